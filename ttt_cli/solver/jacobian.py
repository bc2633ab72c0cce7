"""The Jacobian's sparsity pattern and its column groups (one finite-difference evaluation per group).

The aircraft's 53 states couple sparsely (each exchanger node sees its neighbours and its wall), so
columns that share no row can be perturbed together: 8 groups instead of 53 columns. The pattern is
found once per integration by probing the right-hand side; the groups by greedy colouring.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .ndf import fd_assemble, fd_columns


def detect_sparsity(fun: Callable, t0: float, y0: np.ndarray, scales: np.ndarray, n_probe: int = 3) -> np.ndarray:
    """Boolean Jacobian pattern: which derivatives can depend on which states.

    Two probes, unioned. (1) NaN propagation: each state in turn is set to NaN (all columns in one
    vectorised call) and every derivative that becomes NaN depends on it — this finds dependencies
    even where they are momentarily zero, e.g. a flow that is zero now. (2) Finite differences at a
    few points near ``y0``. What both can miss is a dependence through a branch not taken at the
    probe points; that costs Newton convergence speed, never correctness (the error control works
    with any Jacobian). The diagonal is always included.
    """
    n = y0.size
    pattern = np.eye(n, dtype=bool)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for y in (y0, y0 + 0.01 * scales):
            Y = np.repeat(y[:, None], n, axis=1)
            Y[np.arange(n), np.arange(n)] = np.nan
            pattern |= np.isnan(fun(t0, Y))
    rng = np.random.default_rng(12345)  # fixed seed: determinism
    every = np.arange(n)
    for k in range(n_probe):
        y = y0 + (0.0 if k == 0 else 0.02) * scales * rng.standard_normal(n)
        pattern |= dense_fd_jacobian(fun, t0 + 10.0 * k, y, scales, every) != 0.0
    return pattern


def color_columns(pattern: np.ndarray) -> np.ndarray:
    """Group of each column (0..G-1): greedy, densest columns first; columns of a group share no row."""
    n = pattern.shape[1]
    group = np.empty(n, dtype=np.int64)
    rows_used: list[np.ndarray] = []
    for j in np.argsort(-pattern.sum(axis=0), kind="stable"):
        rows = pattern[:, j]
        for g, used in enumerate(rows_used):
            if not np.any(used & rows):
                group[j] = g
                used |= rows
                break
        else:
            group[j] = len(rows_used)
            rows_used.append(rows.copy())
    return group


def dense_fd_jacobian(fun: Callable, t: float, y: np.ndarray, scales: np.ndarray, group: np.ndarray,
                      pattern: np.ndarray | None = None) -> np.ndarray:
    """Forward-difference Jacobian of ``fun`` at (t, y) with one vectorised call of (groups + 1) columns,
    by the same compiled code the integrator uses; entries outside ``pattern`` are zero (``pattern``
    None: every column is its own group, so every entry is computed)."""
    n = y.size
    y = np.ascontiguousarray(y, dtype=np.float64)
    Y = np.empty((n, int(group.max()) + 2))
    h = np.empty(n)
    fd_columns(y, np.asarray(scales, np.float64), group, Y, h)
    F = np.ascontiguousarray(fun(t, Y), dtype=np.float64)
    rows, cols = np.nonzero(np.ones((n, n), bool) if pattern is None else pattern)
    J = np.empty((n, n))
    fd_assemble(F, h, rows.astype(np.int64), cols.astype(np.int64), group, J)
    return J
