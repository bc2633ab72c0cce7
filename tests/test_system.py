"""Whole-system checks: trimmed cruise, conservation of fuel, determinism, solver statistics."""
from __future__ import annotations

import numpy as np
import pytest

import ttt_cli
from ttt_cli.report.tables import write_timeseries_csv

CORE_US = ["time_s", "altitude_ft", "mach", "ambient_temp_degF", "ambient_pressure_psia", "thrust_demand_lbf",
           "thrust_lbf", "fuel_flow_lb_per_hr", "fuel_mass_lb", "engine_spool_speed_pct", "bleed_pressure_psia",
           "bleed_temp_degF", "fan_bypass_temp_degF", "fan_bypass_flow_lb_per_s"]


def cruise_params(base, minutes=20.0, mach=0.8, alt_ft=35000.0):
    return base.with_table("Mission", {"time": [0.0, minutes], "mach": [mach, mach], "altitude": [alt_ft, alt_ft]})


def test_steady_level_cruise_thrust_equals_drag(default_params):
    r = ttt_cli.simulate(cruise_params(default_params))
    ts = r.timeseries
    tail = ts[ts.time_s > 600]
    # level, unaccelerated: demand is drag, lift is weight, and the controller has settled on it
    np.testing.assert_allclose(tail.thrust_demand_N, tail.drag_N, rtol=1e-9)
    np.testing.assert_allclose(tail.lift_N, tail.aircraft_mass_kg * 9.80665, rtol=1e-9)
    np.testing.assert_allclose(tail.thrust_N, tail.drag_N, rtol=2e-3)
    assert tail.engine_spool_speed_pct.diff().abs().max() < 0.01  # settled: < 0.01 %/s drift
    assert r.metadata["warnings"] == []


def test_cruise_from_offset_start_settles(default_params):
    """Start the spool away from trim (by disturbing the demand with a short climb) and see it settle."""
    p = default_params.with_table("Mission", {"time": [0, 1, 2, 15], "mach": [0.8, 0.8, 0.8, 0.8],
                                              "altitude": [30000, 30000, 30300, 30300]})
    ts = ttt_cli.simulate(p).timeseries
    err = (ts.thrust_N - ts.thrust_demand_N) / ts.thrust_demand_N
    assert err[ts.time_s > 400].abs().max() < 2e-3


def test_fuel_mass_falls_by_integral_of_burn(default_result):
    ts = default_result.timeseries
    burned = ts.fuel_mass_kg.iloc[0] - ts.fuel_mass_kg.iloc[-1]
    integral = np.trapezoid(ts.fuel_flow_kg_per_s, ts.time_s)
    assert burned == pytest.approx(integral, rel=1e-4)
    assert (np.diff(ts.fuel_mass_kg) < 0).all()


def test_required_channels_and_grid(default_result):
    us = default_result.timeseries_in("us")
    for c in CORE_US:
        assert c in us.columns, c
    si = default_result.timeseries_in("si")
    assert {"altitude_m", "thrust_N", "fuel_flow_kg_per_s", "bleed_pressure_Pa", "fan_bypass_temp_K"} <= set(si)
    assert np.all(np.diff(us.time_s) == 1.0)
    assert us.time_s.iloc[-1] / 60 > 120
    np.testing.assert_allclose(us.thrust_lbf, si.thrust_N / 4.4482216152605)


def test_series_by_si_or_us_name(default_result):
    r = default_result
    np.testing.assert_array_equal(r.series("lca_supply_temp_K"), r.timeseries["lca_supply_temp_K"].to_numpy())
    np.testing.assert_allclose(r.series("lca_supply_temp_degF"), (r.series("lca_supply_temp_K") - 273.15) * 1.8 + 32)
    np.testing.assert_array_equal(r.series("time_s"), r.timeseries_in("us")["time_s"].to_numpy())
    with pytest.raises(KeyError, match="no channel"):
        r.series("lca_supply_temp_degC")


def test_mission_shape_like_paper(default_result):
    """The paper's Fig. 3/4 shape: two rapid descents with falling Mach near 30 and 70 min, and the
    thrust demand going negative with actual thrust at zero... (idle) near 65 min."""
    us = default_result.timeseries_in("us")
    t_min = us.time_s / 60
    for start, end in ((26, 34), (62, 70)):
        seg = us[(t_min >= start) & (t_min <= end)]
        assert seg.altitude_ft.iloc[0] - seg.altitude_ft.iloc[-1] > 20000
        assert seg.mach.iloc[-1] < seg.mach.iloc[0] - 0.1
    near65 = us[(t_min > 62) & (t_min < 68)]
    assert near65.thrust_demand_lbf.min() < 0


def test_solver_statistics_in_metadata(default_result):
    m = default_result.metadata
    s = m["solver"]
    for k in ("n_steps", "n_rhs_evals", "n_jac_evals", "n_lu_decomps", "n_states", "wall_time_s"):
        assert s[k] >= 0
    assert m["ttt_version"] == ttt_cli.__version__
    assert len(m["params_sha256"]) == 64 and len(m["input_file_sha256"]) == 64
    assert m["wall_time_s"] > 0


def test_runs_are_byte_identical(default_params, default_result, tmp_path):
    again = ttt_cli.simulate(default_params)
    a = write_timeseries_csv(default_result, tmp_path / "a.csv").read_bytes()
    b = write_timeseries_csv(again, tmp_path / "b.csv").read_bytes()
    assert a == b
