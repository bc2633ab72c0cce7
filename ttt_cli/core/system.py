"""The aircraft as one ODE system: subsystems contribute states to one vector and one right-hand side.

Orchestration in the spirit of pvlib's ModelChain: :class:`AircraftModel` builds the subsystems from
the parameters, lays their states out in one vector and evaluates them in causal order. Each
subsystem works in two phases so no ordering mistake can create an algebraic loop:

1. ``publish(x, bus)``: signals that follow from its own states alone (tank mass, wall temperatures);
2. ``derivatives(t, x, bus)``: d(states)/dt, reading signals published earlier on the ``bus``
   (a dict of SI arrays keyed by channel base name) and publishing its algebraic outputs.

Every array broadcasts over a trailing column axis, so the solver's finite-difference Jacobian and
the output sampling on the whole time grid are single vectorised calls.
"""
from __future__ import annotations

import numpy as np

from .channels import CORE_CHANNELS, TMS_CHANNELS, Channel, hx_channels
from .errors import ModelError, SimulationError
from .faults import FaultMonitor
from .mission import Mission
from .params import Params
from .results import Result
from ..solver.integrate import SolverSettings, integrate
from .system_base import StateSpec, Subsystem
from .tms_params import HX_NAMES  # the exchangers of the architecture, declared with their parameters
from .vehicle import vehicle_forces


class TimeCache:
    """Remembers the value of a function of mission time alone for the last scalar time it saw.

    BDF evaluates the right-hand side several times at one time (Newton iterations, the Jacobian's
    column block), so quantities that depend on time only (flight condition, engine limits, heat-load
    tables) are computed once per distinct time — exactly, no interpolation. Array times (output
    sampling) are computed directly.
    """

    __slots__ = ("fn", "key", "value")

    def __init__(self, fn):
        self.fn = fn
        self.key = None
        self.value = None

    def __call__(self, t):
        if np.ndim(t) != 0:
            return self.fn(t)
        key = float(t)
        if key != self.key:
            self.value = self.fn(key)
            self.key = key
        return self.value


class FlightSubsystem(Subsystem):
    """Environment + AVS: mission schedule, atmosphere, forces, demanded thrust. No states."""

    name = "avs"

    def __init__(self, params: Params):
        m = params.table("Mission")
        self.mission = Mission(m["time"], m["mach"], m["altitude"], params["environment.temp_offset"])
        self.zero_fuel_mass_kg = params["vehicle.zero_fuel_mass"]
        self.aero = dict(wing_area_m2=params["vehicle.wing_area"], cd0=params["vehicle.cd0"],
                         induced_drag_factor=params["vehicle.induced_drag_factor"],
                         drag_rise_mach=params["vehicle.drag_rise_mach"],
                         drag_rise_slope=params["vehicle.drag_rise_slope"])
        self._condition = TimeCache(self.mission.condition)

    def derivatives(self, t, x, bus):
        cond = self._condition(t)
        mass = self.zero_fuel_mass_kg + bus["fuel_mass"]
        lift, drag, demand = vehicle_forces(mass, cond, **self.aero)
        bus.update(flight=cond, altitude=cond.altitude_m, mach=cond.mach, airspeed=cond.airspeed_m_s,
                   ambient_temp=cond.ambient_temp_K, ambient_pressure=cond.ambient_pressure_Pa,
                   aircraft_mass=mass, lift=lift, drag=drag, thrust_demand=demand)
        return x


class PropulsionSubsystem(Subsystem):
    """Identical engines flying one schedule: spool speed and thrust-controller integrator per engine.

    ``model`` is the engine model the spreadsheet names (protocol:
    :class:`ttt_cli.plugins.protocols.EngineModel`); the built-in is the fixed-operating-line turbofan.
    """

    name = "engines"

    def __init__(self, params: Params, model):
        self.model = model
        self.count = int(params["engine.count"])
        self.fuel_ref_kg_s = model.design_fuel_flow_kg_s
        self.states = (
            StateSpec("engine.spool_speed", "-", 1.0, "physical spool speed, fraction of SLS military speed"),
            StateSpec("engine.fuel_integrator", "kg/s", self.fuel_ref_kg_s,
                      "thrust controller integrator (fuel flow of one engine)"),
        )
        self._limits = TimeCache(self._limits_at)
        self._flight = None

    def _limits_at(self, t):
        c = self._flight.condition(t)
        return self.model.limits(c.ambient_temp_K, c.ambient_pressure_Pa, c.mach)

    def initial_state_for(self, flight: FlightSubsystem, fuel_mass_kg: float) -> np.ndarray:
        """Start trimmed: the spool speed whose steady thrust meets the initial demand."""
        cond = flight.mission.condition(np.array([0.0]))
        _, _, demand = vehicle_forces(flight.zero_fuel_mass_kg + fuel_mass_kg, cond, **flight.aero)
        args = (cond.ambient_temp_K, cond.ambient_pressure_Pa, cond.mach)
        lim = self.model.limits(*args)
        speeds = np.linspace(float(np.ravel(lim.idle_speed)[0]), float(np.ravel(lim.max_speed)[0]), 2001)
        st = self.model.state(speeds, *args)
        thrust = st.net_thrust_N
        target = np.clip(demand[0] / self.count, thrust[0], thrust[-1])
        n0 = float(np.interp(target, thrust, speeds))
        wf0 = float(np.interp(n0, speeds, st.fuel_flow_kg_s))
        return np.array([n0, wf0])

    def derivatives(self, t, x, bus):
        n, integ = x[0], x[1]
        c = bus["flight"]
        args = (c.ambient_temp_K, c.ambient_pressure_Pa, c.mach)
        lim = self._limits(t) if self._flight is not None else self.model.limits(*args)
        st = self.model.state(n, *args)
        wf, d_integ = self.model.thrust_controller(bus["thrust_demand"] / self.count, st.net_thrust_N, integ, lim)
        dn = self.model.spool_speed_rate(n, wf, *args, lim.idle_speed, lim.max_speed)
        k = self.count
        bus.update(engine=st, engine_fuel_flow=wf, fuel_flow=k * wf, thrust=k * st.thrust_N,
                   thrust_max=k * np.maximum(lim.max_thrust_N, 0.0), engine_spool_speed=100.0 * n,
                   bleed_pressure=st.Pt3_Pa, bleed_temp=st.Tt3_K, fan_bypass_temp=st.Tt13_K,
                   fan_bypass_pressure=st.Pt13_Pa, fan_bypass_flow=st.bypass_airflow_kg_s,
                   turbine_inlet_temp=st.Tt4_K, fan_bearing_temp=st.fan_bearing_K,
                   compressor_bearing_temp=st.compressor_bearing_K, hpt_bearing_temp=st.hpt_bearing_K,
                   lpt_bearing_temp=st.lpt_bearing_K)
        dx = np.empty((2,) + np.shape(n))  # (cheaper than np.stack)
        dx[0] = dn
        dx[1] = d_integ
        return dx


class EnergyLedger(Subsystem):
    """Adds up the energy flows the subsystems put on ``bus['ledger']`` (W) — no states."""

    name = "ledger"

    def __init__(self, hx_blocks):
        self.hx_blocks = hx_blocks

    def derivatives(self, t, x, bus):
        led = bus["ledger"]
        out = bus["hx_out"]
        fan = out["loop_fan"].heat_to_b_W
        stored_hx = sum(b.count * out[b.key].stored_energy_rate_W for b in self.hx_blocks)
        gen_loads = bus["reps_heat"] + bus["hpeas_heat"]
        generated = gen_loads + led["gen_pumps"] + led["gen_bearings"] + led["gen_turbomachinery"]
        leaving = fan + led["out_burned_fuel"] + led["out_ambient"]
        stored = (led["stored_fuel_tank"] + led["stored_oil"] + led["stored_pao"] + led["stored_ipp"] + stored_hx)
        heat_to_fuel = (out["pao_fuel"].heat_to_b_W + bus["hx_out_count"]["oil_fuel"] * out["oil_fuel"].heat_to_b_W
                        + bus["load_to_fuel"])
        bus.update(heat_to_fan_air=fan, heat_to_fuel=heat_to_fuel, energy_generated=generated,
                   energy_leaving=leaving, energy_stored_rate=stored, energy_residual=generated - leaving - stored,
                   energy_gen_loads=gen_loads, energy_gen_pumps=led["gen_pumps"],
                   energy_gen_bearings=led["gen_bearings"], energy_gen_turbomachinery=led["gen_turbomachinery"],
                   energy_out_fan_air=fan, energy_out_burned_fuel=led["out_burned_fuel"],
                   energy_out_ambient=led["out_ambient"])
        return x


class AircraftModel:
    """Assembles the subsystems named by the parameters into one ODE and runs the mission."""

    def __init__(self, params: Params, models):
        """``models``: what builds the models and fluids the parameters name (a
        :class:`~ttt_cli.plugins.catalog.ModelCatalog`; :func:`ttt_cli.api.build_model` passes the
        process's plugin set). The core never looks plugins up itself."""
        from .tms import (FuelSystem, HeatExchangerBlock, HeatLoads, IntegratedPowerPackage, OilLoop, PaoLoop,
                          pump_maps, turbo_maps)
        factory = models
        self.params = params
        # shared by the plugin models' guards: the time to report a fault at, faults the solver may retry
        self.monitor = FaultMonitor()
        mon = self.monitor
        self.flight = FlightSubsystem(params)
        self.propulsion = PropulsionSubsystem(params, factory.build(params, "engine", monitor=mon))
        self.propulsion._flight = self.flight.mission
        n_eng = self.propulsion.count
        pmaps = pump_maps(params)
        fuel, oil, pao = (factory.fluid(params[k]) for k in ("fuel.fluid", "oil.fluid", "pao.fluid"))
        air = factory.fluid("air")
        pumps = {k: factory.build(params, f"pump.{k}", pmaps, monitor=mon) for k in ("fuel", "oil", "pao")}
        self.fuel = FuelSystem(params, fuel, pumps, n_eng)
        self.oil = OilLoop(params, oil, pumps, n_eng)
        self.pao = PaoLoop(params, pao, pumps)
        self.ipp = IntegratedPowerPackage(params, air, turbo_maps(params))
        init = {"pao_fuel": params["pao.initial_temp"], "oil_fuel": params["fuel.initial_temp"],
                "pao_air": params["pao.initial_temp"], "loop_fan": 320.0}
        counts = {"oil_fuel": n_eng}
        self.hx_blocks = tuple(HeatExchangerBlock(name, factory.build(params, f"hx.{name}", monitor=mon), init[name],
                                                  counts.get(name, 1)) for name in HX_NAMES)
        # derivative phase in causal order; publish phase runs in reverse (exchanger outlets first)
        self.heat_loads = HeatLoads(params)
        self.subsystems: tuple[Subsystem, ...] = ((self.heat_loads, self.flight, self.propulsion, self.fuel,
                                                   self.oil, self.pao, self.ipp) + self.hx_blocks
                                                  + (EnergyLedger(self.hx_blocks),))
        self.channels: tuple[Channel, ...] = CORE_CHANNELS + TMS_CHANNELS + hx_channels(HX_NAMES)
        self.settings = SolverSettings(rtol=params["general.rtol"], atol_scale=params["general.atol_scale"],
                                       max_step_s=params["general.max_step"],
                                       output_step_s=params["general.output_step"])
        self.settle_time_s = params["general.settle_time"]
        self.slices = {}
        i = 0
        for s in self.subsystems:
            self.slices[s.name] = slice(i, i + len(s.states))
            i += len(s.states)
        self.n_states = i
        self._hx_counts = counts
        self._lca_setpoint = params["control.lca.setpoint"]

    @property
    def state_specs(self) -> tuple[StateSpec, ...]:
        return tuple(st for s in self.subsystems for st in s.states)

    def initial_state(self) -> np.ndarray:
        y0 = np.empty(self.n_states)
        for s in self.subsystems:
            y0[self.slices[s.name]] = s.initial_state()
        y0[self.slices["engines"]] = self.propulsion.initial_state_for(self.flight, self.fuel.initial_mass_kg)
        return y0

    def evaluate(self, t, y):
        """(dy/dt, bus of signals) at time(s) t for state(s) y of shape (n,) or (n, k)."""
        self.monitor.t = t
        bus: dict = {"hx_in": {}, "hx_out": {}, "ledger": {}, "hx_out_count": self._hx_counts,
                     "lca_setpoint": self._lca_setpoint}
        xs = [y[self.slices[s.name]] for s in self.subsystems]
        for s, x in zip(reversed(self.subsystems), reversed(xs)):
            s.publish(x, bus)
        dy = np.empty_like(y, dtype=float)
        for s, x in zip(self.subsystems, xs):
            dy[self.slices[s.name]] = s.derivatives(t, x, bus)
        return dy, bus

    def rhs(self, t, y):
        """dy/dt only. The solver's calls (scalar t, y (n,) or (n, k)) go through one compiled kernel
        when every model is a built-in (:class:`~ttt_cli.core.fastrhs.FusedRHS`, same equations);
        anything else through :meth:`evaluate`."""
        fused = self._fused
        if fused is None:
            from .fastrhs import FusedRHS
            fused = self._fused = FusedRHS.build(self) or False
        if (fused is not False and type(y) is np.ndarray and y.ndim in (1, 2) and y.shape[0] == self.n_states
                and np.ndim(t) == 0):
            return fused(t, y)
        return self.evaluate(t, y)[0]

    _fused = None

    def _settled_initial_state(self, scales) -> tuple[np.ndarray, dict]:
        """Trim the thermal systems at the first waypoint: integrate with the flight condition frozen at
        t = 0 and the fuel (mass and bulk temperature, which are inputs) held, for ``settle_time``."""
        y0 = self.initial_state()
        if self.settle_time_s <= 0:
            return y0, {}
        sl = self.slices["fuel"]
        frozen = np.zeros(self.n_states, dtype=bool)
        frozen[sl.start:sl.start + 2] = True

        def fun(t, y):
            dy = self.rhs(0.0 * t, y)
            dy[frozen] = 0.0
            return dy

        settings = SolverSettings(rtol=self.settings.rtol, atol_scale=self.settings.atol_scale,
                                  max_step_s=self.settle_time_s, output_step_s=self.settle_time_s)
        self.monitor.phase = "settle"
        try:
            _, Y, stats = self._integrate(fun, y0, self.settle_time_s, scales, settings, where="settle time")
        except SimulationError as exc:
            exc.partial, exc.t_s = None, 0.0    # settle-time samples are no mission time series
            raise
        finally:
            self.monitor.phase = None
        return Y[:, -1].copy(), stats.as_dict()

    def _integrate(self, fun, y0, t_end, scales, settings, progress=None, where="mission time"):
        """:func:`integrate`, with the plugin models' non-finite outputs held back while the solver may
        still recover (a smaller step), and reported instead of the solver's message when it cannot."""
        names = [st.name for st in self.state_specs]
        mon = self.monitor
        if not mon.active:
            return integrate(fun, y0, t_end, scales, settings, progress, names, where)

        def accepted(t):
            mon.step_accepted()
            if progress is not None:
                progress(t)

        mon.defer = True
        try:
            return integrate(fun, y0, t_end, scales, settings, accepted, names, where, steps_per_call=1)
        except SimulationError as exc:
            fault = mon.pending
            if fault is None or isinstance(exc, ModelError):
                raise
            fault.partial = exc.partial
            raise fault from exc
        finally:
            mon.defer, mon.pending = False, None

    def run(self, progress=None) -> Result:
        t_end = self.flight.mission.duration_s
        scales = self.state_scales()
        t_grid = Y = None
        try:
            y0, settle_stats = self._settled_initial_state(scales)
            cb = None if progress is None else (lambda t: progress(t, t_end))
            t_grid, Y, stats = self._integrate(self.rhs, y0, t_end, scales, self.settings, cb)
            return self.result_from_states(t_grid, Y, {"solver": stats.as_dict(), "settle_solver": settle_stats})
        except SimulationError as exc:
            if exc.result is None:
                try:
                    exc.result = self._partial_result(exc, t_grid, Y)
                except Exception:  # noqa: BLE001 - the partial record must never hide the failure itself
                    pass
            raise

    def state_scales(self) -> np.ndarray:
        return np.array([st.scale for st in self.state_specs])

    def result_from_states(self, t_grid, Y, meta=None) -> Result:
        """Every output channel, the energy ledger and the run warnings for states Y (n, m) at t_grid."""
        ts, dY, bus = self._sample(np.asarray(t_grid, float), np.asarray(Y, float))
        meta = dict(meta or {}, states=[st.name for st in self.state_specs],
                    energy_ledger=self._ledger(t_grid, Y, dY, bus), warnings=self._warnings(ts, bus))
        return Result(ts, self.channels, meta)

    def ode_problem(self):
        """The mission as an :class:`~ttt_cli.solver.problem.ODEProblem` (settled y0, tolerances,
        output grid, a Jacobian on the detected sparsity, and ``result(t, Y)``)."""
        from ..solver.problem import ODEProblem
        scales = self.state_scales()
        y0, _ = self._settled_initial_state(scales)
        t_end = self.flight.mission.duration_s
        step = self.settings.output_step_s
        t_eval = np.arange(int(np.floor(t_end / step + 1e-9)) + 1) * step
        specs = self.state_specs
        return ODEProblem(fun=self.rhs, y0=y0, t_span=(0.0, float(t_end)), t_eval=t_eval,
                          state_names=[st.name for st in specs], state_units=[st.unit for st in specs],
                          rtol=self.settings.rtol, atol=self.settings.atol_scale * scales, scales=scales,
                          result=self.result_from_states)

    def _sample(self, t_grid, Y):
        """The output channels on the grid: (SI columns, dY, bus)."""
        dY, bus = self.evaluate(t_grid, Y)
        data = {"time_s": t_grid}
        for c in self.channels:
            data[c.name("si")] = np.broadcast_to(np.asarray(bus[c.base], float), t_grid.shape).copy()
        return data, dY, bus

    def _partial_result(self, exc: SimulationError, t_grid, Y) -> Result:
        """The run up to the failure, for the run folder: the output channels where they can still be
        computed, else the raw states."""
        if exc.partial is not None:
            t, Yp = exc.partial
        elif t_grid is not None and exc.t_s is not None:     # failed while sampling the finished run
            keep = t_grid < exc.t_s
            t, Yp = t_grid[keep], Y[:, keep]
        elif t_grid is not None:
            t, Yp = t_grid, Y
        else:
            t, Yp = np.empty(0), np.empty((self.n_states, 0))
        specs = self.state_specs
        meta = {"states": [st.name for st in specs], "error": exc.record(), "partial": True, "warnings": []}
        if t.size:
            try:
                return Result(self._sample(t, Yp)[0], self.channels, meta)
            except Exception:   # noqa: BLE001 - the model that failed may fail again here: keep the states
                pass
        cols = {"time_s": t}
        chans = []
        for i, st in enumerate(specs):
            suffix = "" if st.unit == "-" else st.unit.replace("/", "_per_")
            chans.append(Channel(st.name, suffix, suffix, st.description))
            cols[chans[-1].name("si")] = Yp[i]
        return Result(cols, tuple(chans), meta)

    def _ledger(self, t, Y, dY, bus) -> dict:
        """Mission energy totals (MJ) and the closure error; plus the stored energy recomputed from the
        state trajectories (Σ C ΔT) as an independent check of the integration."""
        def total(key):
            return float(np.trapezoid(np.broadcast_to(bus[key], t.shape), t)) / 1e6
        out = {k: total(f"energy_{k}") for k in ("gen_loads", "gen_pumps", "gen_bearings", "gen_turbomachinery",
                                                   "out_fan_air", "out_burned_fuel", "out_ambient")}
        gen, leave, stored = total("energy_generated"), total("energy_leaving"), total("energy_stored_rate")
        closure = (gen - leave - stored) / gen if gen else 0.0
        out.update(generated_MJ=gen, leaving_MJ=leave, stored_change_MJ=stored, closure_error=closure,
                   **self._thermal_storage_check(t, Y, dY, bus))
        return out

    def _thermal_storage_check(self, t, Y, dY, bus) -> dict:
        """Energy stored in the thermal nodes two ways: Σ∫C dT/dt dt from the derivatives, and
        Σ∫C dT from the state trajectory. They agree when the output states follow the equations
        (an independent check of the integration, not of the bookkeeping)."""
        from_rates = from_states = 0.0
        for s in self.subsystems:
            sl = self.slices[s.name]
            x, dx = Y[sl], dY[sl]
            if x.shape[0] == 0:
                continue
            c = np.broadcast_to(np.asarray(s.capacitances(x, bus), float), x.shape)
            from_rates += float(np.trapezoid((c * dx).sum(axis=0), t))
            from_states += float(np.sum(0.5 * (c[:, 1:] + c[:, :-1]) * np.diff(x, axis=1)))
        scale = max(abs(from_rates), abs(from_states), 1.0)
        return {"thermal_stored_from_rates_MJ": from_rates / 1e6, "thermal_stored_from_states_MJ": from_states / 1e6,
                "thermal_storage_mismatch": (from_states - from_rates) / scale}

    def _warnings(self, ts: dict[str, np.ndarray], bus) -> list[str]:
        out = []
        low = ts["fuel_mass_kg"] < 0
        if low.any():
            out.append(f"fuel exhausted at t = {ts['time_s'][np.argmax(low)]:.0f} s: the mission needs more fuel")
        short = ts["thrust_demand_N"] > ts["thrust_max_N"] * 1.001
        if short.any():
            out.append(f"demanded thrust exceeds the maximum available for {int(short.sum())} output samples "
                       f"(first at t = {ts['time_s'][np.argmax(short)]:.0f} s): the schedule is not flyable there")
        if np.any(bus["fuel_pump_shortfall"]):
            out.append("engine fuel pumps deliver less than the engines burn at some times: pump map too small")
        out += self._fluid_range_warnings(ts)
        return out

    def _fluid_range_warnings(self, ts) -> list[str]:
        """Fluid properties clamp outside their fits; say so once per fluid and channel."""
        out = []
        checks = [(self.fuel.fluid, ["fuel_tank_temp_K", "fuel_to_engine_temp_K", "hx_pao_fuel_b_out_temp_K",
                                     "hx_oil_fuel_b_out_temp_K"]),
                  (self.oil.fluid, ["engine_oil_temp_K", "hx_oil_fuel_a_out_temp_K"]),
                  (self.pao.fluid, ["pao_temp_K", "lca_supply_temp_K", "hx_pao_fuel_a_out_temp_K"]),
                  (self.ipp.air, ["hx_loop_fan_a_out_temp_K", "hx_pao_air_b_out_temp_K", "ipp_cold_air_temp_K"])]
        for fluid, cols in checks:
            for c in cols:
                lo, hi = float(ts[c].min()), float(ts[c].max())
                if lo < fluid.t_min_K or hi > fluid.t_max_K:
                    out.append(f"{fluid.name}: {c} spans {lo:.1f}-{hi:.1f} K, outside the property fit "
                               f"{fluid.t_min_K:.0f}-{fluid.t_max_K:.0f} K; properties were clamped there")
        return out

