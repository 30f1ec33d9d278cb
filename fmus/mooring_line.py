"""FMI 2.0 co-simulation adapter of one mooring line (``moorcosim.mooring.MooringLine``).

This file holds no physics: it maps FMI variables onto a ``MooringLine`` and back. It is the
slave module of ``MooringLine.fmu`` (built by ``moorcosim build-fmus``), which bundles the
``moorcosim`` package in its resources.

Errors, logging and the Real value plumbing are those of ``moorcosim_slave.MoorcosimSlave``
(bundled beside this file): every problem is logged with status Error, naming it, and the
next ``fmi2DoStep`` returns fmi2Discard; outputs keep their last valid values, never NaN. See
docs/fmus.md.
"""

from __future__ import annotations

import json
import math

import numpy as np
from moorcosim_slave import MoorcosimSlave
from pythonfmu import Boolean, Fmi2Causality, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

from moorcosim.mooring import MooringLine as Line
from moorcosim.mooring import kernels as K
from moorcosim.mooring import load_line
from moorcosim.mooring.line import default_line_path
from moorcosim.shipped import bundled_package

DEFAULT_LINE = load_line(default_line_path())

# name -> (unit, description); the build step writes the units into modelDescription.xml
PARAMETERS = {
    "line_file": ("", "Path to a line file (TOML/JSON), or its text; empty: the Table 5.1 line"),
    "dt_internal": ("s", "Internal time step; the communication step must be a multiple of it"),
    "ramp_time": ("s", "Time over which the current ramps in from 0 (half-cosine)"),
    "current_speed": ("m/s", "Surface current speed (1/7 power law over depth, thesis eq. 3.7)"),
    "current_dir": ("rad", "Direction the current comes FROM, earth frame, from x0 CCW"),
    "planar": ("", "2-D mode of thesis 4.5: lateral line motion and forces removed"),
}
INPUTS = {
    "fairlead_x": ("m", "Fairlead position x, earth frame (start value: initial position)"),
    "fairlead_y": ("m", "Fairlead position y, earth frame (start value: initial position)"),
    "fairlead_z": ("m", "Fairlead position z, earth frame, z up, 0 at still water"),
    "fairlead_vx": ("m/s", "Fairlead velocity x (first-order hold inside a step)"),
    "fairlead_vy": ("m/s", "Fairlead velocity y"),
    "fairlead_vz": ("m/s", "Fairlead velocity z"),
}
# name -> (unit, description, index into MooringLine.outputs)
OUTPUTS = {
    "Fx": ("N", "Force ON THE VESSEL at the fairlead, x, earth frame", K.OUT_FX),
    "Fy": ("N", "Force on the vessel at the fairlead, y", K.OUT_FY),
    "Fz": ("N", "Force on the vessel at the fairlead, z", K.OUT_FZ),
    "tension_fairlead": ("N", "Magnitude of the force on the vessel", K.OUT_T_FAIRLEAD),
    "tension_anchor": ("N", "Tension of the element at the anchor", K.OUT_T_ANCHOR),
    "anchor_pos_x": ("m", "Anchor position x (it may drag)", K.OUT_ANCHOR_X),
    "anchor_pos_y": ("m", "Anchor position y", K.OUT_ANCHOR_Y),
    "laid_length": ("m", "Unstretched length lying on the seabed from the anchor",
                    K.OUT_LAID_LENGTH),
    "touchdown_x": ("m", "Touchdown point x", K.OUT_TOUCHDOWN_X),
    "touchdown_y": ("m", "Touchdown point y", K.OUT_TOUCHDOWN_Y),
    "holding_force": ("N", "Anchor holding force P_A (thesis eq. 3.49)", K.OUT_HOLDING),
    "residual": ("", "Final relative residual of the length constraints", K.OUT_RESIDUAL),
}
INT_OUTPUTS = {"iterations": ("", "Newton iterations of the hardest internal step of the last "
                                  "communication step", K.OUT_ITERATIONS)}
BOOL_OUTPUTS = {"anchor_moving": ("", "True while the anchor drags")}
STRING_OUTPUTS = {"node_positions": ("", "Node positions, anchor first, earth frame (m): JSON "
                                         "[[x, y, z], ...] to 0.1 mm")}
UNITS = {name: spec[0] for group in (PARAMETERS, INPUTS, OUTPUTS, INT_OUTPUTS, BOOL_OUTPUTS)
         for name, spec in group.items() if spec[0]}


class MooringLine(MoorcosimSlave):
    author = "moorcosim"
    description = ("One 3-D lumped-mass multi-component mooring line (thesis chapters 3-4): "
                   "fairlead position and velocity in, force on the vessel out")
    WHAT = "line"

    def __init__(self, **kwargs):
        super().__init__(__file__, **kwargs)
        self.line_file = ""
        self.dt_internal = 0.01
        self.ramp_time = 0.0
        self.current_speed = 0.0
        self.current_dir = 0.0
        self.planar = False
        fx, fy, fz = DEFAULT_LINE.fairlead
        self._line: Line | None = None
        self._set_outputs(np.zeros(K.N_OUT))  # before initialisation
        self._inputs = np.array([fx, fy, fz, 0.0, 0.0, 0.0])  # the six inputs
        self._pos = self._inputs[:3]  # views: MooringLine.step takes them without a copy
        self._vel = self._inputs[3:]
        fixed = Fmi2Variability.fixed
        par = Fmi2Causality.parameter
        self.register_variable(String("line_file", causality=par, variability=fixed,
                                      description=PARAMETERS["line_file"][1]))
        for name in ("dt_internal", "ramp_time", "current_speed", "current_dir"):
            self.register_variable(Real(name, causality=par, variability=fixed,
                                        description=PARAMETERS[name][1]))
        self.register_variable(Boolean("planar", causality=par, variability=fixed,
                                       description=PARAMETERS["planar"][1]))
        self._input_vrs = []
        for k, name in enumerate(INPUTS):
            var = Real(name, causality=Fmi2Causality.input,
                       variability=Fmi2Variability.continuous, description=INPUTS[name][1],
                       getter=lambda k=k: self._inputs[k], setter=self._input_setter(k))
            self.register_variable(var)
            self._input_vrs.append(var.value_reference)
        self._out_index = {}  # value reference -> index into the line's outputs
        for name, (_, desc, idx) in OUTPUTS.items():
            var = Real(name, causality=Fmi2Causality.output,
                       variability=Fmi2Variability.continuous, description=desc,
                       getter=self._output_getter(idx))
            self.register_variable(var)
            self._out_index[var.value_reference] = idx
        for name, (_, desc, idx) in INT_OUTPUTS.items():
            self.register_variable(Integer(name, causality=Fmi2Causality.output,
                                           variability=Fmi2Variability.discrete,
                                           description=desc, getter=self._output_getter(idx)))
        self.register_variable(Boolean("anchor_moving", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete,
                                       description=BOOL_OUTPUTS["anchor_moving"][1],
                                       getter=lambda: bool(self._line and
                                                           self._line.anchor_moving)))
        self.register_variable(String("node_positions", causality=Fmi2Causality.output,
                                      variability=Fmi2Variability.discrete,
                                      description=STRING_OUTPUTS["node_positions"][1],
                                      getter=self._node_positions))
        self._finish_registration()

    # ------------------------------------------------------------------ variable access
    def _input_setter(self, k: int):
        name = list(INPUTS)[k]

        def setter(value: float) -> None:
            if not math.isfinite(value):
                self._error(f"{name} = {value}: must be a finite number")
                return
            self._inputs[k] = value

        return setter

    def _node_positions(self) -> str:
        if self._line is None:
            return "[]"
        return json.dumps(np.round(self._line.positions, 4).tolist())

    # ---------------------------------------------------------------------- life cycle
    @property
    def _model(self):
        return self._line

    def _build(self) -> None:
        """The line at the fairlead inputs' values: the outputs hold its statics."""
        source = self.line_file.strip() or default_line_path(bundled_package(self.resources))
        line = load_line(source, fairlead=tuple(self._pos))
        self._line = Line(line, dt_internal=self.dt_internal,
                          current_speed=self.current_speed, current_dir=self.current_dir,
                          ramp_time=self.ramp_time, planar=self.planar,
                          start_time=self._start_time)
        self._set_outputs(self._line.outputs)
        self.log(f"{line.name or 'line'}: {line.n_elements} elements, anchor at "
                 f"({self._line.anchor_position[0]:.2f}, "
                 f"{self._line.anchor_position[1]:.2f}) m, static fairlead tension "
                 f"{self._line.tension_fairlead:.1f} N", Fmi2Status.ok)

    def _advance(self, current_time, step_size) -> bool:
        self._line.step(current_time, step_size, self._pos, self._vel)
        return True

    # --------------------------------------------------------------------------- state
    def _get_fmu_state(self):
        line = self._line.get_state() if self._line is not None else None
        return {"line": line, "pos": self._pos.copy(), "vel": self._vel.copy(),
                "failure": self._failure}

    def _set_fmu_state(self, state):
        if state["line"] is not None and self._line is not None:
            self._line.set_state(state["line"])
        self._inputs[:3] = state["pos"]
        self._inputs[3:] = state["vel"]
        self._failure = state["failure"]
