"""Physical constants used throughout the project (SI units).

Sources: ../shared/data/thesis-facts.toml ([units], [water], [air]).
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
