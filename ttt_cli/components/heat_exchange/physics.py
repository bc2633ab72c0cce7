"""Transient N-node counterflow exchanger (paper III.B; :func:`~ttt_cli.core.fastmath._hx_col`):
states are the stream-a nodes (in flow order), the stream-b nodes (b flows the other way, so its
outlet is node 0 of its block) and the wall nodes."""
from __future__ import annotations

from numba import njit

from ...core.fastmath import _hx_col
from ..packing import block

N, RE_PER_MDOT_MU, AREA_OVER_D, WALL_CAP, VOL_A, VOL_B, FLUID_A, FLUID_B = range(8)
N_FIXED = 8
A_FLOW, A_T, A_P, B_FLOW, B_T, B_P, A_OUT, B_OUT, Q_A, Q_B, W_A, W_B, STORED = range(13)


@njit(cache=True, error_model="numpy")
def hx_publish(c, Y, S, so, io, P):
    n = int(P[N])
    S[io[A_OUT], c] = Y[so + n - 1, c]
    S[io[B_OUT], c] = Y[so + n, c]


@njit(cache=True, error_model="numpy")
def counterflow(c, Y, F, S, so, io, P, wk, cap, want_cap):
    n = int(P[N])
    q_a, q_b, w_a, w_b, st = _hx_col(Y, F, so, c, S[io[A_FLOW], c], S[io[A_T], c], S[io[B_FLOW], c], S[io[B_T], c],
                                     S[io[A_P], c], S[io[B_P], c], block(P, FLUID_A), block(P, FLUID_B), n,
                                     P[RE_PER_MDOT_MU], P[AREA_OVER_D], P[WALL_CAP], P[VOL_A], P[VOL_B],
                                     wk[0], wk[1], wk[2], wk[3], wk[4], wk[5])
    S[io[Q_A], c] = q_a
    S[io[Q_B], c] = q_b
    S[io[W_A], c] = w_a
    S[io[W_B], c] = w_b
    S[io[STORED], c] = st
    if want_cap:
        for i in range(n):
            cap[so + i, c] = wk[4, i]
            cap[so + n + i, c] = wk[5, i]
            cap[so + 2 * n + i, c] = P[WALL_CAP]
