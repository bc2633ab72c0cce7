"""Map pumps: flow from the speed/pressure-ratio map, hydraulic work ṁΔp/ρ, all shaft power into
the liquid (:func:`~ttt_cli.core.fastmath._map_pump_col`)."""
from __future__ import annotations

from numba import njit

from ...core.fastmath import _map_pump_col
from ..packing import block, map_grid

COUNT, GEAR, PR, P_IN, ETA, FLUID, MAP = range(7)
N_FIXED = 7
T_IN, DRIVE, FLOW, T_OUT, P_OUT, SHAFT, HYD, FLOW_TOTAL, SHAFT_TOTAL = range(9)


@njit(cache=True, error_model="numpy")
def map_pump(c, S, io, P):
    gx, gy, z = map_grid(P, MAP)
    m, w_hyd, shaft, t_out = _map_pump_col(gx, gy, z, block(P, FLUID), S[io[T_IN], c], P[GEAR] * S[io[DRIVE], c],
                                           P[PR], P[P_IN], P[ETA])
    S[io[FLOW], c] = m
    S[io[T_OUT], c] = t_out
    S[io[P_OUT], c] = P[P_IN] * P[PR]
    S[io[SHAFT], c] = shaft
    S[io[HYD], c] = w_hyd
    S[io[FLOW_TOTAL], c] = P[COUNT] * m
    S[io[SHAFT_TOTAL], c] = P[COUNT] * shaft
