"""Variable-order BDF (NDF) integrator: scipy's ``scipy.integrate.BDF``, trimmed to what the mission
solver uses (a callable Jacobian, a vectorised right-hand side, real states).

Why a copy: ``import scipy.integrate`` loads quadrature, BVP, ``scipy.special`` and
``scipy.optimize`` (~0.35 s, a quarter of a mission's wall time in a fresh process) for one class.
The algorithm, the operations and their order are scipy 1.17's (``scipy/integrate/_ivp/bdf.py``,
``base.py``, ``common.py``; BSD-3-Clause, Copyright (c) 2001-2002 Enthought, Inc. 2003, SciPy
Developers), so a run gives the same numbers bit for bit as with scipy's class. Dense Jacobians use LAPACK's LU through ``scipy.linalg``; a sparse Jacobian (large
systems) ``scipy.sparse.linalg.splu``, imported only then.

References: L. F. Shampine, M. W. Reichelt, "The MATLAB ODE suite", SIAM J. Sci. Comput. 18 (1997);
G. D. Byrne, A. C. Hindmarsh, ACM TOMS 1 (1975); E. Hairer, G. Wanner, *Solving ODEs I*, III.2.
"""
from __future__ import annotations

import math
from warnings import warn

import numpy as np
from scipy.linalg import LinAlgWarning
from scipy.linalg.lapack import dgetrf, dgetrs

MAX_ORDER = 5
NEWTON_MAXITER = 4
MIN_FACTOR = 0.2
MAX_FACTOR = 10
EPS = np.finfo(float).eps


class NonFiniteMatrix(ValueError):
    """The Newton matrix holds NaN or inf (scipy's lu_factor check); ``rows`` marks the states whose
    Jacobian rows are not finite, so the caller can name them."""

    def __init__(self, A):
        super().__init__("array must not contain infs or NaNs")
        self.rows = ~np.isfinite(A).all(axis=1)


def norm(x):
    """RMS norm: ``np.linalg.norm(x) / sqrt(n)`` with the same operations (sqrt of x.x) without its
    wrapper (~3 us a call, ~7,000 calls a mission)."""
    x = x.ravel()
    return math.sqrt(x.dot(x)) / x.size ** 0.5


def compute_R(order, factor):
    """Matrix for changing the differences array."""
    I = np.arange(1, order + 1)[:, None]
    J = np.arange(1, order + 1)
    M = np.zeros((order + 1, order + 1))
    M[1:, 1:] = (I - 1 - factor * J) / I
    M[0] = 1
    return np.cumprod(M, axis=0)


_U = {}   # compute_R(order, 1) by order: constant, computed once


def change_D(D, order, factor):
    """Change the differences array in place when the step size changes."""
    R = compute_R(order, factor)
    U = _U.get(order)
    if U is None:
        U = _U[order] = compute_R(order, 1)
    RU = R.dot(U)
    D[:order + 1] = np.dot(RU.T, D[:order + 1])


def solve_bdf_system(fun, t_new, y_predict, c, psi, LU, solve_lu, scale, tol):
    """Newton iterations on the BDF algebraic system."""
    d = 0
    y = y_predict.copy()
    dy_norm_old = None
    converged = False
    for k in range(NEWTON_MAXITER):
        f = fun(t_new, y)
        if not np.isfinite(f).all():
            break

        dy = solve_lu(LU, c * f - psi - d)
        dy_norm = norm(dy / scale)

        if dy_norm_old is None:
            rate = None
        else:
            rate = dy_norm / dy_norm_old

        if (rate is not None and (rate >= 1 or
                rate ** (NEWTON_MAXITER - k) / (1 - rate) * dy_norm > tol)):
            break

        y += dy
        d += dy

        if (dy_norm == 0 or
                rate is not None and rate / (1 - rate) * dy_norm < tol):
            converged = True
            break

        dy_norm_old = dy_norm

    return converged, k + 1, y, d


class BDF:
    """Implicit variable-order (1-5) BDF with quasi-constant step size and NDF error constants.

    ``fun(t, y)`` takes ``y`` of shape (n,) or (n, k) (vectorised); ``jac(t, y)`` returns the (n, n)
    Jacobian, dense or scipy-sparse. Same interface as scipy's solver objects: :meth:`step`,
    :meth:`dense_output`, ``status``, ``t``, ``y``, ``nfev``, ``njev``, ``nlu``.
    """

    TOO_SMALL_STEP = "Required step size is less than spacing between numbers."

    def __init__(self, fun, t0, y0, t_bound, max_step=np.inf, rtol=1e-3, atol=1e-6, jac=None,
                 vectorized=True, first_step=None):
        if not callable(jac) or not vectorized:
            raise ValueError("this BDF needs a callable Jacobian and a vectorised right-hand side")
        self.t_old = None
        self.t = t0
        y0 = np.asarray(y0).astype(float, copy=False)
        if y0.ndim != 1:
            raise ValueError("`y0` must be 1-dimensional.")
        if not np.isfinite(y0).all():
            raise ValueError("All components of the initial state `y0` must be finite.")
        self.y = y0
        self.t_bound = t_bound

        def fun_counted(t, y):
            # scipy's fun_single(fun_vectorized(...)) in one frame: ~5,000 calls a mission
            self.nfev += 1
            return np.asarray(fun(t, y[:, None]), dtype=float).ravel()

        self.fun = fun_counted
        self.direction = np.sign(t_bound - t0) if t_bound != t0 else 1
        self.n = self.y.size
        self.status = "running"
        self.nfev = 0
        self.njev = 0
        self.nlu = 0

        if max_step <= 0:
            raise ValueError("`max_step` must be positive.")
        self.max_step = max_step
        if np.any(rtol < 100 * EPS):
            warn("At least one element of `rtol` is too small. "
                 f"Setting `rtol = np.maximum(rtol, {100 * EPS})`.", stacklevel=2)
            rtol = np.maximum(rtol, 100 * EPS)
        atol = np.asarray(atol)
        if atol.ndim > 0 and atol.shape != (self.n,):
            raise ValueError("`atol` has wrong shape.")
        if np.any(atol < 0):
            raise ValueError("`atol` must be positive.")
        self.rtol, self.atol = rtol, atol
        f = self.fun(self.t, self.y)
        if first_step is None:
            raise ValueError("this BDF needs first_step")
        if first_step <= 0:
            raise ValueError("`first_step` must be positive.")
        if first_step > np.abs(t_bound - t0):
            raise ValueError("`first_step` exceeds bounds.")
        self.h_abs = first_step
        self.h_abs_old = None
        self.error_norm_old = None

        self.newton_tol = max(10 * EPS / rtol, min(0.03, rtol ** 0.5))

        self.jac_factor = None
        J = jac(t0, self.y)
        self.njev += 1
        if hasattr(J, "tocsc"):  # scipy sparse
            from scipy.sparse import csc_matrix, eye
            from scipy.sparse.linalg import splu
            J = csc_matrix(J, dtype=float)

            def jac_wrapped(t, y):
                self.njev += 1
                return csc_matrix(jac(t, y), dtype=float)

            def lu(A):
                self.nlu += 1
                return splu(A)

            def solve_lu(LU, b):
                return LU.solve(b)

            I = eye(self.n, format="csc", dtype=float)
        else:
            J = np.asarray(J, dtype=float)

            def jac_wrapped(t, y):
                self.njev += 1
                return np.asarray(jac(t, y), dtype=float)

            # scipy.linalg.lu_factor / lu_solve without their wrappers (~40 us a call): the same LAPACK
            # routines with the same checks
            def lu(A):
                self.nlu += 1
                if not np.isfinite(A).all():
                    raise NonFiniteMatrix(A)
                lu_, piv, info = dgetrf(A, overwrite_a=True)
                if info < 0:
                    raise ValueError(f"illegal value in {-info}th argument of internal getrf (lu_factor)")
                if info > 0:
                    warn(f"Diagonal number {info} is exactly zero. Singular matrix.", LinAlgWarning, stacklevel=2)
                return lu_, piv

            def solve_lu(LU, b):
                x, info = dgetrs(LU[0], LU[1], b, trans=0, overwrite_b=True)
                if info != 0:
                    raise ValueError(f"illegal value in {-info}th argument of internal getrs")
                return x

            I = np.identity(self.n, dtype=float)
        if J.shape != (self.n, self.n):
            raise ValueError(f"`jac` is expected to have shape {(self.n, self.n)}, but actually has {J.shape}.")
        self.jac, self.J = jac_wrapped, J
        self.lu = lu
        self.solve_lu = solve_lu
        self.I = I

        kappa = np.array([0, -0.1850, -1 / 9, -0.0823, -0.0415, 0])
        self.gamma = np.hstack((0, np.cumsum(1 / np.arange(1, MAX_ORDER + 1))))
        self.alpha = (1 - kappa) * self.gamma
        self.error_const = kappa * self.gamma + 1 / np.arange(1, MAX_ORDER + 2)

        D = np.empty((MAX_ORDER + 3, self.n), dtype=float)
        D[0] = self.y
        D[1] = f * self.h_abs * self.direction
        self.D = D

        self.order = 1
        self.n_equal_steps = 0
        self.LU = None

    @property
    def step_size(self):
        return None if self.t_old is None else np.abs(self.t - self.t_old)

    def step(self):
        """One integration step; returns a message (a reason on failure) or None."""
        if self.status != "running":
            raise RuntimeError("Attempt to step on a failed or finished solver.")
        if self.n == 0 or self.t == self.t_bound:
            self.t_old = self.t
            self.t = self.t_bound
            message = None
            self.status = "finished"
        else:
            t = self.t
            success, message = self._step_impl()
            if not success:
                self.status = "failed"
            else:
                self.t_old = t
                if self.direction * (self.t - self.t_bound) >= 0:
                    self.status = "finished"
        return message

    def _step_impl(self):
        t = self.t
        D = self.D

        max_step = self.max_step
        min_step = 10 * np.abs(np.nextafter(t, self.direction * np.inf) - t)
        if self.h_abs > max_step:
            h_abs = max_step
            change_D(D, self.order, max_step / self.h_abs)
            self.n_equal_steps = 0
        elif self.h_abs < min_step:
            h_abs = min_step
            change_D(D, self.order, min_step / self.h_abs)
            self.n_equal_steps = 0
        else:
            h_abs = self.h_abs

        atol = self.atol
        rtol = self.rtol
        order = self.order

        alpha = self.alpha
        gamma = self.gamma
        error_const = self.error_const

        J = self.J
        LU = self.LU
        current_jac = False  # the Jacobian is a callable

        step_accepted = False
        while not step_accepted:
            if h_abs < min_step:
                return False, self.TOO_SMALL_STEP

            h = h_abs * self.direction
            t_new = t + h

            if self.direction * (t_new - self.t_bound) > 0:
                t_new = self.t_bound
                change_D(D, order, np.abs(t_new - t) / h_abs)
                self.n_equal_steps = 0
                LU = None

            h = t_new - t
            h_abs = np.abs(h)

            y_predict = np.sum(D[:order + 1], axis=0)

            scale = atol + rtol * np.abs(y_predict)
            psi = np.dot(D[1: order + 1].T, gamma[1: order + 1]) / alpha[order]

            converged = False
            c = h / alpha[order]
            while not converged:
                if LU is None:
                    LU = self.lu(self.I - c * J)

                converged, n_iter, y_new, d = solve_bdf_system(
                    self.fun, t_new, y_predict, c, psi, LU, self.solve_lu, scale, self.newton_tol)

                if not converged:
                    if current_jac:
                        break
                    J = self.jac(t_new, y_predict)
                    LU = None
                    current_jac = True

            if not converged:
                factor = 0.5
                h_abs *= factor
                change_D(D, order, factor)
                self.n_equal_steps = 0
                LU = None
                continue

            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)

            scale = atol + rtol * np.abs(y_new)
            error = error_const[order] * d
            error_norm = norm(error / scale)

            if error_norm > 1:
                factor = max(MIN_FACTOR, safety * error_norm ** (-1 / (order + 1)))
                h_abs *= factor
                change_D(D, order, factor)
                self.n_equal_steps = 0
                # no convergence problem: the LU is kept
            else:
                step_accepted = True

        self.n_equal_steps += 1

        self.t = t_new
        self.y = y_new

        self.h_abs = h_abs
        self.J = J
        self.LU = LU

        # D^{j+1} y_n = D^j y_n - D^j y_{n-1}; d = D^{k+1} y_n
        D[order + 2] = d - D[order + 1]
        D[order + 1] = d
        for i in reversed(range(order + 1)):
            D[i] += D[i + 1]

        if self.n_equal_steps < order + 1:
            return True, None

        if order > 1:
            error_m = error_const[order - 1] * D[order]
            error_m_norm = norm(error_m / scale)
        else:
            error_m_norm = np.inf

        if order < MAX_ORDER:
            error_p = error_const[order + 1] * D[order + 2]
            error_p_norm = norm(error_p / scale)
        else:
            error_p_norm = np.inf

        error_norms = np.array([error_m_norm, error_norm, error_p_norm])
        with np.errstate(divide="ignore"):
            factors = error_norms ** (-1 / np.arange(order, order + 3))

        delta_order = np.argmax(factors) - 1
        order += delta_order
        self.order = order

        factor = min(MAX_FACTOR, safety * np.max(factors))
        self.h_abs *= factor
        change_D(D, order, factor)
        self.n_equal_steps = 0
        self.LU = None

        return True, None

    def dense_output(self):
        """Interpolant over the last successful step."""
        if self.t_old is None:
            raise RuntimeError("Dense output is available after a successful step was made.")
        if self.n == 0 or self.t == self.t_old:
            return _ConstantDenseOutput(self.t_old, self.t, self.y)
        return BdfDenseOutput(self.t_old, self.t, self.h_abs * self.direction, self.order,
                              self.D[:self.order + 1].copy())


class BdfDenseOutput:
    def __init__(self, t_old, t, h, order, D):
        self.t_old = t_old
        self.t = t
        self.t_min = min(t, t_old)
        self.t_max = max(t, t_old)
        self.order = order
        self.t_shift = self.t - h * np.arange(self.order)
        self.denom = h * (1 + np.arange(self.order))
        self.D = D

    def __call__(self, t):
        t = np.asarray(t)
        if t.ndim > 1:
            raise ValueError("`t` must be a float or a 1-D array.")
        if t.ndim == 0:
            x = (t - self.t_shift) / self.denom
            p = np.cumprod(x)
        else:
            x = (t - self.t_shift[:, None]) / self.denom[:, None]
            p = np.cumprod(x, axis=0)
        y = np.dot(self.D[1:].T, p)
        if y.ndim == 1:
            y += self.D[0]
        else:
            y += self.D[0, :, None]
        return y


class _ConstantDenseOutput:
    def __init__(self, t_old, t, value):
        self.t_old, self.t, self.value = t_old, t, value

    def __call__(self, t):
        t = np.asarray(t)
        if t.ndim == 0:
            return self.value
        ret = np.empty((self.value.shape[0], t.shape[0]))
        ret[:] = self.value[:, None]
        return ret
