"""The vessel model: MMG horizontal motions and linear vertical motions (thesis 2.5-2.7, 3.3).

State (earth-frame position and heading, body-frame velocities, vertical motions)::

    x0, y0, psi, u, v, r, heave, roll, pitch, heave_rate, roll_rate, pitch_rate

Horizontal plane, eq. 2.134 (with the relative current of eq. 2.100-2.102; u_c, v_c are the
body components of the current velocity, u* = u - u_c, v* = v - v_c):

    (m + m_x) du/dt = X + (m + m_y) v r + (m_x - m_y) v_c r
    (m + m_y) dv/dt = Y - (m + m_x) u r - (m_y - m_x) u_c r
    (I_zz + i_zz) dr/dt = N
    X = X_H + X_W + X_T (+ X_D optional),  Y = Y_H + Y_W + Y_T + Y_D,  N = N_H + N_W + N_T + N_D

and eq. 2.139-2.140 for psi, x0, y0. Vertical, eq. 2.135/2.141 in dimensional form with the table
coefficients at the wave frequency: (M + A) q'' + B q' + C q = Re(a E(mu) e^{i(k.x_G - omega t)})
for q = (heave, roll, pitch), mu = chi_from + pi - psi at every stage.

Time integration: classical RK4 over all twelve states at the coupling step, with the fairlead
forces held constant in the earth frame over the step (zero-order hold of the FMU input); the
fairlead lever arms and the body components of the forces rotate with psi inside the step.
docs/vessel.md gives the reasons (fourth order, explicit, no iteration, the coupling with the
lines is explicit anyway; stable for omega dt < 2.8, i.e. dt < 4 s for a 10 s heave period).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from numba import njit

from ..constants import GRAVITY
from ..environment.ramp import ramp_factor
from ..environment.waves import RegularWave
from ..errors import InputError, MoorcosimError
from .added_mass import motora_surge
from .definition import VesselDefinition, load_vessel
from .environment import Environment
from .hull_forces import hull_lateral
from .kinematics import (
    IPHI,
    IPHID,
    IPSI,
    IR,
    ITH,
    ITHD,
    IU,
    IV,
    IX,
    IY,
    IZ,
    IZD,
    N_STATE,
    fairlead_kinematics,
)
from .seakeeping import (
    H_COLS,
    H_DN,
    H_DX,
    H_DY,
    H_E,
    SeakeepingCoefficients,
    coefficients_at,
    heading_row,
    read_table_file,
)
from .wind import wind_force

# ------------------------------------------------------------------ packed parameter layout
(P_QLD, P_QL2D, P_L, P_XUU, P_M, P_MX, P_MY, P_IZT, P_QAT, P_QAL, P_LOA, P_XG,
 P_VC, P_ALPHA, P_VW, P_NU, P_AMP, P_CHI, P_OMEGA, P_K, P_PHASE, P_RAMP_T, P_RAMP_DIRS,
 P_HORIZ, P_VERT, P_MOOR3D, P_ROLLYAW, P_SURGE_DRIFT, P_ZG, P_A46, P_B46) = range(31)
P_MINV = 31  # 9: (M + A)^-1, row-major, heave/roll/pitch
P_B = 40  # 9
P_C = 49  # 9
P_KIJ = 58  # 12
P_MUTO = 70  # 24
P_FUJ = 94  # 10
N_PARAMS = 104

# loads record layout (body frame, N and N m)
LOAD_NAMES = ("hull", "wind", "drift", "mooring")
L_VERT = 12  # 3: wave excitation on heave, roll, pitch
L_VMOOR = 15  # 3: mooring heave force, roll and pitch moments (mooring_3d)
L_RAMP = 18
L_MU = 19
L_BETA = 20
N_LOADS = 21

# work rows
W_K1, W_K2, W_K3, W_K4, W_TMP, W_ROW = 1, 2, 3, 4, 5, 6

STATE_NAMES = ("x", "y", "psi", "u", "v", "r", "heave", "roll", "pitch", "heave_rate",
               "roll_rate", "pitch_rate")


@dataclass(frozen=True)
class VesselState:
    """The twelve states (SI; angles in rad; u, v, r in the body frame)."""

    x: float = 0.0
    y: float = 0.0
    psi: float = 0.0
    u: float = 0.0
    v: float = 0.0
    r: float = 0.0
    heave: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    heave_rate: float = 0.0
    roll_rate: float = 0.0
    pitch_rate: float = 0.0

    def to_array(self) -> np.ndarray:
        return np.array([getattr(self, n) for n in STATE_NAMES], dtype=float)

    @classmethod
    def from_array(cls, a: np.ndarray) -> VesselState:
        return cls(**{n: float(a[i]) for i, n in enumerate(STATE_NAMES)})


@njit(cache=True)
def _derivs(t: float, s: np.ndarray, P: np.ndarray, H: np.ndarray, fl: np.ndarray,
            F: np.ndarray, ds: np.ndarray, row: np.ndarray, loads: np.ndarray,
            record: bool) -> None:
    ramp = ramp_factor(t, P[P_RAMP_T])
    dirs = ramp if P[P_RAMP_DIRS] > 0.0 else 1.0
    Vc = P[P_VC] * ramp
    alpha = P[P_ALPHA] * dirs
    Vw = P[P_VW] * ramp
    nu = P[P_NU] * dirs
    amp = P[P_AMP] * ramp
    chi = P[P_CHI] * dirs
    psi = s[IPSI]
    u = s[IU]
    v = s[IV]
    r = s[IR]
    cps = math.cos(psi)
    sps = math.sin(psi)

    # relative current (eq. 2.100)
    uc = -Vc * math.cos(psi - alpha)
    vc = Vc * math.sin(psi - alpha)
    ur = u - uc
    vr = v - vc
    # hull (eq. 2.104-2.116)
    XH = P[P_QLD] * P[P_XUU] * ur * abs(ur)
    yc, nc = hull_lateral(ur, vr, r * P[P_L], P[P_KIJ:P_KIJ + 12],
                          P[P_MUTO:P_MUTO + 24].reshape((4, 6)))
    YH = P[P_QLD] * yc
    NH = P[P_QL2D] * nc
    # wind (eq. 2.117-2.120)
    XW, YW, NW = wind_force(u, v, psi, Vw, nu, P[P_FUJ:P_FUJ + 10], P[P_QAT], P[P_QAL],
                            P[P_LOA], P[P_XG])
    # waves: relative heading and table row (eq. 2.130-2.132)
    mu = chi + math.pi - psi
    heading_row(H, mu, row)
    a2 = amp * amp
    XD = a2 * row[H_DX] if P[P_SURGE_DRIFT] > 0.0 else 0.0
    YD = a2 * row[H_DY]
    ND = a2 * row[H_DN]
    # mooring (eq. 2.133, with the body components of the earth-frame fairlead forces)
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
    X = XH + XW + XT + XD
    Y = YH + YW + YT + YD
    N = NH + NW + NT + ND

    dr = 0.0
    if P[P_HORIZ] > 0.0:
        m = P[P_M]
        mx = P[P_MX]
        my = P[P_MY]
        ds[IX] = u * cps - v * sps
        ds[IY] = u * sps + v * cps
        ds[IPSI] = r
        ds[IU] = (X + (m + my) * v * r + (mx - my) * vc * r) / (m + mx)
        ds[IV] = (Y - (m + mx) * u * r - (my - mx) * uc * r) / (m + my)
        dr = N / P[P_IZT]
        ds[IR] = dr
    else:
        for i in range(6):
            ds[i] = 0.0

    e0 = 0.0
    e1 = 0.0
    e2 = 0.0
    if P[P_VERT] > 0.0:
        chi_to = chi + math.pi
        ph = (P[P_K] * (s[IX] * math.cos(chi_to) + s[IY] * math.sin(chi_to))
              - P[P_OMEGA] * t + P[P_PHASE])
        c = math.cos(ph)
        sn = math.sin(ph)
        e0 = amp * (row[H_E] * c - row[H_E + 1] * sn)
        e1 = amp * (row[H_E + 2] * c - row[H_E + 3] * sn)
        e2 = amp * (row[H_E + 4] * c - row[H_E + 5] * sn)
        f0 = e0
        f1 = e1
        f2 = e2
        if P[P_MOOR3D] > 0.0:
            f0 += FZ
            f1 += KT
            f2 += MT
        if P[P_ROLLYAW] > 0.0:
            f1 -= P[P_A46] * dr + P[P_B46] * r
        q0 = s[IZ]
        q1 = s[IPHI]
        q2 = s[ITH]
        d0 = s[IZD]
        d1 = s[IPHID]
        d2 = s[ITHD]
        Bm = P[P_B:P_B + 9]
        Cm = P[P_C:P_C + 9]
        g0 = f0 - (Bm[0] * d0 + Bm[1] * d1 + Bm[2] * d2) - (Cm[0] * q0 + Cm[1] * q1 + Cm[2] * q2)
        g1 = f1 - (Bm[3] * d0 + Bm[4] * d1 + Bm[5] * d2) - (Cm[3] * q0 + Cm[4] * q1 + Cm[5] * q2)
        g2 = f2 - (Bm[6] * d0 + Bm[7] * d1 + Bm[8] * d2) - (Cm[6] * q0 + Cm[7] * q1 + Cm[8] * q2)
        Mi = P[P_MINV:P_MINV + 9]
        ds[IZ] = d0
        ds[IPHI] = d1
        ds[ITH] = d2
        ds[IZD] = Mi[0] * g0 + Mi[1] * g1 + Mi[2] * g2
        ds[IPHID] = Mi[3] * g0 + Mi[4] * g1 + Mi[5] * g2
        ds[ITHD] = Mi[6] * g0 + Mi[7] * g1 + Mi[8] * g2
    else:
        for i in range(6, 12):
            ds[i] = 0.0

    if record:
        loads[0] = XH
        loads[1] = YH
        loads[2] = NH
        loads[3] = XW
        loads[4] = YW
        loads[5] = NW
        loads[6] = XD
        loads[7] = YD
        loads[8] = ND
        loads[9] = XT
        loads[10] = YT
        loads[11] = NT
        loads[L_VERT] = e0
        loads[L_VERT + 1] = e1
        loads[L_VERT + 2] = e2
        loads[L_VMOOR] = FZ if P[P_MOOR3D] > 0.0 else 0.0
        loads[L_VMOOR + 1] = KT if P[P_MOOR3D] > 0.0 else 0.0
        loads[L_VMOOR + 2] = MT if P[P_MOOR3D] > 0.0 else 0.0
        loads[L_RAMP] = ramp
        loads[L_MU] = mu % (2.0 * math.pi)
        loads[L_BETA] = math.atan2(-vr, ur)


@njit(cache=True)
def _step(W: np.ndarray, t: float, dt: float, P: np.ndarray, H: np.ndarray, fl: np.ndarray,
          F: np.ndarray, pos: np.ndarray, vel: np.ndarray, loads: np.ndarray) -> int:
    """One RK4 step of the twelve states in W[0]; W[1:7] is scratch. 0 = ok."""
    for j in range(F.shape[0]):
        for c in range(3):
            if not math.isfinite(F[j, c]):
                return 2
    s = W[0]
    k1 = W[W_K1]
    k2 = W[W_K2]
    k3 = W[W_K3]
    k4 = W[W_K4]
    tmp = W[W_TMP]
    row = W[W_ROW]
    n = s.shape[0]
    _derivs(t, s, P, H, fl, F, k1, row, loads, True)
    for i in range(n):
        tmp[i] = s[i] + 0.5 * dt * k1[i]
    _derivs(t + 0.5 * dt, tmp, P, H, fl, F, k2, row, loads, False)
    for i in range(n):
        tmp[i] = s[i] + 0.5 * dt * k2[i]
    _derivs(t + 0.5 * dt, tmp, P, H, fl, F, k3, row, loads, False)
    for i in range(n):
        tmp[i] = s[i] + dt * k3[i]
    _derivs(t + dt, tmp, P, H, fl, F, k4, row, loads, False)
    for i in range(n):
        tmp[i] = s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if not math.isfinite(tmp[i]):
            return 1
    for i in range(n):
        s[i] = tmp[i]
    fairlead_kinematics(s, P[P_ZG], fl, pos, vel)
    return 0


@njit(cache=True)
def _evaluate(W: np.ndarray, t: float, P: np.ndarray, H: np.ndarray, fl: np.ndarray,
              F: np.ndarray, pos: np.ndarray, vel: np.ndarray, loads: np.ndarray) -> None:
    """Loads and fairlead kinematics at the current state, without stepping."""
    _derivs(t, W[0], P, H, fl, F, W[W_K1], W[W_ROW], loads, True)
    fairlead_kinematics(W[0], P[P_ZG], fl, pos, vel)


class Vessel:
    """A moored ship-type floating structure: step it with the fairlead forces.

    Parameters
    ----------
    definition:
        A :class:`VesselDefinition`, or a path to / the text of a vessel file.
    tables:
        A table file path or an already read dataset; ``None`` (or "") uses the vessel
        file's ``seakeeping.table_file`` if it has one. Without tables the vertical motions stay
        zero and there is no wave drift (waves are then refused).
    environment:
        :class:`Environment` (waves, wind, current, ramp).
    fairleads:
        (n, 3) body coordinates of the fairleads from G (x forward, y to port, z up), m.
        :meth:`VesselDefinition.fairlead_from_hull` converts midship/waterline coordinates.
    initial_state:
        :class:`VesselState`; default all zero (G at the origin, heading x0, at rest).
    horizontal, vertical:
        integrate surge/sway/yaw, heave/roll/pitch (False holds them at the initial state).
    mooring_3d:
        also apply the vertical fairlead forces and the full moments to heave, roll, pitch.
    roll_yaw_coupling:
        the A46 r' + B46 r terms of eq. 2.141 in the roll equation (off: eq. 2.135).
    surge_drift:
        apply the table's surge drift force (the thesis neglects it, 2.5.3).
    """

    def __init__(self, definition: VesselDefinition | str | Path,
                 tables: str | Path | object | None = None,
                 environment: Environment | None = None,
                 fairleads: np.ndarray | list | None = None,
                 initial_state: VesselState | None = None, *,
                 horizontal: bool = True, vertical: bool = True, mooring_3d: bool = False,
                 roll_yaw_coupling: bool = False, surge_drift: bool = False) -> None:
        if not isinstance(definition, VesselDefinition):
            definition = load_vessel(definition)
        self.definition = vd = definition
        self.environment = env = environment if environment is not None else Environment()
        fl = np.zeros((0, 3)) if fairleads is None else np.array(fairleads, dtype=float)
        if fl.ndim == 1 and fl.size == 0:
            fl = fl.reshape(0, 3)
        if fl.ndim != 2 or fl.shape[1] != 3 or not np.all(np.isfinite(fl)):
            raise InputError("fairleads", fairleads, "must be finite (n, 3) body coordinates")
        self.fairleads = np.ascontiguousarray(fl)
        self.n_fairleads = n = fl.shape[0]

        self.wave = RegularWave.from_parameters(env.wave_height, env.wave_lambda_over_L,
                                                env.wave_period, env.wave_dir, vd.L_pp,
                                                env.wave_phase)
        if isinstance(tables, str) and not tables.strip():
            tables = None  # an empty FMU String parameter: the vessel file's table, if any
        if tables is None and vd.table_file is not None:
            tables = vd.table_file
        self.coefficients: SeakeepingCoefficients | None = None
        if tables is not None:
            ds = read_table_file(tables) if isinstance(tables, str | Path) else tables
            self.coefficients = coefficients_at(ds, self.wave.wavelength, vd.L_pp)
        if self.coefficients is None and env.wave_height > 0.0:
            raise InputError("table_file", None, "waves (wave_height > 0) need a hydrodynamic "
                                                 "table file")
        self.m_x, self.m_y, self.i_zz = self._added_masses()
        self.P = self._pack(horizontal, vertical and self.coefficients is not None, mooring_3d,
                            roll_yaw_coupling, surge_drift)
        if self.coefficients is not None:
            self.H = self.coefficients.headings
        else:
            self.H = np.zeros((2, H_COLS))
            self.H[1, 0] = 2.0 * math.pi
        self._W = np.zeros((7, N_STATE))
        self._pos = np.zeros((n, 3))
        self._vel = np.zeros((n, 3))
        self._loads = np.zeros(N_LOADS)
        self._zero_forces = np.zeros((n, 3))
        self._fshape = (n, 3)
        self.time = 0.0
        self._W[0] = (initial_state or VesselState()).to_array()
        if not np.all(np.isfinite(self._W[0])):
            raise InputError("initial_state", initial_state, "must be finite")
        self.evaluate(self._zero_forces)

    # ------------------------------------------------------------------ construction helpers
    def _added_masses(self) -> tuple[float, float, float]:
        vd = self.definition
        if vd.added_mass_method != "table":
            return float(vd.m_x), float(vd.m_y), float(vd.i_zz)
        if self.coefficients is None:
            raise InputError("added_mass.method", "table", "needs a hydrodynamic table file")
        a22, a66 = self.coefficients.A_sway_yaw_low
        if a22 <= 0.0 or a66 <= 0.0:
            raise InputError("added_mass.method", "table",
                             "the table has no positive Sway/Yaw added mass")
        return motora_surge(vd.mass, vd.L_pp, vd.volume), a22, a66

    def _pack(self, horizontal: bool, vertical: bool, moor3d: bool, rollyaw: bool,
              surge_drift: bool) -> np.ndarray:
        vd, env, wave = self.definition, self.environment, self.wave
        P = np.zeros(N_PARAMS)
        P[P_QLD] = 0.5 * vd.rho_water * vd.L_pp * vd.d
        P[P_QL2D] = 0.5 * vd.rho_water * vd.L_pp**2 * vd.d
        P[P_L] = vd.L_pp
        P[P_XUU] = vd.X_uu
        P[P_M] = vd.mass
        P[P_MX] = self.m_x
        P[P_MY] = self.m_y
        P[P_IZT] = vd.I_zz + self.i_zz
        P[P_QAT] = 0.5 * vd.rho_air * vd.A_T
        P[P_QAL] = 0.5 * vd.rho_air * vd.A_L
        P[P_LOA] = vd.L_oa
        P[P_XG] = vd.x_G
        P[P_VC] = env.current_speed
        P[P_ALPHA] = env.current_dir
        P[P_VW] = env.wind_speed
        P[P_NU] = env.wind_dir
        P[P_AMP] = wave.amplitude
        P[P_CHI] = env.wave_dir
        P[P_OMEGA] = wave.omega
        P[P_K] = wave.wavenumber
        P[P_PHASE] = wave.phase
        P[P_RAMP_T] = env.ramp_time
        P[P_RAMP_DIRS] = float(env.ramp_directions)
        P[P_HORIZ] = float(horizontal)
        P[P_VERT] = float(vertical)
        P[P_MOOR3D] = float(moor3d)
        P[P_ROLLYAW] = float(rollyaw)
        P[P_SURGE_DRIFT] = float(surge_drift)
        P[P_ZG] = vd.z_G
        P[P_KIJ:P_KIJ + 12] = vd.kijima
        P[P_MUTO:P_MUTO + 24] = np.asarray(vd.muto, dtype=float).ravel()
        P[P_FUJ:P_FUJ + 10] = vd.fujiwara
        c = self.coefficients
        if c is not None:
            M = self.rigid_body_matrix() + c.A
            B = c.B.copy()
            for i, zeta in enumerate(vd.damping_ratio):
                if zeta > 0.0:
                    B[i, i] += 2.0 * zeta * math.sqrt(max(c.C[i, i], 0.0) * M[i, i])
            try:
                Minv = np.linalg.inv(M)
            except np.linalg.LinAlgError as exc:
                raise InputError("table_file", "added_mass", "M + A (heave, roll, pitch) is "
                                                             "singular") from exc
            P[P_MINV:P_MINV + 9] = Minv.ravel()
            P[P_B:P_B + 9] = B.ravel()
            P[P_C:P_C + 9] = c.C.ravel()
            P[P_A46] = c.A46
            P[P_B46] = c.B46
        return P

    def rigid_body_matrix(self) -> np.ndarray:
        """Rigid-body mass matrix of (heave, roll, pitch) about G: diag(m, I_xx, I_yy)."""
        vd = self.definition
        return np.diag([vd.mass, vd.I_xx, vd.I_yy])

    # ------------------------------------------------------------------ stepping
    def step(self, t: float, dt: float, forces: np.ndarray | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
        """Advance from t to t + dt under the fairlead forces (n x 3, earth frame, N, ON the
        vessel, held constant over the step). Returns the fairlead positions and velocities
        at t + dt (n x 3, earth frame; views of internal buffers, overwritten by the next call).
        """
        if forces is None:
            forces = self._zero_forces
        elif not (isinstance(forces, np.ndarray) and forces.dtype == np.float64
                  and forces.flags.c_contiguous):
            forces = np.ascontiguousarray(forces, dtype=float)
        if forces.shape != self._fshape:
            raise InputError("fairlead_forces", forces.shape, f"must have shape {self._fshape}")
        if not dt > 0.0:
            raise InputError("dt", dt, "must be > 0")
        status = _step(self._W, t, dt, self.P, self.H, self.fairleads, forces, self._pos,
                       self._vel, self._loads)
        if status:
            if status == 2:
                bad = forces[~np.isfinite(forces).all(axis=1)]
                raise InputError("fairlead_forces", bad.tolist(), "must be finite numbers (N)")
            raise MoorcosimError(f"vessel state became non-finite in the step from t = {t:.6g}"
                                 f" s (dt = {dt:g} s); the state is kept at t")
        self.time = t + dt
        return self._pos, self._vel

    def evaluate(self, forces: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Loads and fairlead kinematics at the current state (no step): for initialisation."""
        f = self._zero_forces if forces is None else np.ascontiguousarray(forces, dtype=float)
        if f.shape != self._fshape:
            raise InputError("fairlead_forces", f.shape, f"must have shape {self._fshape}")
        _evaluate(self._W, self.time, self.P, self.H, self.fairleads, f, self._pos, self._vel,
                  self._loads)
        return self._pos, self._vel

    def settle_vertical(self, forces: np.ndarray) -> VesselState:
        """Set heave, roll, pitch to the static equilibrium C q = F under the mooring's
        vertical force and moments (as ``mooring_3d`` applies them); rates to zero."""
        if self.coefficients is None:
            raise InputError("table_file", None, "settle_vertical needs a hydrodynamic table")
        f = np.ascontiguousarray(forces, dtype=float)
        if f.shape != self._fshape:
            raise InputError("fairlead_forces", f.shape, f"must have shape {self._fshape}")
        fl = self.fairleads
        psi = self._W[0, IPSI]
        xj = f[:, 0] * math.cos(psi) + f[:, 1] * math.sin(psi)
        yj = -f[:, 0] * math.sin(psi) + f[:, 1] * math.cos(psi)
        rhs = np.array([f[:, 2].sum(), np.sum(fl[:, 1] * f[:, 2] - fl[:, 2] * yj),
                        np.sum(fl[:, 2] * xj - fl[:, 0] * f[:, 2])])
        q = np.linalg.solve(self.coefficients.C, rhs)
        self._W[0, IZ:IZ + 3] = q
        self._W[0, IZD:IZD + 3] = 0.0
        self.evaluate(f)
        return self.state

    # ------------------------------------------------------------------ state
    @property
    def state(self) -> VesselState:
        return VesselState.from_array(self._W[0])

    @state.setter
    def state(self, value: VesselState) -> None:
        a = value.to_array()
        if not np.all(np.isfinite(a)):
            raise InputError("state", value, "must be finite")
        self._W[0] = a

    def get_state(self) -> np.ndarray:
        """Time and the twelve states as one array (a copy): for FMU roll-back."""
        return np.concatenate(([self.time], self._W[0]))

    def set_state(self, saved: np.ndarray) -> None:
        """Restore what :meth:`get_state` returned."""
        a = np.asarray(saved, dtype=float)
        if a.shape != (N_STATE + 1,) or not np.all(np.isfinite(a)):
            raise InputError("state", a, f"must be {N_STATE + 1} finite numbers from get_state")
        self.time = float(a[0])
        self._W[0] = a[1:]
        self.evaluate()

    # ------------------------------------------------------------------ outputs
    @property
    def fairlead_positions(self) -> np.ndarray:
        return self._pos

    @property
    def fairlead_velocities(self) -> np.ndarray:
        return self._vel

    def outputs(self) -> dict[str, float]:
        """The FMU's motion outputs: x, y (G, earth), z (heave of G), roll, pitch, yaw, u, v, r."""
        s = self._W[0]
        return {"x": float(s[IX]), "y": float(s[IY]), "z": float(s[IZ]),
                "roll": float(s[IPHI]), "pitch": float(s[ITH]), "yaw": float(s[IPSI]),
                "u": float(s[IU]), "v": float(s[IV]), "r": float(s[IR])}

    @property
    def state_vector(self) -> np.ndarray:
        """The twelve states (``STATE_NAMES`` order) as a read-only view of the internal
        buffer, updated in place by step, set_state and the state setter (for the FMU's
        output path: no copy, no allocation)."""
        view = self._W[0].view()
        view.flags.writeable = False
        return view

    @property
    def load_record(self) -> np.ndarray:
        """The raw loads record behind :attr:`loads` as a read-only view (``N_LOADS``
        values, updated in place): X, Y, N of each of ``LOAD_NAMES`` (body frame, about G),
        then wave excitation and mooring heave F, roll K, pitch M at ``L_VERT`` and
        ``L_VMOOR``, the ramp factor at ``L_RAMP``, mu at ``L_MU`` and beta* at ``L_BETA``."""
        view = self._loads.view()
        view.flags.writeable = False
        return view

    @property
    def loads(self) -> dict[str, np.ndarray]:
        """Force breakdown (X, Y, N; body frame, about G) at the start of the last step."""
        ld = self._loads
        out = {name: ld[3 * i:3 * i + 3].copy() for i, name in enumerate(LOAD_NAMES)}
        out["total"] = sum(out[nm] for nm in LOAD_NAMES)
        out["wave_excitation"] = ld[L_VERT:L_VERT + 3].copy()  # heave F, roll K, pitch M
        out["mooring_vertical"] = ld[L_VMOOR:L_VMOOR + 3].copy()
        return out

    @property
    def ramp(self) -> float:
        return float(self._loads[L_RAMP])

    @property
    def relative_wave_heading(self) -> float:
        """mu (rad, 0 = following sea) at the start of the last step."""
        return float(self._loads[L_MU])

    @property
    def relative_drift_angle(self) -> float:
        """beta* (rad) at the start of the last step."""
        return float(self._loads[L_BETA])

    def describe(self) -> dict:
        """The resolved inputs (for logs): masses, added masses, wave, environment."""
        vd = self.definition
        d = {"name": vd.name, "mass": vd.mass, "I_xx": vd.I_xx, "I_yy": vd.I_yy,
             "I_zz": vd.I_zz, "m_x": self.m_x, "m_y": self.m_y, "i_zz": self.i_zz,
             "added_mass_method": vd.added_mass_method, "muto_notes": list(vd.muto_notes),
             "wave_omega": self.wave.omega, "wavelength": self.wave.wavelength,
             "g": GRAVITY, "environment": asdict(self.environment)}
        if self.coefficients is not None:
            d["table_lambda_over_L"] = self.coefficients.lambda_over_L
        return d
