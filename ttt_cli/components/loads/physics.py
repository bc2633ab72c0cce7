"""Electrical heat loads (REPS, HPEAS) as piecewise-linear tables of mission time, summed per sink."""
from __future__ import annotations

import numpy as np
from numba import njit

N_LOADS = 0           # parameter vector: count, then per load [sink, system, n, times (n), heat (n)]
TO_PAO, TO_FUEL, TO_AIR, REPS, HPEAS, TOTAL = range(6)
SINKS = ("pao", "fuel", "air")
SYSTEMS = ("REPS", "HPEAS")


@njit(cache=True, error_model="numpy")
def heat_loads(c, t, S, io, P):
    q = np.zeros(3)
    sy = np.zeros(2)
    o = 1
    for _ in range(int(P[N_LOADS])):
        sink = int(P[o])
        system = int(P[o + 1])
        n = int(P[o + 2])
        v = np.interp(t, P[o + 3:o + 3 + n], P[o + 3 + n:o + 3 + 2 * n])
        q[sink] += v
        sy[system] += v
        o += 3 + 2 * n
    S[io[TO_PAO], c] = q[0]
    S[io[TO_FUEL], c] = q[1]
    S[io[TO_AIR], c] = q[2]
    S[io[REPS], c] = sy[0]
    S[io[HPEAS], c] = sy[1]
    S[io[TOTAL], c] = sy[0] + sy[1]
