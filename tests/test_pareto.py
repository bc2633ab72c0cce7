"""Pareto fronts: the non-dominated filter against its definition (hand cases, random data full of
ties, duplicates and NaN), the study file's [pareto] table, the front of a cases table, the figure,
and a small grid through `ttt sweep` whose pareto.csv is exactly the non-dominated rows of cases.csv."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from PIL import Image

from ttt_cli.framework.errors import InputError
from ttt_cli.study.pareto import BLOCK, front_mask, non_dominated, pareto_outputs, pareto_table
from ttt_cli.study.spec import Metric, parse_study


def brute_force(F) -> np.ndarray:
    """The definition, pair by pair: row i is on the front when it is finite and no other finite row is
    <= in every column and < in one."""
    F = np.asarray(F, float)
    ok = np.isfinite(F).all(axis=1)
    keep = np.zeros(len(F), bool)
    for i in np.flatnonzero(ok):
        others = F[ok]
        dominates = (others <= F[i]).all(axis=1) & (others < F[i]).any(axis=1)
        keep[i] = not dominates.any()
    return keep


# --- the filter ----------------------------------------------------------------------------------------

def test_hand_cases_two_objectives():
    F = [[1, 2],      # 0 front
         [2, 1],      # 1 front
         [2, 2],      # 2 dominated by 0 and 1
         [1, 2],      # 3 duplicate of 0: kept with it
         [0, 3],      # 4 front
         [3, 0],      # 5 front
         [1, 3],      # 6 tie in f1 with 0, worse f2: dominated
         [3, 1],      # 7 tie in f2 with 1, worse f1: dominated
         [np.nan, -5],   # 8 NaN: never on the front ...
         [np.inf, -9],   # 9 inf: never on the front ...
         [-np.inf, 9]]   # 10 -inf: not a best design either
    assert list(np.flatnonzero(non_dominated(F))) == [0, 1, 3, 4, 5]


def test_hand_cases_three_and_four_objectives():
    F = [[1, 2, 3], [3, 2, 1], [2, 2, 2], [2, 2, 3], [2, 2, 2], [1, 2, 3]]
    # (2,2,3) is dominated by (2,2,2); the duplicates of (2,2,2) and (1,2,3) all stay
    assert list(np.flatnonzero(non_dominated(F))) == [0, 1, 2, 4, 5]
    G = [[0, 0, 0, 1], [0, 0, 1, 0], [0, 0, 1, 1], [1, 1, 1, 1], [0, 0, 0, 1]]
    assert list(np.flatnonzero(non_dominated(G))) == [0, 1, 4]


def test_edge_shapes():
    assert non_dominated(np.zeros((0, 2))).shape == (0,)
    assert not non_dominated([[np.nan, 1.0], [2.0, np.nan]]).any()
    assert list(non_dominated([[5.0, 5.0]])) == [True]
    assert list(non_dominated([[3.0], [1.0], [1.0], [2.0]])) == [False, True, True, False]
    with pytest.raises(ValueError, match="shape"):
        non_dominated([1.0, 2.0])


@pytest.mark.parametrize("m", [2, 3, 4, 5])
def test_random_with_many_ties_equals_the_definition(m):
    rng = np.random.default_rng(20261218 + m)
    for trial in range(150):
        n = int(rng.integers(1, 80))
        F = rng.integers(0, 4, size=(n, m)).astype(float)       # 4 values per objective: ties everywhere
        F[rng.random((n, m)) < 0.04] = np.nan
        if trial % 5 == 0:
            F = np.concatenate([F, F[: n // 2]])                 # exact duplicates of whole rows
        np.testing.assert_array_equal(non_dominated(F), brute_force(F), err_msg=f"m={m} trial={trial}")


@pytest.mark.parametrize("m", [3, 4])
def test_more_points_than_a_block_and_a_large_front(m):
    rng = np.random.default_rng(7)
    n = 3 * BLOCK + 17
    F = rng.integers(0, 12, size=(n, m)).astype(float)
    np.testing.assert_array_equal(non_dominated(F), brute_force(F))
    X = rng.random((n, m))
    X /= X.sum(axis=1, keepdims=True)                             # on a simplex: every point on the front
    assert non_dominated(X).all()
    X[:, 0] += 1e-3 * (np.arange(n) % 2)                          # the odd ones now dominated by ... some
    np.testing.assert_array_equal(non_dominated(X), brute_force(X))


def test_order_of_the_rows_does_not_matter():
    rng = np.random.default_rng(3)
    F = rng.integers(0, 5, size=(300, 3)).astype(float)
    perm = rng.permutation(len(F))
    np.testing.assert_array_equal(non_dominated(F)[perm], non_dominated(F[perm]))


# --- the study file ------------------------------------------------------------------------------------

def doc(pareto, metrics=("max:lca_supply_temp_degF", "passed")):
    return {"name": "p", "method": "grid", "metrics": list(metrics),
            "parameters": {"pao.reservoir_mass": {"levels": [30, 60]}}, "pareto": pareto}


def test_pareto_table_parsed_and_its_metrics_added():
    s = parse_study(doc({"minimize": ["max:lca_supply_temp_degF", " time_outside: lca_supply_temp "],
                         "maximize": ["margin:lca_supply_temp"], "passing_only": True}))
    assert [(o.metric.name, o.sense) for o in s.pareto.objectives] == [
        ("max:lca_supply_temp_degF", "min"), ("time_outside:lca_supply_temp", "min"),
        ("margin:lca_supply_temp", "max")]
    assert s.pareto.passing_only
    assert [m.name for m in s.metrics] == ["max:lca_supply_temp_degF", "passed", "time_outside:lca_supply_temp",
                                           "margin:lca_supply_temp"]
    # the front chooses among stored cases: it is not part of the design a store must match
    plain = parse_study({k: v for k, v in doc(None).items() if k != "pareto"})
    assert s.settings() == plain.settings() and plain.pareto is None
    two_max = parse_study(doc({"maximize": ["margin:lca_supply_temp", "min:fuel_mass_lb"]}))
    assert not two_max.pareto.passing_only and len(two_max.pareto.objectives) == 2


def test_pareto_problems_all_at_once_with_the_key():
    with pytest.raises(InputError) as info:
        parse_study(doc({"minimize": ["maximum:lca_supply_temp_degF", "max:lca_supply_temp_degF", 3, "min"],
                         "maximize": ["max:lca_supply_temp_degF"], "passing_only": "yes", "minimise": []}))
    text = str(info.value)
    for piece in ("pareto.minimize[0]", "unknown metric kind 'maximum'",
                  "pareto.minimize[2]", "is 3", "expected text 'kind:target'",
                  "pareto.minimize[3]", "'min' needs a target",
                  "pareto.maximize[0]", "already listed in pareto.minimize[1]", "either minimized or maximized",
                  "pareto.passing_only", "expected true or false",
                  "pareto.minimise", "unknown key", "did you mean 'minimize'"):
        assert piece in text, piece
    with pytest.raises(InputError, match=r"pareto.maximize.*is 'margin:lca_supply_temp'; expected a list"):
        parse_study(doc({"minimize": ["max:lca_supply_temp_degF"], "maximize": "margin:lca_supply_temp"}))
    with pytest.raises(InputError, match=r"pareto.*has 1 objective\(s\); a front needs at least two"):
        parse_study(doc({"minimize": ["max:lca_supply_temp_degF"]}))
    with pytest.raises(InputError, match=r"pareto.*has 0 objective"):
        parse_study(doc({}))
    with pytest.raises(InputError, match=r"pareto.minimize\[1\].*already listed in pareto.minimize\[0\]"):
        parse_study(doc({"minimize": ["passed", "passed", "max:lca_supply_temp_degF"]}))
    with pytest.raises(InputError, match=r"pareto: expected a table"):
        parse_study(doc(["max:lca_supply_temp_degF", "passed"]))


# --- the front of a cases table ------------------------------------------------------------------------

def cases_table():
    """Six cases: two objectives (lower LCA peak, higher margin of another kind), one failed run, one
    NaN objective, one that broke a limit, two identical."""
    return pd.DataFrame({
        "case_id": [0, 1, 2, 3, 4, 5, 6],
        "status": ["ok", "ok", "failed", "ok", "ok", "ok", "ok"],
        "a.x": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
        "max:lca_supply_temp_degF": [60.0, 62.0, 10.0, np.nan, 58.0, 60.0, 64.0],
        "min:fuel_mass_lb": [100.0, 300.0, 900.0, 900.0, 50.0, 100.0, 200.0]})


def pareto_study(passing_only=False):
    return parse_study({"name": "p", "metrics": ["max:lca_supply_temp_degF"],
                        "parameters": {"a.x": {"levels": [1, 2, 3, 4, 5, 6, 7]}},
                        "pareto": {"minimize": ["max:lca_supply_temp_degF"], "maximize": ["min:fuel_mass_lb"],
                                   "passing_only": passing_only}})


def test_front_of_a_cases_table_maximize_failed_nan_passing_only():
    cases = cases_table()
    passed = np.array([True, True, False, True, False, True, True])
    spec = pareto_study().pareto
    eligible, front = front_mask(cases, spec, passed)
    assert list(eligible) == [True, True, False, False, True, True, True]
    # (58, 50) lowest LCA; (62, 300) most fuel; (60, 100) twice; (64, 200) dominated by (62, 300)
    assert list(np.flatnonzero(front)) == [0, 1, 4, 5]
    table, _e, _f, notes = pareto_table(cases, spec, ["a.x"], passed)
    assert list(table.columns) == ["case_id", "a.x", "max:lca_supply_temp_degF", "min:fuel_mass_lb", "passed"]
    assert list(table.case_id) == [0, 1, 4, 5] and list(table.passed) == [True, True, False, True]
    assert any("1 failed case" in n for n in notes) and any("1 case(s) with a NaN" in n for n in notes)
    only = replace(spec, passing_only=True)
    table, eligible, front, notes = pareto_table(cases, only, ["a.x"], passed)
    assert list(table.case_id) == [0, 1, 5]        # case 4 broke a limit: (60, 100) is on the front now
    assert any("1 case(s) that broke a limit left out" in n for n in notes)


def _records(cases, passed):
    return [{"case_id": int(c), "status": s, "summary": {"passed": bool(p)} if s == "ok" else None}
            for c, s, p in zip(cases.case_id, cases.status, passed)]


def test_pareto_outputs_and_figure(tmp_path):
    from ttt_cli.study.plots import _Context, plot_pareto
    cases = cases_table()
    passed = [True, True, False, True, False, True, True]
    study = pareto_study()
    out = pareto_outputs(study, cases, _records(cases, passed), tmp_path)
    csv = pd.read_csv(tmp_path / "pareto.csv")
    assert list(csv.case_id) == [0, 1, 4, 5]
    notes = [str(v) for v in out["sheet"]["case_id"] if str(v).startswith("note:")]
    assert any("max:lca_supply_temp_degF: minimized (lower is better)" in n for n in notes)
    assert any("min:fuel_mass_lb: maximized (higher is better)" in n for n in notes)
    assert any("4 of 7 cases on the front (3 passed every limit); 5 eligible" in n for n in notes)
    png = plot_pareto(study, _Context(study), cases, out, tmp_path / "pareto.png")
    assert Image.open(png).size[0] > 800
    three = parse_study({"name": "p3", "metrics": ["max:lca_supply_temp_degF"],
                         "parameters": {"a.x": {"levels": [1, 2, 3, 4, 5, 6, 7]}},
                         "pareto": {"minimize": ["max:lca_supply_temp_degF", "time_outside:x"],
                                    "maximize": ["min:fuel_mass_lb"]}})
    cases["time_outside:x"] = [0.0, 5.0, 0.0, 1.0, 30.0, 0.0, 0.0]
    out3 = pareto_outputs(three, cases, _records(cases, passed), tmp_path)
    assert list(out3["table"].case_id) == [0, 1, 4, 5, 6]   # case 6 now best in time outside with (64, 200)
    png = plot_pareto(three, _Context(three), cases, out3, tmp_path / "pareto3.png")
    w, h = Image.open(png).size
    assert w > 2 * h                                        # three panels side by side


# --- end to end -----------------------------------------------------------------------------------------

def ttt(*args, timeout=600):
    r = subprocess.run([sys.executable, "-m", "ttt_cli.cli", *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, env=dict(os.environ, COLUMNS="200"))
    r.out = r.stdout + r.stderr
    assert "Traceback" not in r.out, r.out
    return r


def expected_front(cases: pd.DataFrame, objectives: dict[str, str], passing_only=False) -> list[int]:
    """The non-dominated case ids of cases.csv, by the definition (brute force)."""
    F = np.column_stack([cases[name].to_numpy(float) * (1.0 if sense == "min" else -1.0)
                         for name, sense in objectives.items()])
    ok = (cases.status == "ok").to_numpy()
    if passing_only:
        ok &= cases["passed"].to_numpy(float) == 1.0
    F[~ok] = np.nan
    return list(cases.case_id[brute_force(F)])


@pytest.mark.slow
def test_sweep_writes_the_front_of_cases_csv_and_rereports_without_rerunning(tmp_path, short_workbook):
    study = tmp_path / "p.toml"
    body = textwrap.dedent(f"""
        name = "front"
        params = "{short_workbook}"
        metrics = ["max:lca_supply_temp_degF", "passed"]
        [parameters]
        "fuel.initial_mass" = {{ levels = [40000, 60000, 80000] }}
        "pao.reservoir_mass" = {{ levels = [20, 40, 80] }}
        [pareto]
        minimize = ["max:lca_supply_temp_degF", "final:fuel_tank_temp_degF"]
    """)
    study.write_text(body)
    out = tmp_path / "out"
    r = ttt("sweep", study, "--out", out)
    assert r.returncode == 0, r.out
    assert "9 run now" in r.out and "pareto.csv" in r.out and "pareto.png" in r.out
    cases = pd.read_csv(out / "cases.csv")
    assert "final:fuel_tank_temp_degF" in cases        # an objective not in `metrics` is added to them
    front = pd.read_csv(out / "pareto.csv")
    objectives = {"max:lca_supply_temp_degF": "min", "final:fuel_tank_temp_degF": "min"}
    want = expected_front(cases, objectives)
    assert list(front.case_id) == want and 1 <= len(want) < len(cases)
    assert list(front.columns) == ["case_id", "fuel.initial_mass", "pao.reservoir_mass", *objectives, "passed"]
    merged = front.merge(cases, on="case_id", suffixes=("", "_cases"))
    for col in ("fuel.initial_mass", "pao.reservoir_mass", *objectives):
        np.testing.assert_allclose(merged[col], merged[f"{col}_cases"], rtol=1e-8)
    assert (merged["passed"] == (merged["passed_cases"] == 1)).all()
    sheet = pd.read_excel(out / "summary.xlsx", sheet_name="Pareto")
    assert [int(v) for v in sheet.case_id if not str(v).startswith("note") and str(v) != "nan"] == want
    assert Image.open(out / "pareto.png").size[0] > 800
    # another front over the same cases: nothing is flown again
    study.write_text(body.replace('minimize = ["max:lca_supply_temp_degF", "final:fuel_tank_temp_degF"]',
                                  'minimize = ["max:lca_supply_temp_degF"]\n'
                                  'maximize = ["final:fuel_tank_temp_degF", "min:fuel_mass_lb"]'))
    r = ttt("sweep", study, "--out", out)
    assert r.returncode == 0 and "0 run now, 9 reused" in r.out, r.out
    cases = pd.read_csv(out / "cases.csv")
    front = pd.read_csv(out / "pareto.csv")
    want = expected_front(cases, {"max:lca_supply_temp_degF": "min", "final:fuel_tank_temp_degF": "max",
                                  "min:fuel_mass_lb": "max"})
    assert list(front.case_id) == want and "min:fuel_mass_lb" in front


def test_an_optimisation_and_a_categorical_grid_get_a_front_too(tmp_path):
    """The front is chosen from cases, whatever made them: an optimisation's designs (its history) and
    categorical parameters (the choice's name in the table)."""
    pareto = {"minimize": ["max:lca_supply_temp_degF"], "maximize": ["min:fuel_mass_lb"]}
    opt = parse_study({"name": "o", "method": "optimize", "metrics": ["passed"],
                       "parameters": {"ipp.valve_area": {"bounds": [2.0, 7.0]}},
                       "optimize": {"objective": "max:lca_supply_temp_degF"}, "pareto": pareto})
    assert opt.optimize is not None and len(opt.pareto.objectives) == 2
    assert "min:fuel_mass_lb" in [m.name for m in opt.metrics]
    grid = parse_study({"name": "c", "method": "grid", "metrics": ["passed"],
                        "parameters": {"pao.fluid": {"choices": ["pao", "turbine_oil"]}}, "pareto": pareto})
    cases = pd.DataFrame({"case_id": [0, 1], "status": ["ok", "ok"], "pao.fluid": ["pao", "turbine_oil"],
                          "max:lca_supply_temp_degF": [60.0, 61.0], "min:fuel_mass_lb": [100.0, 120.0]})
    out = pareto_outputs(grid, cases, _records(cases, [True, True]), tmp_path)
    assert list(pd.read_csv(tmp_path / "pareto.csv")["pao.fluid"]) == ["pao", "turbine_oil"]
    assert out["front"].all()
