"""The vehicle's forces against hand calculations: airborne (lift carries the weight), standing, taxiing
and rolling for take-off (the wheels carry what the wing cannot)."""
from __future__ import annotations

import math

import pytest

from ttt_cli.framework.constants import G0_M_S2
from ttt_cli.components.vehicle.physics import ROLLING_MACH, vehicle_forces

S, CD0, K, MDD, SLOPE, CL_LOF, MU = 181.2, 0.018, 0.057, 0.82, 0.5, 1.3, 0.03
MASS = 113_000.0
W = MASS * G0_M_S2


def forces(mach, q, sin_g=0.0, accel=0.0):
    return vehicle_forces(MASS, mach, q, sin_g, math.sqrt(1.0 - sin_g ** 2), accel, S, CD0, K, MDD, SLOPE, CL_LOF, MU)


def test_airborne_lift_carries_the_weight_and_the_wheels_nothing():
    q = 20_000.0                                   # Mach 0.53 at sea level: C_L = W/(qS) = 0.31
    lift, drag, demand, wheels = forces(0.53, q, sin_g=0.05, accel=0.2)
    cl = W * math.sqrt(1 - 0.05 ** 2) / (q * S)
    assert lift == pytest.approx(W * math.sqrt(1 - 0.05 ** 2), rel=1e-12)
    assert drag == pytest.approx(q * S * (CD0 + K * cl * cl), rel=1e-12)
    assert wheels == 0.0
    assert demand == pytest.approx(drag + W * (0.05 + 0.2 / G0_M_S2), rel=1e-12)


def test_standing_aircraft_demands_no_thrust():
    lift, drag, demand, wheels = forces(0.0, 0.0)
    assert (lift, drag, demand) == (0.0, 0.0, 0.0)
    assert wheels == pytest.approx(W)


def test_taxi_costs_rolling_resistance_not_unbounded_induced_drag():
    q = 0.5 * 1.165 * 10.4 ** 2                    # 20 kn on a hot day: 63 Pa
    lift, drag, demand, wheels = forces(0.03, q)
    assert lift == pytest.approx(q * S * CL_LOF)
    assert wheels == pytest.approx(W - q * S * CL_LOF)
    assert drag == pytest.approx(q * S * (CD0 + K * CL_LOF ** 2))
    assert demand == pytest.approx(drag + MU * wheels)          # Raymer's ground roll at constant speed
    # without the cap the polar would ask C_L = W/(qS) ~ 97 and an induced drag of ~ 6 MN
    assert demand < 0.05 * W


def test_rolling_resistance_ramps_in_from_rest():
    lift, drag, demand, wheels = forces(0.5 * ROLLING_MACH, 0.01)
    assert demand == pytest.approx(drag + 0.5 * MU * wheels)


def test_lift_off_is_continuous():
    q_lof = W / (S * CL_LOF)                       # the dynamic pressure at which the wing carries the weight
    below = forces(0.26, q_lof * (1 - 1e-9))
    above = forces(0.26, q_lof * (1 + 1e-9))
    assert above[3] == 0.0 and below[3] == pytest.approx(0.0, abs=1e-3 * W * 1e-3)
    assert below[2] == pytest.approx(above[2], rel=1e-6)
