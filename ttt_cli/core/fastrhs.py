"""The whole aircraft right-hand side as one compiled kernel, for the built-in models.

:meth:`AircraftModel.evaluate <ttt_cli.core.system.AircraftModel.evaluate>` runs the subsystems one
by one and passes signals on a dict ``bus``; that costs ~250 µs of Python per call, most of a
mission's wall time (BDF calls the right-hand side ~5,000 times). When every model is a built-in
(:class:`~ttt_cli.plugins.builtin.Turbofan`, :class:`~ttt_cli.plugins.builtin.MapPump`,
:class:`~ttt_cli.core.heat_exchanger.CounterflowHeatExchanger` on built-in-type fluids and maps)
the solver's calls — a scalar time, states (n,) or (n, k) — go through :func:`aircraft_rhs`
instead: the same equations in the same order, built from the per-column pieces the subsystem
kernels in :mod:`~ttt_cli.core.fastmath` use, so the derivatives agree to rounding (in practice
exactly). Everything else — plugin models, array times, the output sampling that needs every
signal on the bus — stays on the generic path. Quantities of time alone (flight condition, heat
loads, engine limits) are computed once per distinct solver time by :func:`time_vector`, the
scalar arithmetic of ``Mission.condition``, ``HeatLoads`` and ``engine_limits`` in one kernel call
(in Python they were a third of a mission's wall time).

Same rules as the other kernels: no ``fastmath``, NaN propagates (the sparsity probe), division
by zero gives inf/NaN.
"""
from __future__ import annotations

import numpy as np

from . import atmosphere as _atm
from .atmosphere import LAYERS, std_atmosphere_scalar
from .mission import pchip_scalar
from . import fastmath as _fm
from .constants import G0_M_S2
from .fastmath import (_cycle_col, _hx_col, _ipp_col, _jit, _map_pump_col, _max_c, _min_c, _ssff_col, f_cp,
                       f_enthalpy, f_temp_from_enthalpy, pi_scalar)

_G0 = G0_M_S2
_R76 = _atm.R_AIR_1976_J_KG_K
_GR76 = _atm._GAMMA_R

# time vector (one per distinct solver time)
(_T_T0, _T_P0, _T_M, _T_Q, _T_SING, _T_COSG, _T_ACC, _T_QPAO, _T_QFUEL, _T_QAIR, _T_NIDLE, _T_NMAX, _T_FIDLE,
 _T_FMAX, _T_WFIDLE, _T_WFMAX) = range(16)
N_TIME = 16
# static parameters
(_S_ZFM, _S_WING, _S_CD0, _S_KIND, _S_MDD, _S_DRS, _S_COUNT, _S_W2C, _S_TAU, _S_EKP, _S_EKI, _S_ETT, _S_FREF_T,
 _S_FREF_WF, _S_FGEAR, _S_FPR, _S_FPIN, _S_FETA, _S_FSET, _S_FKP, _S_FKI, _S_OGEAR, _S_OPR, _S_OPIN, _S_OETA,
 _S_OMASS, _S_UA0, _S_UA1, _S_UA2, _S_UA3, _S_PSPEED, _S_PPR, _S_PPIN, _S_PETA, _S_PMASS) = range(35)
N_STATIC = 35
# rows of the fluid-pack matrix
_P_FUEL, _P_OIL, _P_PAO, _P_AIR = range(4)   # then exchanger j: a at 4 + 2j, b at 5 + 2j


@_jit
def aircraft_rhs(Y, tv, sp, off, hxn, hxg, packs, d, pm,
                 fp_x, fp_y, fp_z, op_x, op_y, op_z, pp_x, pp_y, pp_z,
                 pt_x, pt_y, pt_z, cc_x, cc_y, cc_z, ct_x, ct_y, ct_z):
    """dY/dt for states Y (n, K) at one time. ``off``: first state of engines, fuel, oil, PAO, IPP,
    then the four exchangers (pao_fuel, oil_fuel, pao_air, loop_fan); ``hxn`` their node counts,
    ``hxg`` (4, 5) their constants (Re per mdot/mu, A_i/d, wall capacity, node volumes a, b)."""
    K = Y.shape[1]
    dY = np.empty_like(Y)
    eng = np.empty((_fm.N_ENGINE_OUT, 1))
    o = np.empty(_fm.N_IPP_OUT)
    nmax = 1
    for j in range(4):
        nmax = max(nmax, hxn[j])
    ha = np.empty(nmax)
    hb = np.empty(nmax)
    qa = np.empty(nmax)
    qb = np.empty(nmax)
    ca = np.empty(nmax)
    cb = np.empty(nmax)
    a_out = np.empty(4)
    b_out = np.empty(4)
    pk_fuel = packs[_P_FUEL]
    pk_oil = packs[_P_OIL]
    pk_pao = packs[_P_PAO]
    pk_air = packs[_P_AIR]
    T0 = tv[_T_T0]
    p0 = tv[_T_P0]
    M = tv[_T_M]
    count = sp[_S_COUNT]
    eo, fo, oo, po, io = off[0], off[1], off[2], off[3], off[4]
    for c in range(K):
        # --- publish: signals of the states alone
        fuel_mass = Y[fo, c]
        tank_t = Y[fo + 1, c]
        oil_t = Y[oo, c]
        pao_t = Y[po, c]
        for j in range(4):
            a_out[j] = Y[off[5 + j] + hxn[j] - 1, c]
            b_out[j] = Y[off[5 + j] + hxn[j], c]
        lca = a_out[2]
        # --- flight: forces and demanded thrust (vehicle.vehicle_forces)
        mass = sp[_S_ZFM] + fuel_mass
        weight = mass * _G0
        q = tv[_T_Q]
        cl = weight * tv[_T_COSG] / (_max_c(q, 1.0) * sp[_S_WING])
        over = _max_c(M - sp[_S_MDD], 0.0)
        cd = sp[_S_CD0] + sp[_S_KIND] * cl * cl + sp[_S_DRS] * over * over
        drag = q * sp[_S_WING] * cd
        demand = drag + weight * (tv[_T_SING] + tv[_T_ACC] / _G0)
        # --- engines: cycle, thrust controller (engine.thrust_controller), spool rate
        n = Y[eo, c]
        integ = Y[eo + 1, c]
        _cycle_col(n, T0, p0, M, sp[_S_W2C], 0.0, 0.0, d, eng, 0)
        fn = eng[0, 0]
        dem = _min_c(_max_c(demand / count, _min_c(tv[_T_FIDLE], 0.0)), tv[_T_FMAX])
        e = (dem - fn) / sp[_S_FREF_T] * sp[_S_FREF_WF]
        raw = sp[_S_EKP] * e + integ
        wf = _min_c(_max_c(raw, tv[_T_WFIDLE]), tv[_T_WFMAX])
        d_integ = sp[_S_EKI] * e + (wf - raw) / sp[_S_ETT]
        wf_ss, slope = _ssff_col(n, T0, p0, M, sp[_S_W2C], 0.0, d)
        rate = (wf - wf_ss) / (_max_c(slope, 1e-12) * sp[_S_TAU])
        blocked = (n >= tv[_T_NMAX] and rate > 0.0) or (n <= tv[_T_NIDLE] and rate < 0.0)
        dY[eo, c] = 0.0 if blocked else rate
        dY[eo + 1, c] = d_integ
        tt3 = eng[9, 0]
        pt3 = eng[10, 0]
        tt13 = eng[7, 0]
        pt13 = eng[8, 0]
        spool = (100.0 * n) / 100.0
        # --- fuel system (tms.FuelSystem)
        m_f, _, _, t_pump = _map_pump_col(fp_x, fp_y, fp_z, pk_fuel, tank_t, sp[_S_FGEAR] * spool, sp[_S_FPR],
                                          sp[_S_FPIN], sp[_S_FETA])
        mdot_total = count * m_f
        valve, d_finteg = pi_scalar(sp[_S_FSET] - lca, Y[fo + 2, c], sp[_S_FKP], sp[_S_FKI], 0.0, 1.0)
        mdot_hx = (1.0 - valve) * mdot_total
        p_fuel = sp[_S_FPIN] * sp[_S_FPR]
        h_pump = f_enthalpy(pk_fuel, t_pump)
        h_hx = f_enthalpy(pk_fuel, b_out[0])
        m_by = mdot_total - mdot_hx
        total = mdot_hx + m_by
        if total > 1e-12:
            h_mix = (mdot_hx * h_hx + m_by * h_pump) / _max_c(total, 1e-12)
        else:
            h_mix = 0.5 * (h_hx + h_pump)
        t_mix = f_temp_from_enthalpy(pk_fuel, h_mix, t_pump)
        t_feed = b_out[1]
        burn = count * wf
        recirc = _max_c(mdot_total - burn, 0.0)
        dY[fo, c] = -burn
        dY[fo + 1, c] = ((recirc * (f_enthalpy(pk_fuel, t_feed) - f_enthalpy(pk_fuel, tank_t)) + tv[_T_QFUEL])
                         / (_max_c(fuel_mass, 1.0) * f_cp(pk_fuel, tank_t)))
        dY[fo + 2, c] = d_finteg
        # --- oil loop (tms.OilLoop)
        m_o, _, _, t_pump_o = _map_pump_col(op_x, op_y, op_z, pk_oil, oil_t, sp[_S_OGEAR] * spool, sp[_S_OPR],
                                            sp[_S_OPIN], sp[_S_OETA])
        p_oil = sp[_S_OPIN] * sp[_S_OPR]
        qb_sum = sp[_S_UA0] * (tt13 - oil_t)
        qb_sum = qb_sum + sp[_S_UA1] * (tt3 - oil_t)
        qb_sum = qb_sum + sp[_S_UA2] * (eng[23, 0] - oil_t)
        qb_sum = qb_sum + sp[_S_UA3] * (eng[24, 0] - oil_t)
        dY[oo, c] = ((m_o * (f_enthalpy(pk_oil, a_out[1]) - f_enthalpy(pk_oil, oil_t)) + qb_sum)
                     / (sp[_S_OMASS] * f_cp(pk_oil, oil_t)))
        # --- PAO loop (tms.PaoLoop)
        m_p, _, _, t_pump_p = _map_pump_col(pp_x, pp_y, pp_z, pk_pao, pao_t, sp[_S_PSPEED], sp[_S_PPR],
                                            sp[_S_PPIN], sp[_S_PETA])
        p_pao = sp[_S_PPIN] * sp[_S_PPR]
        h_ret = f_enthalpy(pk_pao, lca) + tv[_T_QPAO] / _max_c(m_p, 1e-9)
        dY[po, c] = m_p * (h_ret - f_enthalpy(pk_pao, pao_t)) / (sp[_S_PMASS] * f_cp(pk_pao, pao_t))
        # --- IPP (tms.IntegratedPowerPackage)
        _ipp_col(Y, dY, io, c, p0, tt3, pt3, lca, a_out[3], eng[4, 0], tv[_T_QAIR], b_out[2], pm, pk_air,
                 pt_x, pt_y, pt_z, cc_x, cc_y, cc_z, ct_x, ct_y, ct_z, o)
        m_loop = o[8]
        # --- exchangers: pao_fuel, oil_fuel, pao_air, loop_fan
        _hx_col(Y, dY, off[5], c, m_p, t_pump_p, mdot_hx, t_pump, p_pao, p_fuel, packs[4], packs[5], hxn[0],
                hxg[0, 0], hxg[0, 1], hxg[0, 2], hxg[0, 3], hxg[0, 4], ha, hb, qa, qb, ca, cb)
        _hx_col(Y, dY, off[6], c, m_o, t_pump_o, m_f, t_mix, p_oil, p_fuel, packs[6], packs[7], hxn[1],
                hxg[1, 0], hxg[1, 1], hxg[1, 2], hxg[1, 3], hxg[1, 4], ha, hb, qa, qb, ca, cb)
        _hx_col(Y, dY, off[7], c, m_p, a_out[0], m_loop, o[14], p_pao, o[19], packs[8], packs[9], hxn[2],
                hxg[2, 0], hxg[2, 1], hxg[2, 2], hxg[2, 3], hxg[2, 4], ha, hb, qa, qb, ca, cb)
        _hx_col(Y, dY, off[8], c, m_loop, o[12], o[13], tt13, o[18], pt13, packs[10], packs[11], hxn[3],
                hxg[3, 0], hxg[3, 1], hxg[3, 2], hxg[3, 3], hxg[3, 4], ha, hb, qa, qb, ca, cb)
    return dY


@_jit
def time_vector(t, mx, mach_c, alt_c, temp_offset, atm, lx, ly, loff, lsink, e, d, w2c, tv):
    """Everything that depends on mission time alone, into ``tv`` (layout ``_T_*``): flight condition
    (``Mission.condition``), dynamic pressure, sin of the flight-path angle (clipped climb rate over
    airspeed; ``_T_COSG`` is left to the caller), heat loads per sink (``lsink``
    0 PAO, 1 fuel, 2 air; tables concatenated in ``lx``, ``ly`` with offsets ``loff``) and the engine
    limits at idle and maximum speed (``engine_limits`` without bleed or offtake)."""
    h, dh = pchip_scalar(mx, alt_c, t)
    m, dm = pchip_scalar(mx, mach_c, t)
    temp, p = std_atmosphere_scalar(h, atm)
    temp += temp_offset
    rho = p / (_R76 * temp)
    a = np.sqrt(_GR76 * temp)
    a_up = np.sqrt(_GR76 * (std_atmosphere_scalar(h + 1.0, atm)[0] + temp_offset))
    a_dn = np.sqrt(_GR76 * (std_atmosphere_scalar(h - 1.0, atm)[0] + temp_offset))
    dadh = 0.5 * (a_up - a_dn)
    v = m * a
    dv = dm * a + m * dadh * dh
    tv[_T_T0] = temp
    tv[_T_P0] = p
    tv[_T_M] = m
    tv[_T_Q] = 0.5 * rho * v * v
    tv[_T_SING] = min(max(dh / max(v, 1.0), -0.866), 0.866)   # the caller takes sin/cos(asin(.))
    tv[_T_ACC] = dv
    q3 = np.zeros(3)
    for k in range(loff.shape[0] - 1):
        q3[lsink[k]] = q3[lsink[k]] + np.interp(t, lx[loff[k]:loff[k + 1]], ly[loff[k]:loff[k + 1]])
    tv[_T_QPAO] = q3[0]
    tv[_T_QFUEL] = q3[1]
    tv[_T_QAIR] = q3[2]
    n_idle, n_max = _fm._spool_limits_col(temp, m, d, e)   # engine.idle_spool_speed / max_spool_speed
    out = np.empty((_fm.N_ENGINE_OUT, 2))
    _cycle_col(n_idle, temp, p, m, w2c, 0.0, 0.0, d, out, 0)
    _cycle_col(n_max, temp, p, m, w2c, 0.0, 0.0, d, out, 1)
    tv[_T_NIDLE] = n_idle
    tv[_T_NMAX] = n_max
    tv[_T_FIDLE] = out[0, 0]
    tv[_T_FMAX] = out[0, 1]
    tv[_T_WFIDLE] = out[2, 0]
    tv[_T_WFMAX] = out[2, 1]


def kernels_cached() -> bool | None:
    """True when numba's cache holds compiled code of the whole-aircraft kernel for the current source
    (a run only loads the kernels), False when the next run compiles them (10-20 s, once per machine
    and version), None when it cannot tell (numba's cache internals are not public API)."""
    try:
        return bool(aircraft_rhs._cache._cache_file._load_index())
    except Exception:  # noqa: BLE001 - only a hint for the user
        return None


class FusedRHS:
    """``rhs(t, y)`` of an :class:`~ttt_cli.core.system.AircraftModel` through :func:`aircraft_rhs`
    (scalar ``t``, ``y`` (n,) or (n, k)). :meth:`build` returns None unless every model is a built-in
    the kernel reproduces exactly."""

    def __init__(self, model, args):
        self._args = args
        self._tkey = None
        self._tv = None
        mission, loads = model.flight.mission, model.heat_loads.loads
        d = model.propulsion.model.design
        sink = {"pao": 0, "fuel": 1, "air": 2}
        self._time_args = (
            mission.time_s, mission._mach.c, mission._alt.c, mission.temp_offset_K, LAYERS,
            np.concatenate([np.asarray(ld[3], float) for ld in loads] + [np.empty(0)]),
            np.concatenate([np.asarray(ld[4], float) for ld in loads] + [np.empty(0)]),
            np.cumsum([0] + [len(ld[3]) for ld in loads]).astype(np.int64),
            np.array([sink[ld[2]] for ld in loads], dtype=np.int64),
            d._limit_params, d._kernel_params, float(d.design_corrected_airflow_kg_s))

    @classmethod
    def build(cls, model):
        from .engine import ThrustControllerGains, TurbofanDesign
        from .fluids import Fluid
        from .heat_exchanger import CounterflowHeatExchanger
        from .maps import Map2D
        from ..plugins.builtin import Turbofan
        from .system import HX_NAMES
        eng = model.propulsion.model
        if not (type(eng) is Turbofan and type(eng.design) is TurbofanDesign
                and type(eng.gains) is ThrustControllerGains):
            return None
        loops = (model.fuel, model.oil, model.pao)
        if not all(type(s.fluid) is Fluid and not s.fluid.is_gas and s.pump.builtin for s in loops):
            return None
        if not all(s.pump.fluid is s.fluid for s in loops) or np.ndim(model.pao.pump.speed) != 0:
            return None
        ipp = model.ipp
        if type(ipp.air) is not Fluid:
            return None
        blocks = model.hx_blocks
        if tuple(b.key for b in blocks) != HX_NAMES:
            return None
        for b in blocks:
            hx = b.model
            if not (type(hx) is CounterflowHeatExchanger and type(hx.fluid_a) is Fluid and type(hx.fluid_b) is Fluid):
                return None
        for m in (ipp.pt_map, ipp.clc_map, ipp.clt_map):
            if type(m) is not Map2D:
                return None
        d = eng.design
        g = eng.gains
        fl = model.flight
        f, o, p = model.fuel, model.oil, model.pao
        sp = np.empty(N_STATIC)
        sp[[_S_ZFM, _S_WING, _S_CD0, _S_KIND, _S_MDD, _S_DRS]] = (
            fl.zero_fuel_mass_kg, fl.aero["wing_area_m2"], fl.aero["cd0"], fl.aero["induced_drag_factor"],
            fl.aero["drag_rise_mach"], fl.aero["drag_rise_slope"])
        sp[_S_COUNT] = model.propulsion.count
        sp[_S_W2C] = d.design_corrected_airflow_kg_s
        sp[_S_TAU] = d.spool_time_constant_s
        sp[_S_EKP], sp[_S_EKI], sp[_S_ETT] = g.kp, g.ki_1_s, g.tracking_time_s
        sp[_S_FREF_T], sp[_S_FREF_WF] = eng.sls_thrust_N, eng.design_fuel_flow_kg_s
        if f.count != model.propulsion.count or o.count != model.propulsion.count:
            return None
        sp[_S_FGEAR], sp[_S_FPR], sp[_S_FPIN], sp[_S_FETA] = f.pump.gear_ratio, f.pump.pr, f.pump.p_in, f.pump.eta
        sp[_S_FSET], sp[_S_FKP], sp[_S_FKI] = f.setpoint_K, f.kp, f.ki
        sp[_S_OGEAR], sp[_S_OPR], sp[_S_OPIN], sp[_S_OETA] = o.pump.gear_ratio, o.pump.pr, o.pump.p_in, o.pump.eta
        sp[_S_OMASS] = o.mass_kg
        sp[_S_UA0:_S_UA3 + 1] = o.ua
        sp[_S_PSPEED], sp[_S_PPR], sp[_S_PPIN], sp[_S_PETA] = p.pump.speed, p.pump.pr, p.pump.p_in, p.pump.eta
        sp[_S_PMASS] = p.mass_kg
        sl = model.slices
        off = np.array([sl[k].start for k in ("engines", "fuel", "oil", "pao", "ipp")]
                       + [sl[b.name].start for b in blocks], dtype=np.int64)
        hxn = np.array([b.model.n_nodes for b in blocks], dtype=np.int64)
        hxg = np.array([[b.model._re_per_mdot_mu, b.model._area_over_d, b.model._wall_capacity_J_K,
                         b.model._volume_a_node_m3, b.model._volume_b_node_m3] for b in blocks], dtype=np.float64)
        plist = [f.fluid._pack, o.fluid._pack, p.fluid._pack, ipp.air._pack]
        for b in blocks:
            plist += [b.model.fluid_a._pack, b.model.fluid_b._pack]
        packs = np.zeros((len(plist), max(len(q) for q in plist)))
        for i, q in enumerate(plist):
            packs[i, :len(q)] = q
        maps = []
        for m in (f.pump.map, o.pump.map, p.pump.map, ipp.pt_map, ipp.clc_map, ipp.clt_map):
            maps += [m._gx, m._gy, m._zflat]
        args = (sp, off, hxn, hxg, packs, d._kernel_params, ipp._kernel_params, *maps)
        return cls(model, args)

    def _time_vector(self, t: float) -> np.ndarray:
        tv = np.empty(N_TIME)
        time_vector(t, *self._time_args, tv)
        # the flight-path angle's trigonometry through numpy, as vehicle.vehicle_forces: numba's libm
        # sin differs from numpy's in the last bit at some angles, and the paths are to agree exactly
        gamma = np.arcsin(tv[_T_SING])
        tv[_T_SING], tv[_T_COSG] = np.sin(gamma), np.cos(gamma)
        return tv

    def __call__(self, t, y):
        key = float(t)
        if key != self._tkey:
            self._tv = self._time_vector(key)
            self._tkey = key
        if y.ndim == 1:
            return aircraft_rhs(np.ascontiguousarray(y, dtype=np.float64).reshape(-1, 1), self._tv,
                                *self._args).reshape(-1)
        return aircraft_rhs(np.ascontiguousarray(y, dtype=np.float64), self._tv, *self._args)
