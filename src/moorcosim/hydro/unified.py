"""Three-dimensional interaction for the symmetric modes: zero-speed unified theory.

Strip theory (the NSM) treats every section as if it were part of an infinitely long cylinder;
near the ends and in waves as long as the ship this overestimates the heave-pitch coupling and
misses part of the exciting force (docs/hydro.md, "End effects"). The unified slender-body
theory (Newman 1978; Newman & Sclavounos 1980) corrects the sectional solution with a
homogeneous solution whose amplitude follows from matching with the 3-D far field:

    inner:  phi = phi_p + C(x) (phi_3 - conj(phi_3))       (zero normal velocity on the body)
    outer:  a line of 3-D free-surface sources q(x) on the centreline at z = 0

The outer solution near the axis is q(x) G2 + (A q)(x) e^{Kz} cos(Ky), where A multiplies the
x-Fourier transform of q by the symbol (r -> 0 limit of the transformed 3-D Green function
minus the 2-D one; derivation in docs/hydro.md), with lambda = l / K,

    A(lambda) = i (1 - 1/sqrt(1 - lambda^2)) - log(2/lambda)/pi
                + acosh(1/lambda) / (pi sqrt(1 - lambda^2))            (0 < lambda < 1)
    A(lambda) = i - log(2/lambda)/pi - (pi - acos(1/lambda)) / (pi sqrt(lambda^2 - 1))
                                                                        (lambda > 1),

even in lambda, A(0) = 0. The 2-D far field of the inner solution is
(sigma_p + C (sigma_3 - conj sigma_3)) G2 - 2 i C conj(sigma_3) e^{Kz} cos(Ky) (sigma = the 2-D
Kochin function H^+ of eq. 2.129), so matching gives

    q = sigma_p + C (sigma_3 - conj sigma_3),    C = i (A q) / (2 conj sigma_3),

a linear system along the ship for each symmetric mode (heave: sigma_p = sigma_3; pitch:
sigma_p = -x' sigma_3). The integrable singularity of A at lambda = 1 (waves running along the
ship) is averaged exactly over each discrete wavenumber bin of the FFT.

A line source is a section of zero size: its symbol grows like log(l)/pi without bound, and at a
blunt end (a box barge, a transom), where q jumps, the result depended on where the symbol was
cut off. The sources of a real section sit on its contour. Section by section the line is
therefore replaced by a ring of sources on the equivalent semicircle (radius R, same immersed
area; mirrored in the free surface a full circle, the rigid-lid image the free surface gives
for l >> K). On the ring itself a ring source of x-wavenumber l has the potential
-(q/pi) I0(lR) K0(lR) (Graf's addition theorem averaged over the ring) where the line has
-(q/pi) K0(lr) as r -> 0, so the symbol gains

    dA(l R) = -(1/pi) [I0(|l| R) K0(|l| R) + log(|l| R / 2) + gamma],

zero as l R -> 0 (the line-source limit) and cancelling the log growth as l R -> oo (sources
varying faster than the section is wide make no 2-D far field; the corrected potential then
vanishes: tests/hydro/test_bem_kernels.py). Where the section changes along the hull the
operator takes the radius of the field point (frozen coefficient), symmetrised between field
and source point as the exact ring-ring coupling is; it is Toeplitz where the section is
constant. This is what relieves the potential within about R of a blunt end (docs/hydro.md
compares the sectional added mass along a box barge with Capytaine's). The rigid-lid image
holds for l >> K and the line-source form of A for K R << 1, so beyond the matching range
l R_max <~ MATCHING_CUTOFF the symbol is applied only for l >~ RIGID_LID K
(:func:`correction_window`): for K R_max below about 0.25 that is every l; above, a band
between the two ranges, where neither form holds, stays uncorrected (strip theory), in short
waves all of 1/R_max << l << K.

The source strength q = sigma_p + C (sigma_3 - conj sigma_3) takes the inner solution's 2-D
Kochin function for the outer source. That is matching (R << r << 1/l); for l R >> 1 there is
no overlap region, and for l >> K the outer source of a section is its flux, which the
homogeneous solution (zero normal velocity) does not change. So the feedback of C on q uses
the operator windowed to the matching range (R_max of the largest section), while the
correction potential C = i (A q) / (2 conj sigma_3) uses the symbol above. Fed back at every
l, the equation 1 - w A = 0 resonates for single wavenumbers l >> 1/R (for the box barge
condition numbers above 1e3 at lambda/L 0.265-0.275, peak 1.7e4, spikes in the damping).
Sensitivity to both constants: docs/hydro.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache

import numpy as np
from scipy.special import i0e, k0e

from .green2d import EULER_GAMMA

FINE_POINTS = 257
"""Uniform points along the hull on which the matching equation is solved."""
MATCHING_CUTOFF = 2.0
"""l R_max up to which the matching holds: the feedback of C on q, and the whole symbol where
the rigid-lid condition does not (module docstring)."""
RIGID_LID = 4.0
"""Beyond the matching range the symbol is applied for l >= about RIGID_LID K only, where the
free-surface condition acts as the ring term's rigid lid (module docstring)."""
OVERSAMPLE = 4
"""FFT grid points per fine-grid interval (the hat functions are resolved exactly)."""
PAD = 16.0
"""Length of the periodic FFT domain in ship lengths (no wrap-around of the kernel)."""
PAD_RING = 4.0
"""The same for the ring term: its kernel decays like 0.07 R^2 / |x|^3 (against 64 lengths the
operator differs by < 2e-7 of its self term)."""


def interaction_symbol(lam: np.ndarray) -> np.ndarray:
    """A(lambda) without its singular part S(lambda) (see :func:`singular_antiderivative`)."""
    a = np.abs(np.asarray(lam, dtype=float))
    out = np.empty(a.shape, dtype=complex)
    one = np.abs(a - 1.0) < 1e-12
    small = a < 1e-12
    lo = (a < 1.0) & ~small & ~one
    hi = (a > 1.0) & ~one
    # A - S with S = -i / sqrt(1 - lam^2) (|lam| < 1), -1 / sqrt(lam^2 - 1) (|lam| > 1)
    out[lo] = 1j + (-np.log(2.0 / a[lo]) + np.arccosh(1.0 / a[lo]) / np.sqrt(1.0 - a[lo] ** 2)
                    ) / math.pi
    out[hi] = 1j + (-np.log(2.0 / a[hi]) + np.arccos(1.0 / a[hi]) / np.sqrt(a[hi] ** 2 - 1.0)
                    ) / math.pi
    out[one] = 1j + (1.0 - math.log(2.0)) / math.pi
    out[small] = 1j  # A(0) = 0 = (A - S)(0) + S(0), S(0) = -i
    return out


def singular_antiderivative(lam: np.ndarray) -> np.ndarray:
    """Antiderivative of S(lambda): -i asin(lam) inside, continued by -+acosh(|lam|) outside."""
    x = np.asarray(lam, dtype=float)
    a = np.abs(x)
    s = np.sign(x)
    return np.where(a <= 1.0, -1j * np.arcsin(np.clip(x, -1, 1)),
                    s * (-1j * math.pi / 2 - np.arccosh(np.maximum(a, 1.0))))


def ring_correction(ell: np.ndarray, radius: float) -> np.ndarray:
    """dA(l R) (module docstring): the finite-section part of the symbol, real and even in l."""
    x = np.abs(np.asarray(ell, dtype=float)) * radius
    out = np.zeros(x.shape)
    pos = x > 1e-12
    xp = x[pos]
    out[pos] = -(i0e(xp) * k0e(xp) + np.log(0.5 * xp) + EULER_GAMMA) / math.pi
    return out


def _fft_grid(n: int, h: float, pad: float = PAD
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Wavenumbers l, the FFT of one hat function, the Toeplitz index map and the bin width.

    The periodic domain is ``pad`` hull lengths long (no wrap-around of the kernel); the hat
    functions of the fine grid (spacing h) are sampled OVERSAMPLE times per interval. The
    same for every frequency of a hull: built once (read-only arrays).
    """
    return _fft_grid_cached(n, float(h), float(pad), OVERSAMPLE)


@lru_cache(maxsize=8)
def _fft_grid_cached(n: int, h: float, pad: float, oversample: int
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    L = (n - 1) * h
    d = h / oversample
    nf = 1 << int(math.ceil(math.log2(max(pad * L / d, 16.0))))
    ell = 2.0 * math.pi * np.fft.fftfreq(nf, d=d)
    m = np.arange(nf)
    dist = np.minimum(m, nf - m) * d
    hat = np.clip(1.0 - dist / h, 0.0, None)  # hat centred at index 0 (periodic)
    idx = np.subtract.outer(np.arange(n), np.arange(n)) * oversample % nf
    fhat = np.fft.fft(hat)
    for a in (ell, fhat, idx):
        a.setflags(write=False)
    return ell, fhat, idx, 2.0 * math.pi / (nf * d)


def correction_window(K: float, r_max: float, *, feedback: bool
                      ) -> Callable[[np.ndarray], np.ndarray]:
    """The wavenumber window of the symbol (module docstring), as a function of l.

    feedback: M = exp(-(l R_max / MATCHING_CUTOFF)^8), the matching range only. Otherwise that
    range plus, beyond it, the rigid-lid range l >~ RIGID_LID K: M + (1 - M) (1 - exp(-(l /
    (RIGID_LID K))^8)). For K R_max below about MATCHING_CUTOFF / RIGID_LID / 2 this is 1
    everywhere; above, the band between the two ranges, where neither form holds, is left
    uncorrected (strip theory): its depth is 0.85 at K R_max = 0.46, 0.14 at 0.76, and it is
    the whole band 1/R_max << l << K for K R_max >> 1.
    """
    l_match = MATCHING_CUTOFF / max(r_max, 1e-9)
    l_lid = RIGID_LID * K

    def window(ell: np.ndarray) -> np.ndarray:
        match = np.exp(-((ell / l_match) ** 8))
        if feedback:
            return match
        return match + (1.0 - match) * (1.0 - np.exp(-((ell / l_lid) ** 8)))

    return window


@lru_cache(maxsize=4)
def _ring_spectra(n: int, h: float, radii: tuple[float, ...], pad: float, oversample: int
                  ) -> np.ndarray:
    """(n_radii, nf) FFT of a hat times dA(l R) for each radius (frequency-independent;
    read-only, cached per hull)."""
    ell, fhat, _, _ = _fft_grid_cached(n, float(h), float(pad), oversample)
    out = np.array([fhat * ring_correction(ell, r) for r in radii])
    out.setflags(write=False)
    return out


def _ring_rows(n: int, h: float, radius: np.ndarray,
               window: Callable[[np.ndarray], np.ndarray] | None) -> np.ndarray:
    """The ring term's operator, windowed: (dA_R hat_j)(x_i), symmetrised.

    With the radius of the field point ("frozen coefficient": row i uses R_i for every source
    point) the operator is not symmetric, while the exact coupling of two coaxial rings,
    I0(l r<) K0(l r>), is; the mean of the row-frozen operator and its transpose (column
    radii) restores the reciprocity A35 = A53 (tests/hydro/test_unified.py).
    """
    ell, _, idx, _ = _fft_grid(n, h, PAD_RING)
    uniq, inv = np.unique(np.asarray(radius, dtype=float), return_inverse=True)
    spec = _ring_spectra(n, float(h), tuple(float(r) for r in uniq), PAD_RING, OVERSAMPLE)
    if window is not None:
        spec = spec * window(ell)[None, :]
    kern = np.fft.ifft(spec, axis=1).real
    rows = kern[inv[:, None], idx]
    return 0.5 * (rows + rows.T)


def interaction_matrix(n: int, h: float, K: float, radius: np.ndarray | None = None,
                       window: Callable[[np.ndarray], np.ndarray] | None = None
                       ) -> np.ndarray:
    """T[i, j] = (A hat_j)(x_i) on a uniform grid of n points, spacing h.

    The line-source operator is a convolution, so that part is Toeplitz: one FFT of a single
    hat function gives every entry; the symbol's integrable singularity at |l| = K is averaged
    over each FFT bin. ``radius`` (n,), the equivalent radii at the grid points, adds the
    finite-section term dA (:func:`_ring_rows`); without it the line-source symbol alone is
    used.
    ``window`` (a function of l, e.g. :func:`correction_window`) multiplies the whole symbol.
    """
    ell, fhat, idx, bin_width = _fft_grid(n, h)
    half = 0.5 * bin_width / K
    lam = ell / K
    sym = (singular_antiderivative(lam + half) - singular_antiderivative(lam - half)) \
        / (2.0 * half) + interaction_symbol(lam)
    if window is not None:
        sym = sym * window(ell)
    T = np.fft.ifft(fhat * sym)[idx]
    if radius is not None:
        T = T + _ring_rows(n, h, radius, window)
    return T


def equivalent_radius(area: np.ndarray) -> np.ndarray:
    """Radius of the semicircle with the immersed sectional ``area``: sqrt(2 S / pi)."""
    return np.sqrt(2.0 * np.maximum(np.asarray(area, dtype=float), 0.0) / math.pi)


def matching_matrix(sigma3: np.ndarray, T_feedback: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(M, ok) of the matching system M q = sigma_p, M = I - w T_feedback.

    w = i (sigma_3 / conj sigma_3 - 1) / 2 is the feedback of C on the source strength; it is
    0 where sigma_3 vanishes (``ok`` False: a section of zero size).
    """
    ok = np.abs(sigma3) > 1e-12 * max(float(np.abs(sigma3).max()), 1e-300)
    weight = np.zeros_like(sigma3, dtype=complex)
    weight[ok] = 0.5j * (sigma3[ok] / np.conj(sigma3[ok]) - 1.0)
    return np.eye(len(sigma3)) - weight[:, None] * T_feedback, ok


def interaction_amplitudes(T: np.ndarray, sigma3: np.ndarray, sources: np.ndarray,
                           T_feedback: np.ndarray | None = None) -> np.ndarray:
    """C(x) (n_rhs, n) for the particular far fields ``sources`` (n_rhs, n) (matching).

    q solves :func:`matching_matrix` q = sigma_p, then C = i (T q) / (2 conj sigma_3).
    ``T_feedback`` defaults to T (the matching as Newman and Sclavounos write it).
    """
    M, ok = matching_matrix(sigma3, T if T_feedback is None else T_feedback)
    q = np.linalg.solve(M, sources.T).T  # (n_rhs, n)
    C = np.zeros_like(q)
    Tq = q @ T.T
    C[:, ok] = 0.5j * Tq[:, ok] / np.conj(sigma3[ok])
    return C


def _interp_complex(xf: np.ndarray, x: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Linear interpolation of complex station data (last axis) onto xf."""
    f = np.asarray(f)
    flat = f.reshape(-1, f.shape[-1])
    out = np.array([np.interp(xf, x, r.real) + 1j * np.interp(xf, x, r.imag) for r in flat])
    return out.reshape(f.shape[:-1] + (xf.size,))


def symmetric_interaction(sd, k: float, omega: float, betas: np.ndarray, rho: float,
                          g: float, section_area: np.ndarray) -> dict:
    """Heave and pitch radiation and diffraction with the 3-D interaction (module docstring).

    The exciting force comes from the Haskind relation E_j = -rho g H_j(beta + pi) with the
    corrected potentials (plus :func:`end_face_terms`); its Froude-Krylov part is replaced by the
    exact one by the caller, so only the diffraction part D = E - FK is returned. Station data
    are interpolated linearly onto a uniform grid of FINE_POINTS along the hull
    (the matching amplitudes C have integrable logarithmic peaks at blunt ends).
    ``section_area`` (ns,) is the immersed area of every station (for the equivalent radius).
    Returns the corrected 2x2 (heave, pitch) added mass and damping ``A``, ``B`` (row =
    force), the diffraction force and moment ``D3``, ``D5`` (n_beta,) from the Haskind relation
    with the corrected potentials, ``C`` (2, ns) at the stations, and on the fine grid
    ``x_fine`` the corrected int phi_3 n_z dl of heave, ``heave_section`` (sectional added
    mass -rho Re, damping -rho omega Im of it).
    """
    from .filon import filon_weights

    x = sd.x
    xf = np.linspace(x[0], x[-1], FINE_POINTS)
    h = xf[1] - xf[0]
    sig = _interp_complex(xf, x, sd.sigma3)
    f33 = _interp_complex(xf, x, sd.f33)
    radius = equivalent_radius(np.interp(xf, x, section_area))
    r_max = float(radius.max())
    T = interaction_matrix(FINE_POINTS, h, k, radius,
                           correction_window(k, r_max, feedback=False))
    T_feedback = interaction_matrix(FINE_POINTS, h, k, radius,
                                    correction_window(k, r_max, feedback=True))
    C3, C5 = interaction_amplitudes(T, sig, np.array([sig, -xf * sig]), T_feedback)
    im2 = 2j * np.imag(f33)
    z = {(0, 0): f33 + C3 * im2, (0, 1): -xf * f33 + C5 * im2}
    z[(1, 0)] = -xf * z[(0, 0)]
    z[(1, 1)] = -xf * z[(0, 1)]
    A = np.zeros((2, 2))
    B = np.zeros((2, 2))
    for (i, j), f in z.items():  # i: force (heave, pitch), j: motion
        val = np.trapezoid(f, xf)
        A[i, j] = -rho * val.real
        B[i, j] = -rho * omega * val.imag
    hp = _interp_complex(xf, x, sd.h_phi.T)  # (nb, nf)
    dh = hp - _interp_complex(xf, x, sd.h_phic.T)
    W = filon_weights(xf, k * np.cos(betas))  # (nb, nf)
    D3 = -rho * g * np.sum(W * (-hp - C3[None, :] * dh), axis=1)
    D5 = -rho * g * np.sum(W * (xf[None, :] * hp - C5[None, :] * dh), axis=1)
    cs = np.array([np.interp(x, xf, c.real) + 1j * np.interp(x, xf, c.imag) for c in (C3, C5)])
    f3, f5 = end_face_terms(sd, cs, k, betas)
    D3 += -rho * g * f3
    D5 += -rho * g * f5
    return {"A": A, "B": B, "D3": D3, "D5": D5, "C": cs, "x_fine": xf,
            "heave_section": z[(0, 0)]}


def end_face_terms(sd, C: np.ndarray, k: float, betas: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Haskind terms of blunt end faces (transoms, box ends), which no section represents.

    On a vertical end face at x'_e with normal n_x = +-1 the Kochin integrand of a radiation
    potential is -phi d/dn e = -phi (i k cos(beta) n_x) e (theta = beta + pi). The face's
    potential is estimated from the end section's contour potential (with its interaction
    correction) by radial projection from the waterline centre: the triangle between the centre
    and a contour panel carries that panel's value. Returns the terms of H_3 and H_5 (n_beta,),
    with their x-phase; zero for hulls whose end sections close.
    """
    h3 = np.zeros(len(betas), dtype=complex)
    h5 = np.zeros(len(betas), dtype=complex)
    for idx, nx in ((0, -1.0), (len(sd.x) - 1, 1.0)):
        sol = sd.solutions[idx]
        if sol is None:
            continue
        hc = sol.half
        phi3 = sol.phi[1][:hc.n]
        hom = phi3 - np.conj(phi3)
        p3 = phi3 + C[0, idx] * hom
        p5 = -sd.x[idx] * phi3 + C[1, idx] * hom
        area = 0.5 * np.abs(hc.ay * hc.bz - hc.az * hc.by)  # triangles (0,0)-a-b
        cy = (hc.ay + hc.by) / 3.0
        cz = (hc.az + hc.bz) / 3.0
        s = np.sin(betas)[:, None]
        cb = np.cos(betas)
        e = np.exp(k * cz)[None, :] * 2.0 * np.cos(k * cy[None, :] * s) * area[None, :]
        fac = -1j * k * cb * nx * np.exp(1j * k * sd.x[idx] * cb)
        h3 += fac * (e @ p3)
        h5 += fac * (e @ p5)
    return h3, h5
