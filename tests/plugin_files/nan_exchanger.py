"""Test plugin: the built-in counterflow exchanger, but NaN once stream b enters hotter than 340 K —
in its state derivatives (``test.nan_rates``: the solver cannot go on) or only in the heat it
reports to stream b (``test.nan_heat``: no state depends on it, only the outputs)."""
import numpy as np

from ttt_cli.plugins import ModelSpec, hookimpl
from ttt_cli.plugins.builtin import counterflow_exchanger

PLUGIN_NAME = "test-nan-exchanger"
LIMIT_K = 340.0


class NanWhenHot:
    def __init__(self, base, where):
        self.base, self.where = base, where

    def derivatives(self, x, mdot_a, temp_a_in, mdot_b, temp_b_in, pressure_a=None, pressure_b=None):
        dx, out = self.base.derivatives(x, mdot_a, temp_a_in, mdot_b, temp_b_in, pressure_a, pressure_b)
        hot = np.asarray(temp_b_in) > LIMIT_K
        if np.any(hot):
            if self.where == "rates":
                dx = np.where(hot, np.nan, dx)
            else:
                out = out._replace(heat_to_b_W=np.where(hot, np.nan, out.heat_to_b_W))
        return dx, out

    def __getattr__(self, name):  # states, outlets, capacitances: the built-in's
        return getattr(self.base, name)


@hookimpl
def ttt_register_models(register):
    register(ModelSpec("heat_exchanger", "test.nan_rates", lambda ctx: NanWhenHot(counterflow_exchanger(ctx), "rates"),
                       description="NaN state derivatives above 340 K"))
    register(ModelSpec("heat_exchanger", "test.nan_heat", lambda ctx: NanWhenHot(counterflow_exchanger(ctx), "heat"),
                       description="NaN heat to stream b above 340 K"))
