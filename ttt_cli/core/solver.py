"""Stiff time integration with output on a regular grid.

Plenums and heat-exchanger fluid nodes respond in milliseconds while the mission lasts hours, so the
system is stiff: scipy's variable-order BDF (its algorithm, copied into :mod:`.bdf` to spare the
import of ``scipy.integrate``) is used, with a vectorised right-hand side (the finite-difference
Jacobian costs one call) and the Jacobian's sparsity pattern (the pattern groups the
finite-difference columns; for a system this small the matrix itself is stored dense, since LAPACK's
LU on a 53 × 53 matrix is cheaper than scipy's sparse arithmetic and SuperLU). Steps are driven one at a
time so a progress callback sees mission time, and each step's dense output fills the regular output
grid — no re-integration, no per-grid-point stepping.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, asdict
from typing import Callable

import numpy as np
from .bdf import BDF, NonFiniteMatrix
from .errors import SimulationError, at_time


DENSE_MAX_STATES = 200
"""Up to this many states the Jacobian is handed to BDF as a dense matrix (LAPACK LU)."""


@dataclass(frozen=True)
class SolverSettings:
    rtol: float = 1e-4
    atol_scale: float = 1e-4      # absolute tolerance per state = atol_scale × that state's typical size
    max_step_s: float = 30.0
    output_step_s: float = 1.0
    first_step_s: float | None = 1e-3


@dataclass
class SolverStats:
    method: str
    n_states: int
    n_steps: int
    n_rhs_evals: int
    n_jac_evals: int
    n_lu_decomps: int
    jacobian_nonzeros: int
    jacobian_column_groups: int
    wall_time_s: float

    def as_dict(self) -> dict:
        return asdict(self)


def _fd_columns(fun, t, y, scales, cols_of_group):
    """Forward differences for groups of columns in ONE vectorised call: returns (f0, F, steps)."""
    h = np.sqrt(np.finfo(float).eps) * np.maximum(np.abs(y), scales)
    Y = np.repeat(y[:, None], len(cols_of_group) + 1, axis=1)
    for g, cols in enumerate(cols_of_group, start=1):
        Y[cols, g] += h[cols]
    F = fun(t, Y)
    return F[:, 0], F[:, 1:], h


def detect_sparsity(fun: Callable, t0: float, y0: np.ndarray, scales: np.ndarray, n_probe: int = 3) -> np.ndarray:
    """Boolean Jacobian pattern: which derivatives can depend on which states.

    Two probes, unioned. (1) NaN propagation: each state in turn is set to NaN (all columns in one
    vectorised call) and every derivative that becomes NaN depends on it — this finds dependencies
    even where they are momentarily zero, e.g. a flow that is zero now. (2) Finite differences at a
    few points near ``y0``. What both can miss is a dependence through a branch not taken at the
    probe points; that costs Newton convergence speed, never correctness (BDF's error control works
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
    single = [np.array([i]) for i in range(n)]
    for k in range(n_probe):
        y = y0 + (0.0 if k == 0 else 0.02) * scales * rng.standard_normal(n)
        f0, F, _ = _fd_columns(fun, t0 + 10.0 * k, y, scales, single)
        pattern |= (F - f0[:, None]) != 0.0
    return pattern


def color_columns(pattern: np.ndarray) -> list[np.ndarray]:
    """Greedy grouping of columns that share no row, so one perturbation per group suffices."""
    groups: list[list[int]] = []
    rows_used: list[np.ndarray] = []
    order = np.argsort(-pattern.sum(axis=0), kind="stable")
    for j in order:
        rows = pattern[:, j]
        for g, used in enumerate(rows_used):
            if not np.any(used & rows):
                groups[g].append(int(j))
                used |= rows
                break
        else:
            groups.append([int(j)])
            rows_used.append(rows.copy())
    return [np.array(sorted(g)) for g in groups]


class GroupedJacobian:
    """Finite-difference Jacobian on a known sparsity pattern: one vectorised call of (groups + 1)
    columns per evaluation, returned as a dense matrix (small systems) or a sparse one for BDF's LU."""

    def __init__(self, fun, pattern: np.ndarray, scales: np.ndarray):
        self.fun = fun
        self.scales = scales
        self.groups = color_columns(pattern)
        self.rows, self.cols = np.nonzero(pattern)
        self.group_of_col = np.empty(pattern.shape[1], dtype=int)
        for g, cols in enumerate(self.groups):
            self.group_of_col[cols] = g
        self.shape = pattern.shape
        self.n_evals = 0
        self.t_last = None   # time of the latest evaluation: where a non-finite Newton matrix came from
        # small systems: a dense matrix (LAPACK LU) is cheaper than scipy's sparse arithmetic + SuperLU;
        # the sparsity still cuts the finite-difference cost to one call of (groups + 1) columns
        self.dense = pattern.shape[0] <= DENSE_MAX_STATES

    def __call__(self, t, y):
        self.n_evals += 1
        self.t_last = t
        f0, F, h = _fd_columns(self.fun, t, y, self.scales, self.groups)
        g = self.group_of_col[self.cols]
        vals = (F[self.rows, g] - f0[self.rows]) / h[self.cols]
        if self.dense:
            J = np.zeros(self.shape)
            J[self.rows, self.cols] = vals
            return J
        from scipy.sparse import csc_matrix
        return csc_matrix((vals, (self.rows, self.cols)), shape=self.shape)


def _which(mask, names, limit: int = 6) -> tuple[list[str], str]:
    """The states ``mask`` marks, as a list and as text for a one-line message."""
    idx = np.flatnonzero(mask)
    found = [names[i] if names is not None and i < len(names) else f"state {i}" for i in idx]
    text = ", ".join(found[:limit]) + (f" and {len(found) - limit} more" if len(found) > limit else "")
    return found, text or "unknown states"


def integrate(fun: Callable, y0: np.ndarray, t_end_s: float, scales: np.ndarray,
              settings: SolverSettings = SolverSettings(),
              progress: Callable[[float], None] | None = None, names=None,
              where: str = "mission time") -> tuple[np.ndarray, np.ndarray, SolverStats]:
    """Integrate dy/dt = fun(t, y) from 0 to ``t_end_s``; return (t grid, states (n, m), stats).

    ``fun`` must accept ``y`` of shape (n,) or (n, k) and return the same shape.
    ``scales`` gives each state's typical magnitude (absolute tolerance and probe sizes).
    ``names`` (the state names) and ``where`` (what the time is) make failure messages specific. A
    failure raises :class:`SimulationError` with ``partial`` = (grid times, states) solved so far.
    """
    wall0 = time.perf_counter()
    y0 = np.asarray(y0, float)
    scales = np.asarray(scales, float)
    n_out = int(np.floor(t_end_s / settings.output_step_s + 1e-9)) + 1
    t_grid = np.arange(n_out) * settings.output_step_s
    Y = np.empty((y0.size, n_out))
    Y[:, 0] = y0
    filled = 1
    n_steps = 0
    jac = solver = None
    try:
        if not np.isfinite(y0).all():
            found, text = _which(~np.isfinite(y0), names)
            raise SimulationError(f"non-finite initial state {at_time(0.0, where)}: {text}", 0.0, found)
        pattern = detect_sparsity(fun, 0.0, y0, scales)
        jac = GroupedJacobian(fun, pattern, scales)
        n_probe_evals = 5
        solver = BDF(fun, 0.0, y0, t_end_s, max_step=settings.max_step_s, rtol=settings.rtol,
                     atol=settings.atol_scale * scales, jac=jac, vectorized=True,
                     first_step=settings.first_step_s)
        if not np.isfinite(solver.D[1]).all():     # f(0, y0): BDF would only fail later, less clearly
            found, text = _which(~np.isfinite(solver.D[1]), names)
            raise SimulationError(f"non-finite derivatives {at_time(0.0, where)} of {text}", 0.0, found)
        while solver.status == "running":
            msg = solver.step()
            if solver.status == "failed":
                raise SimulationError(f"solver failed {at_time(solver.t, where)}: {msg}", solver.t)
            n_steps += 1
            if not np.all(np.isfinite(solver.y)):
                found, text = _which(~np.isfinite(solver.y), names)
                raise SimulationError(f"non-finite state {at_time(solver.t, where)}: {text}", solver.t, found)
            hi = np.searchsorted(t_grid, solver.t, side="right")
            if hi > filled:
                Y[:, filled:hi] = solver.dense_output()(t_grid[filled:hi])
                filled = hi
            if progress is not None:
                progress(solver.t)
    except (SimulationError, NonFiniteMatrix) as exc:
        err = exc
        if isinstance(exc, NonFiniteMatrix):   # a NaN/inf Jacobian (bdf's LU check): name its rows and time
            t = jac.t_last if jac is not None and jac.t_last is not None else (solver.t if solver else 0.0)
            found, text = _which(exc.rows, names)
            err = SimulationError(f"non-finite derivatives {at_time(float(t), where)} of {text}", float(t), found)
        if err.partial is None:
            err.partial = (t_grid[:filled].copy(), Y[:, :filled].copy())
        if err is exc:
            raise
        raise err from exc
    if filled < n_out:  # t_end not on the grid's last point: it is, by construction, but be safe
        Y[:, filled:] = solver.y[:, None]
    stats = SolverStats("BDF", y0.size, n_steps, solver.nfev + jac.n_evals + n_probe_evals, jac.n_evals,
                        solver.nlu, int(pattern.sum()), len(jac.groups), time.perf_counter() - wall0)
    return t_grid, Y, stats
