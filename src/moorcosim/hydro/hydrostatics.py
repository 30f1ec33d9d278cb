"""Hydrostatic restoring coefficients of a hull about its centre of gravity (thesis eq. 2.89).

Waterplane and volume integrals are taken over the stations with the trapezoidal rule (the
waterline is piecewise linear between stations, so the waterplane integrals are those of the
lofted hull); the section areas and centroids are exact for the polygonal sections.

About G (x_G, 0, z_G), for a hull floating freely (mass m = rho V, G above B):

    C33 = rho g A_w,   C35 = C53 = -rho g int_Sw (x - x_G) dA,
    C44 = rho g (I_T + V z_B) - m g z_G,   C55 = rho g (I_L + V z_B) - m g z_G,

where I_T = int y^2 dA and I_L = int (x - x_G)^2 dA over the waterplane: C44 = W GM and
C55 = W GM_L as in eq. 2.89 (z up, z_B and z_G from the waterline). This is Capytaine's
``compute_hydrostatic_stiffness`` for rigid-body dofs at equilibrium.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import GRAVITY
from .geometry import Hull


@dataclass(frozen=True)
class Hydrostatics:
    volume: float  # m^3
    centre_of_buoyancy: tuple[float, float, float]
    waterplane_area: float  # m^2
    centre_of_flotation: float  # x, m
    I_T: float  # m^4, transverse second moment of the waterplane about the centreline
    I_L: float  # m^4, longitudinal second moment about x_G
    cog: tuple[float, float, float]
    mass: float
    stiffness: np.ndarray  # 6x6 about G

    @property
    def GM(self) -> float:
        """Transverse metacentric height (m)."""
        return self.I_T / self.volume + self.centre_of_buoyancy[2] - self.cog[2]

    @property
    def GM_L(self) -> float:
        return self.I_L / self.volume + self.centre_of_buoyancy[2] - self.cog[2]


def hydrostatics(hull: Hull, g: float = GRAVITY) -> Hydrostatics:
    """Integrals of the hull's waterplane and volume and the stiffness matrix about G."""
    x = hull.x
    b = np.array([s.half_breadth for s in hull.stations])
    mp = hull.mass_properties()
    xg, _, zg = mp.centre_of_gravity
    aw = np.trapezoid(2.0 * b, x)
    xf = np.trapezoid(2.0 * b * x, x) / aw
    # the waterline is linear between stations: integrate b^3 and b (x - xg)^2 exactly
    it = _piecewise_linear_integral(x, b, lambda bb, xx: 2.0 / 3.0 * bb**3)
    il = _piecewise_linear_integral(x, b, lambda bb, xx: 2.0 * bb * (xx - xg) ** 2)
    m1 = _piecewise_linear_integral(x, b, lambda bb, xx: 2.0 * bb * (xx - xg))
    v = hull.volume
    cb = hull.centre_of_buoyancy
    rho = hull.rho
    C = np.zeros((6, 6))
    C[2, 2] = rho * g * aw
    C[2, 4] = C[4, 2] = -rho * g * m1
    C[3, 3] = rho * g * (it + v * cb[2]) - mp.mass * g * zg
    C[4, 4] = rho * g * (il + v * cb[2]) - mp.mass * g * zg
    return Hydrostatics(v, cb, float(aw), float(xf), float(it), float(il),
                        mp.centre_of_gravity, mp.mass, C)


def _piecewise_linear_integral(x: np.ndarray, b: np.ndarray, f) -> float:
    """int f(b(x), x) dx for b linear between stations (5-point Gauss per interval)."""
    xg, wg = np.polynomial.legendre.leggauss(5)
    total = 0.0
    for x0, x1, b0, b1 in zip(x[:-1], x[1:], b[:-1], b[1:], strict=True):
        t = 0.5 * (xg + 1.0)
        xx = x0 + t * (x1 - x0)
        bb = b0 + t * (b1 - b0)
        total += 0.5 * (x1 - x0) * float(np.sum(wg * f(bb, xx)))
    return total
