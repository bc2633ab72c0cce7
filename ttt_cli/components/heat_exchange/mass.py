"""Mass of a counterflow core from its geometry rows: the metal and each stream's fluid hold-up (kg).

The metal that the thermal model holds (``wall_mass``) and the metal the core's geometry needs are
two descriptions of one piece of hardware. The mass counts the larger of them, so neither can be
understated to save mass: a bigger or longer core weighs more once its solid fraction outweighs the
stated wall mass, and a heavier wall weighs more once it outweighs the geometry.
"""
from __future__ import annotations


def core_metal_mass_kg(frontal_area_m2: float, length_m: float, porosity_a: float, porosity_b: float,
                       metal_density_kg_m3: float) -> float:
    """Metal of the core block alone: its solid fraction (1 − σ_a − σ_b) times its volume A_fr L times
    the metal density."""
    return (1.0 - porosity_a - porosity_b) * frontal_area_m2 * length_m * metal_density_kg_m3


def exchanger_metal_mass_kg(wall_mass_kg: float, core_metal_kg: float, header_fraction: float) -> float:
    """Metal of one exchanger: the larger of the thermal model's wall mass and the core's metal with its
    headers, side bars and closure bars (``header_fraction`` of the core's metal on top)."""
    return max(wall_mass_kg, core_metal_kg * (1.0 + header_fraction))


def fluid_holdup_kg(frontal_area_m2: float, length_m: float, porosity: float, density_kg_m3: float) -> float:
    """Fluid held in one stream's passages: its open volume σ A_fr L times the fluid's density."""
    return porosity * frontal_area_m2 * length_m * density_kg_m3
