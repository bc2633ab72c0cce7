"""Figures of a run: the paper's Figures 3-9 (AIAA 2011-5971) and a one-page dashboard.

Every figure is drawn from a :class:`PlotData`: the SI time series, its channel declarations, the
:class:`~ttt_cli.framework.limits.LimitResult` s and the unit system to *label* in. Plots follow the run's
unit system: a run written in US units is plotted in ft, lbf, rpm, lb/s, °F (the paper's units), a run
written in SI in m, N, rad/s, kg/s, K. Limits carry their own unit and are converted to the plotted
unit. Mission time is always in minutes.

matplotlib is used through the object API with the Agg canvas (``FigureCanvasAgg``), never through
pyplot: no global backend switch, no figure manager to leak, safe in notebooks, threads and worker
processes, and no display needed.
"""
from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Callable, Iterable

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter
from matplotlib.transforms import offset_copy

from ..framework import units
from ..framework.limits import LimitResult, violation_windows
from .plot_data import PlotData, pretty_unit  # noqa: F401  (PlotData is part of this module's API)

DPI = 110
FIGSIZE = (10, 5.5)

# colours used the same way in every figure
C_VALUE = "tab:blue"        # the quantity itself (actual)
C_DEMAND = "tab:orange"     # demand / set point / second quantity
C_THIRD = "tab:green"
C_LIMIT = "tab:red"          # limit lines and violation shading
C_SATURATED = "0.55"        # saturated actuator shading (grey)
C_NEGATIVE = "tab:purple"   # negative thrust demand shading
C_LAGGING = "gold"          # a controlled quantity falling short of its demand

VALVE_SATURATION = 0.005    # a valve within this of 0 or 1 counts as saturated

# --- small drawing helpers ---------------------------------------------------------------------------

def _new_figure(figsize=FIGSIZE, layout: str | None = "constrained") -> Figure:
    """An Agg figure; ``layout=None`` for the fixed layouts of the run figures (a layout engine measures
    every text at each save and makes savefig draw the figure twice: ~60 % of a run's plotting time)."""
    fig = Figure(figsize=figsize, dpi=DPI, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    engine = fig.get_layout_engine()
    if engine is not None:
        # lay out once, then save without the engine: with one set, savefig draws the figure twice and
        # lays it out in each draw
        engine.execute(fig)
        fig.set_layout_engine(None)
    # zlib level 1: a third of level 6's encoding time for files ~25 % larger (line art compresses well)
    fig.savefig(path, dpi=DPI, pil_kwargs={"compress_level": 1})
    return path


# fixed layouts, in inches: room for the tick labels and axis labels, a right axis and the legend rows
# below; sized for the widest labels the figures carry (e.g. "-20,000" thrust ticks, two-line labels)
_LEFT_IN, _RIGHT_IN, _RIGHT_TWIN_IN, _TOP_IN = 1.0, 0.3, 0.95, 0.42
_LEGEND_GAP_IN = {False: 0.52, True: 0.47}           # axes bottom to the legend top (full, compact)
_LEGEND_ROW_IN = {False: 0.25, True: 0.2}


def _legend_rows(ax) -> int:
    leg = ax.get_legend()
    return 0 if leg is None else leg.ttt_rows


def _fix_single_layout(fig: Figure, ax) -> None:
    """Place a one-panel figure's axes (and its twin) from the margins above, measuring nothing."""
    w, h = fig.get_size_inches()
    twin = len(fig.axes) > 1
    bottom = _LEGEND_GAP_IN[False] + _LEGEND_ROW_IN[False] * _legend_rows(ax) + 0.12
    fig.subplots_adjust(left=_LEFT_IN / w, right=1 - (_RIGHT_TWIN_IN if twin else _RIGHT_IN) / w,
                        bottom=bottom / h, top=1 - _TOP_IN / h)


def _time_axis(ax, data: PlotData) -> None:
    t = data.t_min
    ax.set_xlim(t[0], t[-1])
    ax.set_xlabel("mission time (min)")
    ax.grid(True, alpha=0.3)


def _thousands(ax, axis: str = "y") -> None:
    """Plain tick labels with thousands separators (no 1e5 offset text)."""
    fmt = FuncFormatter(lambda v, _: f"{v:,.0f}" if abs(v) >= 1000 or v == int(v) else f"{v:g}")
    (ax.yaxis if axis == "y" else ax.xaxis).set_major_formatter(fmt)


def _spans(ax, windows_s: Iterable[tuple[float, float]], color, alpha: float, min_width_min: float = 0.15) -> bool:
    """Shade [start, end] windows given in seconds; returns whether anything was drawn."""
    drawn = False
    for a, b in windows_s:
        a, b = a / 60.0, b / 60.0
        if b - a < min_width_min:
            mid = 0.5 * (a + b)
            a, b = mid - min_width_min / 2, mid + min_width_min / 2
        ax.axvspan(a, b, color=color, alpha=alpha, lw=0, zorder=0)
        drawn = True
    return drawn


def _num(v: float) -> str:
    """Compact number for labels: 65, 291.5, 0.25, 12,000."""
    if abs(v) >= 10000:
        return f"{v:,.0f}"
    if abs(v) >= 100:
        return f"{v:.1f}".rstrip("0").rstrip(".")
    return f"{v:.4g}"


def _windows_where(data: PlotData, mask: np.ndarray) -> list[tuple[float, float]]:
    return violation_windows(data.t_s, np.asarray(mask, bool))


def _limit_lines(ax, data: PlotData, base: str, handles: list, color=C_LIMIT, shade: bool = True,
                 name: str | None = None) -> None:
    """Dashed line per limit on ``base`` and its violation windows shaded."""
    any_violation = False
    for lr in data.limits_on(base):
        v = data.limit_value(lr)
        label = f"{name + ' ' if name else ''}{lr.bound} limit {_num(v)} {data.unit_label(base)}"
        if units.parse_unit(lr.unit or "-") != units.parse_unit(data.unit(base)):
            label += f" ({lr.limit:g} {pretty_unit(lr.unit)})"
        ax.axhline(v, color=color, ls="--", lw=1.4, zorder=3)
        handles.append(Line2D([], [], color=color, ls="--", lw=1.4, label=label))
        if shade and not lr.passed:
            any_violation |= _spans(ax, lr.windows, C_LIMIT, 0.15)
    if any_violation:
        handles.append(Patch(color=C_LIMIT, alpha=0.15, label=f"{name + ' ' if name else ''}limit exceeded"))


def _legend(ax, handles: list, compact: bool, ncol: int | None = None) -> None:
    handles = [h for h in handles if h is not None]
    if not handles:
        return
    # always below the axes (a legend inside would hide data, and "best" cannot see twin axes), a fixed
    # distance under the axes' bottom edge whatever the axes' height
    below = offset_copy(ax.transAxes, fig=ax.figure, y=-_LEGEND_GAP_IN[compact], units="inches")
    ncol = ncol or min(len(handles), 3 if compact else 5)
    style = dict(fontsize=7.5, handlelength=1.8, columnspacing=1.0) if compact else dict(fontsize=9)
    leg = ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below,
                    ncol=ncol, frameon=False, borderaxespad=0, **style)
    leg.ttt_rows = -(-len(handles) // ncol)     # read by the fixed layout (matplotlib keeps ncol private)


def _no_data(ax, title: str, missing: Iterable[str]) -> None:
    ax.set_title(title)
    ax.text(0.5, 0.5, "no data:\n" + "\n".join(missing), ha="center", va="center", transform=ax.transAxes,
            color="0.4")
    ax.set_xticks([])
    ax.set_yticks([])


def _require(ax, data: PlotData, title: str, *bases: str) -> bool:
    missing = [b for b in bases if not data.has(b)]
    if missing:
        _no_data(ax, title, missing)
        return False
    return True


def _plot(ax, data: PlotData, base: str, label: str, color, **kw):
    (line,) = ax.plot(data.t_min, data.values(base), color=color, label=label, **kw)
    return line


# --- the figures, each as a drawer on an Axes ---------------------------------------------------------

def draw_mission(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 3: altitude and Mach number vs mission time."""
    title = "Mission profile" if compact else "Fig. 3 — Mission profile: altitude and Mach number"
    if not _require(ax, data, title, "altitude", "mach"):
        return
    h1 = _plot(ax, data, "altitude", "altitude", C_VALUE, lw=1.8)
    ax.set_ylabel(f"altitude ({data.unit_label('altitude')})", color=C_VALUE)
    ax.set_ylim(bottom=0)
    _thousands(ax)
    ax2 = ax.twinx()
    h2 = _plot(ax2, data, "mach", "Mach number", C_DEMAND, lw=1.8)
    ax2.set_ylabel("Mach number (-)", color=C_DEMAND)
    ax2.set_ylim(0, max(1.0, float(np.nanmax(data.values("mach"))) * 1.1))
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, [h1, h2], compact)


def draw_thrust(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 4: actual vs demanded thrust (all engines), zero line, negative demand shaded."""
    title = "Thrust, all engines" if compact else "Fig. 4 — Actual and demanded thrust (all engines)"
    if not _require(ax, data, title, "thrust", "thrust_demand"):
        return
    demand = data.values("thrust_demand")
    handles = []
    if data.has("thrust_max"):
        handles.append(_plot(ax, data, "thrust_max", "maximum available", "0.5", lw=1.0, ls=":"))
    handles.append(_plot(ax, data, "thrust", "actual", C_VALUE, lw=2.6, zorder=3))
    handles.append(_plot(ax, data, "thrust_demand", "demand", C_DEMAND, lw=1.3, ls="--", zorder=4))
    ax.axhline(0.0, color="black", lw=0.9, zorder=2)
    if _spans(ax, _windows_where(data, demand < 0), C_NEGATIVE, 0.15):
        handles.append(Patch(color=C_NEGATIVE, alpha=0.15, label="demand < 0"))
    ax.set_ylabel(f"thrust ({data.unit_label('thrust')})")
    _thousands(ax)
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact)


def draw_ipp_speed(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 5: IPP shaft speed, actual vs demand; intervals below demand shaded."""
    title = "IPP speed" if compact else "Fig. 5 — IPP rotational speed: actual and demanded"
    if not _require(ax, data, title, "ipp_speed", "ipp_speed_demand"):
        return
    speed, demand = data.values("ipp_speed"), data.values("ipp_speed_demand")
    handles = [_plot(ax, data, "ipp_speed", "actual", C_VALUE, lw=2.6, zorder=3),
               _plot(ax, data, "ipp_speed_demand", "demand", C_DEMAND, lw=1.3, ls="--", zorder=4)]
    if _spans(ax, _windows_where(data, speed < 0.98 * demand), C_LAGGING, 0.3):
        handles.append(Patch(color=C_LAGGING, alpha=0.3, label="actual < 98 % of demand"))
    ax.set_ylabel(f"IPP speed ({data.unit_label('ipp_speed')})")
    _thousands(ax)
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact)


def draw_ipp_valve(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 6: IPP speed-control valve position with actual vs demanded power-turbine flow."""
    title = "IPP valve and PT flow" if compact else \
        "Fig. 6 — IPP speed control valve and power-turbine flow"
    if not _require(ax, data, title, "ipp_valve_position", "ipp_pt_flow", "ipp_pt_flow_demand"):
        return
    pos = data.values("ipp_valve_position")
    handles = [_plot(ax, data, "ipp_valve_position", "valve position", C_THIRD, lw=1.6)]
    ax.set_ylim(-0.03, 1.08)
    ax.set_ylabel("valve position (0 closed, 1 open)", color=C_THIRD)
    if _spans(ax, _windows_where(data, pos >= 1 - VALVE_SATURATION), C_SATURATED, 0.2):
        handles.append(Patch(color=C_SATURATED, alpha=0.2, label="valve fully open"))
    ax2 = ax.twinx()
    handles.append(_plot(ax2, data, "ipp_pt_flow", "PT flow actual", C_VALUE, lw=2.2, zorder=3))
    handles.append(_plot(ax2, data, "ipp_pt_flow_demand", "PT flow demand", C_DEMAND, lw=1.3, ls="--", zorder=4))
    top = float(np.nanmax(np.concatenate([data.values("ipp_pt_flow"), data.values("ipp_pt_flow_demand")])))
    # headroom so flows at their maximum do not sit on the valve's fully-open line
    ax2.set_ylim(0, top * 1.3 if top > 0 else 1.0)
    ax2.set_ylabel(f"power-turbine flow ({data.unit_label('ipp_pt_flow')})")
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact, ncol=5)


def draw_lca(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 7: liquid-cooled-avionics supply temperature, its set point and limit, violations shaded."""
    title = "LCA supply temperature" if compact else \
        "Fig. 7 — Liquid-cooled avionics: PAO supply temperature"
    if not _require(ax, data, title, "lca_supply_temp"):
        return
    handles = []
    if data.has("lca_setpoint"):
        handles.append(_plot(ax, data, "lca_setpoint", "set point", C_DEMAND, lw=1.4, ls="-.", zorder=4))
    handles.append(_plot(ax, data, "lca_supply_temp", "LCA supply", C_VALUE, lw=1.6, zorder=3))
    _limit_lines(ax, data, "lca_supply_temp", handles)
    _annotate_worst(ax, data, "lca_supply_temp", compact)
    ax.set_ylabel(f"PAO temperature into the LCA ({data.unit_label('lca_supply_temp')})")
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact)


def _annotate_worst(ax, data: PlotData, base: str, compact: bool) -> None:
    """Mark the worst value of a violated limit on ``base``."""
    failed = [lr for lr in data.limits_on(base) if not lr.passed]
    if not failed:
        return
    lr = max(failed, key=lambda r: -r.margin)
    ch = data.channels[base]
    v = float(ch.from_si(units.to_si(lr.extreme, lr.unit or "-", difference=ch.difference), data.unit_system))
    t = lr.extreme_time_s / 60
    ax.plot([t], [v], marker="o", color=C_LIMIT, ms=5, zorder=5)
    t0, t1 = data.t_min[0], data.t_min[-1]
    right = t > t0 + 0.75 * (t1 - t0)        # near the right edge: write the label to the left
    ax.annotate(f"{lr.bound} {v:.1f} {data.unit_label(base)}\nat {t:.1f} min", (t, v),
                xytext=(-8 if right else 8, -4), textcoords="offset points", va="top",
                ha="right" if right else "left", fontsize=7 if compact else 9, color=C_LIMIT)


def draw_ftms_bypass(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 8: FTMS heat-exchanger bypass valve position; saturated-closed intervals shaded."""
    title = "FTMS bypass valve" if compact else "Fig. 8 — FTMS heat-exchanger bypass control valve"
    if not _require(ax, data, title, "ftms_bypass_valve_position"):
        return
    pos = data.values("ftms_bypass_valve_position")
    handles = [_plot(ax, data, "ftms_bypass_valve_position", "bypass valve position", C_VALUE, lw=1.6)]
    closed = _windows_where(data, pos <= VALVE_SATURATION)
    if _spans(ax, closed, C_SATURATED, 0.3):
        handles.append(Patch(color=C_SATURATED, alpha=0.3, label="saturated closed (all fuel through HX)"))
    if not compact:
        for a, b in closed:
            if b - a >= 60:
                ax.text((a + b) / 120, 0.5, f"closed {a / 60:.1f}–{b / 60:.1f} min", ha="center",
                        va="center", rotation=90, fontsize=8, color="0.2")
    ax.set_ylim(-0.03, 1.08)
    ax.set_ylabel("bypass valve position\n(0 closed: all fuel via HX, 1 bypassed)" if not compact
                  else "bypass position (0 closed, 1 bypassed)")
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact)


def draw_fuel(ax, data: PlotData, compact: bool = False) -> None:
    """Figure 9: fuel mass and fuel temperatures (tank, to engine) with their limits."""
    title = "Fuel mass and temperature" if compact else "Fig. 9 — Fuel mass and temperature through the mission"
    if not _require(ax, data, title, "fuel_mass", "fuel_tank_temp"):
        return
    handles = [_plot(ax, data, "fuel_mass", "fuel mass", C_VALUE, lw=1.8)]
    ax.set_ylabel(f"fuel mass ({data.unit_label('fuel_mass')})", color=C_VALUE)
    ax.set_ylim(bottom=0)
    _thousands(ax)
    ax2 = ax.twinx()
    handles.append(_plot(ax2, data, "fuel_tank_temp", "tank temperature", C_DEMAND, lw=1.6))
    if data.has("fuel_to_engine_temp"):
        handles.append(_plot(ax2, data, "fuel_to_engine_temp", "fuel to engine", C_THIRD, lw=1.4))
    _limit_lines(ax2, data, "fuel_tank_temp", handles, color=C_DEMAND, name="tank")
    if data.has("fuel_to_engine_temp"):
        _limit_lines(ax2, data, "fuel_to_engine_temp", handles, color=C_THIRD, name="to-engine")
    ax2.set_ylabel(f"fuel temperature ({data.unit_label('fuel_tank_temp')})")
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact)


def draw_limited_channel(ax, data: PlotData, base: str, compact: bool = False) -> None:
    """Any channel with limits: its value, limit lines and violations shaded."""
    ch = data.channels.get(base)
    title = (ch.description if ch else base)
    title = title[0].upper() + title[1:]
    if not _require(ax, data, title, base):
        return
    handles = [_plot(ax, data, base, base.replace("_", " "), C_VALUE, lw=1.6)]
    _limit_lines(ax, data, base, handles)
    _annotate_worst(ax, data, base, compact)
    ax.set_ylabel(f"{base.replace('_', ' ')} ({data.unit_label(base)})")
    _time_axis(ax, data)
    ax.set_title(title)
    _legend(ax, handles, compact)


def draw_limits_status(ax, data: PlotData, fontsize: float = 10) -> None:
    """Text panel: one line per limit, PASS green / FAIL red, with extreme, margin and windows."""
    ax.set_axis_off()
    if not data.limits:
        ax.set_title("Limits: none defined", fontweight="bold")
        return
    n_fail = sum(not lr.passed for lr in data.limits)
    ax.set_title(f"Limits: {'PASS' if n_fail == 0 else 'FAIL'} — {n_fail} of {len(data.limits)} violated",
                 color="tab:green" if n_fail == 0 else C_LIMIT, fontweight="bold", fontsize=fontsize + 2)
    step = min(0.12, 0.92 / (len(data.limits) + 1))
    kw = dict(family="monospace", fontsize=fontsize, va="top", transform=ax.transAxes)
    head = f"{'':6}{'channel':<22}{'limit':>12}{'extreme':>10}{'margin':>9}   outside the limit"
    ax.text(0.0, 0.98, head, fontweight="bold", **kw)
    y = 0.98
    for lr in data.limits:
        y -= step
        unit = pretty_unit(lr.unit or "-")
        bound = f"{'≤' if lr.bound == 'max' else '≥'} {lr.limit:g} {unit}"
        if lr.passed:
            outside = "—"
        else:
            outside = ", ".join(f"{a / 60:.1f}–{b / 60:.1f}" for a, b in lr.windows[:3])
            outside += (" …" if len(lr.windows) > 3 else "") + f" min ({lr.time_outside_s / 60:.1f} min)"
        ax.text(0.0, y, "PASS" if lr.passed else "FAIL", color="tab:green" if lr.passed else C_LIMIT,
                fontweight="bold", **kw)
        ax.text(0.0, y, f"{'':6}{lr.channel[:21]:<22}{bound:>12}{lr.extreme:>10.1f}{lr.margin:>9.1f}   {outside}",
                **kw)


# --- one PNG per figure ---------------------------------------------------------------------------------

def plot_single(draw: Callable, data: PlotData, path: Path) -> Path:
    """One panel drawer (``draw(ax, data)``) as a figure of its own, saved to ``path``."""
    fig = _new_figure(layout=None)
    ax = fig.add_subplot()
    draw(ax, data)
    _fix_single_layout(fig, ax)
    return _save(fig, path)


#: the paper's Figures 3-9: file name → panel drawer (own PNGs and the dashboard, in this order)
PAPER_FIGURES: dict[str, Callable] = {
    "fig3_mission.png": draw_mission,
    "fig4_thrust.png": draw_thrust,
    "fig5_ipp_speed.png": draw_ipp_speed,
    "fig6_ipp_valve.png": draw_ipp_valve,
    "fig7_lca_temp.png": draw_lca,
    "fig8_ftms_bypass.png": draw_ftms_bypass,
    "fig9_fuel.png": draw_fuel,
}


#: channels whose limits the paper figures already show
_SHOWN_IN_FIGURES = {"lca_supply_temp", "fuel_tank_temp", "fuel_to_engine_temp"}


def extra_limited_channels(data: PlotData) -> list[str]:
    """Channels with limits not already drawn in Figures 3-9 (default set: engine oil, cockpit)."""
    out: list[str] = []
    for lr in data.limits:
        if lr.channel not in _SHOWN_IN_FIGURES and lr.channel not in out:
            out.append(lr.channel)
    return out


def plot_dashboard(data: PlotData, path) -> Path:
    """One page: Figures 3-9, every other limited channel with its limits, and the limits status."""
    panels: list[Callable] = list(PAPER_FIGURES.values())
    panels += [lambda ax, d, compact, b=b: draw_limited_channel(ax, d, b, compact)
               for b in extra_limited_channels(data)]
    ncols = 4
    nrows = (len(panels) + 2 + ncols - 1) // ncols      # + status panel spanning two cells
    w, h = 5.0 * ncols, 3.7 * nrows
    fig = _new_figure(figsize=(w, h), layout=None)
    # fixed grid, in inches: suptitle and titles above, right-axis labels and the next panel's left labels
    # between columns, tick labels, x label and up to two legend rows between rows
    left, right, top, bottom, col_gap, row_gap = 0.95, 0.7, 0.75, 0.95, 1.65, 1.35
    ax_w = (w - left - right - (ncols - 1) * col_gap) / ncols
    ax_h = (h - top - bottom - (nrows - 1) * row_gap) / nrows
    gs = fig.add_gridspec(nrows, ncols, left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                          wspace=col_gap / ax_w, hspace=row_gap / ax_h)
    for i, draw in enumerate(panels):
        draw(fig.add_subplot(gs[i // ncols, i % ncols]), data, compact=True)
    i = len(panels)
    r, c = i // ncols, i % ncols
    status = fig.add_subplot(gs[r, c:] if c <= ncols - 2 else gs[r + 1 if r + 1 < nrows else r, :])
    draw_limits_status(status, data)
    n_fail = sum(not lr.passed for lr in data.limits)
    verdict = "no limits" if not data.limits else (
        "all limits PASS" if n_fail == 0 else f"{n_fail} limit{'s' if n_fail > 1 else ''} FAIL")
    name = f" {data.mission}" if data.mission and data.mission != "workbook" else ""
    fig.suptitle(f"ttt run dashboard — {verdict}, mission{name} {data.t_min[-1]:.1f} min, "
                 f"{'US customary' if data.unit_system == 'us' else 'SI'} units",
                 fontsize=14, fontweight="bold")
    return _save(fig, path)


#: file name → figure function, in the order they are written
FIGURES: dict[str, Callable[[PlotData, Path], Path]] = {
    **{name: partial(plot_single, draw) for name, draw in PAPER_FIGURES.items()},
    "dashboard.png": plot_dashboard,
}


def write_plots(data: PlotData, out_dir) -> list[Path]:
    """Every figure of :data:`FIGURES` into ``out_dir``; returns the paths written."""
    out_dir = Path(out_dir)
    return [fn(data, out_dir / name) for name, fn in FIGURES.items()]
