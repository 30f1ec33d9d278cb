"""Numba kernels of the vessel: the right-hand side of the twelve states and one RK4 step
(thesis 2.5-2.7, 3.3).

State (``interface.STATE``; earth-frame position and heading, body-frame velocities, vertical
motions)::

    x, y, yaw, u, v, r, z, roll, pitch, heave_rate, roll_rate, pitch_rate

with yaw the thesis's psi and z its heave. Horizontal plane, eq. 2.134 (with the relative
current of eq. 2.100-2.102; u_c, v_c are the body components of the current velocity,
u* = u - u_c, v* = v - v_c):

    (m + m_x) du/dt = X + (m + m_y) v r + (m_x - m_y) v_c r
    (m + m_y) dv/dt = Y - (m + m_x) u r - (m_y - m_x) u_c r
    (I_zz + i_zz) dr/dt = N
    X = X_H + X_W + X_T (+ X_D optional),  Y = Y_H + Y_W + Y_T + Y_D,  N = N_H + N_W + N_T + N_D

and eq. 2.139-2.140 for psi, x0, y0. Vertical, eq. 2.135/2.141 in dimensional form with the
table coefficients at the wave frequency: (M + A) q'' + B q' + C q = Re(a E(mu) e^{i(k.x_G -
omega t)}) for q = (heave, roll, pitch), mu = chi_from + pi - psi at every stage.

Time integration: classical RK4 over all twelve states at the coupling step, with the
fairlead forces held constant in the earth frame over the step (zero-order hold of the FMU
input); the fairlead lever arms and the body components of the forces rotate with psi inside
the step. docs/vessel.md gives the reasons (fourth order, explicit, no iteration, the
coupling with the lines is explicit anyway; stable for omega dt < 2.8, i.e. dt < 4 s for a
10 s heave period).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..environment.ramp import ramp_factor
from ..interface import layout
from ..jit import guard_cache
from .hull_forces import hull_lateral
from .interface import LOAD, STATE
from .kinematics import fairlead_kinematics
from .seakeeping import H_COLS, H_DN, H_DX, H_DY, H_E, heading_row
from .wind import wind_force

PV = layout("VesselParams", [
    "qld", "ql2d", "L", "xuu", "m", "mx", "my", "izt", "qat", "qal", "loa", "xg",
    "vc", "alpha", "vw", "nu", "amp", "chi", "omega", "k", "phase", "ramp_t", "ramp_dirs",
    "horiz", "vert", "moor3d", "rollyaw", "surge_drift", "zg", "a46", "b46",
    ("minv", 9),  # (M + A)^-1, row-major, heave/roll/pitch
    ("b", 9),  # B, row-major
    ("c", 9),  # C, row-major
    ("kij", 12),  # Kijima coefficients
    ("muto", 24),  # Muto coefficients, 4 x 6
    ("fuj", 10),  # Fujiwara coefficients
])
"""The packed parameter vector ``P`` (written once by ``Vessel``)."""

WK = layout("VesselWork", ["k1", "k2", "k3", "k4", "tmp", "row", "rec"])
"""Rows of the scratch array ``W``, shape (WK.size, STATE.size + LOAD.size): the RK4 stages
and their state (the first STATE.size columns), the heading row of the tables (H_COLS), the
loads record of the step (LOAD.size, kept only on success)."""

STATUS_OK = 0
STATUS_NOT_FINITE_STATE = 1
STATUS_NOT_FINITE_FORCE = 2

INLINE = {"cache": True, "inline": "always"}


@njit(**INLINE)
def _mooring_loads(psi, fl, F):
    """Sum of the fairlead forces (earth frame, held over the step) and their moments about
    G, with the body components of the forces at heading psi (eq. 2.133): X, Y, N and the
    heave force, roll and pitch moments."""
    cps = math.cos(psi)
    sps = math.sin(psi)
    XT = 0.0
    YT = 0.0
    NT = 0.0
    FZ = 0.0
    KT = 0.0
    MT = 0.0
    for j in range(fl.shape[0]):
        fx = F[j, 0]
        fy = F[j, 1]
        xj = fx * cps + fy * sps
        yj = -fx * sps + fy * cps
        XT += xj
        YT += yj
        NT += fl[j, 0] * yj - fl[j, 1] * xj
        FZ += F[j, 2]
        KT += fl[j, 1] * F[j, 2] - fl[j, 2] * yj
        MT += fl[j, 2] * xj - fl[j, 0] * F[j, 2]
    return XT, YT, NT, FZ, KT, MT


@njit(**INLINE)
def _horizontal_rates(s, P, X, Y, N, uc, vc, ds):
    """Surge, sway, yaw: eq. 2.134 and eq. 2.139-2.140 into ds; returns dr/dt."""
    psi = s[STATE.yaw]
    u = s[STATE.u]
    v = s[STATE.v]
    r = s[STATE.r]
    cps = math.cos(psi)
    sps = math.sin(psi)
    m = P[PV.m]
    mx = P[PV.mx]
    my = P[PV.my]
    ds[STATE.x] = u * cps - v * sps
    ds[STATE.y] = u * sps + v * cps
    ds[STATE.yaw] = r
    ds[STATE.u] = (X + (m + my) * v * r + (mx - my) * vc * r) / (m + mx)
    ds[STATE.v] = (Y - (m + mx) * u * r - (my - mx) * uc * r) / (m + my)
    dr = N / P[PV.izt]
    ds[STATE.r] = dr
    return dr


@njit(**INLINE)
def _wave_excitation(t, s, P, row, amp, chi):
    """First-order wave exciting heave force, roll and pitch moments at G's position:
    Re(a E(mu) e^{i(k.x_G - omega t + phase)}) (eq. 2.135)."""
    chi_to = chi + math.pi
    ph = (P[PV.k] * (s[STATE.x] * math.cos(chi_to) + s[STATE.y] * math.sin(chi_to))
          - P[PV.omega] * t + P[PV.phase])
    c = math.cos(ph)
    sn = math.sin(ph)
    e0 = amp * (row[H_E] * c - row[H_E + 1] * sn)
    e1 = amp * (row[H_E + 2] * c - row[H_E + 3] * sn)
    e2 = amp * (row[H_E + 4] * c - row[H_E + 5] * sn)
    return e0, e1, e2


@njit(**INLINE)
def _vertical_rates(s, P, f0, f1, f2, ds):
    """Heave, roll, pitch: (M + A) q'' = f - B q' - C q (eq. 2.135/2.141) into ds."""
    q0, q1, q2 = s[STATE.z], s[STATE.roll], s[STATE.pitch]
    d0, d1, d2 = s[STATE.heave_rate], s[STATE.roll_rate], s[STATE.pitch_rate]
    Bm = P[PV.b:PV.b_end]
    Cm = P[PV.c:PV.c_end]
    g0 = f0 - (Bm[0] * d0 + Bm[1] * d1 + Bm[2] * d2) - (Cm[0] * q0 + Cm[1] * q1 + Cm[2] * q2)
    g1 = f1 - (Bm[3] * d0 + Bm[4] * d1 + Bm[5] * d2) - (Cm[3] * q0 + Cm[4] * q1 + Cm[5] * q2)
    g2 = f2 - (Bm[6] * d0 + Bm[7] * d1 + Bm[8] * d2) - (Cm[6] * q0 + Cm[7] * q1 + Cm[8] * q2)
    Mi = P[PV.minv:PV.minv_end]
    ds[STATE.z] = d0
    ds[STATE.roll] = d1
    ds[STATE.pitch] = d2
    ds[STATE.heave_rate] = Mi[0] * g0 + Mi[1] * g1 + Mi[2] * g2
    ds[STATE.roll_rate] = Mi[3] * g0 + Mi[4] * g1 + Mi[5] * g2
    ds[STATE.pitch_rate] = Mi[6] * g0 + Mi[7] * g1 + Mi[8] * g2


@njit(**INLINE)
def _hold_horizontal(ds):
    """Surge, sway, yaw held at their state (``horizontal`` off)."""
    ds[STATE.x] = ds[STATE.y] = ds[STATE.yaw] = 0.0
    ds[STATE.u] = ds[STATE.v] = ds[STATE.r] = 0.0


@njit(**INLINE)
def _hold_vertical(ds):
    """Heave, roll, pitch held at their state (``vertical`` off or no table)."""
    ds[STATE.z] = ds[STATE.roll] = ds[STATE.pitch] = 0.0
    ds[STATE.heave_rate] = ds[STATE.roll_rate] = ds[STATE.pitch_rate] = 0.0


@njit(cache=True)
def _derivs(t: float, s: np.ndarray, P: np.ndarray, H: np.ndarray, fl: np.ndarray,
            F: np.ndarray, ds: np.ndarray, row: np.ndarray, loads: np.ndarray,
            record: bool) -> None:
    """ds = d s / dt at (t, s) under the fairlead forces F (see the module docstring); with
    ``record`` the loads record (``LOAD``) is filled as well."""
    ramp = ramp_factor(t, P[PV.ramp_t])
    dirs = ramp if P[PV.ramp_dirs] > 0.0 else 1.0
    Vc = P[PV.vc] * ramp
    alpha = P[PV.alpha] * dirs
    amp = P[PV.amp] * ramp
    chi = P[PV.chi] * dirs
    psi = s[STATE.yaw]
    u = s[STATE.u]
    v = s[STATE.v]
    # relative current (eq. 2.100)
    uc = -Vc * math.cos(psi - alpha)
    vc = Vc * math.sin(psi - alpha)
    ur = u - uc
    vr = v - vc
    # hull (eq. 2.104-2.116)
    XH = P[PV.qld] * P[PV.xuu] * ur * abs(ur)
    yc, nc = hull_lateral(ur, vr, s[STATE.r] * P[PV.L], P[PV.kij:PV.kij_end],
                          P[PV.muto:PV.muto_end].reshape((4, 6)))
    YH = P[PV.qld] * yc
    NH = P[PV.ql2d] * nc
    # wind (eq. 2.117-2.120)
    XW, YW, NW = wind_force(u, v, psi, P[PV.vw] * ramp, P[PV.nu] * dirs, P[PV.fuj:PV.fuj_end],
                            P[PV.qat], P[PV.qal], P[PV.loa], P[PV.xg])
    # waves: relative heading and table row (eq. 2.130-2.132)
    mu = chi + math.pi - psi
    heading_row(H, mu, row)
    a2 = amp * amp
    XD = a2 * row[H_DX] if P[PV.surge_drift] > 0.0 else 0.0
    YD = a2 * row[H_DY]
    ND = a2 * row[H_DN]
    # mooring (eq. 2.133, with the body components of the earth-frame fairlead forces)
    XT, YT, NT, FZ, KT, MT = _mooring_loads(psi, fl, F)
    dr = 0.0
    if P[PV.horiz] > 0.0:
        dr = _horizontal_rates(s, P, XH + XW + XT + XD, YH + YW + YT + YD, NH + NW + NT + ND,
                               uc, vc, ds)
    else:
        _hold_horizontal(ds)
    e0 = e1 = e2 = 0.0
    moor3d = P[PV.moor3d] > 0.0
    if P[PV.vert] > 0.0:
        e0, e1, e2 = _wave_excitation(t, s, P, row, amp, chi)
        f0, f1, f2 = (e0 + FZ, e1 + KT, e2 + MT) if moor3d else (e0, e1, e2)
        if P[PV.rollyaw] > 0.0:
            f1 -= P[PV.a46] * dr + P[PV.b46] * s[STATE.r]
        _vertical_rates(s, P, f0, f1, f2, ds)
    else:
        _hold_vertical(ds)
    if record:
        _record(loads, XH, YH, NH, XW, YW, NW, XD, YD, ND, XT, YT, NT, e0, e1, e2,
                FZ if moor3d else 0.0, KT if moor3d else 0.0, MT if moor3d else 0.0,
                ramp, mu, math.atan2(-vr, ur))


@njit(**INLINE)
def _record(loads, XH, YH, NH, XW, YW, NW, XD, YD, ND, XT, YT, NT, e0, e1, e2, FZ, KT, MT,
            ramp, mu, beta):
    """The loads record (``LOAD``): body-frame X, Y, N of each source, the vertical wave
    excitation and mooring loads, the ramp factor, mu in [0, 2 pi) and beta*."""
    loads[LOAD.X_hull] = XH
    loads[LOAD.Y_hull] = YH
    loads[LOAD.N_hull] = NH
    loads[LOAD.X_wind] = XW
    loads[LOAD.Y_wind] = YW
    loads[LOAD.N_wind] = NW
    loads[LOAD.X_drift] = XD
    loads[LOAD.Y_drift] = YD
    loads[LOAD.N_drift] = ND
    loads[LOAD.X_mooring] = XT
    loads[LOAD.Y_mooring] = YT
    loads[LOAD.N_mooring] = NT
    loads[LOAD.wave_F_heave] = e0
    loads[LOAD.wave_K_roll] = e1
    loads[LOAD.wave_M_pitch] = e2
    loads[LOAD.mooring_F_heave] = FZ
    loads[LOAD.mooring_K_roll] = KT
    loads[LOAD.mooring_M_pitch] = MT
    loads[LOAD.ramp] = ramp
    loads[LOAD.wave_heading] = mu % (2.0 * math.pi)
    loads[LOAD.drift_angle] = beta


@njit(**INLINE)
def _stage(s, tmp, h, k):
    """tmp = s + h k: the state at which an RK4 stage evaluates the rates."""
    for i in range(s.shape[0]):
        tmp[i] = s[i] + h * k[i]


@njit(cache=True)
def step(values: np.ndarray, W: np.ndarray, t: float, dt: float, P: np.ndarray,
         H: np.ndarray, fl: np.ndarray, F: np.ndarray, pos: np.ndarray, vel: np.ndarray) -> int:
    """One RK4 step of the twelve states; ``values`` holds the states then the loads record
    (``OUT``), W is scratch (``WK``). On success the states, the loads record (at the start
    of the step) and the fairlead kinematics at t + dt are updated; on failure nothing is.
    Returns a STATUS_* code."""
    for j in range(F.shape[0]):
        for c in range(3):
            if not math.isfinite(F[j, c]):
                return STATUS_NOT_FINITE_FORCE
    n = STATE.size
    s, loads = values[:n], values[n:]
    k1, k2, k3, k4 = W[WK.k1, :n], W[WK.k2, :n], W[WK.k3, :n], W[WK.k4, :n]
    tmp, row, rec = W[WK.tmp, :n], W[WK.row, :H_COLS], W[WK.rec, :LOAD.size]
    _derivs(t, s, P, H, fl, F, k1, row, rec, True)
    # the later stages at t + dt/2, t + dt/2, t + dt, from the one before (classical RK4)
    _stage(s, tmp, 0.5 * dt, k1)
    _derivs(t + 0.5 * dt, tmp, P, H, fl, F, k2, row, loads, False)
    _stage(s, tmp, 0.5 * dt, k2)
    _derivs(t + 0.5 * dt, tmp, P, H, fl, F, k3, row, loads, False)
    _stage(s, tmp, dt, k3)
    _derivs(t + dt, tmp, P, H, fl, F, k4, row, loads, False)
    for i in range(n):
        tmp[i] = s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if not math.isfinite(tmp[i]):
            return STATUS_NOT_FINITE_STATE
    for i in range(rec.shape[0]):
        if not math.isfinite(rec[i]):
            return STATUS_NOT_FINITE_STATE
    for i in range(n):
        s[i] = tmp[i]
    for i in range(rec.shape[0]):
        loads[i] = rec[i]
    fairlead_kinematics(s, P[PV.zg], fl, pos, vel)
    return STATUS_OK


@njit(cache=True)
def evaluate(values: np.ndarray, W: np.ndarray, t: float, P: np.ndarray, H: np.ndarray,
             fl: np.ndarray, F: np.ndarray, pos: np.ndarray, vel: np.ndarray) -> None:
    """Loads and fairlead kinematics at the current state, without stepping."""
    n = STATE.size
    s = values[:n]
    _derivs(t, s, P, H, fl, F, W[WK.k1, :n], W[WK.row, :H_COLS], values[n:], True)
    fairlead_kinematics(s, P[PV.zg], fl, pos, vel)


guard_cache(globals())  # layouts and inlined functions come from other files (moorcosim.jit)
