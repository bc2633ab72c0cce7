"""Figures of a trade study: Sobol' indices, metric vs parameter, and pass/fail and metric maps of a grid.

:func:`study_plots` writes, into the study's output folder:

- ``sobol_<metric>.png`` (Sobol' studies with indices): S1 and ST per parameter with their confidence
  intervals as error bars (and S2 per pair with second order); negative values are drawn as they are;
- ``morris_<metric>.png`` (Morris studies with effects): mu* against sigma per parameter, mu* error
  bars from its bootstrap confidence interval, the sigma = mu* and sigma = 0.1 mu* guides, and the
  parameters ranked by mu* beside it;
- ``metric_vs_param_<metric>.png`` (every study): the metric against each parameter, one panel per
  parameter; in a grid, one line per level of the other parameter (two parameters) or the mean over
  the others (three or more); failed cases marked along the bottom;
- ``passfail_map.png`` and ``grid_<metric>.png`` (grids over exactly two parameters): the grid coloured
  PASS / FAIL / run failed, and a heat map of each numeric metric (``passed`` is the pass/fail map);
- ``convergence.png`` and ``design_map.png`` (optimisations): the objective and the constraint
  violation of every design in the order flown, with the best so far; and the designs flown in the
  plane of each pair of design variables (feasible ones coloured by objective, the best starred).
- ``pareto.png`` (a study with a ``[pareto]`` table): every case faint (passed / broke a limit), the
  non-dominated cases highlighted and joined by the front's staircase, an arrow to the better corner;
  one panel per pair of objectives when there are three or more.

Metric names are sanitised for file names (``max:lca_supply_temp_degF`` → ``max_lca_supply_temp_degF``).
Parameters are labelled in their template units (from the schema), metrics in the unit their name
carries; limits from the workbook's Limits sheet are drawn where they apply.

Like the run plots, matplotlib is used through the object API with the Agg canvas, never pyplot.
"""
from __future__ import annotations

import math
import re
from itertools import combinations
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from ..framework import units
from ..report.figure_workers import draw_forked
from ..report.plots import C_DEMAND, C_LIMIT, C_VALUE, _new_figure, _num, _save, pretty_unit
from .analysis import MORRIS_CONF_LEVEL
from .spec import Study

MORRIS_CONF_PCT = f"{100 * MORRIS_CONF_LEVEL:g}"
C_PASS = "tab:green"
C_FAIL = C_LIMIT
C_RUN_FAILED = "0.6"       # a case whose simulation failed (no metrics)
C_NOT_RUN = "white"        # a grid cell with no stored case
_SUPERSCRIPTS = {"^2": "²", "^3": "³", "^-1": "⁻¹"}


# --- labels and units ---------------------------------------------------------------------------------

def safe_name(metric: str) -> str:
    """A metric name as a file-name part: anything but letters, digits, ``.``, ``-``, ``_`` → ``_``."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", metric).strip("_") or "metric"


def _pretty(unit: str) -> str:
    unit = pretty_unit(unit or "-")
    for k, v in _SUPERSCRIPTS.items():
        unit = unit.replace(k, v)
    return unit


@dataclass
class MetricInfo:
    name: str
    label: str                  # axis label without the unit
    unit: str                   # unit expression ("-" when dimensionless)
    limits: list[tuple[float, str]] = field(default_factory=list)   # (value in `unit`, legend text)
    violated: object = None     # callable(values) -> bool array: the case broke the limit this shows

    @property
    def axis_label(self) -> str:
        return f"{self.label} ({_pretty(self.unit)})"


class _Context:
    """What the figures need besides the data: parameter units, channels, limits."""

    def __init__(self, study: Study):
        self.study = study
        self.schema = None
        self.limits = None       # the Limits sheet (channel, min, max, unit) or None
        try:
            import ttt_cli
            base = ttt_cli.load_params(study.params_path)
            self.schema = base.schema
            self.limits = base.table("Limits")
        except Exception:  # noqa: BLE001 - plots without limits rather than no plots
            try:
                from ..aircraft.defaults import default_schema
                self.schema = default_schema()
            except Exception:  # noqa: BLE001
                self.schema = None
        try:
            from ..aircraft.channels import all_channels
            self.channels = all_channels()
        except Exception:  # noqa: BLE001
            self.channels = {}

    # parameters
    def param_unit(self, name: str) -> str:
        try:
            return self.schema.param(name).unit or "-"
        except Exception:  # noqa: BLE001 - a parameter the schema does not know
            return "?"

    def param_label(self, name: str) -> str:
        return f"{name} ({_pretty(self.param_unit(name))})"

    def param_short(self, name: str, value) -> str:
        if isinstance(value, str):             # a choice: a model, fluid or mission name
            return value
        u = self.param_unit(name)
        return f"{_num(value)} {_pretty(u)}" if u not in ("-", "?") else _num(value)

    # limits
    def _limit_rows(self, base: str) -> list[tuple[str, float, str]]:
        """(bound, value, unit) of every limit on channel ``base``."""
        if self.limits is None:
            return []
        out = []
        chans = list(self.limits["channel"])
        for i, ch in enumerate(chans):
            if ch != base:
                continue
            unit = self.limits["unit"][i] or "-"
            for bound in ("max", "min"):
                v = float(self.limits[bound][i])
                if np.isfinite(v):
                    out.append((bound, v, unit))
        return out

    def metric(self, name: str) -> MetricInfo:
        base_name, at, mission = name.partition("@")
        if at:          # one mission of a several-mission study: that mission's metric, labelled so
            info = self.metric(base_name)
            return replace(info, name=name, label=f"{info.label} on {mission}")
        kind, _, target = name.partition(":")
        from ..framework.results import TOTALS, total_names
        if not _ and kind in total_names():      # a mission total: tms_mass_lb, fuel_burned_kg
            base, unit = kind.rsplit("_", 1)
            return MetricInfo(name, TOTALS[base][2].split(" (")[0], unit)
        if kind == "passed":
            return MetricInfo(name, "passed (1 = every limit held)", "-")
        if kind in ("max", "min", "final", "mean"):
            base, suffix, ch = self._split_channel(target)
            unit = suffix
            info = MetricInfo(name, f"{kind} {base}", unit or "-")
            bounds = {"max": ("max",), "min": ("min",)}.get(kind, ("max", "min"))
            for bound, v, lunit in self._limit_rows(base):
                if bound not in bounds:
                    continue
                try:
                    conv = float(units.convert(v, lunit, unit or "-",
                                               difference=bool(ch and ch.difference)))
                except Exception:  # noqa: BLE001 - a limit in a unit we cannot convert: leave it out
                    continue
                info.limits.append((conv, f"{bound} limit {_num(conv)} {_pretty(unit)}"))
            lims = list(info.limits)
            if lims:
                def violated(y, lims=lims, kind=kind):
                    y = np.asarray(y, float)
                    bad = np.zeros(y.shape, bool)
                    for v, text in lims:
                        bad |= (y > v) if text.startswith("max") else (y < v)
                    return bad
                info.violated = violated
            return info
        if kind == "time_outside":
            info = MetricInfo(name, f"time outside limits, {target}", "s")
            info.violated = lambda y: np.asarray(y, float) > 0
            return info
        if kind == "margin":
            rows = self._limit_rows(target)
            unit = rows[0][2] if rows else "-"
            info = MetricInfo(name, f"margin to limit, {target}", unit)
            info.limits.append((0.0, "margin 0 = on the limit"))
            info.violated = lambda y: np.asarray(y, float) < 0
            return info
        return MetricInfo(name, name, "-")

    def _split_channel(self, target: str):
        """``lca_supply_temp_degF`` → (base, unit expression, Channel or None)."""
        from ..framework.channels import suffix_unit
        for ch in self.channels.values():
            for system, suffix in (("us", ch.us), ("si", ch.si)):
                if ch.name(system) == target:
                    return ch.base, suffix_unit(suffix) if suffix else "-", ch
        parts = target.split("_")           # a plugin channel: the longest suffix that parses as a unit
        for i in range(1, len(parts)):
            suffix = "_".join(parts[i:])
            try:
                units.parse_unit(suffix_unit(suffix))
                return "_".join(parts[:i]), suffix_unit(suffix), None
            except Exception:  # noqa: BLE001
                continue
        return target, "-", None


# --- data helpers -----------------------------------------------------------------------------------------

def _ok(cases: pd.DataFrame) -> np.ndarray:
    return (cases["status"] == "ok").to_numpy() if "status" in cases else np.ones(len(cases), bool)


def _values(cases: pd.DataFrame, column: str) -> np.ndarray:
    """A numeric column (NaN for failed cases and where missing)."""
    if column not in cases:
        return np.full(len(cases), np.nan)
    y = pd.to_numeric(cases[column], errors="coerce").to_numpy(dtype=float)
    return np.where(_ok(cases), y, np.nan)


def _pass_columns(cases: pd.DataFrame) -> list[str]:
    return [c for c in cases.columns if str(c).startswith("pass:")]


def case_passed(cases: pd.DataFrame) -> np.ndarray | None:
    """Per case: 1.0 every limit held, 0.0 a limit broken, NaN the run failed; None if unknown."""
    ok = _ok(cases)
    if "passed" in cases:
        p = pd.to_numeric(cases["passed"], errors="coerce").to_numpy(dtype=float)
        return np.where(ok, p, np.nan)
    cols = _pass_columns(cases)
    if not cols:
        return None
    flags = cases[cols].apply(lambda s: s.map(lambda v: float(bool(v)) if isinstance(v, (bool, np.bool_))
                                              else pd.to_numeric(v, errors="coerce")))
    p = flags.min(axis=1, skipna=True).to_numpy(dtype=float)
    return np.where(ok, p, np.nan)


def _violations(cases: pd.DataFrame, i: int) -> list[str]:
    out = []
    for c in _pass_columns(cases):
        v = cases[c].iloc[i]
        if v is not None and not (isinstance(v, float) and math.isnan(v)) and not bool(v):
            out.append(c[len("pass:"):].replace(".", " "))
    return out


def _legend_below(ax, handles, ncol=None, fontsize=8.5, title=None, offset=-0.16):
    handles = [h for h in handles if h is not None]
    if handles:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, offset), frameon=False,
                  ncol=ncol or min(len(handles), 4), fontsize=fontsize, title=title, title_fontsize=fontsize,
                  handlelength=1.8, columnspacing=1.2)


def _limit_lines(ax, info: MetricInfo, handles: list) -> None:
    for v, text in info.limits:
        ax.axhline(v, color=C_LIMIT, ls="--", lw=1.3, zorder=1)
        handles.append(Line2D([], [], color=C_LIMIT, ls="--", lw=1.3, label=text))


def _passed_axis(ax, info: MetricInfo) -> None:
    if info.name == "passed":
        ax.set_yticks([0, 1], ["0 FAIL", "1 PASS"])
        ax.set_ylim(-0.2, 1.2)


def _panel_grid(n: int) -> tuple[int, int]:
    ncols = n if n <= 3 else (2 if n == 4 else 3)
    return ncols, math.ceil(n / ncols)


# --- Sobol' indices ----------------------------------------------------------------------------------------

def plot_sobol(study: Study, ctx: _Context, sobol: pd.DataFrame, metric: str, path: Path) -> Path:
    """S1 and ST per parameter with confidence intervals; S2 per pair in a second panel if present."""
    info = ctx.metric(metric)
    rows = sobol[sobol["metric"] == metric]
    first = rows[rows["S1"].notna()] if "S1" in rows else rows.iloc[0:0]
    second = rows[rows["S2"].notna()] if "S2" in rows else rows.iloc[0:0]
    fig = _new_figure(figsize=(10, 5.8 if second.empty else 9.5))
    ax = fig.add_subplot(2 if not second.empty else 1, 1, 1)
    names = list(first["parameter"])
    x = np.arange(len(names))
    w = 0.36
    bounds = {p.name: p.bounds for p in study.parameters}
    lows, highs = [0.0], [1.0]
    handles = []
    for off, col, colour, label in ((-w / 2, "S1", C_VALUE, "S1 first order (main effect)"),
                                    (w / 2, "ST", C_DEMAND, "ST total (incl. interactions)")):
        v = pd.to_numeric(first[col], errors="coerce").to_numpy(float)
        e = pd.to_numeric(first[f"{col}_conf"], errors="coerce").to_numpy(float)
        e = np.where(np.isfinite(e), e, 0.0)
        ax.bar(x + off, v, w, color=colour, label=label, zorder=2)
        ax.errorbar(x + off, v, yerr=e, fmt="none", ecolor="black", elinewidth=1.1, capsize=5, zorder=3)
        handles.append(Patch(color=colour, label=label))
        lows.append(float(np.nanmin(v - e)) if len(v) else 0.0)
        highs.append(float(np.nanmax(v + e)) if len(v) else 1.0)
        for xi, vi, ei in zip(x + off, v, e):
            if np.isfinite(vi):
                top = vi + ei if vi >= 0 else vi - ei
                ax.annotate(f"{vi:.2f}\n±{ei:.2f}", (xi, top), xytext=(0, 3 if vi >= 0 else -3),
                            textcoords="offset points", ha="center", va="bottom" if vi >= 0 else "top",
                            fontsize=7.5)
    handles.append(Line2D([], [], color="black", lw=1.1, marker="_", ms=10, label="95 % confidence interval"))
    lo, hi = min(lows), max(highs)
    pad = 0.12 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    ax.axhline(0.0, color="black", lw=0.9, zorder=1)
    ticks = []
    for n in names:
        b = bounds.get(n)
        u = _pretty(ctx.param_unit(n))
        ticks.append(f"{n}\n[{_num(b[0])}, {_num(b[1])}] {u}" if b else n)
    ax.set_xticks(x, ticks, fontsize=8.5)
    ax.set_xlim(-0.6, len(names) - 0.4)
    ax.set_ylabel("Sobol' index (-)")
    ax.grid(True, axis="y", alpha=0.3)
    notes = {str(n) for n in first.get("note", pd.Series(dtype=str)) if isinstance(n, str) and n}
    if notes:
        ax.text(0.5, 0.5, "; ".join(sorted(notes)) + ": indices set to 0", transform=ax.transAxes,
                ha="center", va="center", color="0.35", fontsize=11)
    n_cases = study.sobol_n * (2 * len(study.parameters) + 2 if study.second_order else len(study.parameters) + 2)
    ax.set_title(f"Sobol' indices of {metric} [{_pretty(info.unit)}] — N = {study.sobol_n}, {n_cases} cases\n"
                 "error bars: 95 % confidence; small negative values are estimator noise (shown as computed)",
                 fontsize=11)
    _legend_below(ax, handles, ncol=3, offset=-0.22)
    if not second.empty:
        ax2 = fig.add_subplot(2, 1, 2)
        v = pd.to_numeric(second["S2"], errors="coerce").to_numpy(float)
        e = pd.to_numeric(second["S2_conf"], errors="coerce").to_numpy(float)
        e = np.where(np.isfinite(e), e, 0.0)
        x2 = np.arange(len(v))
        ax2.bar(x2, v, 0.5, color="tab:purple", zorder=2)
        ax2.errorbar(x2, v, yerr=e, fmt="none", ecolor="black", elinewidth=1.1, capsize=5, zorder=3)
        ax2.axhline(0.0, color="black", lw=0.9)
        ax2.set_xticks(x2, [p.replace(" x ", "\n× ") for p in second["parameter"]], fontsize=7.5)
        ax2.set_ylabel("second-order index S2 (-)")
        ax2.grid(True, axis="y", alpha=0.3)
        ax2.set_title("S2: pairwise interactions (error bars: 95 % confidence)", fontsize=10)
    return _save(fig, path)


# --- Morris elementary effects --------------------------------------------------------------------------------

MORRIS_LABELLED = 12        # names written next to the points (all are in the ranking panel)
MORRIS_NEGLIGIBLE = 0.02    # points with mu* below this fraction of the largest are not named


def plot_morris(study: Study, ctx: _Context, morris: pd.DataFrame, metric: str, path: Path) -> Path:
    """Left: mu* (x) against sigma (y) per parameter, the screening plot of Morris (1991) in the mu*
    form of Campolongo et al. (2007). Far right means an influential parameter; high up, an effect
    that changes along the space (non-linear or interacting): above sigma = mu* it changes more than
    its mean size. Right: every parameter ranked by mu*, with the confidence interval and sigma."""
    info = ctx.metric(metric)
    rows = morris[morris["metric"] == metric].sort_values("mu_star", ascending=False, kind="stable")
    names = list(rows["parameter"])
    mu_star = rows["mu_star"].to_numpy(float)
    conf = np.where(np.isfinite(rows["mu_star_conf"].to_numpy(float)), rows["mu_star_conf"].to_numpy(float), 0.0)
    sigma = rows["sigma"].to_numpy(float)
    mu = rows["mu"].to_numpy(float)
    unit = _pretty(info.unit)
    k = len(names)
    fig = _new_figure(figsize=(15, max(6.5, 2.6 + 0.26 * k)))
    gs = fig.add_gridspec(1, 2, width_ratios=[1.35, 1.0])
    ax = fig.add_subplot(gs[0, 0])
    # names where they can be read: the largest mu*, not the crowd of negligible ones at the origin
    small = mu_star <= MORRIS_NEGLIGIBLE * (float(np.max(mu_star)) if k else 0.0)
    # effects of both signs (|mu| well below mu*): the parameter's effect is not monotonic
    mixed = (np.abs(mu) < 0.5 * mu_star) & ~small
    top = max(float(np.max(mu_star + conf)) if k else 0.0, float(np.max(sigma)) if k else 0.0)
    top = top * 1.12 if top > 0 else 1.0
    line = np.array([0.0, top])
    ax.plot(line, line, color="0.35", lw=1.2, zorder=1)
    ax.plot(line, 0.1 * line, color="0.35", lw=1.0, ls=":", zorder=1)
    ax.errorbar(mu_star, sigma, xerr=conf, fmt="none", ecolor="0.25", elinewidth=1.0, capsize=3, zorder=2)
    ax.scatter(mu_star[~mixed & ~small], sigma[~mixed & ~small], s=46, color=C_VALUE, zorder=3)
    ax.scatter(mu_star[small], sigma[small], s=30, color="0.6", zorder=3)
    ax.scatter(mu_star[mixed], sigma[mixed], s=46, facecolors="white", edgecolors=C_DEMAND, linewidths=1.6,
               zorder=3)
    named = [j for j in range(k) if not small[j]][:MORRIS_LABELLED]
    for j in named:
        ax.annotate(names[j], (mu_star[j], sigma[j]), xytext=(5, 4), textcoords="offset points", fontsize=8,
                    zorder=4)
    ax.set_xlim(-0.015 * top, top)
    ax.set_ylim(-0.015 * top, top)
    ax.set_xlabel(f"μ*: mean |elementary effect| ({unit})")
    ax.set_ylabel(f"σ: standard deviation of the elementary effects ({unit})")
    ax.grid(True, alpha=0.3)
    handles = [Line2D([], [], color=C_VALUE, marker="o", ls="none", label="parameter (effects of one sign)"),
               Line2D([], [], color=C_DEMAND, marker="o", mfc="white", mew=1.6, ls="none",
                      label="parameter with effects of both signs (|μ| < μ*/2)"),
               Line2D([], [], color="0.6", marker="o", ls="none",
                      label=f"negligible: μ* ≤ {100 * MORRIS_NEGLIGIBLE:g} % of the largest"),
               Line2D([], [], color="0.25", marker="|", ms=10, ls="none",
                      label=f"μ* {MORRIS_CONF_PCT} % confidence (bootstrap)"),
               Line2D([], [], color="0.35", lw=1.2, label="σ = μ*: above, non-linear or interacting"),
               Line2D([], [], color="0.35", lw=1.0, ls=":", label="σ = 0.1 μ*: below, nearly linear")]
    _legend_below(ax, handles, ncol=2, offset=-0.1)
    unnamed = k - len(named)
    if unnamed:
        ax.text(0.02, 0.98, f"{unnamed} parameter(s) not named here (μ* ≤ {100 * MORRIS_NEGLIGIBLE:g} % of the\n"
                            f"largest, or beyond the {MORRIS_LABELLED} largest): all are ranked on the right",
                transform=ax.transAxes, ha="left", va="top", fontsize=8, color="0.35")
    notes = {str(n) for n in rows.get("note", pd.Series(dtype=str)) if isinstance(n, str) and n}
    if notes:
        ax.text(0.5, 0.5, "; ".join(sorted(notes)), transform=ax.transAxes, ha="center", va="center",
                color="0.35", fontsize=11)
    # ranking: every parameter, largest mu* on top
    ax2 = fig.add_subplot(gs[0, 1])
    yv = np.arange(k)[::-1]
    ax2.barh(yv, mu_star, 0.6, color=C_VALUE, zorder=2, label="μ*")
    ax2.errorbar(mu_star, yv, xerr=conf, fmt="none", ecolor="black", elinewidth=1.0, capsize=3, zorder=3)
    ax2.plot(sigma, yv, "D", color=C_DEMAND, ms=5, zorder=4, label="σ")
    bounds = {p.name: p.bounds for p in study.parameters}
    ticks = []
    for n in names:
        b = bounds.get(n)
        ticks.append(f"{n} [{_num(b[0])}, {_num(b[1])}] {_pretty(ctx.param_unit(n))}" if b else n)
    ax2.set_yticks(yv, ticks, fontsize=8 if k <= 20 else 7)
    ax2.set_ylim(-0.7, k - 0.3)
    ax2.set_xlim(0, top)
    ax2.set_xlabel(f"μ* with its {MORRIS_CONF_PCT} % confidence, and σ ({unit})")
    ax2.grid(True, axis="x", alpha=0.3)
    _legend_below(ax2, [Patch(color=C_VALUE, label="μ*"), Line2D([], [], color=C_DEMAND, marker="D", ls="none",
                                                                     label="σ")], ncol=2, offset=-0.1)
    used = int(rows["trajectories"].iloc[0]) if k else 0
    dropped = int(rows["dropped"].iloc[0]) if k else 0
    fig.suptitle(f"{study.name}: Morris screening of {metric} [{unit}] — {used} trajectories"
                 + (f" ({dropped} dropped: a failed case or no value)" if dropped else "")
                 + f", {study.morris_levels} levels, {k} parameters\n"
                   "elementary effect = change of the metric over one step ÷ the step as a fraction of the "
                   "parameter's range", fontsize=11)
    return _save(fig, path)


# --- metric vs parameter ----------------------------------------------------------------------------------------

def plot_metric_vs_params(study: Study, ctx: _Context, cases: pd.DataFrame, metric: str, path: Path) -> Path:
    """One panel per parameter: the metric against it; failed cases marked on the x axis."""
    info = ctx.metric(metric)
    params = [p.name for p in study.parameters]
    ncols, nrows = _panel_grid(len(params))
    two_grid = study.method == "grid" and len(params) == 2
    fig = _new_figure(figsize=(max(10.0, 5.2 * ncols), 4.4 * nrows + (1.0 if two_grid else 0.6)))
    y = _values(cases, metric)
    ok = _ok(cases)
    passed = case_passed(cases)
    common: dict[str, object] = {}          # legend entries shared by every panel (one figure legend)

    def keep(h):
        common.setdefault(h.get_label(), h)

    for k, pname in enumerate(params):
        ax = fig.add_subplot(nrows, ncols, k + 1)
        xv, xticks, xlabels = _axis_values(study, cases, pname) if pname in cases else \
            (np.full(len(cases), np.nan), None, None)
        if study.method == "grid":
            levels = next(p.levels for p in study.parameters if p.name == pname)
            if xticks is not None:                    # choices: drawn at their index
                levels = tuple(float(i) for i in xticks)
            others = [p for p in study.parameters if p.name != pname]
            if len(others) == 1:
                other = others[0]
                ov, oticks, _ = _axis_values(study, cases, other.name)
                cmap = _level_cmap()
                n_lv = len(other.levels)
                # 0/1 lines of different levels would hide each other: spread them a little
                spread = 0.05 if metric == "passed" and n_lv > 1 else 0.0
                level_handles = []
                for j, lvl in enumerate(other.levels):
                    sel = np.isclose(ov, j if oticks is not None else lvl)
                    order = np.argsort(xv[sel])
                    colour = cmap(j / max(1, n_lv - 1))
                    dy = spread * (j - (n_lv - 1) / 2) / max(1, (n_lv - 1) / 2)
                    # thinner lines and smaller markers for later levels: coincident lines stay visible
                    f = j / max(1, n_lv - 1)
                    # choices along x are not a scale: markers, no line between them
                    (ln,) = ax.plot(xv[sel][order], y[sel][order] + dy, "o" if xticks is not None else "o-",
                                    color=colour, lw=3.0 - 1.8 * f,
                                    ms=9.0 - 5.0 * f, label=ctx.param_short(other.name, lvl))
                    level_handles.append(ln)
                ax.legend(handles=level_handles, loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False,
                          ncol=min(len(level_handles), 6), fontsize=8.5, title=f"lines: {other.name} =",
                          title_fontsize=8.5, handlelength=1.8, columnspacing=1.2)
            else:
                ax.plot(xv, y, "o", color=C_VALUE, alpha=0.35, ms=4, zorder=2)
                means = [np.nanmean(y[np.isclose(xv, lvl)]) if np.any(np.isfinite(y[np.isclose(xv, lvl)]))
                         else np.nan for lvl in levels]
                keep(Line2D([], [], color=C_VALUE, marker="o", ls="none", alpha=0.5, label="case"))
                (ln,) = ax.plot(levels, means, "-", color=C_VALUE, lw=2,
                                label="mean over the other parameters" if others else "case")
                if others:
                    keep(ln)
            ax.set_xticks(list(levels), xlabels or [_num(v) for v in levels])
        else:
            if xticks is not None:
                ax.set_xticks(xticks, xlabels)
            colours = np.array([C_VALUE] * len(cases), dtype=object)
            if passed is not None and metric != "passed":
                colours = np.where(passed == 1, C_PASS, np.where(passed == 0, C_FAIL, C_VALUE))
                n_p, n_f = int(np.sum(passed == 1)), int(np.sum(passed == 0))
                keep(Line2D([], [], color=C_PASS, marker="o", ls="none", label=f"case: every limit held ({n_p})"))
                keep(Line2D([], [], color=C_FAIL, marker="o", ls="none", label=f"case: a limit broken ({n_f})"))
            else:
                keep(Line2D([], [], color=C_VALUE, marker="o", ls="none", label="case"))
            good = np.isfinite(y) & np.isfinite(xv)
            ax.scatter(xv[good], y[good], c=list(colours[good]), s=22, alpha=0.75, edgecolors="none", zorder=2)
            if good.sum() >= 20:                      # binned mean: the main effect S1 measures
                edges = np.linspace(np.min(xv[good]), np.max(xv[good]), 6)
                mids, means = [], []
                for a, b in zip(edges[:-1], edges[1:]):
                    sel = good & (xv >= a) & (xv <= b)
                    if sel.any():
                        mids.append(0.5 * (a + b))
                        means.append(float(np.mean(y[sel])))
                (ln,) = ax.plot(mids, means, "-", color="black", lw=1.6, label="mean in 5 equal bins")
                keep(ln)
        if (~ok).any():
            ax.plot(xv[~ok], np.zeros((~ok).sum()), "X", color=C_RUN_FAILED, ms=9, mec="black", mew=0.6,
                    transform=ax.get_xaxis_transform(), clip_on=False, zorder=4)
            keep(Line2D([], [], color=C_RUN_FAILED, marker="X", mec="black", mew=0.6, ls="none", ms=8,
                        label=f"run failed: no value ({(~ok).sum()} case{'s' if (~ok).sum() > 1 else ''}, "
                              "marked on the x axis)"))
        if not np.isfinite(y).any():
            ax.text(0.5, 0.5, "no successful case", transform=ax.transAxes, ha="center", va="center",
                    color="0.3", fontsize=11, bbox=dict(facecolor="white", edgecolor="0.6"), zorder=5)
        lim_handles: list = []
        _limit_lines(ax, info, lim_handles)
        for h in lim_handles:
            keep(h)
        _passed_axis(ax, info)
        ax.set_xlabel(pname + " (choice)" if xticks is not None else ctx.param_label(pname))
        ax.set_ylabel(info.axis_label)
        ax.grid(True, alpha=0.3)
        ax.set_title(f"vs {pname}", fontsize=10)
    if common:
        fig.legend(handles=list(common.values()), loc="outside lower center", ncol=min(len(common), 4),
                   frameon=False, fontsize=9)
    n_ok = int(np.isfinite(y).sum())
    fig.suptitle(f"{study.name}: {metric} vs each parameter — {n_ok} of {len(cases)} cases with a value",
                 fontsize=12, fontweight="bold")
    return _save(fig, path)


def _level_cmap():
    from matplotlib import colormaps
    cm = colormaps["viridis"]
    return lambda f: cm(0.05 + 0.8 * f)     # not the palest yellow: it disappears on white


# --- two-parameter grids ---------------------------------------------------------------------------------------

def _grid_index(study: Study, cases: pd.DataFrame):
    """(x levels, y levels, {(ix, iy): row index}) for a grid over two parameters."""
    px, py = study.parameters
    xs, ys = np.asarray(px.levels), np.asarray(py.levels)
    cell = {}
    xv, _, _ = _axis_values(study, cases, px.name)       # a choice: its index
    yv, _, _ = _axis_values(study, cases, py.name)
    xpos = np.arange(len(xs)) if px.categorical else xs
    ypos = np.arange(len(ys)) if py.categorical else ys
    for r in range(len(cases)):
        ix = np.nonzero(np.isclose(xpos, xv[r]))[0]
        iy = np.nonzero(np.isclose(ypos, yv[r]))[0]
        if len(ix) and len(iy):
            cell[(int(ix[0]), int(iy[0]))] = r
    return px, py, xs, ys, cell


def _grid_axes(ax, ctx: _Context, px, py, xs, ys) -> None:
    ax.set_xticks(range(len(xs)), [str(v) if px.categorical else _num(v) for v in xs])
    ax.set_yticks(range(len(ys)), [str(v) if py.categorical else _num(v) for v in ys])
    ax.set_xlim(-0.5, len(xs) - 0.5)
    ax.set_ylim(-0.5, len(ys) - 0.5)
    ax.set_xlabel(ctx.param_label(px.name) + "  (grid levels)")
    ax.set_ylabel(ctx.param_label(py.name) + "  (grid levels)")
    ax.set_xticks(np.arange(len(xs) + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(len(ys) + 1) - 0.5, minor=True)
    ax.grid(True, which="minor", color="white", lw=2)
    ax.tick_params(which="minor", length=0)


def _cell_fontsize(nx: int, ny: int) -> float:
    return max(6.0, min(11.0, 40.0 / max(nx, ny, 1)))


def plot_passfail_map(study: Study, ctx: _Context, cases: pd.DataFrame, path: Path) -> Path:
    """The two-parameter grid coloured PASS (green), FAIL (red), run failed (grey), not run (white)."""
    px, py, xs, ys, cell = _grid_index(study, cases)
    passed = case_passed(cases)
    ok = _ok(cases)
    code = np.full((len(ys), len(xs)), 0)            # 0 not run, 1 run failed, 2 FAIL, 3 PASS
    for (ix, iy), r in cell.items():
        if not ok[r]:
            code[iy, ix] = 1
        elif passed is None or np.isnan(passed[r]):
            code[iy, ix] = 3
        else:
            code[iy, ix] = 3 if passed[r] == 1 else 2
    fig = _new_figure(figsize=(10, 6.2))
    ax = fig.add_subplot()
    cmap = ListedColormap([C_NOT_RUN, C_RUN_FAILED, C_FAIL, C_PASS])
    ax.imshow(code, origin="lower", cmap=cmap, norm=BoundaryNorm([-0.5, 0.5, 1.5, 2.5, 3.5], 4), aspect="auto",
              alpha=0.85, extent=(-0.5, len(xs) - 0.5, -0.5, len(ys) - 0.5), interpolation="nearest")
    fs = _cell_fontsize(len(xs), len(ys))
    for iy in range(len(ys)):
        for ix in range(len(xs)):
            r = cell.get((ix, iy))
            c = code[iy, ix]
            if c == 0:
                text = "not run"
            elif c == 1:
                err = str(cases["error"].iloc[r]) if "error" in cases else ""
                text = "run failed\n" + err.split(":")[0][:28]
            elif c == 2:
                bad = _violations(cases, r)
                text = "FAIL\n" + "\n".join(bad[:3]) + ("\n…" if len(bad) > 3 else "")
            else:
                text = "PASS"
            ax.text(ix, iy, text, ha="center", va="center", fontsize=fs if c != 2 else fs * 0.8,
                    fontweight="bold" if c in (2, 3) else "normal", color="black" if c != 2 else "white")
    _grid_axes(ax, ctx, px, py, xs, ys)
    n_pass, n_fail, n_err = int((code == 3).sum()), int((code == 2).sum()), int((code == 1).sum())
    n_todo = int((code == 0).sum())
    ax.set_title(f"{study.name}: every limit held? — {n_pass} PASS, {n_fail} FAIL, {n_err} run failed"
                 + (f", {n_todo} not run" if n_todo else "") + f" of {len(xs) * len(ys)} cases", fontsize=11)
    handles = [Patch(color=C_PASS, alpha=0.85, label="PASS: every limit held"),
               Patch(color=C_FAIL, alpha=0.85, label="FAIL: limit(s) broken (listed)"),
               Patch(color=C_RUN_FAILED, alpha=0.85, label="run failed (no result)")]
    if (code == 0).any():
        handles.append(Patch(facecolor=C_NOT_RUN, edgecolor="0.5", label="not run yet"))
    _legend_below(ax, handles, ncol=len(handles), fontsize=9, offset=-0.13)
    return _save(fig, path)


def plot_grid_metric(study: Study, ctx: _Context, cases: pd.DataFrame, metric: str, path: Path) -> Path:
    """Heat map of one metric over a two-parameter grid; values written in the cells."""
    from matplotlib import colormaps
    info = ctx.metric(metric)
    px, py, xs, ys, cell = _grid_index(study, cases)
    y = _values(cases, metric)
    Z = np.full((len(ys), len(xs)), np.nan)
    for (ix, iy), r in cell.items():
        Z[iy, ix] = y[r]
    fig = _new_figure(figsize=(10, 6.2))
    ax = fig.add_subplot()
    cmap = colormaps["viridis"].with_extremes(bad=C_RUN_FAILED)
    finite = Z[np.isfinite(Z)]
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        if hi - lo <= 1e-12 * max(1.0, abs(hi)):
            lo, hi = lo - 0.5 * max(1.0, abs(lo) * 0.01), hi + 0.5 * max(1.0, abs(hi) * 0.01)
    else:
        lo, hi = 0.0, 1.0
    norm = Normalize(lo, hi)
    im = ax.imshow(np.ma.masked_invalid(Z), origin="lower", cmap=cmap, norm=norm, aspect="auto",
                   extent=(-0.5, len(xs) - 0.5, -0.5, len(ys) - 0.5), interpolation="nearest")
    bad = info.violated(Z) if info.violated is not None else np.zeros(Z.shape, bool)
    fs = _cell_fontsize(len(xs), len(ys))
    ok = _ok(cases)
    for iy in range(len(ys)):
        for ix in range(len(xs)):
            v = Z[iy, ix]
            r = cell.get((ix, iy))
            if np.isfinite(v):
                rgba = cmap(norm(v))
                lum = 0.299 * rgba[0] + 0.587 * rgba[1] + 0.114 * rgba[2]
                ax.text(ix, iy, _num(v), ha="center", va="center", fontsize=fs,
                        color="black" if lum > 0.5 else "white", fontweight="bold" if bad[iy, ix] else "normal")
                if bad[iy, ix]:
                    ax.add_patch(Rectangle((ix - 0.47, iy - 0.47), 0.94, 0.94, fill=False, ec=C_LIMIT, lw=3))
            else:
                ax.text(ix, iy, "not run" if r is None else ("run failed" if not ok[r] else "no value"),
                        ha="center", va="center", fontsize=fs * 0.9, color="black")
    if finite.size:
        cb = fig.colorbar(im, ax=ax, pad=0.02)
        cb.set_label(info.axis_label)
        for v, text in info.limits:
            if lo <= v <= hi:
                cb.ax.axhline(v, color=C_LIMIT, lw=2.5)
    else:
        ax.text(0.5, 0.93, f"no case with a value of {metric}", transform=ax.transAxes, ha="center",
                fontsize=11, bbox=dict(facecolor="white", edgecolor="0.6"))
    _grid_axes(ax, ctx, px, py, xs, ys)
    ax.set_title(f"{study.name}: {metric} [{_pretty(info.unit)}] over the grid", fontsize=11)
    handles = []
    if info.violated is not None:
        kind = metric.partition(":")[0]
        what = {"time_outside": "time outside > 0", "margin": "margin < 0"}.get(kind, ", ".join(
            t for _, t in info.limits))
        if not finite.size:
            pass
        elif bad.any():
            handles.append(Patch(facecolor="none", edgecolor=C_LIMIT, lw=3, label=f"limit broken ({what})"))
        else:
            held = {"time_outside": "no time outside the limits", "margin": "margin >= 0"}.get(
                kind, ", ".join(t for _, t in info.limits))
            handles.append(Patch(facecolor="none", edgecolor="none", label=f"limit held in every case ({held})"))
    for v, text in info.limits:
        if finite.size and lo <= v <= hi:
            handles.append(Line2D([], [], color=C_LIMIT, lw=2.5, label=f"{text} (on the colour bar)"))
    if np.isnan(Z).any():
        handles.append(Patch(color=C_RUN_FAILED, label="no value (run failed / not run)"))
    _legend_below(ax, handles, ncol=max(1, len(handles)), fontsize=9, offset=-0.13)
    return _save(fig, path)


# --- Pareto front -------------------------------------------------------------------------------------------------

PARETO_LABELLED = 15        # front points named by case id when the front is at most this long
PARETO_MARGIN = 0.16        # axes margin (fraction of the data's span) that keeps the "better" arrow clear


def _staircase(x: np.ndarray, y: np.ndarray, sx: float, sy: float) -> tuple[np.ndarray, np.ndarray]:
    """The boundary of the region a 2-D front dominates, through its points: in "lower is better" space
    (u = sx x, v = sy y) the points sorted by u have v falling, and each step goes across then down."""
    u, v = sx * np.asarray(x, float), sy * np.asarray(y, float)
    order = np.lexsort((v, u))
    u, v = u[order], v[order]
    pu, pv = [u[0]], [v[0]]
    for k in range(1, len(u)):
        pu += [u[k], u[k]]
        pv += [pv[-1], v[k]]
    return sx * np.array(pu), sy * np.array(pv)


def _better_arrow(ax, sx: float, sy: float) -> None:
    """A short arrow into the corner where both objectives of the panel are better, with "better" along
    the edge beside it: both inside the margin the axes keep (:data:`PARETO_MARGIN`), clear of the points
    even when the front sits in that corner."""
    cx, cy = (0.012 if sx > 0 else 0.988), (0.015 if sy > 0 else 0.985)
    tx, ty = cx + (0.06 if sx > 0 else -0.06), cy + (0.06 if sy > 0 else -0.06)
    ax.annotate("", xy=(cx, cy), xytext=(tx, ty), xycoords="axes fraction", textcoords="axes fraction",
                zorder=6, arrowprops=dict(arrowstyle="-|>", color="0.3", lw=2.0, shrinkA=0, shrinkB=0))
    ax.text(tx + (0.012 if sx > 0 else -0.012), cy, "better", transform=ax.transAxes,
            ha="left" if sx > 0 else "right", va="bottom" if sy > 0 else "top", fontsize=9, fontweight="bold",
            color="0.3", zorder=6)


def _limit_in_view(ax, v: float, axis: str, text: str) -> str:
    """Draw a limit as a dashed line when it falls inside the data's range (padded); one far outside
    would squeeze the front into a corner, so it is only named."""
    lo, hi = ax.get_xlim() if axis == "x" else ax.get_ylim()
    pad = 0.25 * (hi - lo)
    if lo - pad <= v <= hi + pad:
        (ax.axvline if axis == "x" else ax.axhline)(v, color=C_LIMIT, ls="--", lw=1.3, zorder=1)
        return text
    return f"{text} (off the axis: every case is {'below' if v > hi else 'above'} it)"


def plot_pareto(study: Study, ctx: _Context, cases: pd.DataFrame, pareto: dict, path: Path) -> Path:
    """The front of a study's ``[pareto]`` objectives: all cases faint (green passed every limit, red
    x broke one), the non-dominated cases large with a black edge, joined by the front's staircase;
    limits as dashed lines, the better corner marked. With three or more objectives, one panel per pair:
    the markers are the front of all objectives, the staircase the front of that pair alone."""
    from .pareto import non_dominated
    spec = study.pareto
    objs = list(spec.objectives)
    pairs = list(combinations(range(len(objs)), 2))
    ncols, nrows = _panel_grid(len(pairs))
    fig = _new_figure(figsize=(6.4 * ncols if len(pairs) > 1 else 10.5, 5.6 * nrows if len(pairs) > 1 else 7.2))
    eligible, front, passed = pareto["eligible"], pareto["front"], pareto["passed"]
    ok = _ok(cases)
    vals = [_values(cases, o.metric.name) for o in objs]
    signs = [1.0 if o.sense == "min" else -1.0 for o in objs]
    infos = [ctx.metric(o.metric.name) for o in objs]
    done_pass = ok & passed
    done_fail = ok & ~passed
    handles: dict[str, object] = {}

    def keep(h):
        handles.setdefault(h.get_label(), h)

    for n, (i, j) in enumerate(pairs):
        ax = fig.add_subplot(nrows, ncols, n + 1)
        x, y = vals[i], vals[j]
        for sel, style, label in ((done_pass & ~front, dict(marker="o", color=C_PASS, alpha=0.4, s=20,
                                                              edgecolors="none"), "case: every limit held"),
                                  (done_fail & ~front, dict(marker="x", color=C_FAIL, alpha=0.5, s=22,
                                                              linewidths=1.0), "case: a limit broken")):
            sel = sel & np.isfinite(x) & np.isfinite(y)
            ax.scatter(x[sel], y[sel], zorder=2, **style)
            keep(Line2D([], [], ls="none", marker=style["marker"], color=style["color"], alpha=min(1.0, 2 * style["alpha"]),
                        label=f"{label} ({int((done_pass if style['marker'] == 'o' else done_fail).sum())})"))
        # the staircase: the whole front with two objectives, the pair's own front with more
        fr2 = front if len(objs) == 2 else non_dominated(
            np.where(eligible[:, None], np.column_stack([signs[i] * x, signs[j] * y]), np.nan))
        if fr2.any():
            sx_, sy_ = _staircase(x[fr2], y[fr2], signs[i], signs[j])
            label = "Pareto front" if len(objs) == 2 else "front of this pair alone"
            (ln,) = ax.plot(sx_, sy_, "-", color="black", lw=1.6, zorder=3, label=label)
            keep(ln)
        for sel, colour, label in ((front & passed, C_PASS, "on the front, every limit held"),
                                   (front & ~passed, C_FAIL, "on the front, a limit broken")):
            if sel.any():
                ax.scatter(x[sel], y[sel], s=70, color=colour, edgecolors="black", linewidths=1.3, zorder=4)
            keep(Line2D([], [], ls="none", marker="o", ms=9, color=colour, mec="black", mew=1.3,
                        label=f"{label} ({int(sel.sum())})" + ("" if len(objs) == 2 else
                                                                 f", of all {len(objs)} objectives")))
        if front.sum() <= PARETO_LABELLED:
            for r in np.flatnonzero(front):
                ax.annotate(f"#{cases['case_id'].iloc[r]}", (x[r], y[r]), xytext=(6, 5), textcoords="offset points",
                            fontsize=8, color="0.2", zorder=5)
        ax.margins(PARETO_MARGIN)
        for k, axis in ((i, "x"), (j, "y")):
            for v, text in infos[k].limits:
                shown = _limit_in_view(ax, v, axis, text)
                keep(Line2D([], [], color=C_LIMIT, ls="--", lw=1.3, label=f"{objs[k].metric.name}: {shown}"))
        if not (np.isfinite(x) & np.isfinite(y)).any():
            ax.text(0.5, 0.5, "no case with both values", transform=ax.transAxes, ha="center", va="center",
                    color="0.3", fontsize=11, bbox=dict(facecolor="white", edgecolor="0.6"), zorder=5)
        _better_arrow(ax, signs[i], signs[j])
        better = {1.0: "lower is better", -1.0: "higher is better"}
        ax.set_xlabel(f"{infos[i].axis_label}: {better[signs[i]]}")
        ax.set_ylabel(f"{infos[j].axis_label}: {better[signs[j]]}")
        ax.grid(True, alpha=0.3)
        if len(pairs) > 1:
            ax.set_title(f"{objs[i].metric.name} vs {objs[j].metric.name}", fontsize=10)
    fig.legend(handles=list(handles.values()), loc="outside lower center", ncol=min(len(handles), 3),
               frameon=False, fontsize=9)
    n_fail_run = int((~ok).sum())
    rule = "only cases that held every limit may be on it" if spec.passing_only else \
        "any finished case may be on it"
    fig.suptitle(f"{study.name}: Pareto front — {int(front.sum())} of {len(cases)} cases non-dominated "
                 f"({int((front & passed).sum())} held every limit)"
                 + (f"; {n_fail_run} run(s) failed, not shown" if n_fail_run else "")
                 + f"\n{len(objs)} objectives; {rule}", fontsize=12, fontweight="bold")
    return _save(fig, path)


# --- entry point ------------------------------------------------------------------------------------------------

def _screened(study: Study, morris_df: pd.DataFrame | None, metric: str) -> Study:
    """The study as the metric-vs-parameter figure shows it: a Morris screen of many parameters is cut
    to the :data:`MORRIS_LABELLED` largest mu* of that metric (one panel each), not 40 panels."""
    if study.method != "morris" or len(study.parameters) <= MORRIS_LABELLED or morris_df is None:
        return study
    rows = morris_df[morris_df["metric"] == metric].sort_values("mu_star", ascending=False, kind="stable")
    top = list(rows["parameter"])[:MORRIS_LABELLED]
    if not top:
        return study
    return replace(study, parameters=tuple(p for p in study.parameters if p.name in top))


# --- optimisation ------------------------------------------------------------------------------------------

MAP_VARIABLES = 4        # design-map panels: every pair of the first four design variables


def _objective_label(study: Study, ctx: _Context) -> str:
    opt = study.optimize
    if len(opt.objective) == 1 and opt.objective[0][1] == 1.0:
        return ctx.metric(opt.objective[0][0]).axis_label
    return "objective: " + opt.objective_sum


def _generation_lines(ax, history: pd.DataFrame) -> None:
    """Dotted lines where each generation starts, numbered along the top (at most ~12 labels)."""
    starts = history.groupby("generation").head(1)
    step = max(1, math.ceil(len(starts) / 12))
    for j, (_i, row) in enumerate(starts.iterrows()):
        x = float(history.index.get_loc(_i)) + 0.5
        ax.axvline(x, color="0.75", ls=":", lw=0.9, zorder=0)
        if j % step == 0:
            ax.text(x + 0.3, 1.0, f"g{int(row['generation'])}", transform=ax.get_xaxis_transform(), fontsize=7.5,
                    color="0.4", va="bottom", ha="left")


def plot_convergence(study: Study, ctx: _Context, history: pd.DataFrame, path: Path) -> Path:
    """Objective (top) and constraint violation (bottom) of every design in the order flown."""
    fig = _new_figure(figsize=(10, 7.6))
    top, bottom = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    n = np.arange(1, len(history) + 1)
    feas = history["feasible"].to_numpy(bool)
    obj = pd.to_numeric(history["objective"], errors="coerce").to_numpy(float)
    viol = pd.to_numeric(history["violation"], errors="coerce").to_numpy(float)
    top.scatter(n[~feas], obj[~feas], s=14, color=C_FAIL, alpha=0.35, edgecolors="none",
                label=f"infeasible design ({int((~feas).sum())})")
    top.scatter(n[feas], obj[feas], s=22, color=C_PASS, alpha=0.85, edgecolors="none",
                label=f"feasible design ({int(feas.sum())})")
    best = pd.to_numeric(history["best_so_far"], errors="coerce").to_numpy(float)
    if np.isfinite(best).any():
        top.step(n, best, where="post", color="black", lw=1.8, label="best feasible so far")
        top.set_title(f"best feasible objective {best[-1]:.6g} after {len(history)} missions", fontsize=10)
    else:
        top.set_title(f"no feasible design in {len(history)} missions", fontsize=10, color=C_FAIL)
    top.set_ylabel(_objective_label(study, ctx))
    top.grid(True, alpha=0.3)
    _generation_lines(top, history)
    _legend_below(top, top.get_legend_handles_labels()[0], offset=-0.12)
    bottom.scatter(n, np.where(viol > 0, viol, np.nan), s=14, color=C_FAIL, alpha=0.6, edgecolors="none",
                   label="violation of an infeasible design")
    least = np.minimum.accumulate(np.where(np.isfinite(viol), viol, np.inf))
    shown = np.where(least > 0, least, np.nan)
    bottom.step(n, shown, where="post", color="black", lw=1.6, label="least violation so far (gone: feasible)")
    if np.isfinite(np.where(viol > 0, viol, np.nan)).any():
        bottom.set_yscale("log")
    else:
        bottom.text(0.5, 0.5, "every design met every constraint", transform=bottom.transAxes, ha="center",
                    va="center", color="0.3", fontsize=11)
        bottom.set_yticks([0.0])
    bottom.set_ylabel("constraint violation (limit units; 0 = feasible)")
    bottom.set_xlabel("missions flown, in the order the optimiser asked (g = generation)")
    bottom.grid(True, alpha=0.3, which="both")
    _generation_lines(bottom, history)
    _legend_below(bottom, bottom.get_legend_handles_labels()[0], offset=-0.2)
    for ax in (top, bottom):
        ax.set_xlim(0, len(history) + 1)
    cons = "; ".join(c.text for c in study.optimize.constraints) or "none"
    fig.suptitle(f"{study.name}: {study.optimize.objective_text} — "
                 f"constraints: {cons}", fontsize=11, fontweight="bold")
    return _save(fig, path)


def _axis_values(study: Study, frame: pd.DataFrame, name: str):
    """(values on the axis, tick positions, tick labels), ticks and labels None for a number: a choice
    (a model, fluid or mission name) is drawn at its index in the study's list."""
    p = next(p for p in study.parameters if p.name == name)
    if p.categorical:
        index = {c: i for i, c in enumerate(p.levels)}
        return frame[name].map(index).to_numpy(float), list(range(len(p.levels))), list(p.levels)
    return pd.to_numeric(frame[name], errors="coerce").to_numpy(float), None, None


def plot_design_map(study: Study, ctx: _Context, history: pd.DataFrame, best_id: int | None, path: Path) -> Path:
    """The designs flown in the plane of each pair of design variables: infeasible ones as grey
    crosses, feasible ones coloured by objective, the best as a star; one variable: objective vs it."""
    names = [p.name for p in study.parameters][:MAP_VARIABLES]
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]] or [(names[0], None)]
    ncols, nrows = _panel_grid(len(pairs))
    fig = _new_figure(figsize=(max(6.8, 5.4 * ncols), 4.9 * nrows + 0.9))
    feas = history["feasible"].to_numpy(bool)
    obj = pd.to_numeric(history["objective"], errors="coerce").to_numpy(float)
    ok_obj = obj[feas & np.isfinite(obj)]
    norm = Normalize(float(ok_obj.min()), float(ok_obj.max()) if np.ptp(ok_obj) > 0 else float(ok_obj.min()) + 1) \
        if ok_obj.size else None
    is_best = (history["case_id"] == best_id).to_numpy() if best_id is not None else np.zeros(len(history), bool)
    sc = None
    for k, (a, b) in enumerate(pairs):
        ax = fig.add_subplot(nrows, ncols, k + 1)
        xa, ta, la = _axis_values(study, history, a)
        if b is None:
            ya, tb, lb = obj, None, None
        else:
            ya, tb, lb = _axis_values(study, history, b)
        ax.scatter(xa[~feas], ya[~feas], marker="x", s=18, color="0.55", lw=0.9, label="infeasible", zorder=2)
        if feas.any():
            sc = ax.scatter(xa[feas], ya[feas], c=obj[feas], cmap="viridis_r" if study.optimize.sense == "minimize"
                            else "viridis", norm=norm, s=30, edgecolors="black", linewidths=0.3, zorder=3,
                            label="feasible (colour: objective)")
        if is_best.any():
            ax.scatter(xa[is_best], ya[is_best], marker="*", s=320, color=C_FAIL, edgecolors="black", linewidths=0.8,
                       zorder=5, label=f"best (case {best_id})")
        for ticks, labels, setter in ((ta, la, ax.set_xticks), (tb, lb, ax.set_yticks)):
            if ticks is not None:
                setter(ticks, labels)
        for p, setter in ((a, ax.set_xlim), (b, ax.set_ylim)):
            pr = next((q for q in study.parameters if q.name == p), None)
            if pr is not None and pr.bounds is not None:
                pad = 0.03 * (pr.bounds[1] - pr.bounds[0])
                setter(pr.bounds[0] - pad, pr.bounds[1] + pad)
        ax.set_xlabel(ctx.param_label(a))
        ax.set_ylabel(ctx.param_label(b) if b is not None else _objective_label(study, ctx))
        ax.grid(True, alpha=0.3)
        if k == 0:
            handles = ax.get_legend_handles_labels()[0]
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False, fontsize=9)
    if sc is not None and pairs[0][1] is not None:
        fig.colorbar(sc, ax=fig.axes, shrink=0.85, label=_objective_label(study, ctx))
    more = f" (first {MAP_VARIABLES} of {len(study.parameters)} variables)" if len(study.parameters) > MAP_VARIABLES \
        else ""
    fig.suptitle(f"{study.name}: {int(feas.sum())} of {len(history)} designs feasible{more}", fontsize=12,
                 fontweight="bold")
    return _save(fig, path)


def study_plots(study: Study, cases_df: pd.DataFrame, sobol_df: pd.DataFrame | None, out_dir,
                processes: int = 2, morris_df: pd.DataFrame | None = None,
                history_df: pd.DataFrame | None = None, best_case_id: int | None = None,
                pareto: dict | None = None) -> list[Path]:
    """Every study figure into ``out_dir``, drawn by ``processes`` processes (see
    :func:`~ttt_cli.report.figure_workers.draw_forked`); returns the paths written (none for an empty
    study)."""
    out_dir = Path(out_dir)
    if cases_df is None or len(cases_df) == 0:
        return []
    ctx = _Context(study)
    metrics = [m.name for m in study.metrics]
    jobs: list = []          # each draws one figure and returns its path
    if study.method == "sobol" and sobol_df is not None and len(sobol_df):
        for m in metrics:
            if (sobol_df["metric"] == m).any():
                jobs.append(partial(plot_sobol, study, ctx, sobol_df, m, out_dir / f"sobol_{safe_name(m)}.png"))
    if study.method == "morris" and morris_df is not None and len(morris_df):
        for m in metrics:
            if (morris_df["metric"] == m).any():
                jobs.append(partial(plot_morris, study, ctx, morris_df, m, out_dir / f"morris_{safe_name(m)}.png"))
    for m in metrics:
        jobs.append(partial(plot_metric_vs_params, _screened(study, morris_df, m), ctx, cases_df, m,
                            out_dir / f"metric_vs_param_{safe_name(m)}.png"))
    if study.method == "optimize" and history_df is not None and len(history_df):
        jobs.append(partial(plot_convergence, study, ctx, history_df, out_dir / "convergence.png"))
        jobs.append(partial(plot_design_map, study, ctx, history_df, best_case_id, out_dir / "design_map.png"))
    if study.method == "grid" and len(study.parameters) == 2:
        jobs.append(partial(plot_passfail_map, study, ctx, cases_df, out_dir / "passfail_map.png"))
        for m in metrics:
            if m != "passed":        # the pass/fail map shows it
                jobs.append(partial(plot_grid_metric, study, ctx, cases_df, m, out_dir / f"grid_{safe_name(m)}.png"))
    if study.pareto is not None and pareto is not None:
        jobs.append(partial(plot_pareto, study, ctx, cases_df, pareto, out_dir / "pareto.png"))
    # the sweep's workers are gone by now: both cores draw (~0.3-0.5 s a figure)
    return draw_forked(jobs, processes)
