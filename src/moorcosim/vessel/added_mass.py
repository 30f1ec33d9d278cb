"""Added masses of the horizontal plane, m_x, m_y, i_zz (eq. 2.99; thesis 2.7: Motora's charts).

The thesis reads Motora's charts (Motora 1959-1960), which it does not reproduce. We use
published regressions instead (sources and cross-checks in docs/vessel.md):

- m_y and i_zz: Clarke, Gedling and Hine (1983), "The application of manoeuvring criteria in
  hull design using linear theory", Trans. RINA 125, regressions of the acceleration
  derivatives (non-dimensional on rho/2 L^3 and rho/2 L^5, T = draught):
      -Y'_vdot = pi (T/L)^2 (1 + 0.16 C_b B/T - 5.1 (B/L)^2)
      -N'_rdot = pi (T/L)^2 (1/12 + 0.017 C_b B/T - 0.33 B/L)
- m_x: the common fit of Motora's surge chart, m_x = m / (pi sqrt(L^3/V) - 14) (V: displaced
  volume), as used in the Japanese MMG literature.
"""

from __future__ import annotations

import math


def clarke_sway_yaw(L: float, B: float, d: float, Cb: float, rho: float
                    ) -> tuple[float, float]:
    """m_y (kg) and i_zz (kg m^2) by Clarke et al. (1983)."""
    base = math.pi * (d / L) ** 2
    yv = base * (1.0 + 0.16 * Cb * B / d - 5.1 * (B / L) ** 2)
    nr = base * (1.0 / 12.0 + 0.017 * Cb * B / d - 0.33 * B / L)
    return 0.5 * rho * L**3 * yv, 0.5 * rho * L**5 * nr


def motora_surge(mass: float, L: float, volume: float) -> float:
    """m_x (kg) from the fit of Motora's chart, m / (pi sqrt(L^3 / V) - 14)."""
    den = math.pi * math.sqrt(L**3 / volume) - 14.0
    if den <= 0.0:
        raise ValueError("the Motora surge fit needs pi sqrt(L^3/V) > 14 (slender hulls)")
    return mass / den
