"""Depth-dependent current (thesis eq. 3.7-3.8).

The speed follows the 1/7 power law of eq. 3.7, v(z) = V_c (1 - z_d/D_w)^(1/7) with z_d the
depth below the surface; in the project's earth frame (z up, 0 at the surface) that is
v(z) = V_c ((D_w + z)/D_w)^(1/7). The direction is the one the current comes FROM
(docs/conventions.md), so the water moves toward dir + pi.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def power_law_speed(z: float, depth: float, surface_speed: float) -> float:
    """Current speed at height z (m, z <= 0), eq. 3.7; 0 at and below the seabed."""
    if surface_speed == 0.0:
        return 0.0
    zeta = (depth + z) / depth
    if zeta <= 0.0:
        return 0.0
    if zeta >= 1.0:
        return surface_speed
    return surface_speed * zeta ** (1.0 / 7.0)


def current_velocity(z: float, depth: float, surface_speed: float, dir_from: float) -> np.ndarray:
    """Water velocity vector (m/s, earth frame) at height z; ``dir_from`` in rad (coming from)."""
    s = power_law_speed(z, depth, surface_speed)
    return np.array([-s * math.cos(dir_from), -s * math.sin(dir_from), 0.0])
