"""Radiation memory of the vertical motions: the Cummins equation and its state-space form.

The vessel's heave, roll and pitch q in irregular seas obey the Cummins (1962) equation

    (M + A_inf) q'' + int_0^t K(t - tau) q'(tau) dtau + C q = F(t),

with the retardation (memory) kernels from the radiation damping (Ogilvie 1964)

    K_ij(t) = (2/pi) int_0^inf B_ij(omega) cos(omega t) d omega                      (R1)
    A_ij(omega) = A_inf_ij - (1/omega) int_0^inf K_ij(t) sin(omega t) dt             (R2)
    K^_ij(i omega) = int_0^inf K_ij(t) e^{-i omega t} dt
                   = B_ij(omega) + i omega (A_ij(omega) - A_inf_ij)                   (R3)

(R3 is (R1)-(R2) together; as written by Perez & Fossen 2008, Modeling, Identification and
Control 29(1), 1-19, and Taghipour, Perez & Moan 2008, Ocean Engineering). Equation numbers
of these papers are not cited: they were not checked in this session.

This module, numpy/scipy only and FMI-free, gives

- :func:`retardation_kernels`: (R1) from a tabulated B, extended below and above the table
  (section "Radiation memory (Cummins)" of docs/vessel.md states the extension and its error);
- :func:`infinite_added_mass`: A_inf from (R2) at every tabulated frequency, its mean over the
  well-resolved band and the spread;
- :func:`identify_memory`: a stable continuous-time state-space approximation of each kernel
  that matters, K_ij(t) ~ C_ij exp(A_ij t) B_ij, identified by Hankel-SVD realisation (Kung
  1978; ERA, Juang & Pappa 1985) of the sampled kernel, poles converted exactly to continuous
  time (s = log(lambda) / dt), residues refitted by least squares with int K dt = B(0) = 0 kept,
  the order the smallest that meets the error bound; returned as one block-diagonal MIMO system
  dz/dt = Ar z + Br q', mu = Cr z (:class:`RadiationMemory`);
- :func:`memory_convolution`: the direct convolution int_0^t K(t - tau) q'(tau) dtau
  (trapezoid), the reference the state-space memory is checked against.

Matrices are indexed [equation i, motion j] as ``seakeeping._matrix`` builds them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import sici

from ..errors import InputError
from ..hydro.filon import filon_weights

VERTICAL = ("Heave", "Roll", "Pitch")


def _sorted_table(omega, values, name: str) -> tuple[np.ndarray, np.ndarray]:
    """omega ascending, duplicates dropped; values reordered with it (axis 0)."""
    om = np.asarray(omega, dtype=float).ravel()
    v = np.asarray(values, dtype=float)
    if v.shape[0] != om.size:
        raise InputError(name, v.shape, f"needs {om.size} rows, one per omega")
    if om.size < 2 or not np.all(np.isfinite(om)) or np.any(om <= 0.0):
        raise InputError("omega", om.tolist()[:5], "needs >= 2 finite frequencies > 0 rad/s")
    if not np.all(np.isfinite(v)):
        raise InputError(name, "non-finite entries", "must be finite")
    om_u, idx = np.unique(om, return_index=True)
    return om_u, v[idx]


def _tail_cosine(a: float, t: np.ndarray) -> np.ndarray:
    """int_a^inf (a/omega)^2 cos(omega t) d omega = a cos(a t) - a^2 t (pi/2 - Si(a t)).

    Integration by parts; Si from scipy.special.sici (Abramowitz & Stegun 5.2.1). At t = 0: a.
    """
    si, _ = sici(a * t)
    return a * np.cos(a * t) - a * a * t * (0.5 * math.pi - si)


def retardation_kernels(omega, B, t, tail: bool = True) -> np.ndarray:
    """K(t) = (2/pi) int_0^inf B(omega) cos(omega t) d omega (Ogilvie 1964, (R1)).

    ``omega`` (n,) in any order, ``B`` (n, ...) any trailing shape, ``t`` (m,) >= 0 in s.
    Returns K of shape (m, ...) in B's units per second.

    B is taken piecewise linear in omega between the tabulated frequencies (the table's own
    interpolation rule, thesis 2.7) and integrated against cos(omega t) exactly for that
    interpolant by Filon's method (``moorcosim.hydro.filon``), so no aliasing at any t.
    Outside the table:

    - 0 <= omega < omega_min: B linear from 0 at omega = 0 (the 2-D strip-theory law
      B ~ rho omega b^2 per unit length for omega^2 b / g << 1, and B(0) = 0 of any body in
      deep water); it adds (1/pi) B(omega_min) omega_min to K(0);
    - omega > omega_max (``tail``): B = B(omega_max) (omega_max / omega)^2, the slowest decay a
      relative-degree-1 rational K^(s) has (the structure Perez & Fossen 2008 impose), integrated in
      closed form (:func:`_tail_cosine`); it adds (2/pi) B(omega_max) omega_max to K(0) and
      acts on t < ~ 1 / omega_max only. ``tail=False`` truncates at omega_max.
    """
    om, b = _sorted_table(omega, B, "B")
    tt = np.asarray(t, dtype=float).ravel()
    if np.any(tt < 0.0) or not np.all(np.isfinite(tt)):
        raise InputError("t", tt.tolist()[:5], "times must be finite and >= 0")
    nodes = np.concatenate([[0.0], om])
    vals = np.concatenate([np.zeros((1,) + b.shape[1:]), b]).reshape(nodes.size, -1)
    w = filon_weights(nodes, tt).real  # int f(omega) cos(omega t) d omega = w @ f
    K = w @ vals
    if tail:
        K += _tail_cosine(om[-1], tt)[:, None] * vals[-1][None, :]
    return (2.0 / math.pi) * K.reshape((tt.size,) + b.shape[1:])


@dataclass(frozen=True)
class InfiniteAddedMass:
    """A_inf from Ogilvie's relation (R2): per tabulated omega, the band mean and its spread."""

    value: np.ndarray  # (...) mean of per_omega over the band
    spread: np.ndarray  # (...) standard deviation of per_omega over the band (same units)
    per_omega: np.ndarray  # (n_omega, ...) A(omega) + (1/omega) int K sin(omega t) dt
    omega: np.ndarray  # (n_omega,) ascending
    band: tuple[float, float]  # rad/s, the well-resolved frequencies averaged


def infinite_added_mass(omega, A, K, t, band: tuple[float, float] | None = None
                        ) -> InfiniteAddedMass:
    """A_inf(omega) = A(omega) + (1/omega) int_0^T K(t) sin(omega t) dt (Ogilvie 1964, (R2)).

    ``omega`` (n,) any order, ``A`` (n, ...), ``K`` (m, ...) sampled at ``t`` (m,) from 0 to T
    (increasing; uniform not required). K is taken piecewise linear in t and integrated against
    sin(omega t) exactly for it (Filon, ``moorcosim.hydro.filon``); K beyond T is taken as 0.

    The mean is over ``band`` (default [2 omega_min, omega_max]): below 2 omega_min the
    unknown B under the table (section "Radiation memory (Cummins)" of docs/vessel.md) moves
    A(omega) - A_inf by up to a quarter of what it does at omega_min (the Hilbert transform of
    a low-frequency error decays as (omega_min / omega)^2). The spread over the band measures
    how far the tabulated A and B obey the Kramers-Kronig relation behind (R2).
    """
    om, a = _sorted_table(omega, A, "A")
    tt = np.asarray(t, dtype=float).ravel()
    k = np.asarray(K, dtype=float)
    if k.shape[0] != tt.size or k.shape[1:] != a.shape[1:]:
        raise InputError("K", k.shape, f"needs shape ({tt.size},) + {a.shape[1:]}")
    if tt[0] != 0.0 or np.any(np.diff(tt) <= 0.0):
        raise InputError("t", tt.tolist()[:3], "must start at 0 and increase")
    w = filon_weights(tt, om).imag  # (n_omega, m): int K sin(omega t) dt = w @ K
    sine = (w @ k.reshape(tt.size, -1)).reshape(a.shape)
    per = a + sine / om.reshape((-1,) + (1,) * (a.ndim - 1))
    lo, hi = band if band is not None else (2.0 * om[0], om[-1])
    sel = (om >= lo - 1e-12) & (om <= hi + 1e-12)
    if not np.any(sel):
        raise InputError("band", band, f"holds no tabulated frequency ({om[0]:.4g}-{om[-1]:.4g})")
    return InfiniteAddedMass(per[sel].mean(axis=0), per[sel].std(axis=0), per, om,
                             (float(lo), float(hi)))


@dataclass(frozen=True)
class KernelFit:
    """One kernel's state space K(t) ~ C exp(A t) B (real modal form) and its fit error."""

    A: np.ndarray  # (r, r): 1x1 blocks [s] and 2x2 blocks [[sig, w], [-w, sig]]
    B: np.ndarray  # (r,)
    C: np.ndarray  # (r,)
    order: int
    error: float  # relative L2 error of K over the record


def _era_poles(h: np.ndarray, order: int, dt: float) -> np.ndarray:
    """Continuous-time poles of an order-r Hankel-SVD realisation of h_k = K(k dt).

    Kung (1978) / ERA (Juang & Pappa 1985): H0 = [h_{i+j}], H1 = [h_{i+j+1}], H0 = U S V^T,
    A_d = S_r^{-1/2} U_r^T H1 V_r S_r^{-1/2}; h_k = C A_d^k B. The poles are converted exactly,
    s = log(lambda) / dt (the principal logarithm; exp(A_c dt) = A_d), and made stable by
    reflection, s -> -|Re s| + i Im s (the usual remedy, e.g. Perez & Fossen 2008). A real negative
    lambda (no continuous-time counterpart) gives the real pole log|lambda| / dt.
    """
    p = (h.size - 1) // 2
    H0 = np.array([h[i:i + p] for i in range(p)])
    H1 = np.array([h[i + 1:i + 1 + p] for i in range(p)])
    U, S, Vt = np.linalg.svd(H0)
    r = min(order, p)
    si = 1.0 / np.sqrt(S[:r])
    Ad = (si[:, None] * (U[:, :r].T @ H1 @ Vt[:r].T)) * si[None, :]
    lam = np.linalg.eigvals(Ad).astype(complex)
    s = np.log(lam) / dt
    neg = (np.abs(lam.imag) < 1e-12 * np.abs(lam)) & (lam.real < 0.0)
    s[neg] = np.log(np.abs(lam[neg])) / dt
    floor = 1e-3 / (h.size * dt)  # keeps a pole off the imaginary axis
    return np.minimum(-np.abs(s.real), -floor) + 1j * s.imag


def _modal_form(poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real block-diagonal (A, B) with one 1x1 block per real pole and one 2x2 per pair.

    For a pair sig +- i w: A = [[sig, w], [-w, sig]], B = (1, 0), so exp(A t) B =
    e^{sig t} (cos w t, -sin w t) and K = C exp(A t) B is linear in C.
    """
    tol = 1e-9 * max(1.0, float(np.max(np.abs(poles))))
    real = sorted(p.real for p in poles if abs(p.imag) <= tol)
    pairs = sorted((p for p in poles if p.imag > tol), key=lambda p: p.imag)
    r = len(real) + 2 * len(pairs)
    A = np.zeros((r, r))
    B = np.zeros(r)
    k = 0
    for s in real:
        A[k, k], B[k] = s, 1.0
        k += 1
    for p in pairs:
        A[k:k + 2, k:k + 2] = [[p.real, p.imag], [-p.imag, p.real]]
        B[k] = 1.0
        k += 2
    return A, B


def _impulse_basis(A: np.ndarray, B: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Columns exp(A t) B, evaluated block by block in closed form: (m, r)."""
    r = B.size
    Phi = np.zeros((t.size, r))
    k = 0
    while k < r:
        sig = A[k, k]
        if k + 1 < r and A[k, k + 1] != 0.0:
            w = A[k, k + 1]
            Phi[:, k] = np.exp(sig * t) * np.cos(w * t)
            Phi[:, k + 1] = -np.exp(sig * t) * np.sin(w * t)
            k += 2
        else:
            Phi[:, k] = np.exp(sig * t)
            k += 1
    return Phi


def fit_kernel(t: np.ndarray, K: np.ndarray, order: int, dt: float, zero_dc: bool = True
               ) -> KernelFit:
    """State space of one sampled kernel K(t) (``t`` uniform from 0, step dividing ``dt``).

    Poles from :func:`_era_poles` on K sampled every ``dt``; then the output vector C by least
    squares against K at every given t (the input vector B is fixed by the modal form), with,
    if ``zero_dc``, the constraint int_0^inf C exp(A t) B dt = -C A^{-1} B = 0, i.e. the fitted
    B(0) = 0 as the kernel's (one of the properties of K^ listed by Perez & Fossen 2008). The
    error is ||K_fit - K||_2 / ||K||_2 over the given record.
    """
    t = np.asarray(t, dtype=float)
    K = np.asarray(K, dtype=float)
    step = max(1, int(round(dt / (t[1] - t[0]))))
    scale = float(np.max(np.abs(K)))
    if scale == 0.0:
        return KernelFit(np.zeros((0, 0)), np.zeros(0), np.zeros(0), 0, 0.0)
    k = K / scale
    A, B = _modal_form(_era_poles(k[::step], order, dt))
    Phi = _impulse_basis(A, B, t)
    if zero_dc and B.size > 1:
        g = -np.linalg.solve(A, B)  # int_0^inf exp(A t) B dt
        null = np.linalg.svd(g[None, :])[2][1:].T  # (r, r - 1): g . c = 0
        y = np.linalg.lstsq(Phi @ null, k, rcond=None)[0]
        c = null @ y
    else:
        c = np.linalg.lstsq(Phi, k, rcond=None)[0]
    err = float(np.linalg.norm(Phi @ c - k) / np.linalg.norm(k))
    return KernelFit(A, B, c * scale, B.size, err)


def smallest_fit(t: np.ndarray, K: np.ndarray, dt: float, tolerance: float,
                 max_order: int = 24) -> KernelFit:
    """The :func:`fit_kernel` of the smallest order (from 2) whose error is <= ``tolerance``;
    an InputError if none up to ``max_order`` is."""
    best = None
    for order in range(2, max_order + 1):
        fit = fit_kernel(t, K, order, dt)
        if fit.error <= tolerance:
            return fit
        if best is None or fit.error < best.error:
            best = fit
    raise InputError("tolerance", tolerance, f"not met up to order {max_order} (best error "
                     f"{best.error:.3g} at order {best.order}); raise max_order or the tolerance")


@dataclass(frozen=True)
class RadiationMemory:
    """The Cummins memory of ``dofs`` as one block-diagonal MIMO state space (float64):

        dz/dt = Ar z + Br q',   mu = Cr z ~ int_0^t K(t - tau) q'(tau) dtau,

    one block per fitted kernel (i, j) (equation i, motion j): its input is q'_j (column j of
    Br), its output adds to mu_i (row i of Cr). ``orders`` and ``errors`` (relative L2 of K
    over [0, t_max]) are keyed by (equation dof, motion dof) names.
    """

    dofs: tuple[str, ...]
    A_inf: np.ndarray  # (3, 3) Ogilvie, band mean
    A_inf_spread: np.ndarray  # (3, 3) standard deviation over the band
    Ar: np.ndarray  # (n, n)
    Br: np.ndarray  # (n, 3)
    Cr: np.ndarray  # (3, n)
    orders: dict[tuple[str, str], int]
    errors: dict[tuple[str, str], float]
    dt: float  # s, the kernel sample step of the realisation
    t_max: float  # s, the record the kernels were fitted over
    tolerance: float
    fit: str = "time"  # "frequency": C and A_inf refitted to the table (refit_to_table)


def _arrays(ds_or_arrays, dofs: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(omega, A, B) from a table dataset (``read_tables``) or a tuple of arrays."""
    if isinstance(ds_or_arrays, tuple | list):
        omega, A, B = (np.asarray(x, dtype=float) for x in ds_or_arrays)
        n = len(dofs)
        if A.shape != (omega.size, n, n) or B.shape != A.shape:
            raise InputError("A, B", (A.shape, B.shape), f"need shape ({omega.size}, {n}, {n})")
        return omega, A, B
    from .seakeeping import _matrix

    for name in ("added_mass", "radiation_damping"):
        if name not in ds_or_arrays:
            raise InputError("table_file", name, "the table lacks this variable "
                                                 "(docs/tables-format.md)")
    omega = np.asarray(ds_or_arrays["omega"].values, dtype=float)
    return (omega, _matrix(ds_or_arrays["added_mass"], None, dofs),
            _matrix(ds_or_arrays["radiation_damping"], None, dofs))


def _assemble(fits: dict[tuple[int, int], KernelFit], n: int
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Block-diagonal (Ar, Br, Cr) of the per-kernel fits."""
    size = sum(f.order for f in fits.values())
    Ar, Br, Cr = np.zeros((size, size)), np.zeros((size, n)), np.zeros((n, size))
    k = 0
    for (i, j), f in fits.items():
        r = f.order
        Ar[k:k + r, k:k + r] = f.A
        Br[k:k + r, j] = f.B
        Cr[i, k:k + r] = f.C
        k += r
    return Ar, Br, Cr


FLOOR = 0.05
"""Least weight of a table frequency in :func:`refit_to_table`, relative to the largest: no
band of the table is left out of the fit (where the impedance weight is small the fit
would otherwise be free to turn the damping negative)."""
OUTSIDE = 1.0
"""Weight of the damping rows outside the table in :func:`refit_to_table`, relative to the
weight at the nearer end of the table."""


def extended_damping(omega: np.ndarray, B: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """B on ``grid`` (rad/s) as :func:`retardation_kernels` extends it: linear in the table
    (omega ascending), linear to 0 at omega = 0 below it, B(omega_max) (omega_max /
    omega)^2 above it."""
    w = np.asarray(grid, dtype=float)
    out = np.interp(w, omega, B)
    low = w < omega[0]
    out[low] = B[0] * w[low] / omega[0]
    high = w > omega[-1]
    out[high] = B[-1] * (omega[-1] / w[high]) ** 2
    return out


def refit_to_table(fit: KernelFit, omega: np.ndarray, A: np.ndarray, B: np.ndarray,
                   weight: np.ndarray | None = None) -> tuple[KernelFit, float]:
    """The output vector C of a fitted kernel (its poles kept) and A_inf, fitted together
    to the table's frequency response: C (i w I - A_f)^-1 B_f + i w A_inf = B(w) + i w A(w)
    by least squares (Perez & Fossen 2008's frequency-domain identification, the poles from
    the time domain), with K^(0) = 0 kept. The real part (damping) is fitted also below and
    above the table, to the same extension of B as :func:`retardation_kernels` uses
    (:func:`extended_damping`), so that the fit stays passive (B >= 0) and close to the
    kernel of B where the table says nothing; the imaginary part (added mass) only over
    the table.

    Why: a strip-theory table's A(w) and B(w) need not obey Ogilvie's relation (Kramers-
    Kronig) over a finite range with B extended outside it (docs/vessel.md 12); the kernel of
    B alone then gives a time-domain response off the frequency-domain RAO near resonance
    (measured on ESSO OSAKA: heave 5 to 17 % at 11-17 s). ``weight`` (per table frequency,
    optional) weighs the misfit: ``identify_memory`` gives w / |Z(w)|, Z the table's
    impedance -w^2 (M + A) - i w B + C, so that the fit is closest where the response is
    most sensitive to it (near the natural periods); outside the table the damping rows
    take the weight at the nearer end of the table. Returns the refitted kernel (its
    ``error`` the weighted relative misfit over the table) and A_inf."""
    w = np.asarray(omega, dtype=float)
    wt = np.ones(w.size) if weight is None else np.asarray(weight, dtype=float)
    wt = np.maximum(wt, FLOOR * wt.max())
    below = np.linspace(0.1, 1.0, 10, endpoint=False) * w[0]
    above = w[-1] * np.linspace(1.0, 3.0, 11)[1:]
    w_re = np.concatenate([below, w, above])
    wt_re = np.concatenate([np.full(below.size, OUTSIDE * wt[0]), wt,
                            np.full(above.size, OUTSIDE * wt[-1])])
    eye = np.eye(fit.order)

    def basis(x):
        return np.array([np.linalg.solve(1j * v * eye - fit.A, fit.B) for v in x])

    V_re, V_im = basis(w_re).real, basis(w).imag
    scale = float(np.max(np.abs(B * wt))) or 1.0
    M = np.vstack([np.column_stack([V_re, np.zeros(w_re.size)]) * wt_re[:, None],
                   np.column_stack([V_im, w]) * wt[:, None]]) / scale
    y = np.concatenate([extended_damping(w, B, w_re) * wt_re, w * A * wt]) / scale
    g = np.append(-np.linalg.solve(fit.A, fit.B), 0.0)  # K^(0) = C g = 0
    null = np.linalg.svd(g[None, :])[2][1:].T
    x = null @ np.linalg.lstsq(M @ null, y, rcond=None)[0]
    c, a_inf = x[:-1], float(x[-1])
    err = float(np.linalg.norm(M @ x - y) / np.linalg.norm(y))
    return KernelFit(fit.A, fit.B, c, fit.order, err), a_inf


CONSISTENT_SPREAD = 0.0075
"""``identify_memory(fit="auto")``: a table whose Ogilvie A_inf spreads (standard deviation
over the band) by at most this share of A_inf in every fitted diagonal term counts as
Kramers-Kronig consistent. Measured (heave, roll, pitch): the Capytaine table of the ESSO
OSAKA hull 0.48, 0.05, 0.31 %; the shipped strip-theory tables 1.72, 0.23, 5.24 % (default)
and 0.95, 0.23, 1.00 % (thesis variant): 0.75 % lies between them with a margin of 1.3-1.5
on both sides (docs/waves.md 7.2)."""


def identify_memory(ds_or_arrays, dofs: tuple[str, ...] = VERTICAL, tolerance: float = 0.01,
                    dt: float = 0.25, t_max: float = 60.0, coupling_threshold: float = 0.01,
                    max_order: int = 24, fit: str = "time", rigid_mass: np.ndarray | None = None,
                    stiffness: np.ndarray | None = None, extra_order: int = 4
                    ) -> RadiationMemory:
    """A_inf and the state-space radiation memory of ``dofs`` from a table (section
    "Radiation memory (Cummins)" of docs/vessel.md).

    ``ds_or_arrays``: a table dataset (``moorcosim.hydro.tables.read_tables``) or
    (omega (n,), A (n, 3, 3), B (n, 3, 3)) indexed [omega, equation i, motion j]. K_ij by
    :func:`retardation_kernels` on [0, t_max] every dt / 5; A_inf by
    :func:`infinite_added_mass` with K on [0, 4 t_max] every 0.02 s. A kernel is fitted when
    max|K_ij| >= coupling_threshold sqrt(max|K_ii| max|K_jj|) (the others, e.g. heave-roll of
    a symmetric hull, are left out), each by :func:`smallest_fit` to ``tolerance``.

    ``fit = "frequency"``: then each fitted kernel's poles are taken again at ``extra_order``
    more, and its output vector and A_inf_ij refitted to the table's A and B
    (:func:`refit_to_table`), weighted by w / |Z| when ``rigid_mass`` and ``stiffness`` (3 x
    3, [equation, motion]) give the impedance.

    ``fit = "auto"`` (the vessel's, docs/waves.md 7.2): "time" when the table's A and B obey
    the Kramers-Kronig relation, i.e. when the Ogilvie estimate of A_inf spreads over the
    band by at most CONSISTENT_SPREAD of A_inf in every fitted diagonal term (a 3-D panel
    code's table: the kernel of B alone then reproduces A), else "frequency" (a strip-theory
    table). The chosen fit is the result's ``fit``.
    """
    dofs = tuple(dofs)
    omega, A, B = _arrays(ds_or_arrays, dofs)
    if not 0.0 < tolerance < 1.0 or not 0.0 < dt <= t_max / 20:
        raise InputError("tolerance, dt", (tolerance, dt), "need 0 < tolerance < 1 and "
                         "0 < dt <= t_max / 20")
    t_long = np.arange(0.0, 4.0 * t_max + 1e-9, 0.02)
    a_inf = infinite_added_mass(omega, A, retardation_kernels(omega, B, t_long), t_long)
    t = np.arange(0.0, t_max + 1e-9, dt / 5.0)
    K = retardation_kernels(omega, B, t)
    peak = np.max(np.abs(K), axis=0)
    n = len(dofs)
    fits: dict[tuple[int, int], KernelFit] = {}
    for i in range(n):
        for j in range(n):
            ref = math.sqrt(peak[i, i] * peak[j, j])
            if peak[i, j] > 0.0 and peak[i, j] >= coupling_threshold * ref:
                fits[(i, j)] = smallest_fit(t, K[:, i, j], dt, tolerance, max_order)
    a_inf_value = a_inf.value.copy()
    if fit == "auto":
        fit = "time" if all(a_inf.spread[i, i] <= CONSISTENT_SPREAD * abs(a_inf.value[i, i])
                            for (i, j) in fits if i == j) else "frequency"
    if fit == "frequency":
        order = np.argsort(omega)
        w = omega[order]
        impedance = None
        if rigid_mass is not None and stiffness is not None:
            impedance = [np.abs(-w**2 * (rigid_mass[i, i] + A[order, i, i])
                                - 1j * w * B[order, i, i] + stiffness[i, i]) for i in range(n)]
        for (i, j), f in list(fits.items()):
            richer = fit_kernel(t, K[:, i, j], min(f.order + extra_order, max_order), dt)
            weight = None if impedance is None else w / np.sqrt(impedance[i] * impedance[j])
            fits[(i, j)], a_inf_value[i, j] = refit_to_table(richer, w, A[order, i, j],
                                                             B[order, i, j], weight)
    elif fit != "time":
        raise InputError("fit", fit, "must be 'time' (the kernel of B), 'frequency' "
                                     "(refitted to the table's A and B) or 'auto'")
    Ar, Br, Cr = _assemble(fits, n)
    names = {(dofs[i], dofs[j]): f for (i, j), f in fits.items()}
    return RadiationMemory(dofs, a_inf_value, a_inf.spread, Ar, Br, Cr,
                           {k: f.order for k, f in names.items()},
                           {k: f.error for k, f in names.items()}, float(dt), float(t_max),
                           float(tolerance), fit)


def frequency_response(memory: RadiationMemory, omega) -> np.ndarray:
    """K^(i omega) = Cr (i omega I - Ar)^{-1} Br of the state space, (n_omega, 3, 3) complex;
    compare with B(omega) + i omega (A(omega) - A_inf) (R3)."""
    om = np.asarray(omega, dtype=float).ravel()
    eye = np.eye(memory.Ar.shape[0])
    return np.array([memory.Cr @ np.linalg.solve(1j * w * eye - memory.Ar, memory.Br)
                     for w in om])


def memory_convolution(K, t, qdot) -> np.ndarray:
    """mu(t_n) = int_0^{t_n} K(t_n - tau) q'(tau) dtau by the trapezoid rule on a uniform grid.

    ``t`` (m,) uniform from 0; ``K`` (m,) with ``qdot`` (m,) -> (m,), or K (m, p, q) with
    qdot (m, q) -> (m, p). mu_n = h (sum_{k=0}^n K_{n-k} q'_k - (K_n q'_0 + K_0 q'_n) / 2).
    """
    tt = np.asarray(t, dtype=float).ravel()
    h = tt[1] - tt[0]
    if tt[0] != 0.0 or not np.allclose(np.diff(tt), h, rtol=1e-9, atol=0.0):
        raise InputError("t", tt.tolist()[:3], "must be uniform and start at 0")
    K = np.asarray(K, dtype=float)
    q = np.asarray(qdot, dtype=float)
    if K.ndim == 1:
        full = np.convolve(K, q)[: tt.size]
        return h * (full - 0.5 * (K * q[0] + K[0] * q))
    out = np.zeros((tt.size, K.shape[1]))
    for i in range(K.shape[1]):
        for j in range(K.shape[2]):
            out[:, i] += memory_convolution(K[:, i, j], tt, q[:, j])
    return out
