"""``MooringLine``: one line, from its definition to static equilibrium and time stepping.

Frames: earth frame, z up, 0 at the still-water level, seabed at z = -depth (DESIGN.md). The
thesis's line frame (origin at the anchor, eq. 3.4) is used only inside the statics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConvergenceError, InputError
from ..shipped import shipped_file
from . import kernels as K
from .catenary import (
    CatenaryError,
    CatenaryLine,
    CatenarySolution,
    solve_catenary,
    solve_for_pretension,
)
from .linefile import LineDefinition
from .lumped_statics import LumpedStatics, anchor_distance_for_pretension, solve_lumped_statics
from .mesh import LineMesh, anchor_weight_in_water, build_mesh

MAX_REDO = 8  # re-solves of one step after contact/slack changes


def default_line_path(package_dir: Path | None = None) -> str:
    """The Chapter-5 line of thesis Table 5.1 shipped with the package (the FMU's default)."""
    return str(shipped_file("lines", "table51.toml", package_dir=package_dir))


@dataclass(frozen=True)
class LineState:
    """Everything that evolves in time (for get/set FMU state and roll-back)."""

    X: np.ndarray
    T: np.ndarray
    istate: np.ndarray
    fstate: np.ndarray
    out: np.ndarray


def place_anchor(line: LineDefinition) -> tuple[LineDefinition, CatenarySolution]:
    """Resolve ``[pretension]`` into an anchor position; return the line and its catenary."""
    cl = CatenaryLine.from_definition(line)
    fx, fy, fz = line.fairlead
    Z = fz + line.depth
    if line.pretension is not None:
        sol = solve_for_pretension(cl, line.pretension.horizontal, Z)
        b = math.radians(line.pretension.bearing_deg)
        return line.with_anchor(fx + sol.X * math.cos(b), fy + sol.X * math.sin(b)), sol
    X = math.hypot(fx - line.anchor.x, fy - line.anchor.y)
    return line, solve_catenary(cl, X, Z)


def _vec3(value, buffer: np.ndarray) -> np.ndarray:
    """``value`` as a contiguous float64 (3,) array: itself when it is one, else copied."""
    if (type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (3,)
            and value.flags.c_contiguous):
        return value
    buffer[:] = value
    return buffer


class MooringLine:
    """A 3-D lumped-mass mooring line (thesis chapters 3 and 4).

    Parameters
    ----------
    line : the validated line definition (``load_line``); its fairlead is the initial position.
    dt_internal : internal time step h (s); ``step`` may be called with any multiple of it.
    current_speed, current_dir : surface current (m/s) and the direction it comes FROM (rad,
        earth frame, counter-clockwise from x0); the speed ramps in over ``ramp_time``.
    planar : the 2-D mode of thesis 4.5: nodes move only in the vertical plane through the
        anchor and the initial fairlead; the fairlead input and the force are projected on it.
    start_time : the time of the initial state (s).
    """

    def __init__(self, line: LineDefinition, *, dt_internal: float = 0.01,
                 current_speed: float = 0.0, current_dir: float = 0.0, ramp_time: float = 0.0,
                 planar: bool = False, start_time: float = 0.0) -> None:
        for key, value, ok, allowed in (
            ("dt_internal", dt_internal, dt_internal > 0.0, "must be > 0"),
            ("current_speed", current_speed, current_speed >= 0.0, "must be >= 0"),
            ("current_dir", current_dir, True, ""),
            ("ramp_time", ramp_time, ramp_time >= 0.0, "must be >= 0"),
            ("start_time", start_time, True, ""),
        ):
            if not math.isfinite(value):
                raise InputError(key, value, "must be finite")
            if not ok:
                raise InputError(key, value, allowed)
        pretension = line.pretension
        self.definition, self.catenary = place_anchor(line)
        line = self.definition
        self.dt_internal = float(dt_internal)
        self.planar = bool(planar)
        self.mesh: LineMesh = build_mesh(line)
        anchor = np.array([line.anchor.x, line.anchor.y, -line.depth])
        fairlead = np.array(line.fairlead, dtype=float)
        self.placement = "catenary" if pretension is not None else "given"
        try:
            self.statics: LumpedStatics = solve_lumped_statics(self.mesh, anchor, fairlead,
                                                               H_guess=self.catenary.H)
        except CatenaryError as exc:
            if pretension is None or "slack" not in str(exc):
                raise
            # The catenary's anchor distance leaves the discretised line slack (its touchdown
            # bend is sharper than an element): place the anchor for the same pretension with
            # the lumped-mass model instead (docs/mooring.md, 4.2).
            X = anchor_distance_for_pretension(self.mesh, pretension.horizontal,
                                               fairlead[2] + line.depth)
            b = math.radians(pretension.bearing_deg)
            self.definition = line = line.with_anchor(fairlead[0] + X * math.cos(b),
                                                      fairlead[1] + X * math.sin(b))
            anchor = np.array([line.anchor.x, line.anchor.y, -line.depth])
            self.catenary = solve_catenary(CatenaryLine.from_definition(line),
                                           X, fairlead[2] + line.depth)
            self.statics = solve_lumped_statics(self.mesh, anchor, fairlead,
                                                H_guess=pretension.horizontal)
            self.placement = "lumped"
        nn, ne = self.mesh.n_nodes, self.mesh.n_elements
        self._nn, self._ne = nn, ne

        eh = fairlead[:2] - anchor[:2]
        eh /= np.hypot(*eh)
        p = np.zeros(K.N_PARAMS)
        p[K.PA_DEPTH] = line.depth
        p[K.PA_CURRENT_SPEED] = current_speed
        p[K.PA_CURRENT_COS] = math.cos(current_dir)
        p[K.PA_CURRENT_SIN] = math.sin(current_dir)
        p[K.PA_RAMP_TIME] = ramp_time
        p[K.PA_TOL] = line.solver.tolerance
        p[K.PA_POS_TOL] = line.solver.position_tolerance
        p[K.PA_MAX_ITER] = line.solver.max_iterations
        p[K.PA_FRICTION_VELOCITY] = line.soil.friction_velocity
        p[K.PA_PLANAR] = 1.0 if planar else 0.0
        p[K.PA_PLANE_EX], p[K.PA_PLANE_EY] = eh
        p[K.PA_ANCHOR_FIXED] = 1.0 if line.anchor.fixed else 0.0
        p[K.PA_ANCHOR_MASS] = line.anchor.mass + line.anchor.effective_added_mass(
            line.water_density)
        p[K.PA_ANCHOR_DAMPING] = line.anchor.damping
        p[K.PA_ANCHOR_GRIP] = anchor_weight_in_water(line) * line.soil.lambda_a
        p[K.PA_LAMBDA_C] = line.soil.lambda_c
        p[K.PA_ALLOW_COMPRESSION] = 1.0 if line.solver.allow_compression else 0.0
        p[K.PA_MAX_REDO] = MAX_REDO
        p[K.PA_MAX_REACH] = 1.5 * line.total_length
        self._params = p

        self._X = np.empty((3, nn, 3))
        self._X[:] = self.statics.positions
        self._T = self.statics.tensions.copy()
        self._istate = np.zeros(nn + ne + K.N_ISTATE_EXTRA, dtype=np.int64)
        self._istate[:nn] = self.statics.on_seabed
        self._fstate = np.zeros(K.N_FSTATE)
        self._fstate[K.FS_TIME] = start_time
        self._W3 = np.zeros((K.N_W3, nn, 3))
        self._W1 = np.zeros((K.N_W1, nn))
        self._Bm = np.zeros((3, 3))
        self._pf = np.zeros(3)
        self._pos = np.zeros(3)
        self._vel = np.zeros(3)
        self._zero = np.zeros(3)
        self._last_dt = -1.0
        self._last_n = 0
        self._node, self._elem = self.mesh.node, self.mesh.elem
        self._out = np.zeros(K.N_OUT)
        K.outputs(self._vel, self._X, self._T, self.mesh.node, self.mesh.elem, self._params,
                  self._istate, self._fstate, self._out)
        self._force = self._out[K.OUT_FX:K.OUT_FZ + 1]
        self._force_view = self._force.view()
        self._force_view.flags.writeable = False

    # ---------------------------------------------------------------------------- stepping
    def step(self, t: float, dt: float, fairlead_position, fairlead_velocity=None
             ) -> np.ndarray:
        """Advance from t to t + dt with the fairlead at ``position + velocity * (tau - t)``.

        Returns the force on the vessel at the fairlead (N, earth frame) at t + dt, as a
        read-only view that the next step overwrites (copy it to keep it).
        Raises InputError for bad arguments (non-finite, below the seabed, beyond 1.5 line
        lengths from the anchor) and ConvergenceError when the Newton iteration fails; the
        line then holds the last internal step that converged (see ``time``).
        """
        if dt != self._last_dt:
            self._last_n = self._substeps(dt)
            self._last_dt = dt
        now = self._fstate[0]  # kernels.FS_TIME
        if abs(t - now) > 1e-9 * max(1.0, abs(now)) + 1e-12:
            raise InputError("t", t, f"must equal the line's time {float(now)!r} (use set_state "
                                     "to roll back)")
        n, h = self._last_n, self.dt_internal
        pos = _vec3(fairlead_position, self._pos)
        vel = self._zero if fairlead_velocity is None else _vec3(fairlead_velocity, self._vel)
        status = K.advance(n, h, pos, vel, self._X, self._T, self._node, self._elem,
                           self._params, self._istate, self._fstate, self._W3, self._W1,
                           self._Bm, self._pf, self._out)
        if status != K.STATUS_OK:
            if status == K.STATUS_BAD_INPUT:
                raise InputError("fairlead position/velocity", (list(pos), list(vel)),
                                 "must be finite, above the seabed (z > "
                                 f"{-self._params[K.PA_DEPTH]}) and within "
                                 f"{self._params[K.PA_MAX_REACH]:.0f} m of the anchor")
            self._raise_failure(status)
        return self._force_view

    def _substeps(self, dt: float) -> int:
        h = self.dt_internal
        n = int(round(dt / h)) if math.isfinite(dt) and dt > 0.0 else 0
        if n < 1 or abs(n * h - dt) > 1e-9 * dt:
            raise InputError("dt", dt, f"must be a positive whole multiple of dt_internal = {h}")
        return n

    def _raise_failure(self, status: int) -> None:
        extra = self._nn + self._ne
        e = int(self._istate[extra + K.IS_FAIL_ELEMENT])
        seg = int(self.mesh.segment_of_element[e]) + 1
        s_mid = 0.5 * (self.mesh.arc_length[e] + self.mesh.arc_length[e + 1])
        what = ("mooring line Newton iteration" if status == K.STATUS_NO_CONVERGENCE
                else "mooring line (non-finite value)")
        failed_at = self._fstate[K.FS_TIME] + self.dt_internal
        strain = self._T / self.mesh.elem[:, 1]
        k = int(np.argmax(strain))
        where = (f"element {e + 1} (segment {seg}, {s_mid:.1f} m from the anchor); largest "
                 f"tension {self._T[k] / 1e6:.3g} MN, a strain of {100 * strain[k]:.3g} percent")
        if strain[k] > 0.05:
            where += " (the line is overstretched: it would have broken long before)"
        raise ConvergenceError(what, failed_at, float(self._fstate[K.FS_RESIDUAL]), where,
                               int(self._istate[extra + K.IS_LAST_ITER]))

    # ------------------------------------------------------------------------------ state
    def get_state(self) -> LineState:
        return LineState(self._X.copy(), self._T.copy(), self._istate.copy(),
                         self._fstate.copy(), self._out.copy())

    def set_state(self, state: LineState) -> None:
        if state.X.shape != self._X.shape:
            raise InputError("state", state.X.shape, f"must be of a line with {self._nn} nodes")
        self._X[:] = state.X
        self._T[:] = state.T
        self._istate[:] = state.istate
        self._fstate[:] = state.fstate
        self._out[:] = state.out

    # -------------------------------------------------------------------------- readouts
    @property
    def time(self) -> float:
        return float(self._fstate[K.FS_TIME])

    @property
    def force(self) -> np.ndarray:
        """Force on the vessel at the fairlead (N, earth frame), read-only view."""
        return self._force_view

    @property
    def positions(self) -> np.ndarray:
        """Node positions (n_nodes, 3), anchor first (a copy)."""
        return self._X[0].copy()

    @property
    def tensions(self) -> np.ndarray:
        """Element tensions (n_elements,), anchor first (a copy)."""
        return self._T.copy()

    @property
    def on_seabed(self) -> np.ndarray:
        return self._istate[: self._nn].astype(bool)

    @property
    def slack(self) -> np.ndarray:
        return self._istate[self._nn: self._nn + self._ne].astype(bool)

    @property
    def anchor_moving(self) -> bool:
        return bool(self._istate[self._nn + self._ne + K.IS_ANCHOR_MOVING])

    def output(self, name: str) -> float:
        return float(self._out[getattr(K, "OUT_" + name.upper())])

    @property
    def tension_fairlead(self) -> float:
        return float(self._out[K.OUT_T_FAIRLEAD])

    @property
    def tension_anchor(self) -> float:
        return float(self._out[K.OUT_T_ANCHOR])

    @property
    def anchor_position(self) -> np.ndarray:
        return self._X[0, 0].copy()

    @property
    def laid_length(self) -> float:
        return float(self._out[K.OUT_LAID_LENGTH])

    @property
    def iterations(self) -> int:
        return int(self._out[K.OUT_ITERATIONS])

    @property
    def residual(self) -> float:
        return float(self._out[K.OUT_RESIDUAL])

    @property
    def holding_force(self) -> float:
        return float(self._out[K.OUT_HOLDING])

    @property
    def outputs(self) -> np.ndarray:
        """All outputs (see kernels.OUT_*), read-only view."""
        v = self._out.view()
        v.flags.writeable = False
        return v
