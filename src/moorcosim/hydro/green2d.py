"""The 2-D deep-water free-surface Green function and its integrals over straight panels.

Thesis eq. 2.38-2.40 (Kashiwagi's form), written here for the project's time dependence
exp(-i omega t) (the thesis uses exp(+i omega t): only the sign of the imaginary, wave-like
part changes) and z up, free surface z = 0, fluid z < 0:

    G(P; Q) = 1/(2 pi) log(r / r1) + G_F,
    G_F = -1/pi Re[e^W E1(W)] + e^X sin|Y| - i e^X cos Y,

with P = (y, z) the field point, Q = (eta, zeta) the source point, X = K (z + zeta),
Y = K (y - eta), W = X + i |Y| and r, r1 the distances from P to Q and to its image above
the free surface. G satisfies Laplace's equation (nabla^2 G = delta), the free-surface condition
dG/dz = K G on z = 0 and radiates outgoing waves G ~ -i e^X e^{i K |y - eta|}. The principal-value
integral of eq. 2.40 is e^W E1(W) + i pi e^W (derivation in docs/hydro.md).

For the panel integrals the logarithms are split off and integrated analytically:

    G = 1/(2 pi) (log r + log r1) + G_reg,
    G_reg = log(K)/pi - Re[F(W)]/pi + e^X sin|Y| - i e^X cos Y,   F(W) = e^W E1(W) + log W,

where F is continuous at W = 0; G_reg is integrated with Gauss-Legendre points (4, or 2 for
panels far from the field point). Everything here is numba-compiled (``@njit(cache=True)``):
the assembly of the influence matrices is the hot loop of the table generator.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

EULER_GAMMA = 0.57721566490153286061

# 4-point and 2-point Gauss-Legendre rules on [0, 1]
_GL_X = np.array([0.06943184420297371, 0.33000947820757187, 0.6699905217924281,
                  0.9305681557970262])
_GL_W = np.array([0.17392742256872692, 0.3260725774312731, 0.3260725774312731,
                  0.17392742256872692])
_GL2_X = np.array([0.21132486540518713, 0.7886751345948129])
_GL2_W = np.array([0.5, 0.5])
FAR = 4.0
"""Panels farther than FAR panel lengths from the field point use the 2-point rule."""


@njit(cache=True)
def _e1_series_parts(w: complex) -> tuple[complex, complex]:
    """Return (e^w E1(w), F(w) = e^w E1(w) + log w) from the power series of E1.

    E1(w) = -gamma - log w + sum_{n>=1} (-1)^(n+1) w^n / (n n!)   (Abramowitz & Stegun 5.1.11).
    Used for small |w| and near the negative real axis, where the terms do not cancel.
    """
    s = 0j
    term = 1.0 + 0j
    mw = -w
    for n in range(1, 400):
        term = term * mw * (1.0 / n)
        add = -term * (1.0 / n)
        s += add
        a2 = add.real * add.real + add.imag * add.imag
        if a2 <= 1e-34 * (s.real * s.real + s.imag * s.imag) + 1e-300 and n > 3:
            break
    ew = np.exp(w)
    if w == 0:
        return complex(np.inf), complex(-EULER_GAMMA)
    lw = np.log(w)
    eE1 = ew * (-EULER_GAMMA - lw + s)
    F = -EULER_GAMMA * ew + ew * s + (1.0 - ew) * lw
    return eE1, F


@njit(cache=True)
def _e1_cfrac(w: complex) -> complex:
    """e^w E1(w) by the continued fraction 1/(w+1- 1/(w+3- 4/(w+5- ...))) (modified Lentz)."""
    tiny = 1e-300
    b = w + 1.0
    c = 1.0 / tiny + 0j
    d = 1.0 / b
    h = d
    for i in range(1, 2000):
        an = -float(i * i)
        b = b + 2.0
        d = an * d + b
        if abs(d) < tiny:
            d = tiny + 0j
        c = b + an / c
        if abs(c) < tiny:
            c = tiny + 0j
        d = 1.0 / d
        de = c * d
        h = h * de
        if abs(de - 1.0) < 1e-16:
            break
    return h


@njit(cache=True)
def _e1_asymptotic(w: complex) -> complex:
    """e^w E1(w) ~ sum_{n=0}^{15} (-1)^n n! / w^(n+1); error < 16!/|w|^17 < 1e-13 for |w| > 39."""
    inv = 1.0 / w
    term = inv
    s = inv
    for n in range(1, 16):
        term = -term * n * inv
        s += term
    return s


@njit(cache=True)
def _exp_e1_direct(w: complex) -> complex:
    """e^w E1(w) by series, continued fraction or asymptotic series (slow, accurate)."""
    aw = abs(w)
    if aw < 2.0:
        return _e1_series_parts(w)[0]
    if aw > 39.0:
        return _e1_asymptotic(w)
    if w.real < 0.0 and abs(w.imag) < -0.7 * w.real:
        return _e1_series_parts(w)[0]
    return _e1_cfrac(w)


TABLE_STEP = 0.25
TABLE_MAX = 40.0
_NT = int(round(TABLE_MAX / TABLE_STEP)) + 1


@njit(cache=True)
def _build_table() -> np.ndarray:
    t = np.empty((_NT, _NT), dtype=np.complex128)  # [i, j]: w = -i h + i (j h)
    for i in range(_NT):
        for j in range(_NT):
            w = complex(-i * TABLE_STEP, j * TABLE_STEP)
            t[i, j] = _exp_e1_direct(w) if (i > 0 or j > 0) else 0j
    return t


_TABLE = _build_table()


@njit(cache=True)
def _e1_taylor(w: complex) -> complex:
    """e^w E1(w) from the nearest table node w0 by Taylor series (1 <= |w| <= TABLE_MAX).

    f = e^w E1(w) satisfies f' = f - 1/w, so with d = w - w0 the coefficients follow from
    c_n = (c_{n-1} - (-1)^(n-1) / w0^n) / n, exactly.
    """
    i = int(round(-w.real / TABLE_STEP))
    j = int(round(w.imag / TABLE_STEP))
    w0 = complex(-i * TABLE_STEP, j * TABLE_STEP)
    d = w - w0
    c = _TABLE[i, j]
    inv = 1.0 / w0
    p = inv  # (-1)^(n-1) / w0^n for n = 1
    total = c
    dn = 1.0 + 0j
    for n in range(1, 30):
        c = (c - p) / n
        p = -p * inv
        dn = dn * d
        term = c * dn
        total += term
        if term.real * term.real + term.imag * term.imag < 1e-32 * (
                total.real * total.real + total.imag * total.imag):
            break
    return total


@njit(cache=True)
def exp_e1(w: complex) -> tuple[complex, complex]:
    """(e^w E1(w), F(w) = e^w E1(w) + log w) for w in the closed second quadrant.

    On the negative real axis the limit from above (Im w = +0) is returned, which is the
    branch eq. 2.40 needs (W = X + i |Y|). Series for |w| < 1, table + Taylor series up to
    |w| = 39, asymptotic series beyond.
    """
    a2 = w.real * w.real + w.imag * w.imag
    if a2 < 1.0:
        return _e1_series_parts(w)
    if a2 > 39.0**2:
        f = _e1_asymptotic(w)
    elif w.real > 0.0 or w.imag < 0.0:
        f = _exp_e1_direct(w)
    else:
        f = _e1_taylor(w)
    return f, f + np.log(w)


@njit(cache=True)
def green_regular(y: float, z: float, eta: float, zeta: float, K: float
                  ) -> tuple[complex, complex, complex]:
    """G_reg(P; Q) and its gradient with respect to the source point Q = (eta, zeta).

    Returns (G_reg, dG_reg/deta, dG_reg/dzeta); see the module docstring (eq. 2.40).
    """
    X = K * (z + zeta)
    Y = K * (y - eta)
    aY = abs(Y)
    w = complex(X, aY)
    eE1, F = exp_e1(w)
    eX = math.exp(X)
    cY = math.cos(Y)
    sY = math.sin(Y)
    sgn = 1.0 if Y > 0.0 else (-1.0 if Y < 0.0 else 0.0)
    val = (math.log(K) - F.real) / math.pi + eX * math.sin(aY) - 1j * eX * cY
    dzeta = K * (-eE1.real / math.pi + eX * math.sin(aY) - 1j * eX * cY)
    deta = -K * (sgn * (eE1.imag / math.pi + eX * cY) + 1j * eX * sY)
    return val, deta, dzeta


@njit(cache=True)
def _log_segment(py: float, pz: float, ay: float, az: float, ty: float, tz: float,
                 ny: float, nz: float, h: float, on_panel: bool) -> tuple[float, float]:
    """Integrals of log|P - Q| and of d/dn_Q log|P - Q| over the straight segment.

    The segment runs from a along the unit tangent t for a length h; n is the unit normal used
    for the derivative. Closed forms in local coordinates u = (P-a).t, v = (P-a).n.
    ``on_panel``: P is the segment's own midpoint (the principal value of the double layer is 0).
    """
    dy = py - ay
    dz = pz - az
    u = dy * ty + dz * tz
    v = dy * ny + dz * nz
    if on_panel:
        v = 0.0
    s1 = h - u
    s0 = -u
    if v == 0.0:
        f1 = s1 * math.log(abs(s1)) - s1 if s1 != 0.0 else 0.0
        f0 = s0 * math.log(abs(s0)) - s0 if s0 != 0.0 else 0.0
        ilog = f1 - f0
        idn = 0.0
    else:
        f1 = 0.5 * s1 * math.log(s1 * s1 + v * v) - s1 + v * math.atan(s1 / v)
        f0 = 0.5 * s0 * math.log(s0 * s0 + v * v) - s0 + v * math.atan(s0 / v)
        ilog = f1 - f0
        idn = -math.atan2(v * h, v * v - u * (h - u))
    return ilog, idn


@njit(cache=True)
def panel_influence(py: float, pz: float, ay: float, az: float, by: float, bz: float,
                    ny: float, nz: float, K: float, self_panel: bool) -> tuple[complex, complex]:
    """(S, D) = (int G dl_Q, int dG/dn_Q dl_Q) over the straight panel a -> b with normal n.

    The logarithms of r and r1 are integrated in closed form, G_reg with 4 Gauss points.
    ``self_panel``: P is the midpoint of this panel.
    """
    h = math.hypot(by - ay, bz - az)
    ty = (by - ay) / h
    tz = (bz - az) / h
    inv2pi = 0.5 / math.pi
    ilog, idn = _log_segment(py, pz, ay, az, ty, tz, ny, nz, h, self_panel)
    # image of the panel in z = 0: a* = (ay, -az), t* = (ty, -tz), n* = (ny, -nz)
    ilog1, idn1 = _log_segment(py, pz, ay, -az, ty, -tz, ny, -nz, h, False)
    S = complex(inv2pi * (ilog + ilog1))
    D = complex(inv2pi * (idn + idn1))
    far = math.hypot(py - 0.5 * (ay + by), pz - 0.5 * (az + bz)) > FAR * h
    xs = _GL2_X if far else _GL_X
    ws = _GL2_W if far else _GL_W
    for k in range(xs.shape[0]):
        s = xs[k] * h
        qy = ay + s * ty
        qz = az + s * tz
        g, ge, gz = green_regular(py, pz, qy, qz, K)
        wk = ws[k] * h
        S += wk * g
        D += wk * (ge * ny + gz * nz)
    return S, D


@njit(cache=True)
def assemble_symmetric(py: np.ndarray, pz: np.ndarray, self_idx: np.ndarray,
                       ay: np.ndarray, az: np.ndarray, by: np.ndarray, bz: np.ndarray,
                       ny: np.ndarray, nz: np.ndarray, K: float
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Influence matrices of a port/starboard-symmetric section (half contour given).

    For every field point i and half-contour panel j, the panel and its mirror image in y = 0
    (normal (-ny, nz)) are combined with + (symmetric potentials: heave) and - (antisymmetric:
    sway, roll). ``self_idx[i]`` is the panel whose midpoint is point i, or -1 (lid points).
    Returns S_plus, D_plus, S_minus, D_minus, each of shape (n_points, n_panels).
    """
    npt = py.shape[0]
    npn = ay.shape[0]
    Sp = np.empty((npt, npn), dtype=np.complex128)
    Dp = np.empty((npt, npn), dtype=np.complex128)
    Sm = np.empty((npt, npn), dtype=np.complex128)
    Dm = np.empty((npt, npn), dtype=np.complex128)
    for i in range(npt):
        for j in range(npn):
            s1, d1 = panel_influence(py[i], pz[i], ay[j], az[j], by[j], bz[j], ny[j], nz[j],
                                     K, self_idx[i] == j)
            # mirror panel: endpoints (-by, bz) -> (-ay, az) keeps the orientation of the
            # contour; its outward normal is (-ny, nz)
            s2, d2 = panel_influence(py[i], pz[i], -by[j], bz[j], -ay[j], az[j], -ny[j], nz[j],
                                     K, False)
            Sp[i, j] = s1 + s2
            Dp[i, j] = d1 + d2
            Sm[i, j] = s1 - s2
            Dm[i, j] = d1 - d2
    return Sp, Dp, Sm, Dm
