"""Weighted sum of signals: ``io`` = term rows then the output row; ``P`` the weights."""
from __future__ import annotations

from numba import njit


@njit(cache=True, error_model="numpy")
def weighted_sum(c, S, io, P):
    n = P.shape[0]
    s = 0.0
    for j in range(n):
        s += P[j] * S[io[j], c]
    S[io[n], c] = s
