"""The fuel system (FTMS): tank, exchanger bypass valve and its controller, mixing, recirculation.

The engine pumps (``pump.fuel``, one per engine) and the exchangers are their own instances; the
architecture connects them (see :mod:`ttt_cli.aircraft.architecture`).
"""
from __future__ import annotations

import numpy as np

from ...framework.assembly import Built, Kind, StateSpec
from ..packing import Packer
from . import physics as ph

KIND = Kind("fuel_system", 7, ("pump_flow", "pump_temp", "lca_temp", "exchanger_outlet_temp", "feed_temp",
                                "burn", "load"),
            ("mass", "tank_temp"),
            ("bypass_valve", "exchanger_flow", "mix_temp", "recirc_flow", "pump_flow_total", "pump_shortfall",
             "to_engine_temp", "stored_W", "burned_W"))


class FuelSystem:
    name = "fuel_system"

    def build(self, inst, params, ctx) -> Built:
        fluid = ctx.fluid(params["fuel.fluid"])
        pk = Packer(ph.N_FIXED)
        pk[ph.COUNT] = params["engine.count"]
        pk[ph.SETPOINT] = params["control.lca.setpoint"] + params["control.ftms_bypass.offset"]
        pk[ph.KP] = params["control.ftms_bypass.kp"]
        pk[ph.KI] = params["control.ftms_bypass.ki"]
        pk.block(ph.FLUID, fluid._pack)
        states = (StateSpec("fuel.mass", "kg", 4536.0, "fuel on board"),
                  StateSpec("fuel.tank_temp", "K", 300.0, "bulk fuel temperature (well mixed)"),
                  StateSpec("control.ftms_bypass.integrator", "-", 1.0, "bypass valve controller integrator"))
        y0 = np.array([params["fuel.initial_mass"], params["fuel.initial_temp"], 1.0])
        return Built(KIND, pk.array(), states, y0, energy={"stored_fuel_tank": "stored_W",
                                                          "out_burned_fuel": "burned_W"})


FUEL_SYSTEM = FuelSystem()
