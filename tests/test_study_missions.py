"""Studies over several missions (`missions = [...]`): every case flies each, its metrics are the
worst over them unless they name one (`...@ground_hold`), and it passes only when it passes on all."""
from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import pandas as pd
import pytest

from ttt_cli.framework.errors import InputError
from ttt_cli.study.metrics import combine_missions, compute_metrics, limit_flags
from ttt_cli.study.spec import Metric, parse_study


def doc(**extra):
    d = {"name": "m", "method": "grid", "metrics": ["max:lca_supply_temp_degF", "passed"],
         "parameters": {"pao.reservoir_mass": {"levels": [30, 60]}}, "missions": ["strike", "ground_hold"]}
    d.update(extra)
    return d


def test_missions_parsed_and_part_of_the_design():
    st = parse_study(doc(metrics=["max:lca_supply_temp_degF", "final:fuel_tank_temp_degF@ground_hold",
                                  "passed@strike", "tms_mass_lb", "fuel_burned_lb@strike"]))
    assert st.missions == ("strike", "ground_hold")
    assert [m.name for m in st.metrics] == ["max:lca_supply_temp_degF", "final:fuel_tank_temp_degF@ground_hold",
                                            "passed@strike", "tms_mass_lb", "fuel_burned_lb@strike"]
    assert st.metrics[1] == Metric("final", "fuel_tank_temp_degF", "ground_hold")
    assert st.settings()["missions"] == ["strike", "ground_hold"]
    assert "missions" not in parse_study(doc(missions=[])).settings()     # old stores keep their fingerprint


def test_missions_problems_all_at_once():
    with pytest.raises(InputError) as info:
        parse_study(doc(missions=["strike", "strike", "low_loiter"],
                        metrics=["final:fuel_tank_temp_degF", "max:lca_supply_temp_degF@hot_day", "fuel_burned_lb"],
                        parameters={"environment.mission": {"choices": ["strike", "low_loiter"]}}))
    text = str(info.value)
    for piece in ("'strike' listed twice", "names mission 'hot_day', which is not in the study's missions",
                  "with several missions a final value must name its mission",
                  "'final:fuel_tank_temp_degF@strike'", "each mission burns its own fuel",
                  "parameters.environment.mission", "not both"):
        assert piece in text, piece
    with pytest.raises(InputError, match="expected a list of mission names"):
        parse_study(doc(missions="strike"))
    with pytest.raises(InputError, match="list the missions every case flies"):
        parse_study(doc(missions=[], metrics=["passed@strike"]))


def _summary(lo, hi, passed, margin, fuel):
    return {"stats": {"lca_supply_temp": [lo, hi, 0.5 * (lo + hi), hi]},
            "limits": [{"channel": "lca_supply_temp", "bound": "max", "passed": passed, "margin": margin,
                        "time_outside_s": 0.0 if passed else 60.0}],
            "passed": passed, "totals": {"tms_mass_kg": 500.0, "fuel_burned_kg": fuel}}


def test_combined_case_is_the_worst_over_its_missions():
    s = combine_missions({"strike": _summary(285.0, 300.0, False, -2.0, 20000.0),
                          "ground_hold": _summary(290.0, 295.0, True, 3.0, 900.0)})
    assert s["stats"]["lca_supply_temp"][:2] == [285.0, 300.0] and math.isnan(s["stats"]["lca_supply_temp"][2])
    assert s["passed"] is False and s["totals"] == {"tms_mass_kg": 500.0}
    metrics = (Metric("max", "lca_supply_temp"), Metric("margin", "lca_supply_temp"),
               Metric("time_outside", "lca_supply_temp"), Metric("passed"), Metric("passed", "", "ground_hold"),
               Metric("max", "lca_supply_temp", "ground_hold"), Metric("total", "fuel_burned_kg", "ground_hold"),
               Metric("total", "tms_mass_kg"))
    v = compute_metrics(s, metrics, channels=())
    assert v == {"max:lca_supply_temp": 300.0, "margin:lca_supply_temp": -2.0,
                 "time_outside:lca_supply_temp": 60.0, "passed": 0.0, "passed@ground_hold": 1.0,
                 "max:lca_supply_temp@ground_hold": 295.0, "fuel_burned_kg@ground_hold": 900.0,
                 "tms_mass_kg": 500.0}
    assert limit_flags(s) == {"lca_supply_temp.max": False, "lca_supply_temp.max@strike": False,
                              "lca_supply_temp.max@ground_hold": True}
