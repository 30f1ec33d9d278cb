"""FMI 2.0 co-simulation adapter of the vessel (``moorcosim.vessel.Vessel``).

This file holds no physics: it maps FMI variables onto a ``Vessel`` and back. It is the slave
module of ``Vessel.fmu`` (built by ``moorcosim build-fmus``), which bundles the ``moorcosim``
package in its resources.

Fairlead coordinates (parameters ``fairlead<k>_xb``, ``_yb``, ``_zb``) are given in the body
frame from the hull's reference point, as the thesis's tables give them: x forward of midship,
y to port of the centreline, z up from the still waterline at rest (m). The vessel file's G
(``x_G``, ``KG``, ``d``) converts them (``VesselDefinition.fairlead_from_hull``); a bellmouth at
the keel on the centreline, 160 m forward of midship, is (160, 0, -d).

Errors, logging and the Real value plumbing are those of ``moorcosim_slave.MoorcosimSlave``
(bundled beside this file): every problem is logged with status Error, naming it, and the
next ``fmi2DoStep`` returns fmi2Discard; outputs keep their last valid values, never NaN. See
docs/fmus.md.
"""

from __future__ import annotations

import math

import numpy as np
from moorcosim_slave import MoorcosimSlave
from pythonfmu import Boolean, Fmi2Causality, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

from moorcosim.errors import MoorcosimError
from moorcosim.shipped import bundled_package
from moorcosim.vessel import (
    LOAD_NAMES,
    STATE_NAMES,
    Environment,
    VesselState,
    default_vessel_path,
    load_vessel,
)
from moorcosim.vessel import Vessel as VesselModel
from moorcosim.vessel.model import L_BETA, L_MU, L_RAMP, L_VERT, L_VMOOR, N_LOADS

MAX_FAIRLEADS = 12
"""Fairleads the FMU has variables for; ``n_fairleads`` of them are used."""

_ENV = {
    "wave_height": ("m", "Regular wave height, crest to trough (0: no waves)", 0.0),
    "wave_lambda_over_L": ("", "Wavelength over L_pp (used when wave_period = 0)", 1.0),
    "wave_period": ("s", "Wave period; > 0 overrides wave_lambda_over_L", 0.0),
    "wave_dir": ("rad", "Direction the waves come FROM, earth frame, from x0 CCW", 0.0),
    "wave_phase": ("rad", "Phase of the wave elevation at the earth origin at t = 0", 0.0),
    "wind_speed": ("m/s", "Wind speed (uniform)", 0.0),
    "wind_dir": ("rad", "Direction the wind comes FROM, earth frame, from x0 CCW", 0.0),
    "current_speed": ("m/s", "Surface current speed (the hull sees it uniform)", 0.0),
    "current_dir": ("rad", "Direction the current comes FROM, earth frame, from x0 CCW", 0.0),
    "ramp_time": ("s", "Wave amplitude, wind and current speeds ramp in over this time "
                       "(half-cosine from the start of the run at t = 0)", 0.0),
}
# initial-state parameter -> (unit, description, VesselState field)
_INITIAL = {
    "initial_x": ("m", "Initial x of G, earth frame", "x"),
    "initial_y": ("m", "Initial y of G, earth frame", "y"),
    "initial_z": ("m", "Initial heave of G (0 at rest)", "heave"),
    "initial_roll": ("rad", "Initial roll (positive lifts the port side)", "roll"),
    "initial_pitch": ("rad", "Initial pitch (positive lowers the bow)", "pitch"),
    "initial_yaw": ("rad", "Initial heading psi from x0, CCW", "psi"),
    "initial_u": ("m/s", "Initial surge velocity (body frame)", "u"),
    "initial_v": ("m/s", "Initial sway velocity (body frame, to port)", "v"),
    "initial_r": ("rad/s", "Initial yaw rate", "r"),
    "initial_heave_rate": ("m/s", "Initial heave velocity", "heave_rate"),
    "initial_roll_rate": ("rad/s", "Initial roll rate", "roll_rate"),
    "initial_pitch_rate": ("rad/s", "Initial pitch rate", "pitch_rate"),
}
_FAIRLEAD_AXES = {
    "xb": "forward of midship",
    "yb": "to port of the centreline",
    "zb": "up from the still waterline at rest (the keel is at -draught)",
}
FAIRLEAD_PARAMETERS = {
    f"fairlead{k}_{ax}": ("m", f"Fairlead {k}, body frame, {where}")
    for k in range(1, MAX_FAIRLEADS + 1) for ax, where in _FAIRLEAD_AXES.items()
}
STRING_PARAMETERS = {
    "vessel_file": ("", "Path to a vessel file (TOML/JSON), or its text; empty: the shipped "
                        "ESSO OSAKA file"),
    "table_file": ("", "Hydrodynamic table file (netCDF); empty: the vessel file's "
                       "seakeeping.table_file, if any (without a table no vertical motions, "
                       "no wave drift, no waves)"),
}
INTEGER_PARAMETERS = {"n_fairleads": ("", f"Number of fairleads used (0 to {MAX_FAIRLEADS})")}
# name -> (description, Vessel keyword, default)
BOOLEAN_PARAMETERS = {
    "ramp_directions": ("Ramp the wave, wind and current directions from 0 too",
                        "ramp_directions", False),
    "horizontal": ("Integrate surge, sway, yaw (false: held at the initial state)",
                   "horizontal", True),
    "vertical": ("Integrate heave, roll, pitch (needs a table; false: held)", "vertical", True),
    "mooring_3d": ("Apply the vertical fairlead forces and the full moments to heave, roll, "
                   "pitch", "mooring_3d", False),
    "roll_yaw_coupling": ("A46 r' + B46 r terms of thesis eq. 2.141 in the roll equation",
                          "roll_yaw_coupling", False),
    "surge_drift": ("Apply the table's surge drift force (the thesis neglects it)",
                    "surge_drift", False),
}

REAL_PARAMETERS = {**{n: s[:2] for n, s in _ENV.items()}, **FAIRLEAD_PARAMETERS,
                   **{n: s[:2] for n, s in _INITIAL.items()}}
INPUTS = {
    f"fairlead{k}_F{c}": ("N", f"Force ON THE VESSEL at fairlead {k}, {c}, earth frame")
    for k in range(1, MAX_FAIRLEADS + 1) for c in "xyz"
}

# ------------------------------------------------------------------------- output buffer
# One buffer holds every output, in the order of the variables (value references), so that a
# getReal of all outputs in that order is one slice: [0:12) the states in STATE_NAMES order,
# [12:84) per fairlead x, y, z, vx, vy, vz, [84:84 + N_LOADS) the vessel's loads record.
O_FAIRLEADS = len(STATE_NAMES)
O_LOADS = O_FAIRLEADS + 6 * MAX_FAIRLEADS
N_OUT = O_LOADS + N_LOADS

_STATE_OUTPUTS = {  # state name -> (output name, unit, description)
    "x": ("x", "m", "x of G, earth frame"),
    "y": ("y", "m", "y of G, earth frame"),
    "psi": ("yaw", "rad", "Heading psi from x0, CCW (not wrapped)"),
    "u": ("u", "m/s", "Surge velocity of G, body frame"),
    "v": ("v", "m/s", "Sway velocity of G, body frame (to port)"),
    "r": ("r", "rad/s", "Yaw rate"),
    "heave": ("z", "m", "Heave of G (0 at rest; G is at KG - d + z above the waterline)"),
    "roll": ("roll", "rad", "Roll (positive lifts the port side)"),
    "pitch": ("pitch", "rad", "Pitch (positive lowers the bow)"),
    "heave_rate": ("heave_rate", "m/s", "Heave velocity"),
    "roll_rate": ("roll_rate", "rad/s", "Roll rate"),
    "pitch_rate": ("pitch_rate", "rad/s", "Pitch rate"),
}
_LOAD_WORDS = {"hull": "hull (Kijima/Muto, relative current)", "wind": "wind (Fujiwara)",
               "drift": "wave drift", "mooring": "mooring (fairlead forces)"}
_VERTICAL = (("F_heave", "N", "heave force"), ("K_roll", "N.m", "roll moment"),
             ("M_pitch", "N.m", "pitch moment"))
_LAST = "at the start of the last step"

# name -> (unit, description, index into the output buffer); registered in this order
OUTPUTS = {}
for _i, _state in enumerate(STATE_NAMES):
    _name, _unit, _desc = _STATE_OUTPUTS[_state]
    OUTPUTS[_name] = (_unit, _desc, _i)
for _k in range(MAX_FAIRLEADS):
    for _c, _q in enumerate(("x", "y", "z", "vx", "vy", "vz")):
        _what = "position" if _c < 3 else "velocity"
        OUTPUTS[f"fairlead{_k + 1}_{_q}"] = (
            "m" if _c < 3 else "m/s",
            f"Fairlead {_k + 1} {_what} {_q[-1]}, earth frame (0 if unused)",
            O_FAIRLEADS + 6 * _k + _c)
for _i, _load in enumerate(LOAD_NAMES):
    for _c, (_ax, _unit) in enumerate((("X", "N"), ("Y", "N"), ("N", "N.m"))):
        OUTPUTS[f"{_ax}_{_load}"] = (_unit, f"{_ax} of the {_LOAD_WORDS[_load]} load, body "
                                            f"frame, about G, {_LAST}", O_LOADS + 3 * _i + _c)
for _c, (_name, _unit, _what) in enumerate(_VERTICAL):
    OUTPUTS[f"wave_{_name}"] = (_unit, f"First-order wave exciting {_what} {_LAST}",
                                O_LOADS + L_VERT + _c)
for _c, (_name, _unit, _what) in enumerate(_VERTICAL):
    OUTPUTS[f"mooring_{_name}"] = (_unit, f"Mooring {_what} (0 unless mooring_3d) {_LAST}",
                                   O_LOADS + L_VMOOR + _c)
OUTPUTS["ramp"] = ("", f"Environment ramp factor (0 to 1) {_LAST}", O_LOADS + L_RAMP)
OUTPUTS["wave_heading"] = ("rad", "Relative wave heading mu of the tables (0 following sea, "
                                  f"pi head sea) {_LAST}", O_LOADS + L_MU)
OUTPUTS["drift_angle"] = ("rad", "Drift angle beta* of the hull through the water (> 0: "
                                 f"moving to starboard) {_LAST}", O_LOADS + L_BETA)
assert [spec[2] for spec in OUTPUTS.values()] == list(range(N_OUT))

UNITS = {name: spec[0] for group in (REAL_PARAMETERS, INPUTS, OUTPUTS)
         for name, spec in group.items() if spec[0]}


class Vessel(MoorcosimSlave):
    """The FMU's slave (pythonfmu takes the model name from the class name)."""

    author = "moorcosim"
    description = ("Moored ship-type vessel (thesis 2.5-2.7, 3.3): MMG surge/sway/yaw with "
                   "current, wind, wave drift and mooring forces; heave/roll/pitch from "
                   "hydrodynamic tables. Fairlead forces in, motions and fairlead positions "
                   "and velocities out")

    WHAT = "vessel"

    def __init__(self, **kwargs):
        super().__init__(__file__, **kwargs)
        self._str = {name: "" for name in STRING_PARAMETERS}
        self._n_fairleads = 0
        self._n3 = 0  # 3 x the fairleads in use: the inputs that are checked and used
        self._bool = {name: spec[2] for name, spec in BOOLEAN_PARAMETERS.items()}
        self._par = {name: spec[2] for name, spec in _ENV.items()}
        self._par.update({name: 0.0 for name in FAIRLEAD_PARAMETERS})
        self._par.update({name: 0.0 for name in _INITIAL})
        self._vessel: VesselModel | None = None
        self._F = np.zeros((MAX_FAIRLEADS, 3))  # the force inputs, earth frame, N
        self._inputs = self._F.reshape(-1)  # view: the inputs in variable order
        self._Fused = self._F[:0]
        self._set_outputs(np.zeros(N_OUT))  # every output (see OUTPUTS)
        self._out_fairleads = self._out[O_FAIRLEADS:O_LOADS].reshape(MAX_FAIRLEADS, 6)

        fixed = Fmi2Variability.fixed
        par = Fmi2Causality.parameter
        for name, (_, desc) in STRING_PARAMETERS.items():
            self.register_variable(String(name, causality=par, variability=fixed,
                                          description=desc, getter=self._getter(self._str, name),
                                          setter=self._setter(self._str, name, str)))
        self.register_variable(Integer("n_fairleads", causality=par, variability=fixed,
                                       description=INTEGER_PARAMETERS["n_fairleads"][1],
                                       getter=lambda: self._n_fairleads,
                                       setter=self._set_n_fairleads))
        for name, (_, desc) in REAL_PARAMETERS.items():
            self.register_variable(Real(name, causality=par, variability=fixed,
                                        description=desc, getter=self._getter(self._par, name),
                                        setter=self._setter(self._par, name, float)))
        for name, (desc, _, _) in BOOLEAN_PARAMETERS.items():
            self.register_variable(Boolean(name, causality=par, variability=fixed,
                                           description=desc,
                                           getter=self._getter(self._bool, name),
                                           setter=self._setter(self._bool, name, bool)))
        for j, (name, (_, desc)) in enumerate(INPUTS.items()):
            self.register_variable(Real(name, causality=Fmi2Causality.input,
                                        variability=Fmi2Variability.continuous,
                                        description=desc, getter=self._input_getter(j),
                                        setter=self._input_setter(j, name)))
        self._out_index = {}  # value reference -> index into the output buffer
        for name, (_, desc, idx) in OUTPUTS.items():
            var = Real(name, causality=Fmi2Causality.output,
                       variability=Fmi2Variability.continuous, description=desc,
                       getter=self._output_getter(idx))
            self.register_variable(var)
            self._out_index[var.value_reference] = idx
        by_name = {v.name: v.value_reference for v in self.vars.values()}
        self._input_vrs = [by_name[n] for n in INPUTS]
        self._finish_registration()

    # ------------------------------------------------------------------ variable access
    @staticmethod
    def _getter(store: dict, name: str):
        return lambda: store[name]

    @staticmethod
    def _setter(store: dict, name: str, kind):
        def setter(value) -> None:
            store[name] = kind(value)

        return setter

    def _set_n_fairleads(self, value: int) -> None:
        self._n_fairleads = int(value)
        if self._vessel is None:  # a fixed parameter: once built, the vessel's count holds
            self._n3 = 3 * min(max(self._n_fairleads, 0), MAX_FAIRLEADS)

    def _input_getter(self, j: int):
        return lambda: self._inputs[j]

    def _input_setter(self, j: int, name: str):
        def setter(value: float) -> None:
            if j < self._n3 and not math.isfinite(value):
                self._error(f"{name} = {value}: must be a finite number (N)")
                return
            self._inputs[j] = value  # unused fairleads' inputs are stored and ignored

        return setter

    # ---------------------------------------------------------------------- life cycle
    @property
    def _model(self):
        return self._vessel

    def _build(self) -> None:
        """The vessel from the parameters: the outputs hold its initial state and the fairlead
        positions and velocities computed from it."""
        self._vessel = None
        n = self._n_fairleads
        if not 0 <= n <= MAX_FAIRLEADS:
            raise _ParameterError(f"n_fairleads = {n}: must be an integer from 0 to "
                                  f"{MAX_FAIRLEADS}")
        for name, value in self._par.items():
            if not math.isfinite(value):
                raise _ParameterError(f"{name} = {value}: must be a finite number")
        bad = np.flatnonzero(~np.isfinite(self._inputs[:3 * n]))
        if bad.size:
            name = list(INPUTS)[bad[0]]
            raise _ParameterError(f"{name} = {self._inputs[bad[0]]} (start value): must be a "
                                  "finite number (N)")
        vd = load_vessel(self._str["vessel_file"].strip()
                         or default_vessel_path(bundled_package(self.resources)))
        p = self._par
        fairleads = [vd.fairlead_from_hull(p[f"fairlead{k}_xb"], p[f"fairlead{k}_yb"],
                                           p[f"fairlead{k}_zb"]) for k in range(1, n + 1)]
        env = Environment(**{name: p[name] for name in _ENV},
                          ramp_directions=self._bool["ramp_directions"])
        state = VesselState(**{s: p[name] for name, (_, _, s) in _INITIAL.items()})
        options = {kw: self._bool[name] for name, (_, kw, _) in BOOLEAN_PARAMETERS.items()
                   if kw != "ramp_directions"}
        vessel = VesselModel(vd, self._str["table_file"], env,
                             fairleads=np.array(fairleads, dtype=float).reshape(n, 3),
                             initial_state=state, **options)
        vessel.time = self._start_time
        # compile the step now, not in the first (timed) doStep: one step, then roll back
        saved = vessel.get_state()
        try:
            vessel.step(vessel.time, 1e-3)
        except MoorcosimError:
            pass  # the first doStep will report it
        vessel.set_state(saved)
        self._Fused = self._F[:n]
        self._n3 = 3 * n
        vessel.evaluate(self._Fused)
        self._vessel = vessel
        self._state_view = vessel.state_vector
        self._loads_view = vessel.load_record
        self._pos_view = vessel.fairlead_positions
        self._vel_view = vessel.fairlead_velocities
        self._refresh()
        info = vessel.describe()
        table = (f"table at lambda/L = {info['table_lambda_over_L']:.4g}"
                 if "table_lambda_over_L" in info else "no hydrodynamic table")
        self.log(f"{vd.name}: {n} fairlead{'' if n == 1 else 's'}, mass {vd.mass:.5g} kg, "
                 f"added masses m_x {vessel.m_x:.4g} kg, m_y {vessel.m_y:.4g} kg, i_zz "
                 f"{vessel.i_zz:.4g} kg m2; wavelength {info['wavelength']:.5g} m; {table}",
                 Fmi2Status.ok)
        if vessel.coefficients is None and self._bool["vertical"]:
            self.log("no hydrodynamic table: heave, roll and pitch stay at their initial "
                     "values and there is no wave drift", Fmi2Status.warning)

    def _refresh(self) -> None:
        """Copy the vessel's state, fairlead kinematics and loads into the output buffer."""
        out = self._out
        n = self._Fused.shape[0]
        out[:O_FAIRLEADS] = self._state_view
        self._out_fairleads[:n, :3] = self._pos_view
        self._out_fairleads[:n, 3:] = self._vel_view
        out[O_LOADS:] = self._loads_view

    def _advance(self, current_time, step_size) -> bool:
        vessel = self._vessel
        now = vessel.time
        if abs(current_time - now) > 1e-9 * max(1.0, abs(now)) + 1e-12:
            self.log(f"doStep at t = {current_time!r}: must equal the vessel's time {now!r} "
                     "(use fmi2SetFMUstate to roll back)", Fmi2Status.error)
            return False
        vessel.step(current_time, step_size, self._Fused)
        self._refresh()
        return True

    # --------------------------------------------------------------------------- state
    def _get_fmu_state(self):
        vessel = self._vessel.get_state() if self._vessel is not None else None
        return {"vessel": vessel, "F": self._F.copy(), "out": self._out.copy(),
                "failure": self._failure}

    def _set_fmu_state(self, state):
        try:
            if state["vessel"] is not None and self._vessel is not None:
                self._vessel.set_state(state["vessel"])
            self._F[:] = state["F"]
            self._out[:] = state["out"]
            self._failure = state["failure"]
        except Exception as exc:  # a state from another instance or build
            self._error(f"cannot restore the FMU state: {exc!r}")


class _ParameterError(MoorcosimError):
    """A parameter or start value the adapter refuses (message names it)."""
