"""Small numeric helpers and compiled kernels for the right-hand side, where numpy's per-call
overhead on tiny arrays dominates.

The kernels are compiled with numba (``cache=True``: the machine code is stored in ``__pycache__``
beside this file, so only the first run on a machine pays the compile). Rules they all follow:

* no ``fastmath``: IEEE semantics, so results are deterministic and NaN propagates — the solver's
  sparsity probe sets single states to NaN and looks for NaN in the derivatives. ``min``/``max``/
  clamps are written so that a NaN input gives a NaN output, as ``np.minimum``/``np.maximum`` do;
* ``error_model="numpy"``: a division by zero gives inf/NaN as numpy does, never an exception;
* the operations are done in the same order as the numpy reference implementations, so results
  agree to rounding.

Fluids are passed to kernels as a packed float64 array (see :func:`pack_fluid`).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .constants import GAMMA_AIR, P_SL_PA, R_AIR_J_KG_K, T_SL_K

_min, _max = np.minimum, np.maximum


def cached_check(obj, key, check) -> bool:
    """``check()`` evaluated once per ``key`` and remembered on ``obj`` (the fast-path eligibility of a
    model: recomputed only if what it depends on, e.g. the fluid objects, is swapped)."""
    cached = obj.__dict__.get("_fast_cache")
    if cached is not None and cached[0] == key:
        return cached[1]
    ok = check()
    obj.__dict__["_fast_cache"] = (key, ok)
    return ok


def clip(x, lo, hi):
    """``np.clip`` without its wrapper overhead (about 3x cheaper on the tiny arrays of an ODE RHS)."""
    return _min(_max(x, lo), hi)


def _jit(fn):
    return njit(cache=True, nogil=True, error_model="numpy")(fn)


def _inline(fn):
    return njit(cache=True, nogil=True, error_model="numpy")(fn)


# --- NaN-propagating scalar helpers -----------------------------------------------------------------
@_inline
def _max_c(a, c):
    """np.maximum(a, c) for a constant c: NaN stays NaN."""
    return c if a < c else a


@_inline
def _min_c(a, c):
    """np.minimum(a, c) for a constant c: NaN stays NaN."""
    return c if a > c else a


# --- fluid properties ------------------------------------------------------------------------------
# pack layout: header of _HDR floats, then the coefficient blocks (highest power first)
_T_MIN, _T_MAX, _IS_GAS, _R, _VISC_LOG, _H_REF, _CP_LO, _CP_HI = range(8)
_O_RHO, _N_RHO, _O_CP, _N_CP, _O_MU, _N_MU, _O_K, _N_K, _O_H, _N_H = range(8, 18)
_HDR = 18


def pack_fluid(t_min, t_max, is_gas, gas_constant, viscosity_is_log, h_ref, cp_lo, cp_hi,
               rho_c, cp_c, mu_c, k_c, h_c) -> np.ndarray:
    """One float64 array holding everything a kernel needs to evaluate a :class:`~.fluids.Fluid`."""
    blocks = [tuple(rho_c), tuple(cp_c), tuple(mu_c), tuple(k_c), tuple(h_c)]
    head = [t_min, t_max, 1.0 if is_gas else 0.0, gas_constant or 0.0, 1.0 if viscosity_is_log else 0.0,
            h_ref, cp_lo, cp_hi]
    offs = []
    pos = _HDR
    for b in blocks:
        offs += [pos, len(b)]
        pos += len(b)
    pack = np.array(head + offs + [c for b in blocks for c in b], dtype=np.float64)
    assert pack.size == pos
    return pack


@_inline
def _poly(pk, which, x):
    """Horner's scheme, same operation order as ``fluids._horner`` (a constant gives c + 0 x)."""
    off = int(pk[which])
    n = int(pk[which + 1])
    r = pk[off]
    if n == 1:
        return r + 0.0 * x
    for j in range(1, n):
        r = r * x + pk[off + j]
    return r


@_inline
def _clamp(pk, t):
    lo = pk[_T_MIN]
    hi = pk[_T_MAX]
    t = lo if t < lo else t
    return hi if t > hi else t


@_inline
def f_cp(pk, temp):
    return _poly(pk, _O_CP, _clamp(pk, temp))


@_inline
def f_enthalpy(pk, temp):
    t = _clamp(pk, temp)
    return (_poly(pk, _O_H, t) - pk[_H_REF]
            + pk[_CP_LO] * _min_c(temp - pk[_T_MIN], 0.0)
            + pk[_CP_HI] * _max_c(temp - pk[_T_MAX], 0.0))


@_inline
def _density_clamped(pk, t, p):
    if pk[_IS_GAS] != 0.0:
        return p / (pk[_R] * t)
    return _poly(pk, _O_RHO, t)


@_inline
def f_density(pk, temp, p):
    return _density_clamped(pk, _clamp(pk, temp), p)


@_inline
def _viscosity_clamped(pk, t):
    v = _poly(pk, _O_MU, t)
    return np.exp(v) if pk[_VISC_LOG] != 0.0 else v


@_inline
def f_temp_from_enthalpy(pk, h, guess):
    """Two Newton steps on h(T) = h from ``guess`` (as ``thermal.temp_from_enthalpy_K``)."""
    t = guess
    for _ in range(2):
        t = t + (h - f_enthalpy(pk, t)) / f_cp(pk, t)
    return t


@_jit
def enthalpy_1d(pk, temp):
    out = np.empty(temp.shape[0])
    for i in range(temp.shape[0]):
        out[i] = f_enthalpy(pk, temp[i])
    return out


@_jit
def enthalpy_scalar(pk, temp):
    return f_enthalpy(pk, temp)


@_jit
def cp_1d(pk, temp):
    out = np.empty(temp.shape[0])
    for i in range(temp.shape[0]):
        out[i] = f_cp(pk, temp[i])
    return out


@_jit
def density_1d(pk, temp, p):
    """Density; ``p`` has length 1 (broadcast) or the length of ``temp``."""
    out = np.empty(temp.shape[0])
    sp = 1 if p.shape[0] > 1 else 0
    for i in range(temp.shape[0]):
        out[i] = f_density(pk, temp[i], p[i * sp])
    return out


@_jit
def temp_from_enthalpy_1d(pk, h, guess):
    """Vectorised two-step Newton inversion; ``h`` and ``guess`` have length 1 or n."""
    n = max(h.shape[0], guess.shape[0])
    sh = 1 if h.shape[0] > 1 else 0
    sg = 1 if guess.shape[0] > 1 else 0
    out = np.empty(n)
    for i in range(n):
        out[i] = f_temp_from_enthalpy(pk, h[i * sh], guess[i * sg])
    return out


# --- tube heat transfer ----------------------------------------------------------------------------
_RE_LAM = 2300.0
_RE_TURB = 10000.0
_NU_LAM = 3.66
_INV_SPAN = 1.0 / (_RE_TURB - _RE_LAM)


@_inline
def nusselt_tube_scalar(re, pr, heating):
    """``heat_transfer.nusselt_tube`` for one node (continuous laminar/blend/Dittus–Boelter)."""
    nu_turb = 0.023 * _max_c(re, _RE_TURB) ** 0.8 * pr ** (0.4 if heating else 0.3)
    blend = _min_c(_max_c((re - _RE_LAM) * _INV_SPAN, 0.0), 1.0)
    return _NU_LAM + blend * (nu_turb - _NU_LAM)


# --- counterflow heat exchanger --------------------------------------------------------------------
@_inline
def _hx_col(x, dx, r0, c, mdot_a_in, t_a_in, mdot_b_in, t_b_in, pa, pb, pka, pkb, n,
            re_per_mdot_mu, area_over_d, wall_cap, vol_a, vol_b, ha, hb, qa, qb, ca, cb):
    """One column of :func:`counterflow_hx`: states x[r0:r0+3N, c] -> dx[r0:r0+3N, c]; returns
    (heat_to_a, heat_to_b, heat_wall_to_a, heat_wall_to_b, stored_energy_rate). ha..cb: scratch (N,)."""
    mdot_a = _max_c(mdot_a_in, 0.0)
    mdot_b = _max_c(mdot_b_in, 0.0)
    for i in range(n):
        tw = x[r0 + 2 * n + i, c]
        # stream a
        ta = x[r0 + i, c]
        t = _clamp(pka, ta)
        rho = _density_clamped(pka, t, pa)
        cp = _poly(pka, _O_CP, t)
        mu = _viscosity_clamped(pka, t)
        k = _poly(pka, _O_K, t)
        re = mdot_a * re_per_mdot_mu / mu
        pr = cp * mu / k
        qa[i] = nusselt_tube_scalar(re, pr, tw > ta) * k * area_over_d * (tw - ta)
        ca[i] = rho * vol_a * cp
        ha[i] = f_enthalpy(pka, ta)
        # stream b
        tb = x[r0 + n + i, c]
        t = _clamp(pkb, tb)
        rho = _density_clamped(pkb, t, pb)
        cp = _poly(pkb, _O_CP, t)
        mu = _viscosity_clamped(pkb, t)
        k = _poly(pkb, _O_K, t)
        re = mdot_b * re_per_mdot_mu / mu
        pr = cp * mu / k
        qb[i] = nusselt_tube_scalar(re, pr, tw > tb) * k * area_over_d * (tw - tb)
        cb[i] = rho * vol_b * cp
        hb[i] = f_enthalpy(pkb, tb)
    ha_in = f_enthalpy(pka, t_a_in)
    hb_in = f_enthalpy(pkb, t_b_in)
    tr_a = 0.0
    tr_b = 0.0
    wa = 0.0
    wb = 0.0
    sa = 0.0
    sb = 0.0
    sw = 0.0
    for i in range(n):
        up_a = ha_in if i == 0 else ha[i - 1]
        up_b = hb_in if i == n - 1 else hb[i + 1]
        trans_a = mdot_a * (up_a - ha[i])
        trans_b = mdot_b * (up_b - hb[i])
        da = (trans_a + qa[i]) / ca[i]
        db = (trans_b + qb[i]) / cb[i]
        dw = -(qa[i] + qb[i]) / wall_cap
        dx[r0 + i, c] = da
        dx[r0 + n + i, c] = db
        dx[r0 + 2 * n + i, c] = dw
        tr_a += trans_a
        tr_b += trans_b
        wa += qa[i]
        wb += qb[i]
        sa += ca[i] * da
        sb += cb[i] * db
        sw += dw
    return -tr_a, -tr_b, wa, wb, sa + sb + wall_cap * sw


@_jit
def counterflow_hx(x, mdot_a_in, t_a_in, mdot_b_in, t_b_in, p_a, p_b, pka, pkb, n,
                   re_per_mdot_mu, area_over_d, wall_cap, vol_a, vol_b):
    """N-node counterflow exchanger, all columns: see ``CounterflowHeatExchanger.derivatives``.

    ``x`` is (3N, K); every other array input has length 1 (broadcast) or K. Returns
    (dxdt (3N, K), out (5, K)) with out rows heat_to_a, heat_to_b, heat_wall_to_a, heat_wall_to_b,
    stored_energy_rate.
    """
    K = x.shape[1]
    dx = np.empty_like(x)
    out = np.empty((5, K))
    s_ma = 1 if mdot_a_in.shape[0] > 1 else 0
    s_ta = 1 if t_a_in.shape[0] > 1 else 0
    s_mb = 1 if mdot_b_in.shape[0] > 1 else 0
    s_tb = 1 if t_b_in.shape[0] > 1 else 0
    s_pa = 1 if p_a.shape[0] > 1 else 0
    s_pb = 1 if p_b.shape[0] > 1 else 0
    ha = np.empty(n)
    hb = np.empty(n)
    qa = np.empty(n)
    qb = np.empty(n)
    ca = np.empty(n)
    cb = np.empty(n)
    for c in range(K):
        o0, o1, o2, o3, o4 = _hx_col(x, dx, 0, c, mdot_a_in[c * s_ma], t_a_in[c * s_ta], mdot_b_in[c * s_mb],
                                     t_b_in[c * s_tb], p_a[c * s_pa], p_b[c * s_pb], pka, pkb, n,
                                     re_per_mdot_mu, area_over_d, wall_cap, vol_a, vol_b, ha, hb, qa, qb, ca, cb)
        out[0, c] = o0
        out[1, c] = o1
        out[2, c] = o2
        out[3, c] = o3
        out[4, c] = o4
    return dx, out


# --- bilinear map lookup ---------------------------------------------------------------------------
@_inline
def _frac_index(grid, v):
    """Fractional index of v in an increasing grid, clamped to [0, n-1] (as ``np.interp(v, grid,
    arange(n))``); NaN gives NaN."""
    n = grid.shape[0]
    if v != v:
        return v
    if v <= grid[0]:
        return 0.0
    if v >= grid[n - 1]:
        return float(n - 1)
    j = np.searchsorted(grid, v, side="right") - 1
    slope = 1.0 / (grid[j + 1] - grid[j])
    return slope * (v - grid[j]) + j


@_jit
def bilinear_map(gx, gy, zflat, xq, yq):
    """Bilinear interpolation of every row of ``zflat`` (outputs × nx·ny) at (xq, yq), clamped to
    the grid; xq, yq have length 1 or K. Returns (outputs, K). Same arithmetic as ``Map2D``."""
    nx = gx.shape[0]
    ny = gy.shape[0]
    K = max(xq.shape[0], yq.shape[0])
    sx = 1 if xq.shape[0] > 1 else 0
    sy = 1 if yq.shape[0] > 1 else 0
    m = zflat.shape[0]
    out = np.empty((m, K))
    for c in range(K):
        fi = _frac_index(gx, xq[c * sx])
        fj = _frac_index(gy, yq[c * sy])
        # NaN maps to cell 0 for the index only: fx/fy stay NaN, so NaN propagates
        i = min(int(fi), nx - 2) if fi > 0.0 else 0
        j = min(int(fj), ny - 2) if fj > 0.0 else 0
        fx = fi - i
        fy = fj - j
        k = i * ny + j
        for r in range(m):
            out[r, c] = ((zflat[r, k] * (1 - fx) + zflat[r, k + ny] * fx) * (1 - fy)
                         + (zflat[r, k + 1] * (1 - fx) + zflat[r, k + ny + 1] * fx) * fy)
    return out


def as_columns(*args):
    """Broadcast arguments to one shape and flatten each to a contiguous 1-D float64 array
    (length 1 where the argument is a scalar). Returns (shape, arrays)."""
    shapes = [np.shape(a) for a in args]
    shape = shapes[0] if all(s == shapes[0] for s in shapes) else np.broadcast_shapes(*shapes)
    size = 1
    for d in shape:
        size *= d
    out = []
    for a, s in zip(args, shapes):
        a = np.asarray(a, dtype=np.float64)
        if a.size == 1:
            out.append(a.reshape(1))
        elif s == shape:
            out.append(np.ascontiguousarray(a).reshape(-1))
        else:
            out.append(np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1))
    return shape, out


# --- turbofan cycle --------------------------------------------------------------------------------
# design-parameter vector layout (see engine.TurbofanDesign._kernel_params)
(_D_G, _D_CP, _D_GT, _D_CPT, _D_RMAX, _D_TSL, _D_PSL, _D_KLP, _D_A, _D_BPR, _D_C, _D_FALL, _D_TAUF,
 _D_EFAN, _D_HPCRISE, _D_EHPC, _D_TT4R, _D_B, _D_ETAB, _D_LHV, _D_ETAM, _D_ETAT, _D_PIB, _D_MIXED, _D_PIMIX,
 _D_CV, _D_XH, _D_XL) = range(28)
N_ENGINE_OUT = 25


@_inline
def _conv_nozzle(mdot, Tt, Pt, p0, g, cp, cv):
    npr = _max_c(Pt / p0, 1.0)
    npr_exit = _min_c(npr, (0.5 * (g + 1.0)) ** (g / (g - 1.0)))
    v_exit = np.sqrt(2.0 * cp * Tt * (1.0 - npr_exit ** (-(g - 1.0) / g)))
    return mdot * v_exit * (cv + (1.0 - npr_exit / npr) / g)


@_inline
def _cycle_col(N, t0, pa, m0, w2c, bleed, power, d, out, c):
    """One column of :func:`turbofan_cycle` (scalar inputs), written to ``out[:, c]``."""
    g, cp, gt, cpt = d[_D_G], d[_D_CP], d[_D_GT], d[_D_CPT]
    # flight: fan-face totals
    ram = 1.0 + 0.5 * (g - 1.0) * m0 * m0
    Tt2 = t0 * ram
    excess = _max_c(m0 - 1.0, 0.0)
    Pt2 = pa * ram ** (g / (g - 1.0)) * (d[_D_RMAX] * (1.0 - 0.075 * excess ** 1.35))
    V0 = m0 * np.sqrt((g - 1.0) * cp * t0)
    sqrt_theta2 = np.sqrt(Tt2 / d[_D_TSL])
    delta2 = Pt2 / d[_D_PSL]
    # cycle
    Nc = _max_c(N, 1e-3) / sqrt_theta2
    NLc = Nc ** d[_D_KLP]
    W2 = w2c * NLc ** d[_D_A] * delta2 / sqrt_theta2
    bpr = d[_D_BPR] * Nc ** (-d[_D_C])
    W_core = W2 / (1.0 + bpr)
    W_bypass = W2 - W_core
    eff_lp = 1.0 - d[_D_FALL] * (1.0 - NLc) ** 2
    eff_hp = 1.0 - d[_D_FALL] * (1.0 - Nc) ** 2
    tau_f = 1.0 + (d[_D_TAUF] - 1.0) * NLc * NLc
    Tt13 = Tt2 * tau_f
    ex_c = g / (g - 1.0)
    Pt13 = Pt2 * tau_f ** (ex_c * d[_D_EFAN] * eff_lp)
    tau_hpc = 1.0 + d[_D_HPCRISE] * Nc * Nc / tau_f
    Tt3 = Tt13 * tau_hpc
    Pt3 = Pt13 * tau_hpc ** (ex_c * d[_D_EHPC] * eff_hp)
    Tt4 = Tt2 * d[_D_TT4R] * Nc ** d[_D_B]
    f = (cpt * Tt4 - cp * Tt3) / (d[_D_ETAB] * d[_D_LHV] - cpt * Tt4)
    W_burner = W_core - bleed
    wf = f * W_burner
    W4 = W_burner + wf
    per_K = 1.0 / (d[_D_ETAM] * W4 * cpt)
    Tt45 = Tt4 - (W_core * cp * (Tt3 - Tt13) + power) * per_K
    Tt5 = Tt45 - W2 * cp * (Tt13 - Tt2) * per_K
    ex_t = gt / ((gt - 1.0) * d[_D_ETAT])
    pi_hpt = (Tt45 / Tt4) ** (ex_t / eff_hp)
    pi_lpt = (Tt5 / Tt45) ** (ex_t / eff_lp)
    Pt5 = Pt3 * d[_D_PIB] * pi_hpt * pi_lpt
    Cv = d[_D_CV]
    if d[_D_MIXED] != 0.0:
        W6 = W4 + W_bypass
        cpW = W4 * cpt + W_bypass * cp
        cp6 = cpW / W6
        R6 = (W4 * cpt * (gt - 1.0) / gt + W_bypass * cp * (g - 1.0) / g) / W6
        Tt6 = (W4 * cpt * Tt5 + W_bypass * cp * Tt13) / cpW
        Pt6 = d[_D_PIMIX] * (W4 * Pt5 + W_bypass * Pt13) / W6
        g6 = cp6 / (cp6 - R6)
        npr6 = _max_c(Pt6 / pa, 1.0)
        F_gross = W6 * Cv * np.sqrt(2.0 * cp6 * Tt6 * (1.0 - npr6 ** (-(g6 - 1.0) / g6)))
        npr = Pt6 / pa
    else:
        F_gross = (_conv_nozzle(W4, Tt5, Pt5, pa, gt, cpt, Cv)
                   + _conv_nozzle(W_bypass, Tt13, Pt13, pa, g, cp, Cv))
        npr = Pt5 / pa
    Fn = F_gross - W2 * V0
    out[0, c] = Fn
    out[1, c] = _max_c(Fn, 0.0)
    out[2, c] = wf
    out[3, c] = W_core
    out[4, c] = W_bypass
    out[5, c] = Tt2
    out[6, c] = Pt2
    out[7, c] = Tt13
    out[8, c] = Pt13
    out[9, c] = Tt3
    out[10, c] = Pt3
    out[11, c] = Tt4
    out[12, c] = Tt45
    out[13, c] = Tt5
    out[14, c] = Pt5
    out[15, c] = Nc
    out[16, c] = NLc
    out[17, c] = f
    out[18, c] = npr
    out[19, c] = Pt5 / pa
    out[20, c] = Pt13 / pa
    out[21, c] = Tt13
    out[22, c] = Tt3
    out[23, c] = Tt3 + d[_D_XH] * (Tt45 - Tt3)
    out[24, c] = Tt13 + d[_D_XL] * (Tt5 - Tt13)


# spool-limit vector layout (see engine.TurbofanDesign._limit_params)
(_E_IDLE, _E_FIDLE, _E_FIMACH, _E_TT4MAX, _E_MAXNC, _E_MAXN) = range(6)


@_inline
def _spool_limits_col(t0, m0, d, e):
    """(idle, max) physical spool speed at ambient temperature t0 and Mach m0, the equations of
    ``engine.idle_spool_speed`` / ``engine.max_spool_speed``; NaN propagates."""
    frac = _min_c(_max_c(m0 / e[_E_FIMACH], 0.0), 1.0)
    n_idle = e[_E_IDLE] - (e[_E_IDLE] - e[_E_FIDLE]) * frac
    tt2 = t0 * (1.0 + 0.5 * (d[_D_G] - 1.0) * m0 * m0)
    nc_tt4 = (e[_E_TT4MAX] / (tt2 * d[_D_TT4R])) ** (1.0 / d[_D_B])
    n_max = _min_c(_min_c(nc_tt4, e[_E_MAXNC]) * np.sqrt(tt2 / d[_D_TSL]), e[_E_MAXN])
    return n_idle, _max_c(n_max, n_idle)


@_jit
def spool_limits(T0, M0, d, e):
    """:func:`_spool_limits_col` on 1-D inputs (length 1 or K): returns (2, K), idle then max."""
    K = max(T0.shape[0], M0.shape[0])
    sT = 1 if T0.shape[0] > 1 else 0
    sM = 1 if M0.shape[0] > 1 else 0
    out = np.empty((2, K))
    for c in range(K):
        out[0, c], out[1, c] = _spool_limits_col(T0[c * sT], M0[c * sM], d, e)
    return out


@_jit
def turbofan_cycle(N, T0, p0, M0, w2c, bleed, power, d):
    """``engine._cycle`` on 1-D inputs (length 1 or K): returns (25, K) in EngineState field order."""
    K = max(N.shape[0], T0.shape[0], p0.shape[0], M0.shape[0], bleed.shape[0], power.shape[0])
    sN = 1 if N.shape[0] > 1 else 0
    sT = 1 if T0.shape[0] > 1 else 0
    sp = 1 if p0.shape[0] > 1 else 0
    sM = 1 if M0.shape[0] > 1 else 0
    sb = 1 if bleed.shape[0] > 1 else 0
    sw = 1 if power.shape[0] > 1 else 0
    out = np.empty((N_ENGINE_OUT, K))
    for c in range(K):
        _cycle_col(N[c * sN], T0[c * sT], p0[c * sp], M0[c * sM], w2c, bleed[c * sb], power[c * sw], d, out, c)
    return out


# --- scalar building blocks for the IPP kernel (same formulas as control / turbomachinery) ---------
@_inline
def pi_scalar(error, integ, kp, ki, lo, hi):
    """``control.pi_controller`` with the default tracking time, for one value: (u, dI/dt)."""
    raw = kp * error + integ
    u = _min_c(_max_c(raw, lo), hi)
    if ki == 0:
        return u, 0.0 * raw
    tt = kp / ki if kp > 0 else 1.0
    return u, ki * error + (u - raw) / tt


_GAM = GAMMA_AIR
_KGAM = (_GAM - 1.0) / _GAM
_R_AIR = R_AIR_J_KG_K
_PSI_CHOKED = np.sqrt(_GAM) * (2.0 / (_GAM + 1.0)) ** ((_GAM + 1.0) / (2.0 * (_GAM - 1.0)))
_PR_CRIT = (2.0 / (_GAM + 1.0)) ** (_GAM / (_GAM - 1.0))
_PR_LIN = 0.999


@_inline
def psi_scalar(pr):
    p = _min_c(_max_c(pr, _PR_CRIT), _PR_LIN)
    sub = np.sqrt(2.0 / (_GAM - 1.0) * _GAM * (p ** (2.0 / _GAM) - p ** ((_GAM + 1.0) / _GAM)))
    if pr > _PR_LIN:
        return sub * (1.0 - _min_c(_max_c(pr, _PR_CRIT), 1.0)) / (1.0 - _PR_LIN)
    if pr < _PR_CRIT:
        return _PSI_CHOKED
    return sub


@_inline
def orifice_scalar(area, p_up, t_up, p_down):
    fwd = p_up >= p_down
    p_hi = p_up if fwd else p_down
    p_lo = p_down if fwd else p_up
    mdot = area * p_hi / np.sqrt(_R_AIR * t_up) * psi_scalar(p_lo / _max_c(p_hi, 1.0))
    return mdot if fwd else -mdot


@_inline
def map2_scalar(gx, gy, zflat, xv, yv):
    """Two-output bilinear lookup at one point (as :func:`bilinear_map`)."""
    nx = gx.shape[0]
    ny = gy.shape[0]
    fi = _frac_index(gx, xv)
    fj = _frac_index(gy, yv)
    i = min(int(fi), nx - 2) if fi > 0.0 else 0
    j = min(int(fj), ny - 2) if fj > 0.0 else 0
    fx = fi - i
    fy = fj - j
    k = i * ny + j
    v0 = ((zflat[0, k] * (1 - fx) + zflat[0, k + ny] * fx) * (1 - fy)
          + (zflat[0, k + 1] * (1 - fx) + zflat[0, k + ny + 1] * fx) * fy)
    v1 = ((zflat[1, k] * (1 - fx) + zflat[1, k + ny] * fx) * (1 - fy)
          + (zflat[1, k + 1] * (1 - fx) + zflat[1, k + ny + 1] * fx) * fy)
    return v0, v1


_T_SL = T_SL_K
_P_SL = P_SL_PA


@_inline
def turbine_scalar(gx, gy, z, w, t_in, p_in, p_out, cp):
    """(mdot, t_out, power) of ``turbomachinery.turbine``."""
    theta = t_in / _T_SL
    sq = np.sqrt(theta)
    nc = w / sq
    flow_scale = p_in / _P_SL / sq
    pr = _max_c(p_in / p_out, 1.0)
    wc, eta = map2_scalar(gx, gy, z, nc, pr)
    mdot = _max_c(wc, 0.0) * flow_scale
    t_out = t_in * (1.0 - eta * (1.0 - pr ** -_KGAM))
    return mdot, t_out, mdot * cp * (t_in - t_out)


@_inline
def compressor_scalar(gx, gy, z, w, t_in, p_in, p_out, cp):
    """(mdot, t_out, power) of ``turbomachinery.compressor``."""
    theta = t_in / _T_SL
    sq = np.sqrt(theta)
    nc = w / sq
    flow_scale = p_in / _P_SL / sq
    pr = _max_c(p_out / p_in, 1.0)
    wc, eta = map2_scalar(gx, gy, z, nc, pr)
    mdot = _max_c(wc, 0.0) * flow_scale
    t_out = t_in * (1.0 + (pr ** _KGAM - 1.0) / eta)
    return mdot, t_out, mdot * cp * (t_out - t_in)


# IPP parameter vector layout (tms.IntegratedPowerPackage._kernel_params)
(_I_SET, _I_KPT, _I_KIT, _I_WMIN, _I_WMAX, _I_KPS, _I_KIS, _I_FMAX, _I_KPF, _I_KIF, _I_VAREA, _I_EAREA,
 _I_VPTIN, _I_VPTOUT, _I_VHI, _I_VLO, _I_FANF, _I_CABUA, _I_CABC, _I_LOSS, _I_WDES, _I_J, _I_CP) = range(23)
N_IPP_OUT = 20


@_inline
def _ipp_col(x, dx, r0, c, p0, t3, p3, lca, t_h, bypass, load_air, t_ret, pm, pkair,
             pt_x, pt_y, pt_z, cc_x, cc_y, cc_z, ct_x, ct_y, ct_z, o):
    """One column of :func:`ipp_derivatives`: states x[r0:r0+10, c] -> dx[r0:r0+10, c], outputs to
    the 1-D ``o`` (N_IPP_OUT)."""
    cp = pm[_I_CP]
    g = _GAM
    w = x[r0 + 0, c]
    p1 = x[r0 + 1, c]
    p2 = x[r0 + 2, c]
    p_hi = x[r0 + 3, c]
    p_lo = x[r0 + 4, c]
    t_lo = x[r0 + 5, c]
    t_cab = x[r0 + 6, c]
    T3 = t3
    P3 = p3
    w_dem, d_itemp = pi_scalar(lca - pm[_I_SET], x[r0 + 7, c], pm[_I_KPT], pm[_I_KIT], pm[_I_WMIN], pm[_I_WMAX])
    m_dem, d_ispeed = pi_scalar(w_dem - w, x[r0 + 8, c], pm[_I_KPS], pm[_I_KIS], 0.0, pm[_I_FMAX])
    pt_m, pt_t, pt_p = turbine_scalar(pt_x, pt_y, pt_z, w, T3, p1, p2, cp)
    valve, d_iflow = pi_scalar(m_dem - pt_m, x[r0 + 9, c], pm[_I_KPF], pm[_I_KIF], 0.0, 1.0)
    m_valve = orifice_scalar(valve * pm[_I_VAREA], P3, T3, p1)
    m_exh = orifice_scalar(pm[_I_EAREA], p2, pt_t, p0)
    dp1 = _R_AIR * T3 / pm[_I_VPTIN] * (m_valve - pt_m)
    dp2 = _R_AIR * pt_t / pm[_I_VPTOUT] * (pt_m - m_exh)
    cc_m, cc_t, _ = compressor_scalar(cc_x, cc_y, cc_z, w, t_lo, p_lo, p_hi, cp)
    th = t_h
    m_loop, t_cold, _ = turbine_scalar(ct_x, ct_y, ct_z, w, th, p_hi, p_lo, cp)
    fan_flow = pm[_I_FANF] * bypass
    # cockpit / ACA node on the coldest air
    cc = _max_c(m_loop * f_cp(pkair, t_cold), 1e-9)
    q_cab = (1.0 - np.exp(-pm[_I_CABUA] / cc)) * cc * (t_cab - t_cold)
    h_cab_out = f_enthalpy(pkair, t_cold) + q_cab / _max_c(m_loop, 1e-9)
    t_cab_out = f_temp_from_enthalpy(pkair, h_cab_out, t_cold)
    d_tcab = (load_air - q_cab) / pm[_I_CABC]
    tr = t_ret
    dp_hi = _R_AIR * cc_t / pm[_I_VHI] * (cc_m - m_loop)
    dp_lo = g * _R_AIR / pm[_I_VLO] * (m_loop * tr - cc_m * t_lo)
    d_tlo = _R_AIR * t_lo / (p_lo * pm[_I_VLO]) * (m_loop * (g * tr - t_lo) - cc_m * (g - 1.0) * t_lo)
    h_cc_out = f_enthalpy(pkair, cc_t)
    h_lo = f_enthalpy(pkair, t_lo)
    p_clc = cc_m * (h_cc_out - h_lo)
    p_clt = m_loop * (f_enthalpy(pkair, th) - f_enthalpy(pkair, t_cold))
    r = w / pm[_I_WDES]
    p_loss = pm[_I_LOSS] * r * r
    p_net = pt_p + p_clt - p_clc - p_loss
    wmin = pm[_I_WMIN]
    rate = p_net / (pm[_I_J] * _max_c(w, wmin))
    dw = 0.0 if (w <= wmin and rate < 0.0) else rate
    p_held = p_net if dw == 0.0 else 0.0
    dx[r0 + 0, c] = dw
    dx[r0 + 1, c] = dp1
    dx[r0 + 2, c] = dp2
    dx[r0 + 3, c] = dp_hi
    dx[r0 + 4, c] = dp_lo
    dx[r0 + 5, c] = d_tlo
    dx[r0 + 6, c] = d_tcab
    dx[r0 + 7, c] = d_itemp
    dx[r0 + 8, c] = d_ispeed
    dx[r0 + 9, c] = d_iflow
    o[0] = w_dem
    o[1] = valve
    o[2] = pt_m
    o[3] = m_dem
    o[4] = m_valve
    o[5] = pt_p
    o[6] = p_clc
    o[7] = p_clt
    o[8] = m_loop
    o[9] = p_hi / p_lo
    o[10] = t_cold
    o[11] = q_cab
    o[12] = cc_t
    o[13] = fan_flow
    o[14] = t_cab_out
    o[15] = p_loss + p_held
    o[16] = (pm[_I_J] * _max_c(w, wmin) * dw + (cc_m - m_loop) * h_cc_out
                  + m_loop * f_enthalpy(pkair, tr) - cc_m * h_lo + pm[_I_CABC] * d_tcab)
    o[17] = p1
    o[18] = p_hi
    o[19] = p_lo


@_jit
def ipp_derivatives(x, p0, t3, p3, lca, t_h, bypass, load_air, t_ret, pm, pkair,
                    pt_x, pt_y, pt_z, cc_x, cc_y, cc_z, ct_x, ct_y, ct_z):
    """``tms.IntegratedPowerPackage`` right-hand side for all columns of x (10, K); every other array
    has length 1 or K. Returns (dx (10, K), out (N_IPP_OUT, K)); see the wrapper for the rows."""
    K = x.shape[1]
    dx = np.empty_like(x)
    out = np.empty((N_IPP_OUT, K))
    s0 = 1 if p0.shape[0] > 1 else 0
    s3 = 1 if t3.shape[0] > 1 else 0
    sp3 = 1 if p3.shape[0] > 1 else 0
    sl = 1 if lca.shape[0] > 1 else 0
    sh = 1 if t_h.shape[0] > 1 else 0
    sb = 1 if bypass.shape[0] > 1 else 0
    sa = 1 if load_air.shape[0] > 1 else 0
    sr = 1 if t_ret.shape[0] > 1 else 0
    o = np.empty(N_IPP_OUT)
    for c in range(K):
        _ipp_col(x, dx, 0, c, p0[c * s0], t3[c * s3], p3[c * sp3], lca[c * sl], t_h[c * sh], bypass[c * sb],
                 load_air[c * sa], t_ret[c * sr], pm, pkair, pt_x, pt_y, pt_z, cc_x, cc_y, cc_z, ct_x, ct_y, ct_z, o)
        for r in range(N_IPP_OUT):
            out[r, c] = o[r]
    return dx, out


def columns(args, k):
    """Each argument as a contiguous 1-D float64 array of length 1 or ``k``; None if one is not."""
    out = []
    for a in args:
        a = np.ascontiguousarray(a, dtype=np.float64).reshape(-1)
        if a.shape[0] != 1 and a.shape[0] != k:
            return None
        out.append(a)
    return out


@_inline
def _map_pump_col(gx, gy, zflat, pk, t, speed, pr, p_in, eta):
    """One point of :func:`map_pump`: (mdot, hydraulic power, shaft power, outlet temperature)."""
    nx = gx.shape[0]
    ny = gy.shape[0]
    fi = _frac_index(gx, speed)
    fj = _frac_index(gy, pr)
    i = min(int(fi), nx - 2) if fi > 0.0 else 0
    j = min(int(fj), ny - 2) if fj > 0.0 else 0
    fx = fi - i
    fy = fj - j
    k = i * ny + j
    mdot = ((zflat[0, k] * (1 - fx) + zflat[0, k + ny] * fx) * (1 - fy)
            + (zflat[0, k + 1] * (1 - fx) + zflat[0, k + ny + 1] * fx) * fy)
    mdot = _max_c(mdot, 0.0)
    w_hyd = mdot * p_in * (pr - 1.0) / f_density(pk, t, 0.0)
    shaft = w_hyd / eta
    h_out = f_enthalpy(pk, t) + shaft / _max_c(mdot, 1e-9)
    return mdot, w_hyd, shaft, f_temp_from_enthalpy(pk, h_out, t)


@_jit
def map_pump(gx, gy, zflat, pk, temp, speed, pr, p_in, eta):
    """``tms.PumpSpec``: map pump at liquid temperature ``temp`` (1-D) and ``speed`` (length 1 or
    n). Returns (4, n): mdot, hydraulic power, shaft power, outlet temperature (enthalpy raised by
    the shaft power)."""
    n = temp.shape[0]
    ss = 1 if speed.shape[0] > 1 else 0
    out = np.empty((4, n))
    for c in range(n):
        m, w, sh, t = _map_pump_col(gx, gy, zflat, pk, temp[c], speed[c * ss], pr, p_in, eta)
        out[0, c] = m
        out[1, c] = w
        out[2, c] = sh
        out[3, c] = t
    return out


@_inline
def _ssff_col(N, t0, pa, m0, w2c, bleed, d):
    """One point of :func:`steady_fuel_flow`: (fuel flow, d fuel flow / d N)."""
    g, cp, cpt = d[_D_G], d[_D_CP], d[_D_CPT]
    a, b, cc, k = d[_D_A], d[_D_B], d[_D_C], d[_D_KLP]
    ram = 1.0 + 0.5 * (g - 1.0) * m0 * m0
    Tt2 = t0 * ram
    excess = _max_c(m0 - 1.0, 0.0)
    Pt2 = pa * ram ** (g / (g - 1.0)) * (d[_D_RMAX] * (1.0 - 0.075 * excess ** 1.35))
    sqrt_theta2 = np.sqrt(Tt2 / d[_D_TSL])
    delta2 = Pt2 / d[_D_PSL]
    Nc = _max_c(N, 1e-3) / sqrt_theta2
    bpr = d[_D_BPR] * Nc ** (-cc)
    W_core = w2c * Nc ** (k * a) * delta2 / (sqrt_theta2 * (1.0 + bpr))
    dW_core = W_core * (k * a + cc * bpr / (1.0 + bpr)) / Nc
    A = d[_D_TAUF] - 1.0
    B = d[_D_HPCRISE]
    A_Nc2k = A * Nc ** (2.0 * k)
    B_Nc2 = B * Nc * Nc
    Tt3 = Tt2 * (1.0 + A_Nc2k + B_Nc2)
    dTt3 = Tt2 * 2.0 * (k * A_Nc2k + B_Nc2) / Nc
    Tt4 = Tt2 * d[_D_TT4R] * Nc ** b
    dTt4 = b * Tt4 / Nc
    den = d[_D_ETAB] * d[_D_LHV] - cpt * Tt4
    f = (cpt * Tt4 - cp * Tt3) / den
    df = (cpt * dTt4 * (1.0 + f) - cp * dTt3) / den
    W_burner = W_core - bleed
    return f * W_burner, (df * W_burner + f * dW_core) / sqrt_theta2


@_jit
def steady_fuel_flow(N, T0, p0, M0, w2c, bleed, d):
    """``engine.steady_fuel_flow_and_slope`` on 1-D inputs (length 1 or K): returns (2, K)."""
    K = max(N.shape[0], T0.shape[0], p0.shape[0], M0.shape[0], bleed.shape[0])
    sN = 1 if N.shape[0] > 1 else 0
    sT = 1 if T0.shape[0] > 1 else 0
    sp = 1 if p0.shape[0] > 1 else 0
    sM = 1 if M0.shape[0] > 1 else 0
    sb = 1 if bleed.shape[0] > 1 else 0
    out = np.empty((2, K))
    for c in range(K):
        wf, slope = _ssff_col(N[c * sN], T0[c * sT], p0[c * sp], M0[c * sM], w2c, bleed[c * sb], d)
        out[0, c] = wf
        out[1, c] = slope
    return out
