"""Mass of the Integrated Power Package from its rating (kg).

The package is rated by its closed-loop compressor, the machine that absorbs the output of both
turbines on the shaft: its power at the peak-efficiency point of the design-speed line of its map,
with the loop charged to ``ipp.loop_charge_pressure`` and the inlet at the map's reference
temperature (so the corrected flow is the actual flow scaled by the charge pressure).
"""
from __future__ import annotations

import math


def compressor_power_W(corrected_flow_kg_s: float, pressure_ratio: float, efficiency: float,
                       inlet_pressure_Pa: float, inlet_temp_K: float, reference_pressure_Pa: float,
                       reference_temp_K: float, cp_J_kg_K: float, gamma: float) -> float:
    """Compressor shaft power ṁ cp T_in (PR^((γ−1)/γ) − 1) / η, with the actual flow from the corrected
    flow ṁ = ṁ_c δ / √θ (δ = p_in / p_ref, θ = T_in / T_ref)."""
    mdot = corrected_flow_kg_s * (inlet_pressure_Pa / reference_pressure_Pa) / math.sqrt(inlet_temp_K / reference_temp_K)
    return mdot * cp_J_kg_K * inlet_temp_K * (pressure_ratio ** ((gamma - 1.0) / gamma) - 1.0) / efficiency


def ipp_mass_kg(rated_power_W: float, specific_power_W_kg: float) -> float:
    """Package mass (turbomachinery on one shaft, casings, valve, plenums and ducts) from its rated power
    and a power-to-mass figure."""
    return rated_power_W / specific_power_W_kg
