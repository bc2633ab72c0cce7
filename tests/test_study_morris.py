"""Morris elementary-effects screening: the study file's [morris] table, the sample, the analysis
(trajectories with a failed case dropped and counted), and one small screen through `ttt sweep`."""
from __future__ import annotations

import sqlite3
import subprocess
import sys
import textwrap
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from ttt_cli.framework.errors import InputError
from ttt_cli.study.analysis import MORRIS_COLUMNS, morris_indices
from ttt_cli.study.runner import run_study
from ttt_cli.study.sampling import cases, expected_rows
from ttt_cli.study.spec import load_study, parse_study


def write(tmp_path, text, name="m.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def morris_doc(**morris):
    return {"name": "m", "method": "morris", "metrics": ["max:lca_supply_temp_degF"],
            "parameters": {"a.x": {"bounds": [0, 1]}, "b.y": {"bounds": [10, 20]}, "c.z": {"bounds": [-1, 1]}},
            "morris": morris or {"trajectories": 5, "levels": 4, "seed": 3}}


def test_morris_table_validated_every_problem_at_once(tmp_path):
    p = write(tmp_path, """
        name = "x"
        method = "morris"
        [parameters]
        "ipp.valve_area" = { levels = [2, 3] }
        [morris]
        trajectories = 1
        levels = 5
        sed = 2
        optimal_trajectories = 4
    """)
    with pytest.raises(InputError) as info:
        load_study(p)
    text = str(info.value)
    for piece in ("morris.trajectories", "whole number >= 2", "morris.levels", "even whole number >= 2",
                  "morris.sed", "did you mean 'seed'", "parameters.ipp.valve_area.levels",
                  "not allowed with method 'morris'", str(p)):
        assert piece in text, piece
    with pytest.raises(InputError, match="morris.optimal_trajectories.*must be below morris.trajectories"):
        parse_study(morris_doc(trajectories=4, optimal_trajectories=4))
    with pytest.raises(InputError, match="morris.levels.*is 0"):
        parse_study(morris_doc(levels=0))
    with pytest.raises(InputError, match="morris.trajectories.*is 2.5"):
        parse_study(morris_doc(trajectories=2.5))
    grid = {"name": "g", "method": "grid", "metrics": ["passed"], "parameters": {"a.x": {"levels": [1, 2]}},
            "morris": {"trajectories": 4}}
    with pytest.raises(InputError, match="only applies with method = 'morris'"):
        parse_study(grid)
    with pytest.raises(InputError, match="expected 'grid', 'sobol', 'morris' or 'optimize'"):
        parse_study(dict(grid, method="latin", morris={}))


def test_cli_bad_morris_study_exit_2_without_traceback(tmp_path):
    p = write(tmp_path, """
        name = "x"
        method = "morris"
        metrics = ["max:lca_supply_temp_degF"]
        [parameters]
        "pao.reservoir_mass" = { bounds = [30, 90] }
        [morris]
        levels = 3
        trajectories = 0
    """)
    r = subprocess.run([sys.executable, "-m", "ttt_cli.cli", "sweep", str(p), "--dry-run"], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "morris.levels" in r.stderr and "morris.trajectories" in r.stderr and str(p.name) in r.stderr


def test_morris_sample_size_determinism_and_settings():
    s = parse_study(morris_doc(trajectories=5, levels=4, seed=3))
    X = cases(s)
    assert len(X) == expected_rows(s) == 5 * (3 + 1)
    assert X == cases(s)                                       # same seed, same design: a rerun resumes
    assert X != cases(replace(s, seed=4))
    # one trajectory: k + 1 points, each step moves exactly one parameter, on the p = 4 levels of its bounds
    for t in range(5):
        traj = [np.array(list(X[t * 4 + j].values())) for j in range(4)]
        moved = [int(np.sum(~np.isclose(a, b))) for a, b in zip(traj, traj[1:])]
        assert moved == [1, 1, 1]
    assert {round(v["b.y"], 9) for v in X} <= {round(10 + 10 * j / 3, 9) for j in range(4)}
    assert parse_study(morris_doc()).morris_r == 5
    defaults = parse_study(dict(morris_doc(), morris={}))
    assert (defaults.morris_r, defaults.morris_levels) == (10, 4)
    # the settings (the store's fingerprint) carry the Morris design; grid settings are unchanged by it
    st = s.settings()
    assert (st["morris_trajectories"], st["morris_levels"], st["seed"]) == (5, 4, 3)
    assert st != replace(s, morris_levels=6).settings() and st != replace(s, morris_r=6).settings()
    grid = parse_study({"name": "g", "method": "grid", "metrics": ["passed"], "parameters": {"a.x": {"levels": [1]}}})
    assert not any(k.startswith("morris") for k in grid.settings())
    opt = parse_study(morris_doc(trajectories=12, optimal_trajectories=4, seed=3))
    assert len(cases(opt)) == expected_rows(opt) == 4 * 4 and cases(opt) == cases(opt)


def _records(study, fail=(), nan=()):
    """Synthetic stored cases: y = 3 a.x - 0.5 b.y + 0 c.z; `fail` case ids failed, `nan` ids without a value."""
    out = []
    for i, ov in enumerate(cases(study)):
        y = 3.0 * ov["a.x"] - 0.5 * ov["b.y"]
        ok = i not in fail
        out.append({"case_id": i, "status": "ok" if ok else "failed", "overrides": ov,
                    "metrics": {"max:lca_supply_temp_degF": float("nan") if i in nan else y} if ok else None,
                    "limits": {}, "wall_s": 1.0, "error": "" if ok else "SimulationError: boom"})
    return out


def test_morris_effects_and_dropped_trajectories():
    s = parse_study(morris_doc(trajectories=5, levels=4, seed=3))
    df, notes = morris_indices(s, _records(s), s.settings())
    assert list(df.columns) == MORRIS_COLUMNS and not notes
    e = df.set_index("parameter")
    # a linear model: every elementary effect is its slope times the range, so sigma = 0, mu* = |mu|
    assert e.loc["a.x", "mu_star"] == pytest.approx(3.0) and e.loc["a.x", "mu"] == pytest.approx(3.0)
    assert e.loc["b.y", "mu_star"] == pytest.approx(5.0) and e.loc["b.y", "mu"] == pytest.approx(-5.0)
    assert e.loc["c.z", "mu_star"] == 0.0 and e.loc["b.y", "sigma"] == pytest.approx(0.0, abs=1e-9)
    assert list(df["parameter"]) == ["b.y", "a.x", "c.z"] and list(df["rank"]) == [1, 2, 3]
    assert (df["trajectories"] == 5).all() and (df["dropped"] == 0).all()
    # case 5 is in trajectory 1 (cases 4-7): that trajectory is dropped, and said so
    df, notes = morris_indices(s, _records(s, fail=(5,)), s.settings())
    assert (df["trajectories"] == 4).all() and (df["dropped"] == 1).all()
    assert any("1 of 5 trajectories dropped for 1 failed case" in n for n in notes)
    assert df.set_index("parameter").loc["a.x", "mu_star"] == pytest.approx(3.0)
    # a non-finite value drops its trajectory for that metric
    df, notes = morris_indices(s, _records(s, nan=(0,)), s.settings())
    assert (df["trajectories"] == 4).all() and any("non-finite" in n for n in notes)
    # fewer than two complete trajectories: refused for the metric, with the reason
    df, notes = morris_indices(s, _records(s, fail=(0, 4, 8, 12)), s.settings())
    assert df.empty and any("refused: 1 complete trajectory" in n for n in notes)
    # missing cases, changed settings, another sample: refused outright
    with pytest.raises(InputError, match="missing"):
        morris_indices(s, _records(s)[:-1], s.settings())
    with pytest.raises(InputError, match="differ"):
        morris_indices(s, _records(s), dict(s.settings(), morris_levels=6))
    with pytest.raises(InputError, match="do not match"):
        morris_indices(replace(s, seed=9), _records(s), None)


@pytest.mark.slow
def test_morris_screen_end_to_end_resume_and_rerun(tmp_path, short_workbook):
    # vehicle.drag_rise_slope acts only above the drag-rise Mach (0.82): the short mission cruises at 0.8,
    # so it cannot move any metric; the fuel load is the tank's heat sink and must
    p = write(tmp_path, f"""
        name = "screen"
        params = "{short_workbook}"
        method = "morris"
        workers = 2
        metrics = ["max:lca_supply_temp_degF", "final:fuel_tank_temp_degF"]
        [parameters]
        "vehicle.drag_rise_slope" = {{ bounds = [0.2, 1.0] }}
        "fuel.initial_mass" = {{ bounds = [50000, 90000] }}
        "pao.reservoir_mass" = {{ bounds = [30, 90] }}
        [morris]
        trajectories = 3
        levels = 4
        seed = 5
    """)
    out = tmp_path / "out"
    cli = [sys.executable, "-m", "ttt_cli.cli", "sweep", str(p), "--out", str(out)]
    r = subprocess.run(cli + ["--dry-run"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0 and "morris, 12 cases over 3 parameter(s)" in r.stdout, r.stdout + r.stderr
    # an interrupted sweep (after its first finished case), then `ttt sweep` resumes it
    study = load_study(p)

    def stop_after_first(kind, outcome, rec=None):
        if kind == "case":
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, workers=1, progress=stop_after_first)
    db = sqlite3.connect(out / "cases.sqlite")
    assert db.execute("SELECT COUNT(*) FROM cases").fetchone()[0] == 1
    db.close()
    r = subprocess.run(cli, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "resuming: 1 of 12 cases already stored" in r.stdout and "11 run now" in r.stdout
    m = pd.read_csv(out / "morris.csv")
    assert list(m.columns) == MORRIS_COLUMNS and len(m) == 2 * 3
    assert (m["trajectories"] == 3).all() and (m["dropped"] == 0).all()
    tank = m[m.metric == "final:fuel_tank_temp_degF"].set_index("parameter")
    lca = m[m.metric == "max:lca_supply_temp_degF"].set_index("parameter")
    for t in (tank, lca):
        assert t.loc["vehicle.drag_rise_slope", "mu_star"] == pytest.approx(0.0, abs=1e-9)
        assert t.loc["vehicle.drag_rise_slope", "sigma"] == pytest.approx(0.0, abs=1e-9)
    assert tank.loc["fuel.initial_mass", "mu_star"] > 0.1          # degF over the range
    assert tank.loc["fuel.initial_mass", "mu"] < 0                  # more fuel, a cooler tank
    assert tank.loc["fuel.initial_mass", "rank"] == 1
    for metric in ("max_lca_supply_temp_degF", "final_fuel_tank_temp_degF"):
        png = out / f"morris_{metric}.png"
        assert png.is_file() and png.stat().st_size > 20_000
    import openpyxl
    wb = openpyxl.load_workbook(out / "summary.xlsx")
    assert "Morris" in wb.sheetnames
    assert [c.value for c in wb["Morris"][1]] == MORRIS_COLUMNS
    # a rerun reuses every stored case and writes the same effects
    r2 = subprocess.run(cli, capture_output=True, text=True, timeout=600)
    assert r2.returncode == 0 and "resuming: 12 of 12 cases already stored" in r2.stdout and "0 run now" in r2.stdout
    pd.testing.assert_frame_equal(pd.read_csv(out / "morris.csv"), m)
    # another seed is another design: the stored cases are refused, not mixed
    p.write_text(p.read_text().replace("seed = 5", "seed = 6"))
    r3 = subprocess.run(cli, capture_output=True, text=True, timeout=600)
    assert r3.returncode == 2 and "changed since the 12 stored case(s)" in r3.stderr and "Traceback" not in r3.stderr
