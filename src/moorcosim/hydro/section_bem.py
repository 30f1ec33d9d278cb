"""2-D radiation and diffraction by one hull section at zero speed (thesis 2.3.3-2.3.6).

Direct boundary-element method (thesis eq. 2.36-2.37) with the free-surface Green function of
:mod:`moorcosim.hydro.green2d` (eq. 2.38-2.40): on the wetted contour C,

    1/2 phi(P) + int_C phi(Q) dG/dn_Q dl = int_C G(P; Q) dphi/dn(Q) dl,

with n the unit normal out of the body (into the fluid), piecewise-constant phi on straight
panels and collocation at the panel midpoints (zero-order elements, as the thesis's
Kinoshita 2003 scheme). The section is port/starboard symmetric, so only the starboard half is
discretised: the heave problem (symmetric) and the sway and roll problems (antisymmetric) each
use half-size matrices (the mirror panel enters with + or -).

Irregular frequencies (thesis 2.3.4, modified Haraguchi-Ohmatsu method) are removed by
enforcing, in least squares, the interior form of Green's identity
``0 = int_C (G dphi/dn - phi dG/dn) dl`` at points on the interior free surface (the lid
z = 0 between the waterline points). At an irregular frequency the spurious solution of the
surface equation produces a non-zero interior field on the lid, so these rows remove it (the
CHIEF idea of Schenck 1968 with its points on the inner free surface, which is where Haraguchi
and Ohmatsu impose their extra condition). See docs/hydro.md.

Time dependence exp(-i omega t); z up, free surface z = 0; y to port. Radiation potentials are
per unit velocity: dphi_j/dn = n_j (eq. 2.27) with n_2 = n_y, n_3 = n_z,
n_4 = y n_z - z n_y (roll about the origin of the section, on the waterline, eq. 2.24).
Added mass and damping per unit length (eq. 2.67, signs for exp(-i omega t)):

    a_ij = -rho Re int_C phi_j n_i dl,   b_ij = -rho omega Im int_C phi_j n_i dl.

Diffraction (eq. 2.49, 2.54): the unit incident wave at the section is
phi_0 = e^{K z + i K y s} with s = sin(beta); the diffraction potential psi_D has
d psi_D/dn = -d phi_0/dn = -K (n_z + i s n_y) phi_0 (the x-derivative of phi_0 is dropped,
eq. 2.45). It is solved with the same influence matrices as the radiation problems; the thesis's
shortcut eq. 2.55 (psi_D from phi_2 and phi_3) is available in :mod:`moorcosim.hydro.strip`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import GRAVITY, RHO_WATER
from .green2d import assemble_symmetric

N_BASE_PANELS = 40
"""Panels on the half contour at low frequency (refined near corners and the waterline)."""

WAVELENGTH_PER_PANEL = 32.0
"""At least this many waterline panels per wavelength (panel size near the free surface)."""

GROWTH = 0.15
"""Panel size grows by at most this fraction of the distance from a corner or the waterline."""

CORNER_ANGLE_DEG = 30.0
"""Vertices where the contour turns by more than this are kept as panel ends and refined."""


@dataclass(frozen=True)
class HalfContour:
    """Straight panels on the starboard half of a section, keel (y = 0) to waterline (z = 0)."""

    ay: np.ndarray  # panel start points
    az: np.ndarray
    by: np.ndarray  # panel end points
    bz: np.ndarray
    ny: np.ndarray  # unit normal out of the body
    nz: np.ndarray
    length: np.ndarray
    lid_y: np.ndarray  # collocation points on the interior free surface (z = 0)

    @property
    def n(self) -> int:
        return int(self.ay.shape[0])

    @property
    def my(self) -> np.ndarray:
        return 0.5 * (self.ay + self.by)

    @property
    def mz(self) -> np.ndarray:
        return 0.5 * (self.az + self.bz)

    @property
    def half_breadth(self) -> float:
        return float(self.by[-1])


@dataclass(frozen=True)
class FullContour:
    """Midpoints, normals and lengths of all panels: starboard half then its port mirror."""

    y: np.ndarray
    z: np.ndarray
    ny: np.ndarray
    nz: np.ndarray
    dl: np.ndarray

    def mode_normals(self) -> np.ndarray:
        """(3, 2N) generalised normals n_2, n_3, n_4 (eq. 2.24)."""
        return np.array([self.ny, self.nz, self.y * self.nz - self.z * self.ny])


def _arc_length(points: np.ndarray) -> np.ndarray:
    seg = np.hypot(np.diff(points[:, 0]), np.diff(points[:, 1]))
    return np.concatenate([[0.0], np.cumsum(seg)])


def _corner_indices(points: np.ndarray) -> list[int]:
    """Indices of the polyline vertices kept as panel ends: both ends and sharp corners."""
    idx = [0]
    d = np.diff(points, axis=0)
    ang = np.arctan2(d[:, 1], d[:, 0])
    for i in range(1, len(points) - 1):
        turn = abs((ang[i] - ang[i - 1] + math.pi) % (2 * math.pi) - math.pi)
        if math.degrees(turn) > CORNER_ANGLE_DEG:
            idx.append(i)
    idx.append(len(points) - 1)
    return idx


def panelize(points: np.ndarray, wavenumber: float, n_base: int = N_BASE_PANELS
             ) -> HalfContour:
    """Panels on the half section ``points`` (keel at y = 0 to the waterline at z = 0).

    Sizes: girth / n_base in general, refined geometrically toward sharp corners, the keel
    (unless the bottom is flat there) and the waterline, where the size is at most the
    wavelength / WAVELENGTH_PER_PANEL, halved in octaves so that the mesh changes only at a few
    frequencies.
    """
    pts = np.asarray(points, dtype=float)
    keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > 1e-12])
    pts = pts[keep]
    s = _arc_length(pts)
    girth = s[-1]
    h_geo = girth / n_base
    lam = 2.0 * math.pi / wavenumber
    h_wl = h_geo
    while h_wl > lam / WAVELENGTH_PER_PANEL and h_wl > 1e-4 * girth:
        h_wl *= 0.5
    corners = _corner_indices(pts)
    refine_s = [s[i] for i in corners[1:-1]]
    d0 = pts[1] - pts[0]
    if abs(math.atan2(d0[1], d0[0])) > math.radians(15.0):  # keel is a corner (V bottom)
        refine_s.append(0.0)
    h_c = h_geo / 6.0
    ss = np.linspace(0.0, girth, 4001)
    zz = np.interp(ss, s, pts[:, 1])
    h = np.minimum(h_geo, np.minimum(h_geo / 6.0, h_wl) + GROWTH * (-zz))
    h = np.minimum(h, h_wl + GROWTH * (girth - ss))
    for sc in refine_s:
        h = np.minimum(h, h_c + GROWTH * np.abs(ss - sc))
    tau = np.concatenate([[0.0], np.cumsum(0.5 * (1 / h[1:] + 1 / h[:-1]) * np.diff(ss))])
    knots = [s[i] for i in corners]
    ends: list[float] = []
    for k0, k1 in zip(knots[:-1], knots[1:], strict=True):
        t0, t1 = np.interp([k0, k1], ss, tau)
        n = max(2, int(math.ceil(t1 - t0 - 1e-9)))
        tt = np.linspace(t0, t1, n + 1)
        se = np.interp(tt, tau, ss)
        se[0], se[-1] = k0, k1
        ends.extend(se[:-1].tolist())
    ends.append(girth)
    se = np.array(ends)
    ey = np.interp(se, s, pts[:, 0])
    ez = np.interp(se, s, pts[:, 1])
    ay, az, by, bz = ey[:-1], ez[:-1], ey[1:], ez[1:]
    length = np.hypot(by - ay, bz - az)
    ny = (bz - az) / length
    nz = -(by - ay) / length
    b = float(ey[-1])
    m_lid = max(6, int(math.ceil(2.0 * wavenumber * b)) + 4)
    lid_y = b * 0.9 * (np.arange(m_lid) + 0.5) / m_lid
    return HalfContour(ay, az, by, bz, ny, nz, length, lid_y)


def full_contour(half: HalfContour) -> FullContour:
    """The full wetted contour as the starboard panels followed by their port mirrors."""
    return FullContour(
        y=np.concatenate([half.my, -half.my]),
        z=np.concatenate([half.mz, half.mz]),
        ny=np.concatenate([half.ny, -half.ny]),
        nz=np.concatenate([half.nz, half.nz]),
        dl=np.concatenate([half.length, half.length]),
    )


@dataclass
class SectionSolution:
    """Radiation (and optionally diffraction) solution of one section at one frequency."""

    wavenumber: float
    omega: float
    rho: float
    half: HalfContour
    contour: FullContour
    phi: np.ndarray  # (3, 2N) radiation potentials of modes 2, 3, 4 on the full contour
    sines: np.ndarray  # s = sin(beta) of the diffraction problems solved
    psi_d: np.ndarray  # (n_s, 2N) diffraction potentials, BC -K (n_z + i s n_y) phi_0
    psi_nu: np.ndarray  # (n_s, 2N) part due to the hull's longitudinal slope, per cos(beta)
    nu: np.ndarray  # (2N,) slope factor n_x / |n_yz| of the 3-D normal on each panel

    @property
    def added_mass(self) -> np.ndarray:
        """a_ij per unit length (eq. 2.67), i, j over (sway, heave, roll): kg/m, kg, kg m."""
        return -self.rho * np.real(self._phi_n())

    @property
    def damping(self) -> np.ndarray:
        """b_ij per unit length (eq. 2.67): kg/(m s), kg/s, kg m/s."""
        return -self.rho * self.omega * np.imag(self._phi_n())

    def _phi_n(self) -> np.ndarray:
        n = self.contour.mode_normals()
        return (n * self.contour.dl) @ self.phi.T  # [i, j] = int phi_j n_i dl

    def incident(self, sines: np.ndarray | None = None) -> np.ndarray:
        """(n_s, 2N) unit incident potential e^{K z + i K y s} on the panels."""
        s = self.sines if sines is None else np.asarray(sines, dtype=float)
        c = self.contour
        return np.exp(self.wavenumber * c.z[None, :]
                      + 1j * self.wavenumber * np.outer(s, c.y))

    def diffraction(self, sine_index: np.ndarray, cosines: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Diffraction potential and its normal velocity (n_b, 2N) for headings given by the
        index of their sin(beta) in ``sines`` and their cos(beta).

        d psi/dn = -(d phi_0/dn) with the 3-D normal: -K (n_z + i s n_y + i c nu) phi_0, where
        nu = n_x / |n_yz| is the hull's longitudinal slope (zero in the thesis's NSM, eq. 2.45).
        """
        c = np.asarray(cosines, dtype=float)[:, None]
        idx = np.asarray(sine_index)
        s = self.sines[idx][:, None]
        cc = self.contour
        psi = self.psi_d[idx] + c * self.psi_nu[idx]
        v = -self.wavenumber * (cc.nz[None, :] + 1j * s * cc.ny[None, :]
                                + 1j * c * self.nu[None, :]) * self.incident(self.sines[idx])
        return psi, v

    def kochin_factors(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(E, dE) (2N, n_theta): e^{K z - i K (y sin(theta))} dl and d/dn of the exponent.

        The outgoing wave function of direction theta is e^{K z - i K (x cos + y sin)}; its
        normal derivative per unit 2-D normal is K (n_z - i sin n_y - i cos nu).
        """
        c = self.contour
        k = self.wavenumber
        th = np.asarray(theta, dtype=float)
        e = np.exp(k * c.z[:, None] - 1j * k * np.outer(c.y, np.sin(th))) * c.dl[:, None]
        dn = k * (c.nz[:, None] - 1j * np.outer(c.ny, np.sin(th))
                  - 1j * np.outer(self.nu, np.cos(th)))
        return e, dn * e

    def kochin(self, theta: np.ndarray, psi: np.ndarray | None = None,
               v: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Section Kochin integrals for the 3-D far-field directions ``theta`` (eq. 2.129).

        h_m(theta) = int_C (dphi_m/dn - phi_m d/dn) e^{K z - i K y sin(theta)} dl for the three
        radiation modes (dphi/dn = n_j) and, if given, the diffraction potentials ``psi`` with
        normal velocities ``v`` (from :meth:`diffraction`). Returns (h_rad (3, n_theta),
        h_dif (n_b, n_theta)). theta = +pi/2 and -pi/2 give the 2-D Kochin functions H^+ and
        H^- of eq. 2.129.
        """
        e, de = self.kochin_factors(theta)
        h_rad = self.contour.mode_normals() @ e - self.phi @ de
        if psi is None:
            return h_rad, np.zeros((0, e.shape[1]), dtype=complex)
        return h_rad, v @ e - psi @ de


def solve_section(points: np.ndarray, wavenumber: float, sines: np.ndarray | None = None, *,
                  rho: float = RHO_WATER, g: float = GRAVITY, n_base: int = N_BASE_PANELS,
                  remove_irregular: bool = True, half: HalfContour | None = None,
                  nu: np.ndarray | None = None) -> SectionSolution:
    """Solve the sway, heave and roll radiation problems (eq. 2.36-2.40, 2.50) of a section.

    ``points``: half section from the keel centreline (y = 0) to the waterline (z = 0), z <= 0.
    ``wavenumber``: K = omega^2 / g (deep water). ``sines``: values s = sin(beta) for which the
    diffraction problem is solved too (eq. 2.54). ``remove_irregular``: add the lid rows.
    """
    K = float(wavenumber)
    if not K > 0.0:
        raise ValueError(f"wavenumber must be > 0, got {K!r}")
    hc = panelize(points, K, n_base) if half is None else half
    N = hc.n
    my, mz = hc.my, hc.mz
    if remove_irregular:
        py = np.concatenate([my, hc.lid_y])
        pz = np.concatenate([mz, np.zeros_like(hc.lid_y)])
    else:
        py, pz = my, mz
    self_idx = np.full(py.shape[0], -1, dtype=np.int64)
    self_idx[:N] = np.arange(N)
    Sp, Dp, Sm, Dm = assemble_symmetric(py, pz, self_idx, hc.ay, hc.az, hc.by, hc.bz,
                                        hc.ny, hc.nz, K)
    Ap = Dp.copy()
    Am = Dm.copy()
    Ap[np.arange(N), np.arange(N)] += 0.5
    Am[np.arange(N), np.arange(N)] += 0.5

    s = np.zeros(0) if sines is None else np.atleast_1d(np.asarray(sines, dtype=float))
    # right-hand sides on the starboard half: normal velocities
    n2, n3, n4 = hc.ny, hc.nz, my * hc.nz - mz * hc.ny
    ez = np.exp(K * mz)
    ky = K * np.outer(s, my)  # (n_s, N)
    # d psi_D/dn = -K (n_z + i s n_y) e^{K z + i K y s}, split into its even and odd parts in y
    v_even = -K * ez * (np.cos(ky) * n3 - s[:, None] * np.sin(ky) * n2)
    v_odd = -1j * K * ez * (np.sin(ky) * n3 + s[:, None] * np.cos(ky) * n2)
    nu_h = np.zeros(N) if nu is None else np.asarray(nu, dtype=float)
    with_nu = nu is not None and np.any(nu_h != 0.0)
    if with_nu:  # the part of -dphi_0/dn from the incident wave's x-velocity, per unit cos(beta)
        v_even = np.vstack([v_even, -1j * K * ez * nu_h * np.cos(ky)])
        v_odd = np.vstack([v_odd, K * ez * nu_h * np.sin(ky)])
    rhs_p = np.vstack([n3[None, :], v_even]).T.astype(complex)  # (N, 1 + n_s)
    rhs_m = np.vstack([n2[None, :], n4[None, :], v_odd]).T.astype(complex)
    sol_p = _least_squares(Ap, Sp @ rhs_p)
    sol_m = _least_squares(Am, Sm @ rhs_m)
    phi3 = sol_p[:, 0]
    phi2 = sol_m[:, 0]
    phi4 = sol_m[:, 1]
    ns_ = s.size
    psi_even = sol_p[:, 1:1 + ns_].T
    psi_odd = sol_m[:, 2:2 + ns_].T
    if with_nu:
        nu_even = sol_p[:, 1 + ns_:].T
        nu_odd = sol_m[:, 2 + ns_:].T
        psi_nu = np.concatenate([nu_even + nu_odd, nu_even - nu_odd], axis=1)
    else:
        psi_nu = np.zeros((ns_, 2 * N), dtype=complex)
    phi = np.array([np.concatenate([phi2, -phi2]), np.concatenate([phi3, phi3]),
                    np.concatenate([phi4, -phi4])])
    psi_d = np.concatenate([psi_even + psi_odd, psi_even - psi_odd], axis=1)
    if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(psi_d))):
        raise FloatingPointError(f"section BEM gave non-finite potentials at K = {K}")
    omega = math.sqrt(K * g)
    return SectionSolution(K, omega, rho, hc, full_contour(hc), phi, s, psi_d, psi_nu,
                           np.concatenate([nu_h, nu_h]))


def _least_squares(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Solve A x = B (A square or tall) in least squares, by QR."""
    if A.shape[0] == A.shape[1]:
        return np.linalg.solve(A, B)
    q, r = np.linalg.qr(A)
    return np.linalg.solve(r, q.conj().T @ B)
