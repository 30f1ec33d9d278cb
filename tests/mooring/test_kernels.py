"""The constrained inverse mass matrix of the node equations (eq. 3.16, 3.19-3.21)."""

from __future__ import annotations

import numpy as np
import pytest

from moorcosim.mooring.kernels import _inv_mass


def _reference(mn, mt, tau, Q, k):
    """B = Q (Q^T M Q)^-1 Q^T with M = mn I + (mt - mn) tau tau^T (+ k on horizontal Q)."""
    M = mn * np.eye(3) + (mt - mn) * np.outer(tau, tau)
    S = Q.T @ M @ Q
    horizontal = np.abs(Q[2]) < 1e-15
    S += k * np.diag(horizontal.astype(float))
    return Q @ np.linalg.inv(S) @ Q.T


@pytest.mark.parametrize("mode", [0, 1, 2, 3])
def test_inverse_mass_matches_numpy(mode):
    rng = np.random.default_rng(mode)
    for _ in range(20):
        tau = rng.normal(size=3)
        tau /= np.linalg.norm(tau)
        ang = rng.uniform(0, 2 * np.pi)
        ex, ey = np.cos(ang), np.sin(ang)
        mn, mt = rng.uniform(1e3, 1e4, size=2)
        k = rng.uniform(0, 5e3) if mode in (1, 3) else 0.0
        Q = {0: np.eye(3), 1: np.eye(3)[:, :2], 2: np.array([[ex, 0], [ey, 0], [0, 1.0]]),
             3: np.array([[ex], [ey], [0.0]])}[mode]
        B = np.zeros((3, 3))
        _inv_mass(mn, mt, *tau, mode, ex, ey, k, B)
        np.testing.assert_allclose(B, _reference(mn, mt, tau, Q, k), rtol=1e-12, atol=1e-18)
