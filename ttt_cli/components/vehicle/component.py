"""The air vehicle: mass, lift, drag and the thrust that holds the mission schedule."""
from __future__ import annotations

import numpy as np

from ...framework.assembly import Built, Kind

KIND = Kind("vehicle", 3, ("fuel_mass", "mach", "dynamic_pressure", "sin_gamma", "cos_gamma", "acceleration"), (),
            ("mass", "lift", "drag", "thrust_demand"))


class Vehicle:
    name = "vehicle"

    def build(self, inst, params, ctx) -> Built:
        v = params.section("vehicle")
        return Built(KIND, np.array([v["zero_fuel_mass"], v["wing_area"], v["cd0"], v["induced_drag_factor"],
                                     v["drag_rise_mach"], v["drag_rise_slope"], v["lift_off_cl"],
                                     v["rolling_friction"]], dtype=np.float64))


VEHICLE = Vehicle()
