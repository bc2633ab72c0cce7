"""The compiled whole-RHS kernel and the trimmed BDF must equal the generic code they replace."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ttt_cli
from ttt_cli.api import build_model

HERE = Path(__file__).parent / "plugin_files"


@pytest.fixture(scope="module")
def model_and_states(default_params, default_result):
    m = build_model(default_params)
    names = [s.name for s in m.state_specs]
    ts = default_result.timeseries
    return m, names, ts


def test_fused_kernel_equals_generic_evaluate(default_params):
    m = build_model(default_params)
    scales = np.array([s.scale for s in m.state_specs])
    y0, _ = m._settled_initial_state(scales)
    rng = np.random.default_rng(1)
    for t in (0.0, 1700.0, 1900.0, 3950.0, 7000.0):           # cruise, descents, low level, cruise home
        for _ in range(3):
            y = y0 + 0.01 * scales * rng.standard_normal(y0.size)
            fast = m.rhs(t, y)
            generic = m.evaluate(t, y)[0]
            np.testing.assert_allclose(fast, generic, rtol=1e-12, atol=1e-12)
        Y = y0[:, None] + 0.01 * scales[:, None] * rng.standard_normal((y0.size, 9))
        np.testing.assert_allclose(m.rhs(t, Y), m.evaluate(t, Y)[0], rtol=1e-12, atol=1e-12)
    assert m._fused not in (None, False)                      # the built-in aircraft uses the kernel


def test_fused_kernel_is_off_for_plugin_models(tmp_path):
    import shutil

    import openpyxl
    wb_path = tmp_path / "p.xlsx"
    shutil.copyfile(ttt_cli.bundled_template(), wb_path)
    wb = openpyxl.load_workbook(wb_path)
    for row in wb["Pumps"].iter_rows(min_row=2):
        if row[0].value == "pump.fuel.model":
            row[1].value = "test.double"
    wb.save(wb_path)
    p = ttt_cli.load_params(wb_path, plugins=[HERE / "double_pump.py"])
    m = build_model(p)
    y = m.initial_state()
    m.rhs(0.0, y)
    assert m._fused is False


def test_time_vector_kernel_equals_the_python_models_exactly(default_params):
    """Flight condition, loads and engine limits from the compiled time kernel are the generic path's
    numbers bit for bit, at waypoints, between them and outside the mission."""
    from ttt_cli.core import fastrhs as fr
    from ttt_cli.core.atmosphere import dynamic_pressure_Pa
    from ttt_cli.core.engine import engine_limits
    from ttt_cli.core.vehicle import flight_path_angle_rad
    m = build_model(default_params)
    m.rhs(0.0, m.initial_state())
    fused = m._fused
    waypoints = list(m.flight.mission.time_s)
    times = waypoints + [w + 0.5 for w in waypoints] + list(np.linspace(-10.0, m.flight.mission.duration_s + 60, 400))
    design = m.propulsion.model.design
    for t in times:
        tv = fused._time_vector(float(t))
        c = m.flight.mission.condition(float(t))
        gamma = flight_path_angle_rad(c.climb_rate_m_s, c.airspeed_m_s)
        loads = m.heat_loads._sums_at(float(t))
        lim = engine_limits(c.ambient_temp_K, c.ambient_pressure_Pa, c.mach, design)
        expected = {fr._T_T0: c.ambient_temp_K, fr._T_P0: c.ambient_pressure_Pa, fr._T_M: c.mach,
                    fr._T_Q: dynamic_pressure_Pa(c.ambient_density_kg_m3, c.airspeed_m_s),
                    fr._T_SING: np.sin(gamma), fr._T_COSG: np.cos(gamma), fr._T_ACC: c.acceleration_m_s2,
                    fr._T_QPAO: loads["load_to_pao"], fr._T_QFUEL: loads["load_to_fuel"],
                    fr._T_QAIR: loads["load_to_air"]}
        for i, v in expected.items():
            assert tv[i] == float(v), (t, i, tv[i], v)
        for i, v in zip((fr._T_NIDLE, fr._T_NMAX, fr._T_FIDLE, fr._T_FMAX, fr._T_WFIDLE, fr._T_WFMAX), lim):
            assert tv[i] == float(v), (t, i, tv[i], v)


def test_fused_kernel_is_bit_identical_along_the_mission(default_params):
    m = build_model(default_params)
    scales = np.array([s.scale for s in m.state_specs])
    y0, _ = m._settled_initial_state(scales)
    for t in np.linspace(0.0, m.flight.mission.duration_s, 120):
        np.testing.assert_array_equal(m.rhs(float(t), y0), m.evaluate(float(t), y0)[0])
