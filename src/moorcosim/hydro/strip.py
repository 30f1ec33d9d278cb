"""Strip integration at zero speed: sectional solutions -> 3-D A, B and E about G.

Thesis eq. 2.65-2.80. Coordinates about G: x' = x - x_G along the hull (x from midship), y to
port, z up from the waterline; G is at (x_G, 0, z_G). The sections are solved about their
waterline point (roll mode n_4 = y n_z - z n_y); the roll mode about G is
n_4^G = n_4 + z_G n_2 (eq. 2.73) and the pitch and yaw modes are n_5 = -x' n_3, n_6 = x' n_2
(eq. 2.46, the New Strip Method drops the n_1 terms, eq. 2.45). With phi_5 = -x' phi_3 and
phi_6 = x' phi_2 (eq. 2.52) the 3-D coefficients are (eq. 2.67, 2.75, 2.78)

    A33 = int a33,  A35 = A53 = -int x' a33,  A55 = int x'^2 a33,
    A22 = int a22,  A24 = int a24^G,  A26 = A62 = int x' a22,  A44 = int a44^G,
    A46 = int x' a42^G,  A64 = int x' a24^G,  A66 = int x'^2 a22,

and the same for B, where a^G are the sectional values with the roll mode about G (the matrix
form of eq. 2.74-2.80; the thesis's printed eq. 2.76 and 2.80 have OCR sign and index errors,
docs/hydro.md). Exciting forces (eq. 2.69-2.72), per unit wave amplitude, phase relative to the
incident wave at G:

    E_j = int e^{i k x' cos(beta)} f_j(x) dx,  f_j = -rho g int_C (phi_0 + psi_D) n_j dl,

with phi_0 = e^{k z + i k y sin(beta)} and psi_D the sectional diffraction potential
(:mod:`moorcosim.hydro.section_bem`). The x-integrals use :func:`moorcosim.hydro.filon`.

The Froude-Krylov part is the exact hull-pressure integral: its x-components (surge force, and
the n_x parts of the pitch and yaw moments, which the NSM drops) come from the divergence
theorem, int_S p n_x dS = int_V dp/dx dV, with the section integrals done by Green's theorem.

Surge (the NSM's x-mode is not solved; docs/hydro.md): A11 is the added mass of the double-body
prolate spheroid of the same length and volume (Lamb 1932, k1), the surge diffraction force is
the long-wave estimate E1 = (1 + A11 / (rho V)) E1^FK (G. I. Taylor), and B11 follows from E1 by
the Haskind-Newman relation B11 = omega k / (4 pi rho g^2) int |E1(beta)|^2 d beta.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import GRAVITY
from ..errors import InputError
from .filon import filon_weights, phase_integrals
from .geometry import Hull
from .section_bem import N_BASE_PANELS, SectionSolution, panelize, solve_section

DOF_NAMES = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
METHODS = ("unified", "strip", "strip-2.55")
"""``unified`` (default): NSM sections with the hull's longitudinal slope in the diffraction
condition, and the 3-D interaction correction of :mod:`moorcosim.hydro.unified` for heave and
pitch; ``strip``: the thesis's NSM (eq. 2.45: no n_x), diffraction solved with the eq. 2.54
condition; ``strip-2.55``: the same with the diffraction potential of eq. 2.55."""


def resolve_method(method: str) -> str:
    if method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(METHODS))
    return method


@dataclass
class StationData:
    """Sectional results of all stations at one frequency (per unit length, about G's x)."""

    x: np.ndarray  # (ns,) x' = x - x_G
    a: np.ndarray  # (ns, 3, 3) added mass, modes (sway, heave, roll about G)
    b: np.ndarray  # (ns, 3, 3) damping
    f_fk: np.ndarray  # (ns, nb, 3) Froude-Krylov force per unit length, modes 2, 3, 4^G
    f_d: np.ndarray  # (ns, nb, 3) diffraction force per unit length
    vol: np.ndarray  # (ns, nb, 3) int_A phi_0 * (1, z - z_G, y) dA
    solutions: list[SectionSolution | None]
    psi: list[np.ndarray | None]  # per station (nb, 2N) diffraction potential per heading
    v: list[np.ndarray | None]  # per station (nb, 2N) its normal velocity
    sigma3: np.ndarray  # (ns,) 2-D Kochin function H^+ of the heave potential
    f33: np.ndarray  # (ns,) int_C phi_3 n_z dl
    h_n: np.ndarray  # (ns, nb) int n_z e dl at theta = beta + pi (Haskind)
    h_phi: np.ndarray  # (ns, nb) int phi_3 de/dn dl
    h_phic: np.ndarray  # (ns, nb) int conj(phi_3) de/dn dl
    zg: float = 0.0


def heading_sines(betas: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distinct sin(beta) values (rounded) and, for every heading, the index of its value."""
    s = np.round(np.sin(betas), 12) + 0.0
    uniq, inv = np.unique(s, return_inverse=True)
    return uniq, inv


def _roll_about_g(m: np.ndarray, zg: float) -> np.ndarray:
    """Sectional 3x3 (sway, heave, roll) coefficients with roll about (0, z_G): eq. 2.74."""
    P = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [zg, 0.0, 1.0]])
    return P @ m @ P.T


def _girth_map(points: np.ndarray):
    """(y, z) as a function of the girth fraction t in [0, 1] (keel 0, waterline 1)."""
    seg = np.hypot(*np.diff(points, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s = s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(points))

    def f(t: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(t, s, points[:, 0]), np.interp(t, s, points[:, 1])])

    return f


def station_slope(hull: Hull, i: int, half) -> np.ndarray:
    """nu = n_x / |n_yz| on the half panels of station i: -(n_y dy/dx + n_z dz/dx).

    The hull between stations is lofted by joining points at equal girth fractions (as the
    Capytaine comparison mesh); d(y, z)/dx is the central difference of the neighbours.
    """
    st = hull.stations
    j0, j1 = max(i - 1, 0), min(i + 1, len(st) - 1)
    dx = st[j1].x - st[j0].x
    ends = np.concatenate([[0.0], np.cumsum(half.length)])
    tm = 0.5 * (ends[:-1] + ends[1:]) / ends[-1]
    d = (_girth_map(st[j1].points)(tm) - _girth_map(st[j0].points)(tm)) / dx
    return -(half.ny * d[:, 0] + half.nz * d[:, 1])


def station_data(hull: Hull, wavenumber: float, betas: np.ndarray, *,
                 method: str = "unified", n_base: int = N_BASE_PANELS,
                 g: float = GRAVITY) -> StationData:
    """Solve every distinct section at ``wavenumber`` and collect the sectional quantities."""
    method = resolve_method(method)
    k = float(wavenumber)
    mp = hull.mass_properties()
    xg, _, zg = mp.centre_of_gravity
    betas = np.asarray(betas, dtype=float)
    cb = np.cos(betas)
    sines, sidx = heading_sines(betas)
    ns, nb = len(hull.stations), len(betas)
    a = np.zeros((ns, 3, 3))
    b = np.zeros((ns, 3, 3))
    f_fk = np.zeros((ns, nb, 3), dtype=complex)
    f_d = np.zeros((ns, nb, 3), dtype=complex)
    vol = np.zeros((ns, nb, 3), dtype=complex)
    sigma3 = np.zeros(ns, dtype=complex)
    f33 = np.zeros(ns, dtype=complex)
    h_n = np.zeros((ns, nb), dtype=complex)
    h_phi = np.zeros((ns, nb), dtype=complex)
    h_phic = np.zeros((ns, nb), dtype=complex)
    panels: dict[bytes, object] = {}
    cache: dict[bytes, SectionSolution] = {}
    sols: list[SectionSolution | None] = []
    psis: list[np.ndarray | None] = []
    vs: list[np.ndarray | None] = []
    rho = hull.rho
    th_h = betas + np.pi  # Haskind direction
    for i, st in enumerate(hull.stations):
        if st.is_degenerate:
            sols.append(None)
            psis.append(None)
            vs.append(None)
            continue
        key = st.points.tobytes()
        hc = panels.get(key)
        if hc is None:
            hc = panels[key] = panelize(st.points, k, n_base)
        nu = station_slope(hull, i, hc) if method == "unified" else np.zeros(hc.n)
        skey = key + nu.tobytes()
        sol = cache.get(skey)
        if sol is None:
            sol = solve_section(st.points, k, sines, rho=rho, g=g, half=hc, nu=nu)
            cache[skey] = sol
        sols.append(sol)
        a[i] = _roll_about_g(sol.added_mass, zg)
        b[i] = _roll_about_g(sol.damping, zg)
        c = sol.contour
        n = c.mode_normals()
        n[2] += zg * n[0]  # roll about G
        phi0 = sol.incident()[sidx]  # (nb, 2N)
        psi, v = sol.diffraction(sidx, cb)
        if method == "strip-2.55":  # psi_D = -k phi_0 (phi_3 + i s phi_2), pointwise
            s_b = sines[sidx][:, None]
            psi = -k * phi0 * (sol.phi[1][None, :] + 1j * s_b * sol.phi[0][None, :])
        psis.append(psi)
        vs.append(v)
        f_fk[i] = -rho * g * (phi0 * c.dl) @ n.T
        f_d[i] = -rho * g * (psi * c.dl) @ n.T
        # volume integrals by Green's theorem: int_A f dA = oint F n_y dl with dF/dy = f
        ez = np.exp(k * c.z)
        p0, p1 = phase_integrals(k * np.outer(sines, c.y))
        F1 = ez * c.y * p0  # f = phi_0
        Fz = F1 * (c.z - zg)  # f = phi_0 (z - z_G)
        Fy = ez * c.y**2 * p1  # f = phi_0 y
        w = c.ny * c.dl
        vol[i] = np.stack([F1 @ w, Fz @ w, Fy @ w], axis=-1)[sidx]
        # heave quantities for the 3-D interaction (unified) and the Haskind exciting force
        phi3 = sol.phi[1]
        sigma3[i] = sol.kochin(np.array([0.5 * np.pi]))[0][1, 0]
        f33[i] = np.sum(phi3 * c.nz * c.dl)
        e, de = sol.kochin_factors(th_h)
        h_n[i] = c.nz @ e
        h_phi[i] = phi3 @ de
        h_phic[i] = np.conj(phi3) @ de
    return StationData(hull.x - xg, a, b, f_fk, f_d, vol, sols, psis, vs, sigma3, f33, h_n,
                       h_phi, h_phic, zg)


def strip_radiation(sd: StationData) -> tuple[np.ndarray, np.ndarray]:
    """6x6 added mass and damping about G from the sectional values (surge row empty)."""
    out = []
    x = sd.x
    for m in (sd.a, sd.b):
        M = np.zeros((6, 6))

        def integ(f: np.ndarray) -> float:
            return float(np.trapezoid(f, x))

        M[2, 2] = integ(m[:, 1, 1])
        M[2, 4] = M[4, 2] = -integ(x * m[:, 1, 1])
        M[4, 4] = integ(x**2 * m[:, 1, 1])
        M[1, 1] = integ(m[:, 0, 0])
        M[1, 3] = integ(m[:, 0, 2])
        M[3, 1] = integ(m[:, 2, 0])
        M[3, 3] = integ(m[:, 2, 2])
        M[1, 5] = M[5, 1] = integ(x * m[:, 0, 0])
        M[3, 5] = integ(x * m[:, 2, 0])
        M[5, 3] = integ(x * m[:, 0, 2])
        M[5, 5] = integ(x**2 * m[:, 0, 0])
        out.append(M)
    return out[0], out[1]


def strip_excitation(sd: StationData, wavenumber: float, betas: np.ndarray, rho: float,
                     g: float = GRAVITY) -> tuple[np.ndarray, np.ndarray]:
    """Froude-Krylov and diffraction forces (n_beta, 6) about G, per unit wave amplitude.

    Surge is the exact Froude-Krylov force only (its diffraction estimate is added by the
    caller, which knows A11).
    """
    k = float(wavenumber)
    betas = np.asarray(betas, dtype=float)
    cb = np.cos(betas)
    W = filon_weights(sd.x, k * cb)  # (nb, ns)
    x = sd.x
    fk = np.zeros((len(betas), 6), dtype=complex)
    fd = np.zeros((len(betas), 6), dtype=complex)
    for out, f in ((fk, sd.f_fk), (fd, sd.f_d)):
        out[:, 1] = np.einsum("bs,sb->b", W, f[:, :, 0])
        out[:, 2] = np.einsum("bs,sb->b", W, f[:, :, 1])
        out[:, 3] = np.einsum("bs,sb->b", W, f[:, :, 2])
        out[:, 4] = -np.einsum("bs,sb->b", W, x[:, None] * f[:, :, 1])
        out[:, 5] = np.einsum("bs,sb->b", W, x[:, None] * f[:, :, 0])
    # x-components of the incident-wave pressure: -int_S p n_x dS = -i k cos(beta) int_V p dV
    ikc = 1j * k * cb
    fk[:, 0] = -rho * g * ikc * np.einsum("bs,sb->b", W, sd.vol[:, :, 0])
    # pitch: -int p (z - z_G) n_x dS; yaw: +int p y n_x dS
    fk[:, 4] += -rho * g * ikc * np.einsum("bs,sb->b", W, sd.vol[:, :, 1])
    fk[:, 5] += rho * g * ikc * np.einsum("bs,sb->b", W, sd.vol[:, :, 2])
    return fk, fd


def surge_added_mass(hull: Hull) -> float:
    """Lamb's k1 for the prolate spheroid with the double body's length and volume, x rho V."""
    a = 0.5 * hull.L_pp
    v = hull.volume
    b = math.sqrt(3.0 * 2.0 * v / (4.0 * math.pi * a))
    if b >= a:
        return 0.5 * hull.rho * v  # not slender: the sphere value
    e = math.sqrt(1.0 - (b / a) ** 2)
    alpha0 = 2.0 * (1.0 - e**2) / e**3 * (0.5 * math.log((1 + e) / (1 - e)) - e)
    k1 = alpha0 / (2.0 - alpha0)
    return k1 * hull.rho * v


def haskind_newman_damping(E: np.ndarray, betas: np.ndarray, omega: float, k: float,
                           rho: float, g: float = GRAVITY) -> float:
    """B_jj = omega k / (4 pi rho g^2) int_0^{2 pi} |E_j(beta)|^2 d beta (deep water).

    ``betas`` must cover the full circle with uniform spacing (periodic trapezoidal rule).
    """
    d = 2.0 * math.pi / len(betas)
    return float(omega * k / (4.0 * math.pi * rho * g**2) * np.sum(np.abs(E) ** 2) * d)
