"""Error types that carry every problem found, so users fix a file in one pass."""
from __future__ import annotations

from dataclasses import dataclass

# A hostile file can hold 200,000 bad rows or a 35,000-character cell: messages show the first
# MAX_SHOWN problems, cell text cut to MAX_ECHO characters and any line to MAX_LINE.
MAX_SHOWN = 50
MAX_ECHO = 60
MAX_LINE = 500


def clip(value, limit: int = MAX_ECHO) -> str:
    """``repr(value)`` for a message, cut to about ``limit`` characters (long text says how long it was)."""
    if isinstance(value, str) and len(value) > limit:
        return f"{value[:limit - 1] + '…'!r} ({len(value):,} characters)"
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 1] + "…"


@dataclass(frozen=True)
class Problem:
    """One problem in an input: where it is and what was expected."""

    message: str
    file: str | None = None
    sheet: str | None = None
    cell: str | None = None
    key: str | None = None

    def location(self) -> str:
        parts = []
        if self.file:
            parts.append(self.file)
        if self.sheet and self.cell:
            parts.append(f"{self.sheet}!{self.cell}")
        elif self.sheet:
            parts.append(f"sheet {self.sheet!r}")
        if self.key:
            parts.append(self.key)
        return ": ".join(parts)

    def __str__(self) -> str:
        loc = self.location()
        return f"{loc}: {self.message}" if loc else self.message


class InputError(Exception):
    """Bad user input (parameter file, study file, overrides, plugin). Carries all problems found."""

    def __init__(self, problems: list[Problem] | Problem | str, title: str = "invalid input"):
        if isinstance(problems, (Problem, str)):
            problems = [problems if isinstance(problems, Problem) else Problem(problems)]
        self.problems = list(problems)
        self.title = title
        super().__init__(self.render())

    def count(self) -> str:
        n = len(self.problems)
        return f"{n:,} problem{'s' if n != 1 else ''}"

    def lines(self, limit: int = MAX_SHOWN) -> list[str]:
        """The first ``limit`` problems as text, then how many more there are."""
        out = [shorten(str(p)) for p in self.problems[:limit]]
        rest = len(self.problems) - limit
        if rest > 0:
            out.append(f"… and {rest:,} more problem{'s' if rest != 1 else ''}")
        return out

    def render(self) -> str:
        return "\n".join([f"{self.title} ({self.count()}):"] + [f"  - {line}" for line in self.lines()])


def shorten(text: str, limit: int = MAX_LINE) -> str:
    """``text`` cut to ``limit`` characters, ending in an ellipsis when cut."""
    return text if len(text) <= limit else text[:limit - 1] + "…"


class ParameterError(InputError):
    """A parameter file or override set failed validation."""

    def __init__(self, problems, title: str = "invalid parameters"):
        super().__init__(problems, title)


class SimulationError(RuntimeError):
    """The solver failed (step size collapsed, non-finite state)."""
