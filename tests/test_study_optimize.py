"""Optimisation studies: the [optimize] table, the differential-evolution driver on functions with a
known optimum (constrained, integer, categorical, maximised), its determinism and reuse of designs,
a comparison with a random sample of the same size, and an optimisation through `ttt sweep` that is
interrupted, resumed and re-reported."""
from __future__ import annotations

import math
import sqlite3
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest

from ttt_cli.framework.errors import InputError
from ttt_cli.study.optimize import (FAILED_VIOLATION, history_frame, initial_population, run_optimizer,
                                    variables, violations)
from ttt_cli.study.runner import run_study
from ttt_cli.study.sampling import expected_rows
from ttt_cli.study.spec import Constraint, load_study, parse_study

OBJ = "max:lca_supply_temp_degF"        # any metric name: the synthetic evaluator fills it


def opt_doc(parameters=None, **optimize):
    base = {"objective": OBJ, "population": 10, "generations": 25, "seed": 3}
    base.update(optimize)
    return {"name": "o", "method": "optimize", "metrics": [OBJ],
            "parameters": parameters or {"a": {"bounds": [-2, 2]}, "b": {"bounds": [-2, 2]}},
            "optimize": base}


class Synthetic:
    """An evaluator with a known answer: objective f(design), one limit whose margin is g(design)
    (>= 0 passes), case ids in the order asked, every design asked recorded."""

    def __init__(self, f, g=None, fail=None):
        self.f, self.g, self.fail = f, g, fail
        self.asked: list[dict] = []

    def __call__(self, batch):
        out = []
        for ov in batch:
            i = len(self.asked)
            self.asked.append(ov)
            if self.fail is not None and self.fail(ov):
                out.append({"case_id": i, "status": "failed", "overrides": ov, "metrics": None, "summary": None})
                continue
            margin = self.g(ov) if self.g else 1.0
            out.append({"case_id": i, "status": "ok", "overrides": ov,
                        "metrics": {OBJ: self.f(ov), "passed": float(margin >= 0)},
                        "summary": {"limits": [{"passed": margin >= 0, "margin": margin}]}})
        return out


def optimise(doc, ev):
    st = parse_study(doc)
    return st, run_optimizer(st, ev, variables(st))


# ----------------------------------------------------------------------------- the study file
def test_optimize_table_parsed_and_metrics_added():
    st = parse_study(opt_doc(objective={"final:fuel_tank_temp_degF": 2.0, OBJ: 1.0}, sense="maximize",
                             constraints=["passed", "margin:lca_supply_temp >= 2", "time_outside:cockpit_temp <= 0"]))
    o = st.optimize
    assert o.objective == (("final:fuel_tank_temp_degF", 2.0), (OBJ, 1.0)) and o.sense == "maximize"
    assert o.constraints == (Constraint("passed"), Constraint("margin:lca_supply_temp", ">=", 2.0),
                             Constraint("time_outside:cockpit_temp", "<=", 0.0))
    # the metrics the objective and constraints need are reported, and "passed" always is
    assert [m.name for m in st.metrics] == [OBJ, "final:fuel_tank_temp_degF", "margin:lca_supply_temp",
                                            "time_outside:cockpit_temp", "passed"]
    assert expected_rows(st) == 10 * 26 == o.max_evaluations
    assert st.settings()["optimize"]["constraints"][1] == "margin:lca_supply_temp >= 2"
    # a seed is part of the design: another seed is another study
    assert parse_study(opt_doc(seed=4)).settings() != st.settings()


def test_optimize_table_every_problem_at_once(tmp_path):
    p = tmp_path / "o.toml"
    p.write_text(textwrap.dedent("""
        name = "o"
        method = "optimize"
        [parameters]
        "pao.reservoir_mass" = { levels = [30, 60] }
        "hx.pao_air.n_nodes" = { bounds = [2, 6.5], integer = true }
        "pao.fluid" = { choices = ["pao"] }
        [optimize]
        objective = { "tms" = 0 }
        sense = "down"
        constraints = ["passed", "passed", "margin:x = 2"]
        population = 3
        generations = 0
        tolerance = -1
        populaton = 3
    """))
    with pytest.raises(InputError) as info:
        load_study(p)
    text = str(info.value)
    for piece in ("parameters.pao.reservoir_mass.levels", "not allowed with method 'optimize'",
                  "parameters.hx.pao_air.n_nodes.bounds", "whole-number bounds",
                  "parameters.pao.fluid.choices", "at least two choices",
                  "optimize.objective", "non-zero weights", "optimize.sense", "'minimize' or 'maximize'",
                  "'passed' listed twice", "optimize.constraints[2]", "METRIC >= NUMBER",
                  "optimize.population", "whole number >= 5", "optimize.generations", "optimize.tolerance",
                  "optimize.populaton", "did you mean 'population'", str(p)):
        assert piece in text, piece
    grid = {"name": "g", "method": "grid", "metrics": ["passed"], "parameters": {"a": {"levels": [1]}},
            "optimize": {"objective": OBJ}}
    with pytest.raises(InputError, match="only applies with method = 'optimize'"):
        parse_study(grid)


def test_choices_in_grid_are_levels_and_in_sobol_refused():
    st = parse_study({"name": "g", "method": "grid", "metrics": ["passed"],
                      "parameters": {"pao.fluid": {"choices": ["pao", "turbine_oil"]}, "x": {"levels": [1, 2]}}})
    p = st.parameters[0]
    assert p.categorical and p.levels == ("pao", "turbine_oil") and expected_rows(st) == 4
    assert st.settings()["parameters"][0] == ["pao.fluid", ["pao", "turbine_oil"], [], "choices"]
    with pytest.raises(InputError, match="categorical choices work in grid and optimize"):
        parse_study({"name": "s", "method": "sobol", "metrics": ["passed"], "sobol": {"n": 8},
                     "parameters": {"pao.fluid": {"choices": ["pao", "jp8"]}}})


# ----------------------------------------------------------------------------- the driver
def test_constrained_optimum_found():
    # minimise (a - 1)^2 + (b + 0.5)^2 subject to a + b <= 0.2: the optimum is on the line, at
    # (0.85, -0.65) with f = 0.045 (the unconstrained minimum, a + b = 0.5, is infeasible)
    ev = Synthetic(lambda d: (d["a"] - 1) ** 2 + (d["b"] + 0.5) ** 2, lambda d: 0.2 - (d["a"] + d["b"]))
    st, out = optimise(opt_doc(), ev)
    best = out.best()
    assert best.feasible and best.objective == pytest.approx(0.045, abs=2e-3)
    assert best.overrides["a"] == pytest.approx(0.85, abs=0.05) and best.overrides["b"] == pytest.approx(-0.65, abs=0.05)
    assert out.generations == 25 and len(out.evaluations) <= 10 * 26
    # the initial population is generation 0, then one generation per scipy iteration
    gens = [e.generation for e in out.evaluations]
    assert gens[:10] == [0] * 10 and gens == sorted(gens) and gens[-1] == 25
    # every infeasible design has a positive violation; feasible ones none
    for e in out.evaluations:
        a_b = e.overrides["a"] + e.overrides["b"]
        assert (e.violation[0] > 0) == (a_b > 0.2)


def test_same_seed_same_path_and_designs_flown_once():
    f = lambda d: (d["n"] - 3) ** 2 + (d["a"] - 0.3) ** 2     # noqa: E731
    doc = opt_doc({"a": {"bounds": [0, 1]}, "n": {"bounds": [1, 6], "integer": True}}, generations=15)
    ev1, ev2 = Synthetic(f), Synthetic(f)
    _, o1 = optimise(doc, ev1)
    _, o2 = optimise(doc, ev2)
    assert ev1.asked == ev2.asked                      # the path is the seed's
    keys = [tuple(sorted(d.items())) for d in ev1.asked]
    assert len(keys) == len(set(keys))                 # a design asked twice is flown once
    assert all(float(d["n"]).is_integer() and 1 <= d["n"] <= 6 for d in ev1.asked)
    assert o1.best().overrides["n"] == 3.0 and o1.best().overrides["a"] == pytest.approx(0.3, abs=0.02)
    _, o3 = optimise(dict(doc, optimize=dict(doc["optimize"], seed=4)), Synthetic(f))
    assert [e.overrides for e in o3.evaluations] != [e.overrides for e in o1.evaluations]


def test_categorical_and_maximise():
    # maximise a score that is best for the choice "b" at x = 0.7
    score = {"a": 1.0, "b": 3.0, "c": 2.0}
    ev = Synthetic(lambda d: score[d["m"]] - (d["x"] - 0.7) ** 2)
    st, out = optimise(opt_doc({"m": {"choices": ["a", "b", "c"]}, "x": {"bounds": [0, 1]}}, sense="maximize",
                               generations=15), ev)
    assert {d["m"] for d in ev.asked} == {"a", "b", "c"}
    best = out.best()
    assert best.overrides["m"] == "b" and best.overrides["x"] == pytest.approx(0.7, abs=0.03)
    frame = history_frame(st, _records(ev), out.as_dict())
    assert frame["objective"].max() == pytest.approx(3.0, abs=2e-3)    # reported as written: not negated


def _records(ev):
    """The records of every design the evaluator was asked, again (what the store would hold)."""
    again = Synthetic(ev.f, ev.g, ev.fail)
    return again(ev.asked)


def test_failed_cases_lose_and_nan_objective_is_infeasible():
    ev = Synthetic(lambda d: d["a"] ** 2, fail=lambda d: d["a"] < -1)
    st, out = optimise(opt_doc({"a": {"bounds": [-2, 2]}}, generations=10), ev)
    failed = [e for e in out.evaluations if e.status == "failed"]
    assert failed and all(not e.feasible and e.violation[0] == FAILED_VIOLATION for e in failed)
    assert out.best().status == "ok" and abs(out.best().overrides["a"]) < 0.05
    rec = {"status": "ok", "metrics": {OBJ: float("nan")}, "summary": {"limits": []}}
    st2 = parse_study(opt_doc(constraints=[f"{OBJ} <= 5"]))
    assert violations(rec, st2)[0] == FAILED_VIOLATION


def test_better_than_a_random_sample_of_the_same_size():
    # a constrained Rosenbrock valley in 3 variables (a + b + c <= 1.5), 12 designs x 13 generations: over
    # 20 seeds the optimiser's best feasible design beats the best feasible point of a uniform random
    # sample of as many missions in most seeds, by a median factor of ~3 (measured: 15 of 20, 0.42). A
    # stochastic method cannot win every seed on every function; a driver that lost the population's
    # progress (or ignored the constraint) would be near 10 of 20 and a ratio near 1.
    def f(d):
        return (1 - d["a"]) ** 2 + 100 * (d["b"] - d["a"] ** 2) ** 2 + (d["c"] - 0.5) ** 2

    def g(d):
        return 1.5 - (d["a"] + d["b"] + d["c"])

    params = {"a": {"bounds": [-2, 2]}, "b": {"bounds": [-1, 3]}, "c": {"bounds": [-1, 2]}}
    wins, ratios = 0, []
    for seed in range(20):
        ev = Synthetic(f, g)
        _, out = optimise(opt_doc(params, population=12, generations=12, seed=seed), ev)
        assert out.best().feasible
        rng = np.random.default_rng(100 + seed)
        sample = [{k: rng.uniform(*v["bounds"]) for k, v in params.items()} for _ in range(len(out.evaluations))]
        random_best = min(f(d) for d in sample if g(d) >= 0)
        wins += out.best().objective <= random_best
        ratios.append(out.best().objective / random_best)
    assert wins >= 14 and np.median(ratios) < 0.6, (wins, np.median(ratios))


def test_initial_population_is_a_latin_hypercube():
    st = parse_study(opt_doc({"a": {"bounds": [0, 10]}, "n": {"bounds": [1, 4], "integer": True}}, population=8))
    X = initial_population(variables(st), 8, 5)
    strata = np.floor((X[:, 0] - 0) / 10 * 8).astype(int)
    assert sorted(strata) == list(range(8))            # one design in each eighth of the range
    assert set(np.round(X[:, 1])) <= {1, 2, 3, 4} and X[:, 1].min() >= 0.5 and X[:, 1].max() < 4.5


def test_schema_integers_are_integral():
    from ttt_cli.aircraft.defaults import default_schema
    st = parse_study(opt_doc({"hx.pao_air.n_nodes": {"bounds": [2, 8]}, "pao.reservoir_mass": {"bounds": [30, 90]}}))
    v = variables(st, default_schema())
    assert [x.integer for x in v] == [True, False]


# ----------------------------------------------------------------------------- through `ttt sweep`
@pytest.mark.slow
def test_optimisation_end_to_end_interrupted_resumed_rereported(tmp_path, short_workbook):
    p = tmp_path / "o.toml"
    p.write_text(textwrap.dedent(f"""
        name = "opt"
        params = "{short_workbook}"
        method = "optimize"
        workers = 2
        metrics = ["final:fuel_tank_temp_degF"]
        [parameters]
        "fuel.initial_mass" = {{ bounds = [50000, 90000] }}
        "hx.pao_air.n_nodes" = {{ bounds = [2, 4] }}
        [optimize]
        objective = "final:fuel_tank_temp_degF"
        constraints = ["passed", "final:fuel_tank_temp_degF >= 60"]
        population = 6
        generations = 2
        seed = 7
    """))
    out = tmp_path / "out"
    study = load_study(p)

    def stop_after_two(kind, outcome, rec=None):
        if kind == "case" and outcome.ran == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, workers=2, progress=stop_after_two)
    db = sqlite3.connect(out / "cases.sqlite")
    assert db.execute("SELECT COUNT(*) FROM cases").fetchone()[0] == 2
    db.close()
    cli = [sys.executable, "-m", "ttt_cli.cli", "sweep", str(p), "--out", str(out)]
    r = subprocess.run(cli, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 reused" in r.stdout and "best feasible design" in r.stdout, r.stdout
    h = pd.read_csv(out / "history.csv")
    assert list(h.columns[:7]) == ["case_id", "generation", "status", "objective", "violation", "feasible",
                                   "best_so_far"]
    assert set(h["generation"]) == {0, 1, 2} and (h["generation"] == 0).sum() == 6
    assert set(h["hx.pao_air.n_nodes"]) <= {2.0, 3.0, 4.0}
    # more fuel is a larger heat sink: the least final tank temperature is near the most fuel
    best = h[h.feasible].sort_values("objective").iloc[0]
    assert best["objective"] == h["best_so_far"].iloc[-1] and best["fuel.initial_mass"] > 75000
    # the best design's full run report
    assert (out / "best" / "limits.csv").is_file() and (out / "best" / "dashboard.png").is_file()
    for png in ("convergence.png", "design_map.png"):
        assert (out / png).stat().st_size > 20_000
    import openpyxl
    wb = openpyxl.load_workbook(out / "summary.xlsx")
    items = {row[0].value: row[1].value for row in wb["Optimum"].iter_rows(min_row=2)}
    assert items["best case"] == int(best["case_id"]) and items["feasible"] is True
    # a rerun asks the same designs and flies none of them again
    r2 = subprocess.run(cli, capture_output=True, text=True, timeout=900)
    assert r2.returncode == 0 and "0 run now" in r2.stdout, r2.stdout + r2.stderr
    pd.testing.assert_frame_equal(pd.read_csv(out / "history.csv"), h)
    # another seed is another optimisation: refused, not mixed
    p.write_text(p.read_text().replace("seed = 7", "seed = 8"))
    r3 = subprocess.run(cli, capture_output=True, text=True, timeout=900)
    assert r3.returncode == 2 and "changed since the" in r3.stderr and "Traceback" not in r3.stderr



@pytest.mark.slow
def test_ride_through_optimum_passes_and_beats_a_random_sample(tmp_path):
    # the shipped ride-through problem on a smaller budget (8 designs x 7 generations = 56 missions of
    # the full strike mission): the best design passes every limit with its LCA margin, and it is no
    # worse than the best feasible point of as many designs drawn uniformly over the same bounds
    import tomllib
    from pathlib import Path
    import ttt_cli
    from ttt_cli.study.metrics import case_summary, compute_metrics
    from ttt_cli.study.optimize import objective_value, violations
    shipped = tomllib.loads((Path(__file__).parents[1] / "studies" / "ride_through.toml").read_text())
    shipped["optimize"].update(population=8, generations=6)
    shipped.pop("pareto", None)
    study = parse_study(shipped)
    out = run_study(study, tmp_path / "out", workers=2)
    assert out.failed == 0
    best = out.optimization.best()
    assert best.feasible and best.violation.sum() == 0
    n = len(out.optimization.evaluations)
    base = ttt_cli.load_params()
    rng = np.random.default_rng(1)
    random_best = math.inf
    for _ in range(n):
        design = {p.name: float(rng.uniform(*p.bounds)) for p in study.parameters}
        summary = case_summary(ttt_cli.simulate(base.with_overrides(design)))
        rec = {"status": "ok", "summary": summary, "metrics": compute_metrics(summary, study.metrics)}
        if not np.any(violations(rec, study) > 0):
            random_best = min(random_best, objective_value(rec["metrics"], study))
    assert best.objective <= random_best, (best.objective, random_best)
    flown = ttt_cli.simulate(base.with_overrides(best.overrides))
    assert flown.passed and min(r.margin for r in flown.limits if r.channel == "lca_supply_temp") >= 1.0


@pytest.mark.slow
def test_optimisation_on_dask_flies_the_same_designs(tmp_path, short_workbook):
    # the optimiser's generations fed to a Dask cluster (127.0.0.1) ask for and find exactly what the
    # local workers do: the path depends on the seed and the stored values only
    distributed = pytest.importorskip("distributed")
    study = parse_study({"name": "od", "params": str(short_workbook), "method": "optimize", "workers": 2,
                         "metrics": ["final:fuel_tank_temp_degF"],
                         "parameters": {"fuel.initial_mass": {"bounds": [50000, 90000]}},
                         "optimize": {"objective": "final:fuel_tank_temp_degF", "population": 5, "generations": 1,
                                      "seed": 2}})
    local = run_study(study, tmp_path / "local", workers=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", processes=True,
                                  dashboard_address=None) as cluster:
        dask = run_study(study, tmp_path / "dask", backend="dask", scheduler=cluster.scheduler_address)
    a, b = local.optimization, dask.optimization
    assert [e.overrides for e in a.evaluations] == [e.overrides for e in b.evaluations]
    assert [e.objective for e in a.evaluations] == [e.objective for e in b.evaluations]
    assert a.best().case_id == b.best().case_id and len(a.evaluations) == 10
