"""Thermal management subsystems: heat loads, FTMS (fuel, oil), APTMS (PAO loop, IPP, cabin).

Topology (one engine's oil loop and oil/fuel exchanger stand for four identical ones)::

  fuel:  tank ─ 4 engine pumps ─┬─ PAO/fuel HX (b) ─┬─ mix ─ oil/fuel HX (b, per engine) ─┬─ burn (engines)
                                 └──── bypass valve ──┘                                      └─ recirculation → tank
  oil:   sump (+ 4 bearing nodes) ─ oil pump ─ oil/fuel HX (a) ─ sump
  PAO:   reservoir ─ pump ─ PAO/fuel HX (a) ─ PAO/air HX (a) ─ [LCA supply, 60 °F] ─ LCA + loads ─ reservoir
  IPP:   bleed (P3,T3) ─ speed control valve ─ plenum ─ power turbine ─ plenum ─ overboard
         closed loop: compressor ─ plenum(hi) ─ loop/fan HX (a) ─ loop turbine ─ cockpit/ACA
                      ─ PAO/air HX (b) ─ plenum(lo) ─ compressor;  fan bypass air on loop/fan HX (b)

Streams carry enthalpy ``ṁ·h(T)`` between components, so every loop conserves energy exactly; the
ledger subsystem adds the terms up.
"""
from __future__ import annotations

import numpy as np

from .constants import CP_AIR_J_KG_K
from . import fastmath as _fm
from .control import pi_controller
from .fluids import Fluid
from .thermal import PumpState
from .maps import Map2D, map_from_rows
from .params import Params
from .system_base import StateSpec, Subsystem
from .thermal import (bearing_heat_W, mix_enthalpy_J_kg, pump_outlet_temp_K, tank_temperature_rate_K_s,
                      temp_from_enthalpy_K)

BEARINGS = ("fan", "compressor", "hpt", "lpt")


class HeatLoads(Subsystem):
    """REPS and HPEAS heat loads as tables of mission time, summed per sink and per system."""

    name = "loads"

    def __init__(self, params: Params):
        t = params.table("HeatLoads")
        self.loads = []
        for load, ix in t.groups("load").items():
            self.loads.append((load, t["system"][ix[0]], t["sink"][ix[0]], t["time"][ix], t["heat"][ix]))
        from .system import TimeCache
        self._sums = TimeCache(self._sums_at)

    def _sums_at(self, t):
        sums = {"pao": 0.0, "fuel": 0.0, "air": 0.0, "REPS": 0.0, "HPEAS": 0.0}
        for _, system, sink, times, heat in self.loads:
            q = np.interp(t, times, heat)
            sums[sink] = sums[sink] + q
            sums[system] = sums[system] + q
        return dict(load_to_pao=sums["pao"], load_to_fuel=sums["fuel"], load_to_air=sums["air"],
                    reps_heat=sums["REPS"], hpeas_heat=sums["HPEAS"])

    def derivatives(self, t, x, bus):
        bus.update(self._sums(t))  # a function of time only: cached per distinct solver time
        return x


class HeatExchangerBlock(Subsystem):
    """States of one exchanger; inlet conditions come from the loops via ``bus['hx_in'][name]``."""

    def __init__(self, name: str, model, init_temp_K: float, count: int = 1):
        self.name = f"hx.{name}"
        self.key = name
        self.model = model
        self.count = count  # identical exchangers in parallel (per engine): heat totals scale
        self.init_temp_K = init_temp_K
        self.states = tuple(StateSpec(f"hx.{name}.{s}", "K", 300.0, f"{name} exchanger node temperature")
                            for s in model.state_names())

    def initial_state(self):
        return self.model.initial_state(self.init_temp_K)

    def publish(self, x, bus):
        ta, tb = self.model.outlet_temperatures(x)
        bus[f"hx_{self.key}_a_out_temp"] = ta
        bus[f"hx_{self.key}_b_out_temp"] = tb

    def derivatives(self, t, x, bus):
        a, b = bus["hx_in"][self.key]
        dx, out = self.model.derivatives(x, a[0], a[1], b[0], b[1], a[2], b[2])
        bus["hx_out"][self.key] = out
        return dx

    def capacitances(self, x, bus):
        a, b = bus["hx_in"][self.key]
        return self.count * self.model.capacitances_J_K(x, a[2], b[2])


def pump_maps(params: Params) -> dict[str, Map2D]:
    t = params.table("PumpMaps")
    return {name: map_from_rows(t["speed"][ix], t["pressure_ratio"][ix], t["flow"][ix])
            for name, ix in t.groups("pump").items()}


def turbo_maps(params: Params) -> dict[str, Map2D]:
    t = params.table("TurboMaps")
    return {name: map_from_rows(t["speed"][ix], t["pressure_ratio"][ix], t["corrected_flow"][ix],
                                t["efficiency"][ix])
            for name, ix in t.groups("machine").items()}


class PumpSpec:
    """A map pump as the loops use it: speed from the drive, heat = shaft power into the liquid."""

    def __init__(self, params: Params, name: str, model, fluid: Fluid):
        p = params.section(f"pump.{name}")
        if fluid.is_gas:
            raise ValueError(f"pump {name!r}: fluid {fluid.name!r} is a gas; a pump moves a liquid")
        self.model = model        # the pump model the spreadsheet names (PumpModel protocol)
        # the built-in map pump runs as one compiled kernel (map, work and outlet temperature); any
        # other model through its .performance()
        self.builtin = type(model).__name__ == "MapPump" and type(model).__module__.endswith("plugins.builtin")
        self.map = getattr(model, "map", None)
        self.gear_ratio = p.get("gear_ratio", 1.0)
        self.speed = p.get("speed")
        self.pr = p["pressure_ratio"]
        self.p_in = p["inlet_pressure"]
        self.eta = getattr(model, "efficiency", p["efficiency"])
        self.fluid = fluid

    def __call__(self, temp_K, spool_speed=None):
        """(PumpState, outlet temperature [K]) at liquid temperature ``temp_K`` and the drive's speed."""
        speed = self.speed if spool_speed is None else self.gear_ratio * spool_speed
        if self.builtin:
            m = self.map
            shape, A = _fm.stack_columns(temp_K, speed)
            o = _fm.unstack(_fm.map_pump(m._gx, m._gy, m._zflat, self.fluid._pack, A, float(self.pr),
                                         float(self.p_in), float(self.eta)), shape)
            return PumpState(*o[:3]), o[3]
        rho = self.fluid.density_kg_m3(temp_K)
        st = self.model.performance(speed * np.ones_like(temp_K), self.pr, self.p_in, rho)
        return st, pump_outlet_temp_K(self.fluid, temp_K, st.shaft_power_W, st.mdot_kg_s)


class FuelSystem(Subsystem):
    """FTMS: fuel tank (mass, temperature), engine fuel pumps, bypass valve and its controller,
    recirculation of warm fuel. Also routes the fuel through both fuel-cooled exchangers."""

    name = "fuel"

    def __init__(self, params: Params, fluid: Fluid, maps, engine_count: int):
        self.fluid = fluid
        self.count = engine_count
        self.initial_mass_kg = params["fuel.initial_mass"]
        self.initial_temp_K = params["fuel.initial_temp"]
        self.pump = PumpSpec(params, "fuel", maps["fuel"], fluid)
        self.setpoint_K = params["control.lca.setpoint"] + params["control.ftms_bypass.offset"]
        self.kp = params["control.ftms_bypass.kp"]
        self.ki = params["control.ftms_bypass.ki"]
        self.states = (
            StateSpec("fuel.mass", "kg", 4536.0, "fuel on board"),
            StateSpec("fuel.tank_temp", "K", 300.0, "bulk fuel temperature (well mixed)"),
            StateSpec("control.ftms_bypass.integrator", "-", 1.0, "bypass valve controller integrator"),
        )

    def initial_state(self):
        return np.array([self.initial_mass_kg, self.initial_temp_K, 1.0])

    def publish(self, x, bus):
        bus["fuel_mass"] = x[0]
        bus["fuel_tank_temp"] = x[1]

    def derivatives(self, t, x, bus):
        mass, temp, integ = x[0], x[1], x[2]
        f = self.fluid
        n = bus["engine_spool_speed"] / 100.0
        st, t_pump = self.pump(temp, n)
        mdot_total = self.count * st.mdot_kg_s
        # bypass valve: 1 = all fuel bypasses the PAO/fuel exchanger; closes when the LCA runs hot
        valve, d_integ = pi_controller(self.setpoint_K - bus["lca_supply_temp"], integ, self.kp, self.ki, 0.0, 1.0)
        mdot_hx = (1.0 - valve) * mdot_total
        p_fuel = self.pump.p_in * self.pump.pr
        h_pump = f.enthalpy_J_kg(t_pump)
        h_mix = mix_enthalpy_J_kg(mdot_hx, f.enthalpy_J_kg(bus["hx_pao_fuel_b_out_temp"]), mdot_total - mdot_hx, h_pump)
        t_mix = temp_from_enthalpy_K(f, h_mix, t_pump)
        bus["hx_in"]["pao_fuel"] = (None, (mdot_hx, t_pump, p_fuel))  # a side filled by the PAO loop
        bus["hx_in"]["oil_fuel"] = (None, (st.mdot_kg_s, t_mix, p_fuel))  # per engine; a side: oil loop
        t_feed = bus["hx_oil_fuel_b_out_temp"]
        burn = bus["fuel_flow"]
        recirc = np.maximum(mdot_total - burn, 0.0)
        d_temp = tank_temperature_rate_K_s(mass, f.cp_J_kg_K(temp), temp, recirc, f.enthalpy_J_kg(t_feed),
                                           f.enthalpy_J_kg(temp), bus["load_to_fuel"])
        bus.update(ftms_bypass_valve_position=valve, fuel_pump_flow=mdot_total, fuel_recirc_flow=recirc,
                   fuel_pump_temp=t_pump, fuel_to_engine_temp=t_feed, fuel_pump_power=self.count * st.shaft_power_W,
                   fuel_pump_shortfall=burn > mdot_total)
        # ledger pieces: tank energy m h(T) changes with mass and temperature; burned fuel leaves at t_feed
        bus["ledger"]["stored_fuel_tank"] = mass * f.cp_J_kg_K(temp) * d_temp - burn * f.enthalpy_J_kg(temp)
        bus["ledger"]["out_burned_fuel"] = burn * f.enthalpy_J_kg(t_feed)
        bus["ledger"]["gen_pumps"] = bus["ledger"].get("gen_pumps", 0.0) + self.count * st.shaft_power_W
        dx = np.empty((3,) + np.shape(mass))  # (cheaper than np.stack of broadcast views)
        dx[0] = -burn
        dx[1] = d_temp
        dx[2] = d_integ
        return dx

    def capacitances(self, x, bus):
        c = np.zeros_like(x)
        c[1] = x[0] * self.fluid.cp_J_kg_K(x[1])
        return c


class OilLoop(Subsystem):
    """Engine oil (one engine shown, four identical): sump node heated by four bearing nodes,
    cooled through the oil/fuel exchanger."""

    name = "oil"

    def __init__(self, params: Params, fluid: Fluid, maps, engine_count: int):
        self.fluid = fluid
        self.count = engine_count
        self.mass_kg = params["oil.sump_mass"]
        self.initial_temp_K = params["oil.initial_temp"]
        self.ua = tuple(params[f"oil.ua_{b}_bearing"] for b in BEARINGS)
        self.pump = PumpSpec(params, "oil", maps["oil"], fluid)
        self.states = (StateSpec("oil.sump_temp", "K", 300.0, "engine oil sump temperature"),)

    def initial_state(self):
        return np.array([self.initial_temp_K])

    def publish(self, x, bus):
        bus["engine_oil_temp"] = x[0]

    def derivatives(self, t, x, bus):
        temp = x[0]
        f = self.fluid
        st, t_pump = self.pump(temp, bus["engine_spool_speed"] / 100.0)
        a_in = (st.mdot_kg_s, t_pump, self.pump.p_in * self.pump.pr)
        bus["hx_in"]["oil_fuel"] = (a_in, bus["hx_in"]["oil_fuel"][1])
        q = sum(bearing_heat_W(ua, bus[f"{b}_bearing_temp"], temp) for ua, b in zip(self.ua, BEARINGS))
        t_ret = bus["hx_oil_fuel_a_out_temp"]
        d_temp = (st.mdot_kg_s * (f.enthalpy_J_kg(t_ret) - f.enthalpy_J_kg(temp)) + q) / (self.mass_kg * f.cp_J_kg_K(temp))
        k = self.count
        bus.update(bearing_heat=k * q, oil_flow=st.mdot_kg_s, oil_pump_power=k * st.shaft_power_W)
        led = bus["ledger"]
        led["gen_pumps"] = led.get("gen_pumps", 0.0) + k * st.shaft_power_W
        led["gen_bearings"] = k * q
        led["stored_oil"] = k * self.mass_kg * f.cp_J_kg_K(temp) * d_temp
        return d_temp[None] if np.ndim(d_temp) < np.ndim(x) else d_temp

    def capacitances(self, x, bus):
        return self.count * self.mass_kg * self.fluid.cp_J_kg_K(x)


class PaoLoop(Subsystem):
    """Liquid-cooled avionics loop: reservoir, pump, PAO/fuel then PAO/air exchangers, the LCA."""

    name = "pao"

    def __init__(self, params: Params, fluid: Fluid, maps):
        self.fluid = fluid
        self.mass_kg = params["pao.reservoir_mass"]
        self.initial_temp_K = params["pao.initial_temp"]
        self.pump = PumpSpec(params, "pao", maps["pao"], fluid)
        self.states = (StateSpec("pao.reservoir_temp", "K", 300.0, "PAO loop return (reservoir) temperature"),)

    def initial_state(self):
        return np.array([self.initial_temp_K])

    def publish(self, x, bus):
        bus["pao_temp"] = x[0]
        bus["lca_supply_temp"] = bus["hx_pao_air_a_out_temp"]

    def derivatives(self, t, x, bus):
        temp = x[0]
        f = self.fluid
        st, t_pump = self.pump(temp)
        p = self.pump.p_in * self.pump.pr
        bus["hx_in"]["pao_fuel"] = ((st.mdot_kg_s, t_pump, p), bus["hx_in"]["pao_fuel"][1])
        bus["hx_in"]["pao_air_a"] = (st.mdot_kg_s, bus["hx_pao_fuel_a_out_temp"], p)
        q_lca = bus["load_to_pao"]
        h_ret = f.enthalpy_J_kg(bus["lca_supply_temp"]) + q_lca / np.maximum(st.mdot_kg_s, 1e-9)
        d_temp = st.mdot_kg_s * (h_ret - f.enthalpy_J_kg(temp)) / (self.mass_kg * f.cp_J_kg_K(temp))
        bus.update(pao_flow=st.mdot_kg_s, pao_pump_power=st.shaft_power_W)
        led = bus["ledger"]
        led["gen_pumps"] = led.get("gen_pumps", 0.0) + st.shaft_power_W
        led["stored_pao"] = self.mass_kg * f.cp_J_kg_K(temp) * d_temp
        return d_temp[None] if np.ndim(d_temp) < np.ndim(x) else d_temp

    def capacitances(self, x, bus):
        return self.mass_kg * self.fluid.cp_J_kg_K(x)


class IntegratedPowerPackage(Subsystem):
    """IPP: bleed-driven power turbine on one shaft with a closed-loop compressor and turbine, the
    plenums after each machine, the cockpit/ACA node, and the three-stage cascade controller
    (LCA temperature → speed demand → power-turbine flow demand → valve)."""

    name = "ipp"

    def __init__(self, params: Params, air: Fluid, maps: dict[str, Map2D]):
        g = params.section("ipp")
        self.air = air
        self.pt_map, self.clc_map, self.clt_map = maps["power_turbine"], maps["loop_compressor"], maps["loop_turbine"]
        for m in (self.pt_map, self.clc_map, self.clt_map):
            if len(m.z) != 2:   # the kernel reads exactly these two outputs
                raise ValueError("an IPP turbomachine map needs two outputs: corrected flow and efficiency")
        self.w_design = g["design_speed"]
        self.w_min = g["min_speed"] * self.w_design
        self.w_max = g["max_speed"] * self.w_design
        self.inertia = g["inertia"]
        self.loss_design_W = g["loss_at_design"]
        self.valve_area = g["valve_area"]
        self.exhaust_area = g["exhaust_area"]
        self.v_pt_in, self.v_pt_out = g["pt_inlet_volume"], g["pt_exhaust_volume"]
        self.v_hi, self.v_lo = g["loop_high_volume"], g["loop_low_volume"]
        self.p_charge = g["loop_charge_pressure"]
        self.fan_fraction = g["fan_hx_flow_fraction"]
        self.w0 = g["initial_speed"] * self.w_design
        self.setpoint_K = params["control.lca.setpoint"]
        c = params
        self.g_temp = (c["control.ipp_temp.kp"], c["control.ipp_temp.ki"])
        self.g_speed = (c["control.ipp_speed.kp"], c["control.ipp_speed.ki"], c["control.ipp_speed.max_flow"])
        self.g_flow = (c["control.ipp_flow.kp"], c["control.ipp_flow.ki"])
        cab = params.section("cabin")
        self.cabin_C = cab["capacity"]
        self.cabin_ua = cab["ua"]
        self.cabin_T0 = cab["initial_temp"]
        self.states = (
            StateSpec("ipp.speed", "rad/s", self.w_design, "IPP shaft speed"),
            StateSpec("ipp.pt_inlet_pressure", "Pa", 1e5, "plenum after the control valve"),
            StateSpec("ipp.pt_exhaust_pressure", "Pa", 1e5, "plenum after the power turbine"),
            StateSpec("ipp.loop_high_pressure", "Pa", 1e5, "closed loop, after the compressor"),
            StateSpec("ipp.loop_low_pressure", "Pa", 1e5, "closed loop, after the cold-side loads"),
            StateSpec("ipp.loop_low_temp", "K", 300.0, "closed loop, gas temperature at the compressor inlet"),
            StateSpec("cabin.temp", "K", 300.0, "cockpit / air-cooled avionics temperature"),
            StateSpec("control.ipp_temp.integrator", "rad/s", self.w_design, "cascade outer integrator (speed demand)"),
            StateSpec("control.ipp_speed.integrator", "kg/s", 0.1, "cascade middle integrator (flow demand)"),
            StateSpec("control.ipp_flow.integrator", "-", 1.0, "cascade inner integrator (valve position)"),
        )

    @property
    def _kernel_params(self) -> np.ndarray:
        return np.array([self.setpoint_K, *self.g_temp, self.w_min, self.w_max, *self.g_speed, *self.g_flow,
                         self.valve_area, self.exhaust_area, self.v_pt_in, self.v_pt_out, self.v_hi, self.v_lo,
                         self.fan_fraction, self.cabin_ua, self.cabin_C, self.loss_design_W, self.w_design,
                         self.inertia, CP_AIR_J_KG_K], dtype=np.float64)

    def initial_state(self):
        p_lo = self.p_charge
        return np.array([self.w0, 3.0e5, 1.2e5, 3.5 * p_lo, p_lo, 290.0, self.cabin_T0, self.w0, 0.2, 0.5])

    def publish(self, x, bus):
        bus["cockpit_temp"] = x[6]
        bus["ipp_speed"] = x[0]

    def derivatives(self, t, x, bus):
        """The IPP right-hand side, in one compiled kernel (:func:`~ttt_cli.core.fastmath.ipp_derivatives`):
        cascade control (LCA temperature -> speed demand -> power-turbine flow demand -> valve), bleed
        valve, power turbine and exhaust with their plenums, the closed loop (compressor, hi plenum,
        loop/fan exchanger, loop turbine, cockpit/ACA node, PAO/air exchanger, lo plenum) and the
        shaft, whose powers come from enthalpy so the ledger closes."""
        e = bus["engine"]
        shape, X, A = _fm.stack_states(x, bus["ambient_pressure"], e.Tt3_K, e.Pt3_Pa, bus["lca_supply_temp"],
                                       bus["hx_loop_fan_a_out_temp"], e.bypass_airflow_kg_s, bus["load_to_air"],
                                       bus["hx_pao_air_b_out_temp"])
        if self._pm is None:
            self._pm = self._kernel_params
        m1, m2, m3 = self.pt_map, self.clc_map, self.clt_map
        dx, o = _fm.ipp_derivatives(X, A, self._pm, self.air._pack, m1._gx, m1._gy, m1._zflat,
                                    m2._gx, m2._gy, m2._zflat, m3._gx, m3._gy, m3._zflat)
        o = _fm.unstack(o, shape)
        m_loop = o[8]
        bus["hx_in"]["loop_fan"] = ((m_loop, o[12], o[18]), (o[13], e.Tt13_K, e.Pt13_Pa))
        a_in = bus["hx_in"].pop("pao_air_a")
        bus["hx_in"]["pao_air"] = (a_in, (m_loop, o[14], o[19]))
        bus.update(ipp_speed_demand=o[0], ipp_valve_position=o[1], ipp_pt_flow=o[2],
                   ipp_pt_flow_demand=o[3], ipp_bleed_flow=o[4], ipp_pt_power=o[5],
                   ipp_compressor_power=o[6], ipp_loop_turbine_power=o[7], ipp_loop_flow=m_loop,
                   ipp_loop_pressure_ratio=o[9], ipp_cold_air_temp=o[10],
                   ipp_pt_inlet_pressure=o[17], cabin_cooling=o[11])
        led = bus["ledger"]
        led["gen_turbomachinery"] = o[5]
        led["out_ambient"] = o[15]        # shaft losses, and power the shaft cannot absorb at its floor
        led["stored_ipp"] = o[16]
        return dx.reshape(dx.shape[:1] + shape)

    _pm = None

    def capacitances(self, x, bus):
        c = np.zeros_like(x)
        c[6] = self.cabin_C
        return c
