"""Motion response amplitude operators from frequency-domain coefficients (thesis eq. 2.11).

[-omega^2 (M + A) - i omega (B + B_v) + C] X = E   (exp(-i omega t), per unit wave amplitude),

for every frequency and heading. ``B_v`` is an optional additional (viscous) roll damping, given
as a fraction of the critical roll damping 2 sqrt((I44 + A44) C44): potential-flow roll damping
of a ship is small and a resonant roll would otherwise dominate quantities that depend on the
motions (the drift force's radiation part). Works on any dataset in the table format, ours or
Capytaine's.
"""

from __future__ import annotations

import numpy as np


def roll_viscous_damping(M: np.ndarray, A: np.ndarray, C: np.ndarray, ratio: float
                         ) -> np.ndarray:
    """(n_omega,) additional roll damping = ratio x critical, N m s/rad."""
    crit = 2.0 * np.sqrt(np.maximum((M[3, 3] + A[:, 3, 3]) * C[3, 3], 0.0))
    return ratio * crit


def motion_raos(omega: np.ndarray, M: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray,
                E: np.ndarray, roll_damping_ratio: float = 0.0) -> np.ndarray:
    """X (n_omega, n_beta, 6) for A, B (n_omega, 6, 6), C, M (6, 6), E (n_omega, n_beta, 6)."""
    omega = np.asarray(omega, dtype=float)
    Bt = np.array(B, dtype=float, copy=True)
    if roll_damping_ratio:
        Bt[:, 3, 3] += roll_viscous_damping(M, A, C, roll_damping_ratio)
    Z = (-omega[:, None, None] ** 2 * (M[None] + A) - 1j * omega[:, None, None] * Bt
         + C[None].astype(complex))
    X = np.linalg.solve(Z[:, None, :, :], E[..., None])[..., 0]
    return X
