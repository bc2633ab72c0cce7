"""The protocols each model kind follows (defined with the framework, :mod:`ttt_cli.framework.protocols`,
so that the built-in models implement them without importing the plugin machinery)."""
from ..framework.protocols import EngineModel, HeatExchangerModel, HXOutputs, PumpModel, PumpPerformance

__all__ = ["EngineModel", "HeatExchangerModel", "HXOutputs", "PumpModel", "PumpPerformance"]
