"""The environment ramp (thesis 3.5.1: loads raised gradually over a pre-calculation time).

The thesis does not give the shape; we use the smooth half-cosine 0.5*(1 - cos(pi*t/T_r)),
which starts and ends with zero slope (docs/conventions.md).
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def ramp_factor(t: float, ramp_time: float) -> float:
    """0 at t <= 0, 1 at t >= ramp_time, half-cosine in between (1 at once if ramp_time <= 0)."""
    if ramp_time <= 0.0 or t >= ramp_time:
        return 1.0
    if t <= 0.0:
        return 0.0
    return 0.5 * (1.0 - math.cos(math.pi * t / ramp_time))
