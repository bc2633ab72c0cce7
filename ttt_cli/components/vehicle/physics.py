"""Point-mass longitudinal vehicle that follows the schedule (see :mod:`ttt_cli.core.vehicle`):
L = W cos γ, C_D = C_D0 + K C_L² + slope (M - M_dd)², thrust to hold it D + W sin γ + (W/g) dV/dt."""
from __future__ import annotations

from numba import njit

from ...core.constants import G0_M_S2

ZFM, WING, CD0, KIND_, MDD, DRS = range(6)
FUEL_MASS, MACH, Q, SIN_G, COS_G, ACCEL, MASS, LIFT, DRAG, DEMAND = range(10)


@njit(cache=True, error_model="numpy")
def vehicle(c, S, io, P):
    mass = P[ZFM] + S[io[FUEL_MASS], c]
    weight = mass * G0_M_S2
    q = S[io[Q], c]
    cl = weight * S[io[COS_G], c] / ((1.0 if q < 1.0 else q) * P[WING])
    over = S[io[MACH], c] - P[MDD]
    over = 0.0 if over < 0.0 else over
    cd = P[CD0] + P[KIND_] * cl * cl + P[DRS] * over * over
    drag = q * P[WING] * cd
    S[io[MASS], c] = mass
    S[io[LIFT], c] = cl * q * P[WING]
    S[io[DRAG], c] = drag
    S[io[DEMAND], c] = drag + weight * (S[io[SIN_G], c] + S[io[ACCEL], c] / G0_M_S2)
