"""Every library mission flown by the default aircraft: duration, the headline metrics of
tools/envelope.py and the fuel left, as the Markdown table in docs/missions.md (``python
tools/missions.py`` prints it); tests/test_missions.py checks each mission's behaviour."""
from __future__ import annotations

import ttt_cli
from ttt_cli.components.environment.library import mission_names

from envelope import metrics, table     # tools/ is this script's folder


def run_all(p=None) -> dict[str, dict]:
    p = p or ttt_cli.load_params()
    rows = {}
    for name in mission_names():
        r = ttt_cli.simulate(p.with_overrides({"environment.mission": name}))
        us = r.timeseries_in("us")
        rows[name] = {"duration min": us.time_s.iloc[-1] / 60.0, **metrics(r),
                      "fuel left lb": us.fuel_mass_lb.iloc[-1], "warnings": float(len(r.metadata.get("warnings", [])))}
    return rows


if __name__ == "__main__":
    print(table(run_all()).replace("| case |", "| mission |", 1))
