"""Physical constants used throughout the project (SI units).

Sources: the thesis (kgf with standard gravity; air density of 3.5.2); sea water and steel
where the thesis states none (standard values, docs/conventions.md).
"""

GRAVITY = 9.80665
"""Standard gravity, m/s^2 (the thesis's kgf -> N factor)."""

RHO_WATER = 1025.0
"""Sea-water density, kg/m^3 (the thesis does not state it; standard sea water)."""

RHO_STEEL = 7850.0
"""Steel density, kg/m^3, for the submerged weight of chain, anchors and clumps."""

RHO_AIR = 0.1296 * GRAVITY
"""Air density at 5 C, kg/m^3 (thesis 3.5.2: 0.1296 kgf s^2/m^4)."""

KGF = GRAVITY
"""One kilogram-force in newtons."""
