"""Independent 2-D reference: Rankine-source BEM with an eigenfunction radiation condition.

A method that shares nothing with moorcosim's free-surface Green function: the fluid box
|y| <= Y, -h <= z <= 0 around the section is bounded by the body, the free surface
(d phi/dz = K phi), the bottom (d phi/dz = 0) and two vertical boundaries y = +-Y where the
outgoing-wave (Dirichlet-to-Neumann) condition of the finite-depth eigenfunction expansion
is imposed exactly:

    d phi/d nu = sum_n lambda_n psi_n(z) <phi, psi_n> / <psi_n, psi_n>,
    psi_0 = cosh k_0 (z + h), lambda_0 = i k_0,  K = k_0 tanh(k_0 h),
    psi_n = cos kappa_n (z + h), lambda_n = -kappa_n,  K = -kappa_n tan(kappa_n h).

Green's identity with G = log(r) / (2 pi) on constant panels (closed-form integrals) gives
the potential everywhere on the boundary. The water depth is max(6/K, 40 (b + T)): deep water
for the waves (within e^-12) and for the near field, which the bottom blocks algebraically.
This is the "hybrid" method of Yeung (1975) for 2-D bodies; it has no irregular frequencies.
Converged settings below (checked against Ursell's multipoles for the semicircle to 0.5 %).
exp(-i omega t), z up.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

MATCH_DISTANCE = 4.0
"""Distance from the waterline point to the matching boundaries, in max(T, 1/K)."""
FS_PER_WAVE = 240.0
"""Free-surface panels per wavelength away from the body."""
DEPTH_K = 6.0
"""Water depth times K (deep water to within exp(-2 DEPTH_K))."""
REF_PANEL = 0.0075
"""Panel size on the body / (b + T); the free surface uses the same near the body."""


def _segments(points: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Split the polyline into panels no longer than ``sizes`` (per polyline segment)."""
    out = [points[0]]
    for p, q, h in zip(points[:-1], points[1:], sizes, strict=True):
        n = max(1, int(math.ceil(np.hypot(*(q - p)) / h)))
        for t in np.linspace(0, 1, n + 1)[1:]:
            out.append(p + t * (q - p))
    return np.array(out)


def _graded(a: float, b: float, h0: float, growth: float, hmax: float) -> np.ndarray:
    """Points from a to b (a < b) with spacing h0 at a growing geometrically to hmax."""
    pts = [a]
    h = h0
    while pts[-1] + h < b - 0.5 * h:
        pts.append(pts[-1] + h)
        h = min(h * growth, hmax)
    pts.append(b)
    return np.array(pts)


def _modes(K: float, h: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Wavenumbers k_0 (propagating) and kappa_1..n-1 (evanescent)."""
    k0 = brentq(lambda k: k * math.tanh(k * h) - K, 1e-12, K + 10.0 / h)
    ks = [k0]
    for m in range(1, n):
        lo = (m - 0.5) * math.pi / h + 1e-12
        hi = m * math.pi / h - 1e-12
        ks.append(brentq(lambda k: K + k * math.tan(k * h), lo, hi))
    return np.array([k0]), np.array(ks[1:])


def _log_integrals(P: np.ndarray, A: np.ndarray, B: np.ndarray, nrm: np.ndarray,
                   self_mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """S = int log r dl / 2pi and D = int d/dnu log r dl / 2pi for all points x panels."""
    t = B - A
    L = np.hypot(t[:, 0], t[:, 1])
    t = t / L[:, None]
    d = P[:, None, :] - A[None, :, :]
    u = d[..., 0] * t[None, :, 0] + d[..., 1] * t[None, :, 1]
    v = d[..., 0] * nrm[None, :, 0] + d[..., 1] * nrm[None, :, 1]
    v = np.where(self_mask, 0.0, v)
    s1, s0 = L[None, :] - u, -u

    def F(s: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            r2 = s * s + v * v
            lg = np.where(r2 > 0, 0.5 * s * np.log(np.where(r2 > 0, r2, 1.0)), 0.0)
            at = np.where(v != 0, v * np.arctan(s / np.where(v != 0, v, 1.0)), 0.0)
        return lg - s + at

    S = (F(s1) - F(s0)) / (2 * math.pi)
    D = -np.arctan2(v * L[None, :], v * v - u * (L[None, :] - u)) / (2 * math.pi)
    D = np.where(self_mask, 0.0, D)
    return S, D


def solve(points: np.ndarray, K: float, rho: float = 1025.0, g: float = 9.80665
          ) -> tuple[np.ndarray, np.ndarray]:
    """(a, b): 2x2 added mass and damping per unit length for (sway, heave) of the section.

    ``points``: half section from the keel (y = 0) to the waterline (z = 0), as moorcosim's.
    """
    half = np.asarray(points, dtype=float)
    b = half[-1, 0]
    T = -half[:, 1].min()
    h = max(DEPTH_K / K, 40.0 * (b + T))  # the bottom blocks the near field algebraically
    Y = b + MATCH_DISTANCE * max(T, 1.0 / K)
    lam = 2 * math.pi / K
    hs = min(REF_PANEL * (b + T), lam * REF_PANEL / 1.2)
    # body, from the starboard waterline round the keel to the port waterline
    body = np.vstack([half[::-1], (half * [-1, 1])[1:]])
    body = _segments(body, np.full(len(body) - 1, hs))
    fs_r = np.column_stack([_graded(b, Y, hs, 1.1, lam / FS_PER_WAVE)[::-1], np.zeros(1)
                            .repeat(len(_graded(b, Y, hs, 1.1, lam / FS_PER_WAVE)))])
    zm = -_graded(0.0, h, hs, 1.12, max(lam / FS_PER_WAVE, h / 60))
    right = np.column_stack([np.full(zm.size, Y), zm[::-1]])  # bottom to surface
    bottom = np.column_stack([np.linspace(-Y, Y, 9), np.full(9, -h)])
    left = np.column_stack([np.full(zm.size, -Y), zm])  # surface to bottom
    fs_l = fs_r * [-1, 1]
    pieces = [("bottom", bottom), ("right", right), ("fs", fs_r), ("body", body),
              ("fs", fs_l[::-1]), ("left", left)]
    A, B, kind = [], [], []
    for name, pts in pieces:
        A.append(pts[:-1])
        B.append(pts[1:])
        kind += [name] * (len(pts) - 1)
    A = np.vstack(A)
    B = np.vstack(B)
    kind = np.array(kind)
    t = B - A
    L = np.hypot(t[:, 0], t[:, 1])
    nrm = np.column_stack([t[:, 1], -t[:, 0]]) / L[:, None]  # outward from the fluid
    P = 0.5 * (A + B)
    n = len(P)
    S, D = _log_integrals(P, A, B, nrm, np.eye(n, dtype=bool))
    # unknown phi on all panels; d phi/d nu = M phi + r
    M = np.zeros((n, n), dtype=complex)
    fs = kind == "fs"
    M[fs, fs] = K
    k0, kap = _modes(K, h, int((kind == "right").sum()))
    for side in ("right", "left"):
        idx = np.nonzero(kind == side)[0]
        z = P[idx, 1]
        dz = L[idx]
        psi0 = np.cosh(k0[0] * (z + h)) / math.cosh(k0[0] * h)
        N0 = (h / 2) * (1 + math.sinh(2 * k0[0] * h) / (2 * k0[0] * h)) / math.cosh(k0[0] * h) ** 2
        blk = 1j * k0[0] * np.outer(psi0, psi0 * dz) / N0
        for kk in kap:
            psi = np.cos(kk * (z + h))
            Nn = (h / 2) * (1 + math.sin(2 * kk * h) / (2 * kk * h))
            blk = blk - kk * np.outer(psi, psi * dz) / Nn
        M[np.ix_(idx, idx)] = blk
    # 1/2 phi - D phi = -S (M phi + r)
    Asys = 0.5 * np.eye(n) - D + S @ M
    bidx = kind == "body"
    nb = -nrm[bidx]  # normal out of the body
    yb, zb = P[bidx, 0], P[bidx, 1]
    del yb, zb
    out = np.zeros((2, 2), dtype=complex)
    for j, vn in enumerate((nb[:, 0], nb[:, 1])):
        r = np.zeros(n)
        r[bidx] = -vn  # d phi/d nu = -v_n on the body
        phi = np.linalg.solve(Asys, -S @ r)
        for i, ni in enumerate((nb[:, 0], nb[:, 1])):
            out[i, j] = np.sum(phi[bidx] * ni * L[bidx])
    omega = math.sqrt(K * g)
    return -rho * out.real, -rho * omega * out.imag
