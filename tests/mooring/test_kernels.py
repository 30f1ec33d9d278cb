"""Each inverse-mass path of the node equations (eq. 3.16, 3.19-3.21, 3.38), against numpy.

A node's coefficients are g = hist + B (h^2/2 f + k (Q - hist)), a = (h^2/2) B t_i and
b = (h^2/2) B t_{i-1}, with B = Q (Q^T M Q)^-1 Q^T the inverse of
M = m_n I + (m_t - m_n) tau tau^T (+ k on the horizontal directions on the seabed, the
implicit friction) restricted to the node's free directions Q. The kernel has one closed form
per kind of node; each is checked here against that definition, built with numpy.
"""

from __future__ import annotations

import numpy as np
import pytest

from moorcosim.mooring.kernels import _free_node, _inv_mass, _planar_node, _seabed_node

ZBED = -500.0


def _reference_B(mn, mt, tau, Q, k):
    """B = Q (Q^T M Q)^-1 Q^T with M = mn I + (mt - mn) tau tau^T (+ k on horizontal Q)."""
    M = mn * np.eye(3) + (mt - mn) * np.outer(tau, tau)
    S = Q.T @ M @ Q
    horizontal = np.abs(Q[2]) < 1e-15
    S += k * np.diag(horizontal.astype(float))
    return Q @ np.linalg.inv(S) @ Q.T


def _random_node(rng, nn=4):
    tau = rng.normal(size=3)
    tau /= np.linalg.norm(tau)
    TE = rng.normal(size=(nn, 3))
    TE /= np.linalg.norm(TE, axis=1)[:, None]
    mn, mt = rng.uniform(1e3, 1e4, size=2)
    return (tau, TE, mn, mt, rng.normal(size=3) * 1e4, rng.normal(size=(nn, 3)),
            rng.uniform(0.0, 5e3), rng.normal(size=2) * 1e2, 0.5 * rng.uniform(1e-4, 1e-2))


def _check_coefficients(B, c, f, q, TE, HIST, i, A, Bc, G, on_seabed):
    """The kernel's a_i, b_i, g_i against g = hist + B (c f + q), a = c B t_i, b = c B t_{i-1}
    (on the seabed g_z is the seabed itself)."""
    g = HIST[i] + B @ (c * f + np.array([q[0], q[1], 0.0]))
    np.testing.assert_allclose(G[i, :2], g[:2], rtol=1e-10)
    assert G[i, 2] == (ZBED if on_seabed else pytest.approx(g[2], rel=1e-10))
    np.testing.assert_allclose(A[i], c * B @ TE[i], rtol=1e-10, atol=1e-18)
    np.testing.assert_allclose(Bc[i], c * B @ TE[i - 1], rtol=1e-10, atol=1e-18)


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.parametrize("on_seabed", [False, True])
def test_3d_node_matches_the_inverse_mass(seed, on_seabed):
    """A free node (B in closed form) and a node on the seabed (the horizontal block with the
    friction term, by Sherman-Morrison)."""
    rng = np.random.default_rng(seed)
    tau, TE, mn, mt, f, HIST, k, q, c = _random_node(rng)
    i = 2
    A, Bc, G = np.zeros((3, 4, 3))
    if on_seabed:
        _seabed_node(i, False, c, mn, mt, k, tau[0], tau[1], f[0], f[1], q[0], q[1], ZBED, TE,
                     HIST, A, Bc, G)
        B = _reference_B(mn, mt, tau, np.eye(3)[:, :2], k)
    else:
        _free_node(i, False, c, 1.0 / mn, 1.0 / mt, *tau, *f, TE, HIST, A, Bc, G)
        B, q = _reference_B(mn, mt, tau, np.eye(3), 0.0), (0.0, 0.0)
    _check_coefficients(B, c, f, q, TE, HIST, i, A, Bc, G, on_seabed)


@pytest.mark.parametrize("contact", [False, True])
def test_planar_node_matches_the_inverse_mass(contact):
    rng = np.random.default_rng(int(contact))
    for _ in range(10):
        tau, TE, mn, mt, f, HIST, k, q, c = _random_node(rng)
        ang = rng.uniform(0, 2 * np.pi)
        ex, ey = np.cos(ang), np.sin(ang)
        if not contact:
            k, q = 0.0, np.zeros(2)
        Q = np.array([[ex], [ey], [0.0]]) if contact else np.array([[ex, 0], [ey, 0], [0, 1.0]])
        B_ref = _reference_B(mn, mt, tau, Q, k)
        Bm = np.zeros((3, 3))
        _inv_mass(mn, mt, *tau, contact, ex, ey, k, Bm)
        np.testing.assert_allclose(Bm, B_ref, rtol=1e-12, atol=1e-18)
        i = 2
        A, Bc, G = np.zeros((3, 4, 3))
        _planar_node(i, False, c, Bm, *f, q[0], q[1], contact, ZBED, TE, HIST, A, Bc, G)
        _check_coefficients(B_ref, c, f, q, TE, HIST, i, A, Bc, G, on_seabed=contact)


def test_the_ends_have_no_outer_coefficient():
    """The last free node has no element beyond it (a = 0); node 0 none before it (b = 0)."""
    rng = np.random.default_rng(7)
    tau, TE, mn, mt, f, HIST, k, q, c = _random_node(rng)
    A, Bc, G = np.ones((3, 4, 3))
    _free_node(3, True, c, 1.0 / mn, 1.0 / mt, *tau, *f, TE, HIST, A, Bc, G)
    assert np.all(A[3] == 0.0)
    _seabed_node(0, False, c, mn, mt, k, tau[0], tau[1], f[0], f[1], q[0], q[1], ZBED, TE, HIST,
                 A, Bc, G)
    assert np.all(Bc[0] == 0.0)
