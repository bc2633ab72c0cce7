"""The ram-air scoop against the isentropic relations, at rest (a ground hold: no flow, ambient air)
and in flight."""
from __future__ import annotations

import numpy as np
import pytest

from ttt_cli.framework.constants import GAMMA_AIR, R_AIR_J_KG_K
from ttt_cli.components.ram_air import physics as ph


def scoop(t0, p0, mach, speed, area=0.02, recovery=0.9):
    S = np.zeros((7, 1))
    S[ph.T0, 0], S[ph.P0, 0], S[ph.M, 0], S[ph.V, 0] = t0, p0, mach, speed
    ph.ram_air(0, S, np.arange(7), np.array([area, recovery]))
    return S[ph.FLOW, 0], S[ph.T_OUT, 0], S[ph.P_OUT, 0]


def test_at_rest_the_scoop_delivers_no_flow_at_ambient_conditions():
    flow, t, p = scoop(303.15, 101325.0, 0.0, 0.0)
    assert flow == 0.0 and t == 303.15 and p == 101325.0      # no negative ram pressure rise, no NaN


def test_in_flight_recovery_temperature_and_isentropic_total_pressure():
    t0, p0, m = 288.15, 101325.0, 0.5
    v = m * np.sqrt(GAMMA_AIR * R_AIR_J_KG_K * t0)
    flow, t, p = scoop(t0, p0, m, v)
    assert flow == pytest.approx(p0 / (R_AIR_J_KG_K * t0) * v * 0.02, rel=1e-12)
    assert t == pytest.approx(t0 * (1 + 0.9 * 0.2 * m * m), rel=1e-12)
    assert p / p0 == pytest.approx((1 + 0.2 * m * m) ** 3.5, rel=1e-3)     # 1.186 at Mach 0.5
