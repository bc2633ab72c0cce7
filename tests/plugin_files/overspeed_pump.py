"""Test plugin: a map pump whose (deliberately broken) seal model raises above 86 % speed, so a
mission that spools the engines up fails part-way."""
import numpy as np

from ttt_cli.plugins import ModelSpec, hookimpl
from ttt_cli.plugins.builtin import MapPump

PLUGIN_NAME = "test-overspeed-pump"
OVERSPEED = 0.86


class OverspeedPump(MapPump):
    def performance(self, speed_fraction, pressure_ratio, inlet_pressure_Pa, density_kg_m3):
        if np.max(speed_fraction) > OVERSPEED:
            raise ZeroDivisionError("seal leakage fit divides by (0.86 - speed)")
        return super().performance(speed_fraction, pressure_ratio, inlet_pressure_Pa, density_kg_m3)


def make(ctx):
    return OverspeedPump(ctx.maps[ctx.section["map"]], ctx.section["efficiency"])


@hookimpl
def ttt_register_models(register):
    register(ModelSpec("pump", "test.overspeed", make, description="raises above 86 % speed"))
