"""Seabed soil factors (thesis Table 3.1) and the anchor holding force (eq. 3.49).

Honda (1992) holding force with the Inoue and Usui (1993) reduction for the line angle at the
anchor (thesis eq. 3.49 and its multi-component form in 4.3.7):

    P_A = W_A * lambda_a * exp(-0.05 * kappa) + lambda_c * sum(w_i * l_laying,i)

with W_A the anchor's weight in water, kappa the angle (degrees) of the line above the seabed
at the anchor (0 while chain lies on the seabed), w_i the submerged weight per metre of the
laid segments and l_laying,i their laid lengths.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Soil:
    name: str
    lambda_a: float  # anchor grip factor
    lambda_c: float  # line friction factor
    friction_velocity: float = 1.0  # m/s, velocity at which line friction reaches its full value


SOILS: dict[str, Soil] = {
    "sand": Soil("sand", 7.0, 0.75),
    "mud": Soil("mud", 10.0, 1.00),
}
"""Thesis Table 3.1."""


def holding_force(anchor_weight_in_water: float, lambda_a: float, lambda_c: float,
                  kappa_deg: float, laid_weight: float) -> float:
    """Anchor holding force P_A (N), eq. 3.49 with the exp(-0.05 kappa) reduction.

    ``laid_weight`` is sum(w_i * l_laying,i) over the laid part of the line (N).
    """
    return (anchor_weight_in_water * lambda_a * math.exp(-0.05 * max(kappa_deg, 0.0))
            + lambda_c * laid_weight)
