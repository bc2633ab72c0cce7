"""Metrics of one case from its result: the catalogue a study file chooses from."""
from __future__ import annotations

import numpy as np

from .spec import Metric


def compute_metrics(result, metrics: tuple[Metric, ...]) -> dict[str, float]:
    """{metric name: value} — channel statistics in the unit the channel name carries."""
    out: dict[str, float] = {}
    for m in metrics:
        if m.kind == "passed":
            out[m.name] = 1.0 if result.passed else 0.0
        elif m.kind in ("max", "min", "final", "mean"):
            v = result.series(m.target)
            out[m.name] = float({"max": np.max, "min": np.min, "mean": np.mean, "final": lambda a: a[-1]}[m.kind](v))
        else:
            lims = [r for r in result.limits if r.channel == m.target]
            if m.kind == "time_outside":
                out[m.name] = float(sum(r.time_outside_s for r in lims))
            else:
                out[m.name] = float(min(r.margin for r in lims))
    return out


def check_metric_targets(metrics, channel_names: set[str], limit_channels: set[str]) -> list[str]:
    """Problems with metric targets (unknown channel or a limit that does not exist)."""
    from ..core.params import suggest
    msgs = []
    for m in metrics:
        if m.kind in ("max", "min", "final", "mean") and m.target not in channel_names:
            msgs.append(f"metric {m.name!r}: unknown channel {m.target!r}{suggest(m.target, channel_names)} "
                        "(write the unit suffix, e.g. lca_supply_temp_degF)")
        if m.kind in ("time_outside", "margin") and m.target not in limit_channels:
            msgs.append(f"metric {m.name!r}: no limit on {m.target!r} in the Limits sheet"
                        f"{suggest(m.target, limit_channels)}")
    return msgs
