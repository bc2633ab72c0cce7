"""Mass of a pump from its rating: design shaft power over a specific power (kg)."""
from __future__ import annotations


def rated_shaft_power_W(mdot_kg_s: float, pressure_ratio: float, inlet_pressure_Pa: float, density_kg_m3: float,
                        efficiency: float) -> float:
    """Shaft power at the rating point: hydraulic power ṁ Δp / ρ (Δp = p_in (PR − 1), the pump kernel's
    relation) over the efficiency."""
    return mdot_kg_s * inlet_pressure_Pa * (pressure_ratio - 1.0) / density_kg_m3 / efficiency


def pump_mass_kg(shaft_power_W: float, specific_power_W_kg: float) -> float:
    """Pump (with its drive) mass from its rated shaft power and a power-to-mass figure."""
    return shaft_power_W / specific_power_W_kg
