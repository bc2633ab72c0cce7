"""What the run figures are drawn from, without matplotlib (so the tables can be written, and the data
handed to figure workers, by a process that never imports it)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from ..framework import units
from ..framework.channels import Channel, suffix_unit
from ..framework.limits import LimitResult

_PRETTY_UNITS = {"degF": "°F", "degC": "°C", "degR": "°R"}


@dataclass
class PlotData:
    """What the figures need; build it with :meth:`from_result`."""

    timeseries: Mapping[str, Any]            # SI columns: time_s + <base>_<si suffix> (arrays or a DataFrame)
    channels: dict[str, Channel]
    limits: list[LimitResult] = field(default_factory=list)
    unit_system: str = "us"
    mission: str = ""                        # the mission flown (metadata "mission" name), for titles

    @classmethod
    def from_result(cls, result, unit_system: str = "us") -> "PlotData":
        if unit_system not in ("us", "si"):
            raise ValueError(f"units must be 'us' or 'si', not {unit_system!r}")
        mission = (result.metadata or {}).get("mission") or {}
        return cls(result.columns, {c.base: c for c in result.channels}, result.limits_in(unit_system),
                   unit_system, str(mission.get("name") or "") if isinstance(mission, dict) else "")

    @property
    def t_s(self) -> np.ndarray:
        return np.asarray(self.timeseries["time_s"], dtype=float)

    @property
    def t_min(self) -> np.ndarray:
        return self.t_s / 60.0

    def has(self, base: str) -> bool:
        return base in self.channels and self.channels[base].name("si") in self.timeseries

    def values(self, base: str) -> np.ndarray:
        """Channel ``base`` in the plotted unit system."""
        ch = self.channels[base]
        return np.asarray(ch.from_si(np.asarray(self.timeseries[ch.name("si")], dtype=float), self.unit_system),
                          dtype=float)

    def unit(self, base: str) -> str:
        """Unit expression of ``base`` in the plotted system (``-`` when dimensionless)."""
        ch = self.channels[base]
        suffix = ch.us if self.unit_system == "us" else ch.si
        return suffix_unit(suffix) if suffix else "-"

    def unit_label(self, base: str) -> str:
        return pretty_unit(self.unit(base))

    def limits_on(self, base: str) -> list[LimitResult]:
        return [lr for lr in self.limits if lr.channel == base]

    def limit_value(self, lr: LimitResult) -> float:
        """A limit converted from its own unit into the plotted unit of its channel."""
        ch = self.channels[lr.channel]
        return float(units.convert(lr.limit, lr.unit or "-", self.unit(lr.channel), difference=ch.difference))


def pretty_unit(unit: str) -> str:
    """``degF`` → ``°F`` (also inside compound units); anything else unchanged."""
    for k, v in _PRETTY_UNITS.items():
        unit = unit.replace(k, v)
    return unit
