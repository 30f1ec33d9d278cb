"""Independent reference for the half-immersed circle: Ursell's multipole method.

Ursell, F. (1949) "On the heaving motion of a circular cylinder on the surface of a fluid",
Q. J. Mech. Appl. Math. 2, 218-231 (heave), and the antisymmetric counterpart (sway) with a
horizontal wave dipole. The potential is a wave source (heave) or wave dipole (sway) at the centre
of the circle plus wave-free multipoles that satisfy the free-surface condition; their strengths
are fitted to the body condition in least squares. The wave source is evaluated here by direct
numerical quadrature of the principal-value integral of thesis eq. 2.40 (scipy quad with the
Cauchy and Fourier weights), so nothing is shared with moorcosim's Green function code.

Coordinates: z up, free surface z = 0; polar y = r sin(t), z = -r cos(t), t measured from the
downward vertical; time dependence exp(-i omega t).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.integrate import quad


def _pv(f, K: float, y: float, trig: str = "cos") -> float:
    """PV int_0^inf f(k) trig(k y) / (k - K) dk, trig cos or sin (f smooth and decaying like
    e^{k z})."""
    fn = math.cos if trig == "cos" else math.sin
    a = quad(lambda k: f(k) * fn(k * y), 0.0, 2.0 * K, weight="cauchy", wvar=K, limit=200)[0]
    if y > 1e-12:
        b = quad(lambda k: f(k) / (k - K), 2.0 * K, np.inf, weight=trig, wvar=y, limlst=200)[0]
    elif trig == "cos":
        b = quad(lambda k: f(k) / (k - K), 2.0 * K, np.inf, limit=400)[0]
    else:
        b = 0.0  # sin(0) = 0
    return a + b


def wave_source(y: float, z: float, K: float) -> tuple[complex, complex, complex]:
    """Source at the origin (on the free surface): potential and (d/dy, d/dz), eq. 2.40.

    G = -1/pi PV int e^{kz} cos(ky)/(k-K) dk - i e^{Kz} cos(Ky) for exp(-i omega t); the
    Rankine part log(r/r1) vanishes for a source on z = 0.
    """
    ay = abs(y)
    sg = 1.0 if y >= 0 else -1.0
    p = -_pv(lambda k: math.exp(k * z), K, ay) / math.pi
    py = sg * _pv(lambda k: k * math.exp(k * z), K, ay, "sin") / math.pi
    pz = -_pv(lambda k: k * math.exp(k * z), K, ay) / math.pi
    e = math.exp(K * z)
    p += -1j * e * math.cos(K * y)
    py += 1j * K * e * math.sin(K * y)
    pz += -1j * K * e * math.cos(K * y)
    return p, py, pz


def wave_dipole(y: float, z: float, K: float) -> tuple[complex, complex, complex]:
    """d/dy of the wave source (an antisymmetric wave-making singularity) and its gradient."""
    ay = abs(y)
    sg = 1.0 if y >= 0 else -1.0
    # d/dy of -1/pi PV int e^{kz} cos(ky)/(k-K): +1/pi PV int k e^{kz} sin(ky)/(k-K)
    p = sg * _pv(lambda k: k * math.exp(k * z), K, ay, "sin") / math.pi
    pyy = _pv(lambda k: k * k * math.exp(k * z), K, ay) / math.pi
    pyz = sg * _pv(lambda k: k * k * math.exp(k * z), K, ay, "sin") / math.pi
    e = math.exp(K * z)
    p += 1j * K * e * math.sin(K * y)
    pyy += 1j * K * K * e * math.cos(K * y)
    pyz += 1j * K * K * e * math.sin(K * y)
    return p, pyy, pyz


def _multipole(n: int, K: float, r: float, t: float, symmetric: bool
               ) -> tuple[float, float]:
    """Wave-free multipole of order n (Ursell): value and d/dr at (r, t)."""
    if symmetric:  # n even: cos(n t)/r^n + K/(n-1) cos((n-1) t)/r^(n-1)
        v = math.cos(n * t) / r**n + K / (n - 1) * math.cos((n - 1) * t) / r ** (n - 1)
        d = -n * math.cos(n * t) / r ** (n + 1) - K * math.cos((n - 1) * t) / r**n
    else:  # n odd: sin(n t)/r^n + K/(n-1) sin((n-1) t)/r^(n-1)
        v = math.sin(n * t) / r**n + K / (n - 1) * math.sin((n - 1) * t) / r ** (n - 1)
        d = -n * math.sin(n * t) / r ** (n + 1) - K * math.sin((n - 1) * t) / r**n
    return v, d


@lru_cache(maxsize=64)
def semicircle(mode: str, KR: float, n_mult: int = 12, n_col: int = 28
               ) -> tuple[float, float, float]:
    """Heave or sway of a half-immersed circle of radius 1 at K R = KR.

    Returns (mu, nu_near, nu_far): added mass / (rho pi R^2 / 2), damping near field / same /
    omega, and the damping from the wave amplitude at infinity.
    """
    K = KR
    sym = mode == "heave"
    # collocation on the starboard quarter, t in (0, pi/2)
    tc = (np.arange(n_col) + 0.5) / n_col * (math.pi / 2)
    A = np.zeros((n_col, n_mult + 1), dtype=complex)
    rhs = np.zeros(n_col)
    for i, t in enumerate(tc):
        y, z = math.sin(t), -math.cos(t)
        if sym:
            _, sy, sz = wave_source(y, z, K)
            rhs[i] = -math.cos(t)  # n_z on r = 1
        else:
            _, sy, sz = wave_dipole(y, z, K)
            rhs[i] = math.sin(t)  # n_y
        A[i, 0] = sy * math.sin(t) - sz * math.cos(t)  # d/dr
        for m in range(1, n_mult + 1):
            n = 2 * m if sym else 2 * m + 1
            A[i, m] = _multipole(n, K, 1.0, t, sym)[1]
    coef = np.linalg.lstsq(A, rhs.astype(complex), rcond=None)[0]
    # integrate phi n_j over the full contour (twice the starboard quarter), Gauss-Legendre
    xg, wg = np.polynomial.legendre.leggauss(40)
    tq = (xg + 1) * math.pi / 4
    wq = wg * math.pi / 4
    total = 0j
    for t, w in zip(tq, wq, strict=True):
        y, z = math.sin(t), -math.cos(t)
        s = wave_source(y, z, K)[0] if sym else wave_dipole(y, z, K)[0]
        phi = coef[0] * s + sum(coef[m] * _multipole(2 * m if sym else 2 * m + 1, K, 1.0, t,
                                                     sym)[0] for m in range(1, n_mult + 1))
        nj = -math.cos(t) if sym else math.sin(t)
        total += 2 * w * phi * nj
    norm = math.pi / 2
    mu = -np.real(total) / norm
    nu = -np.imag(total) / norm
    # far field: source ~ -i e^{Kz} e^{iK|y|}; dipole ~ d/dy of it = K e^{Kz} e^{iK|y|} sgn(y)
    amp = abs(coef[0]) * (1.0 if sym else K)
    nu_far = amp**2 / norm  # b / omega = rho (|h+|^2 + |h-|^2) / 2 per unit rho
    return float(mu), float(nu), float(nu_far)
