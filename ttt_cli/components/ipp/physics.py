"""Integrated Power Package: the bleed-driven power turbine, the closed-loop air cycle (compressor,
loop turbine) on the same shaft, the plenums, the cockpit/ACA node and the three-stage cascade
controller (:func:`~ttt_cli.core.fastmath._ipp_col`)."""
from __future__ import annotations

from numba import njit

from ...core.fastmath import _I_CABC, _ipp_col
from ..packing import block, map_grid

N_PM = 23                       # the controller/plenum/shaft vector (layout of fastmath._I_*)
AIR, PT_MAP, CLC_MAP, CLT_MAP = N_PM, N_PM + 1, N_PM + 2, N_PM + 3
N_FIXED = N_PM + 4
N_IN = 8
COCKPIT, SPEED = N_IN, N_IN + 1
OUT0 = N_IN + 2                 # then the 20 outputs of _ipp_col in its order


@njit(cache=True, error_model="numpy")
def ipp_publish(c, Y, S, so, io):
    S[io[COCKPIT], c] = Y[so + 6, c]
    S[io[SPEED], c] = Y[so, c]


@njit(cache=True, error_model="numpy")
def ipp(c, Y, F, S, so, io, P, o, cap, want_cap):
    ptx, pty, ptz = map_grid(P, PT_MAP)
    ccx, ccy, ccz = map_grid(P, CLC_MAP)
    ctx, cty, ctz = map_grid(P, CLT_MAP)
    _ipp_col(Y, F, so, c, S[io[0], c], S[io[1], c], S[io[2], c], S[io[3], c], S[io[4], c], S[io[5], c],
             S[io[6], c], S[io[7], c], P[:N_PM], block(P, AIR), ptx, pty, ptz, ccx, ccy, ccz, ctx, cty, ctz, o)
    for j in range(20):
        S[io[OUT0 + j], c] = o[j]
    if want_cap:
        for j in range(10):
            cap[so + j, c] = 0.0
        cap[so + 6, c] = P[_I_CABC]     # the cabin node
