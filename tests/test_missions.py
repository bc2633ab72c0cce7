"""The mission library: files valid and complete, selection by name (workbook cell, overrides, ttt run
--mission), the strike mission identical to the default sheets, and each mission's behaviour."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import shutil

import numpy as np
import pytest

import ttt_cli
from ttt_cli.components.environment import library
from ttt_cli.framework.errors import ParameterError
from ttt_cli.framework import units

from .workbooks import set_rows

MISSIONS = ("ground_hold", "low_loiter", "strike")


def ttt(*args, cwd=None):
    env = dict(os.environ, COLUMNS="160")
    return subprocess.run([sys.executable, "-m", "ttt_cli.cli", *args], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=300)


# --------------------------------------------------------------------------------------- the files
def test_library_holds_the_three_missions_each_valid_with_one_sentence(default_params):
    assert library.mission_names() == MISSIONS
    for name in MISSIONS:
        m = library.read_mission(name)
        assert m.description.endswith(".") and m.description.count(". ") == 0, m.description   # one sentence
        values, tables, record = library.mission_expansion(name, default_params.schema)
        assert set(tables) == {"Mission", "HeatLoads"}
        assert "environment.temp_offset" in values         # every mission says what day it flies
        assert record["name"] == name and record["description"] == m.description


def test_strike_is_exactly_the_default_sheets(default_params):
    strike = default_params.with_overrides({"environment.mission": "strike"})
    for sheet in ("Mission", "HeatLoads"):
        a, b = default_params.table(sheet), strike.table(sheet)
        assert a.columns.keys() == b.columns.keys()
        for c in a.columns:
            assert np.array_equal(np.asarray(a[c]), np.asarray(b[c])), (sheet, c)
    for name in default_params.names():
        if name != "environment.mission":
            assert strike[name] == default_params[name], name


@pytest.mark.slow
def test_default_workbook_flies_identically_with_library_strike(default_params, default_result):
    strike = ttt_cli.simulate(default_params.with_overrides({"environment.mission": "strike"}))
    assert strike.metadata["mission"]["name"] == "strike"
    assert default_result.metadata["mission"]["name"] == "workbook"
    for k, v in default_result.columns.items():
        assert np.array_equal(np.asarray(v), np.asarray(strike.columns[k]), equal_nan=True), k


# ------------------------------------------------------------------------------------ selection
def test_override_replaces_tables_day_and_initial_conditions_and_switching_back_restores(default_params):
    gh = default_params.with_overrides({"environment.mission": "ground_hold"})
    assert gh.table("Mission")["mach"][0] == 0.0 and gh.table("Mission")["time"][-1] == 61 * 60.0
    assert gh.table("HeatLoads")["time"][-1] == 61 * 60.0
    assert gh.display("environment.temp_offset") == pytest.approx(27.0)
    assert gh.display("fuel.initial_temp_above_ambient") == pytest.approx(25.0)
    assert gh.expanded["environment.mission"]["sets"]["environment.temp_offset"]["value"] == 27.0
    assert gh.digest() != default_params.digest()
    # an explicit override in the same call wins over the mission's day
    warm = default_params.with_overrides({"environment.mission": "ground_hold", "environment.temp_offset": 10})
    assert warm.display("environment.temp_offset") == pytest.approx(10.0)
    assert warm.table("Mission")["mach"][0] == 0.0
    assert warm.expanded["environment.mission"]["overridden"] == ["environment.temp_offset"]
    assert "overridden" not in gh.expanded["environment.mission"]
    edited = gh.with_table("HeatLoads", {"load": ["x", "x"], "system": ["REPS"] * 2, "sink": ["pao"] * 2,
                                         "time": [0, 61], "heat": [1, 1]})
    assert edited.expanded["environment.mission"]["overridden"] == ["HeatLoads"]
    # from one library mission to another, and back to the workbook's own sheets
    ll = gh.with_overrides({"environment.mission": "low_loiter"})
    assert ll.display("environment.temp_offset") == pytest.approx(0.0)
    assert ll.table("Mission")["time"][-1] == 210 * 60.0
    back = ll.with_overrides({"environment.mission": "workbook"})
    assert back.digest() == default_params.with_overrides({"environment.mission": "workbook"}).digest()
    assert back.digest() == default_params.digest()


def test_unknown_mission_name_lists_the_choices(default_params):
    with pytest.raises(ParameterError) as e:
        default_params.with_overrides({"environment.mission": "ground_hodl"})
    text = str(e.value)
    assert "environment.mission" in text and "ground_hold" in text and "low_loiter" in text
    assert "did you mean 'ground_hold'" in text


def test_workbook_cell_selects_a_library_mission(template_copy):
    set_rows(template_copy, "General", {"environment.mission": "low_loiter"})
    p = ttt_cli.load_params(template_copy)
    assert p["environment.mission"] == "low_loiter"
    assert p.table("Mission")["time"][-1] == 210 * 60.0
    assert p.expanded["environment.mission"]["file"].endswith("low_loiter.toml")


def test_params_with_a_library_mission_survive_pickling(default_params):
    import pickle
    gh = default_params.with_overrides({"environment.mission": "ground_hold"})
    again = pickle.loads(pickle.dumps(gh))         # study workers receive parameters this way
    assert again.digest() == gh.digest() and again.expanded == gh.expanded
    assert again.with_overrides({"environment.mission": "workbook"}).digest() == default_params.digest()


# -------------------------------------------------------------------------------- broken files
def _library_copy(tmp_path, name, text):
    folder = tmp_path / "missions"
    folder.mkdir(exist_ok=True)
    (folder / f"{name}.toml").write_text(text)
    library.read_mission.cache_clear()
    return str(folder)


def test_broken_structure_every_problem_with_file_and_key(tmp_path):
    folder = _library_copy(tmp_path, "bad", '''
description = ""
speed = 3
waypoints = [ { time_min = 0.0, mach = "fast", altitude_ft = 0.0 }, { time_min = 5.0, altitude_ft = 10.0 } ]
[parameters]
"vehicle.cd0" = { value = 0.02, unit = "-", source = "x" }
"fuel.initial_mass" = 5
[[heat_loads]]
load = "x"
system = "REPS"
sink = "pao"
time_min = [0.0, 1.0]
heat_kW = [1.0]
''')
    with pytest.raises(ParameterError) as e:
        library.read_mission("bad", folder)
    text = str(e.value)
    for piece in ("bad.toml", "description", "speed: unknown key", "source", "waypoints[1].mach", "waypoints[2].mach",
                  "parameters.vehicle.cd0: a mission sets only the day", "parameters.fuel.initial_mass",
                  "heat_loads[1]: time_min has 2 values but heat_kW has 1"):
        assert piece in text, piece
    assert len(e.value.problems) == 8


def test_broken_values_are_checked_like_the_workbook(tmp_path, default_params):
    folder = _library_copy(tmp_path, "hot", '''
description = "Too hot."
source = "test"
waypoints = [ { time_min = 0.0, mach = 2.0, altitude_ft = 0.0 }, { time_min = 0.0, mach = 0.5, altitude_ft = 10.0 } ]
[parameters]
"environment.temp_offset" = { value = 500, unit = "K", source = "x" }
"fuel.initial_temp_above_ambient" = { value = 5, unit = "kg", source = "x" }
[[heat_loads]]
load = "x"
system = "REPS"
sink = "oven"
time_min = [0.0, 1.0]
heat_kW = [1.0, 2.0]
''')
    with pytest.raises(ParameterError) as e:
        library.mission_expansion("hot", default_params.schema, folder)
    text = str(e.value)
    for piece in ("hot.toml: parameters.environment.temp_offset: value is 500 K", "out of bounds",
                  "parameters.fuel.initial_temp_above_ambient: value has unit problem",
                  "waypoints[1] mach: mach is 2", "waypoints[2] time_min: time must be strictly increasing",
                  "heat_loads[1] point 1 sink: sink is 'oven'"):
        assert piece in text, piece


# ------------------------------------------------------------------------- behaviour (flights)
@pytest.fixture(scope="module")
def flights(default_params):
    return {name: ttt_cli.simulate(default_params.with_overrides({"environment.mission": name}))
            for name in ("ground_hold", "low_loiter")}


def _window(result, t0_min, t1_min):
    t = np.asarray(result.columns["time_s"]) / 60.0
    return (t >= t0_min) & (t <= t1_min)


@pytest.mark.slow
def test_ground_hold_starves_the_ipp_and_warms_the_fuel(flights, default_result):
    r = flights["ground_hold"]
    c = {k: np.asarray(v) for k, v in r.columns.items()}
    hold = _window(r, 0.0, 40.0)
    # standing at ground idle: no speed, no thrust demanded, the wheels carry the aircraft
    assert np.all(c["mach"][hold] == 0.0) and np.all(c["thrust_demand_N"][hold] == 0.0)
    assert np.all(c["lift_N"][hold] == 0.0)
    spool = c["engine_spool_speed_pct"][hold]
    assert np.ptp(spool) < 0.1 and spool[0] < 65.0          # held at ground idle
    # idle bleed cannot drive the IPP: its valve is wide open and the LCA supply is over its 65 degF limit
    assert np.all(c["ipp_valve_position"][hold] > 0.999)
    lca_F = units.from_si(c["lca_supply_temp_K"][hold], "degF")
    assert np.all(lca_F > 65.0)
    # the hot-soaked fuel starts at 86 + 25 degF and warms steadily through the hold
    tank = c["fuel_tank_temp_K"][hold]
    assert units.from_si(tank[0], "degF") == pytest.approx(111.0, abs=0.01)
    assert np.all(np.diff(tank) >= -1e-9) and tank[-1] - tank[0] > 1.5
    # no ram air: the tank skin sees still air (a tenth of the strike mission's exchange), and the
    # weak idle fan stream takes about half the heat it takes in the climb-out
    skin = np.abs(c["fuel_tank_skin_heat_W"][hold]).mean()
    assert skin < 0.2 * np.abs(np.asarray(default_result.columns["fuel_tank_skin_heat_W"])).mean()
    fan = c["heat_to_fan_air_W"]
    climb = _window(r, 55.0, 61.0)
    assert fan[hold].mean() < 0.6 * fan[climb].mean()
    # once the engines spool up the IPP recovers the set point in the climb
    assert np.all(units.from_si(c["lca_supply_temp_K"][climb], "degF") < 61.0)
    assert abs(r.metadata["energy_ledger"]["closure_error"]) < 1e-6


@pytest.mark.slow
def test_low_loiter_burns_more_and_ends_warmer_and_lighter_than_strike(flights, default_result):
    r = flights["low_loiter"]
    c = {k: np.asarray(v) for k, v in r.columns.items()}
    s = {k: np.asarray(v) for k, v in default_result.columns.items()}
    loiter = _window(r, 5.0, 184.0)
    assert np.all(c["altitude_m"][loiter] < 700.0)                  # 2,000 ft
    assert c["fuel_mass_kg"][-1] < 0.6 * s["fuel_mass_kg"][-1]      # ends much lighter
    assert c["fuel_mass_kg"][-1] > 0.0                               # and does not run dry
    assert c["fuel_tank_temp_K"][-1] > s["fuel_tank_temp_K"][-1] + 10.0   # and much warmer
    # the tank warms all through the loiter (warm dense air outside, less fuel inside)
    tank = c["fuel_tank_temp_K"][loiter]
    assert np.all(np.diff(tank[::60]) > 0.0)
    assert not any("fuel exhausted" in w for w in r.metadata.get("warnings", []))


@pytest.mark.slow
def test_a_ram_air_exchanger_gives_nothing_at_rest_and_heats_in_the_hot_climb(flights, default_params):
    """The architecture variant with a PAO/ram-air exchanger (tests/test_architecture.py) on the ground
    hold: a stagnant ram stream stays finite and closes the ledger, and it cannot cool the standing
    aircraft's avionics. In the climb-out of a hot day the ram air's recovery temperature (~110 degF at
    Mach 0.5 near the ground) is above the PAO's 60 degF: the exchanger heats the loop and the IPP
    works harder."""
    from ttt_cli.aircraft.model import AircraftModel
    from .test_architecture import ram_air_params, ram_air_variant
    p = ram_air_params(default_params.with_overrides({"environment.mission": "ground_hold"}))
    r = AircraftModel(p, ttt_cli.api.model_catalog(()), architecture=ram_air_variant()).run()
    assert abs(r.metadata["energy_ledger"]["closure_error"]) < 1e-6
    base = flights["ground_hold"]
    hold, climb = _window(base, 5.0, 40.0), _window(base, 55.0, 61.0)
    assert np.all(r.series("ipp_valve_position")[hold] > 0.999)          # the IPP is still starved
    assert np.max(np.abs(r.series("lca_supply_temp_K")[hold] - base.series("lca_supply_temp_K")[hold])) < 0.3
    assert r.series("ipp_pt_power_W")[climb].mean() > 1.1 * base.series("ipp_pt_power_W")[climb].mean()


# ------------------------------------------------------------------------------------- commands
def test_ttt_missions_lists_each_with_its_description():
    r = ttt("missions")
    assert r.returncode == 0, r.stderr
    flat = re.sub(r"\s+", " ", r.stdout)
    for name in MISSIONS:
        assert name in flat
        first_words = " ".join(library.read_mission(name).description.split()[:4])
        assert first_words in flat
    assert "workbook" in flat


@pytest.mark.slow
def test_run_mission_records_it_in_run_json_and_the_summary(tmp_path):
    import openpyxl
    out = tmp_path / "gh"
    r = ttt("run", "--mission", "ground_hold", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "mission ground_hold" in r.stdout and "environment.temp_offset = 27 degF" in r.stdout
    meta = json.loads((out / "run.json").read_text())["metadata"]
    assert meta["mission"]["name"] == "ground_hold"
    assert meta["mission"]["sets"]["fuel.initial_temp_above_ambient"]["value"] == 25.0
    ws = openpyxl.load_workbook(out / "summary.xlsx", read_only=True)["Summary"]
    rows = {row[0]: row[1] for row in ws.iter_rows(min_row=2, values_only=True)}
    assert rows["mission"] == "ground_hold"
    mission = openpyxl.load_workbook(out / "summary.xlsx", read_only=True)["Mission (input)"]
    first = list(mission.iter_rows(min_row=2, max_row=2, values_only=True))[0]
    assert first[1] == 0.0                                   # the flown table, Mach 0 on the ground
