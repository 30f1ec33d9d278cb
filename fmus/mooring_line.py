"""FMI 2.0 co-simulation adapter of one mooring line (``moorcosim.mooring.MooringLine``).

This file holds no physics: it maps FMI variables onto a ``MooringLine`` and back. It is the
slave module of ``MooringLine.fmu`` (built by ``moorcosim build-fmus``), which bundles the
``moorcosim`` package in its resources.

Errors never leave as Python exceptions (pythonfmu 0.7.0 turns any exception into fmi2Fatal and
destroys the instance): they are logged through the FMI logger with status Error, naming the
problem, and the next ``fmi2DoStep`` returns fmi2Discard; outputs keep their last valid values,
never NaN. See docs/fmus.md.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

from moorcosim.errors import MoorcosimError
from moorcosim.mooring import MooringLine as Line
from moorcosim.mooring import kernels as K
from moorcosim.mooring import load_line
from moorcosim.mooring.line import default_line_path
from moorcosim.provenance import check_bundle
from moorcosim.shipped import bundled_package
from moorcosim.value_regions import regions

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


class MooringLine(Fmi2Slave):
    author = "moorcosim"
    description = ("One 3-D lumped-mass multi-component mooring line (thesis chapters 3-4): "
                   "fairlead position and velocity in, force on the vessel out")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # All Python FMUs in a process share sys.modules: if another build's moorcosim or
        # adapter is already loaded, this instance must not silently run it.
        check_bundle(Path(self.resources or Path(__file__).parent), Path(__file__))
        self.line_file = ""
        self.dt_internal = 0.01
        self.ramp_time = 0.0
        self.current_speed = 0.0
        self.current_dir = 0.0
        self.planar = False
        fx, fy, fz = DEFAULT_LINE.fairlead
        self._line: Line | None = None
        self._out = np.zeros(K.N_OUT)  # before initialisation
        self._out_bytes = memoryview(self._out).cast("B")
        self._failure = ""
        self._start_time = 0.0
        self._in = np.array([fx, fy, fz, 0.0, 0.0, 0.0])  # the six inputs
        self._pos = self._in[:3]  # views: MooringLine.step takes them without a copy
        self._vel = self._in[3:]
        fixed = Fmi2Variability.fixed
        par = Fmi2Causality.parameter
        self.register_variable(String("line_file", causality=par, variability=fixed,
                                      description=PARAMETERS["line_file"][1]))
        for name in ("dt_internal", "ramp_time", "current_speed", "current_dir"):
            self.register_variable(Real(name, causality=par, variability=fixed,
                                        description=PARAMETERS[name][1]))
        self.register_variable(Boolean("planar", causality=par, variability=fixed,
                                       description=PARAMETERS["planar"][1]))
        for k, name in enumerate(INPUTS):
            self.register_variable(Real(name, causality=Fmi2Causality.input,
                                        variability=Fmi2Variability.continuous,
                                        description=INPUTS[name][1],
                                        getter=lambda k=k: self._in[k],
                                        setter=self._input_setter(k)))
        self._output_getters = {}  # value reference -> index into the line's outputs
        for name, (_, desc, idx) in OUTPUTS.items():
            var = Real(name, causality=Fmi2Causality.output,
                       variability=Fmi2Variability.continuous, description=desc,
                       getter=self._output_getter(idx))
            self.register_variable(var)
            self._output_getters[var.value_reference] = idx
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
        reals = [v for v in self.vars.values() if isinstance(v, Real)]
        self._real_get = {v.value_reference: v.getter for v in reals}
        self._real_set = {v.value_reference: v.setter for v in reals}
        # fast paths for what a master does every step: all inputs at once, outputs at once
        by_name = {v.name: v.value_reference for v in self.vars.values()}
        self._input_vrs = [by_name[n] for n in INPUTS]
        self._input_index = {vr: k for k, vr in enumerate(self._input_vrs)}
        self._input_vr_bytes = np.array(self._input_vrs, dtype=np.uint32).tobytes()
        self._in_bytes = memoryview(self._in).cast("B")
        self._buffer_spans = {}  # value-reference bytes -> byte span of consecutive outputs
        self._output_vrs = {}  # tuple of value references -> indices into the outputs

    # ------------------------------------------------------------------ variable access
    def _input_setter(self, k: int):
        name = list(INPUTS)[k]

        def setter(value: float) -> None:
            if not math.isfinite(value):
                self._error(f"{name} = {value}: must be a finite number")
                return
            self._in[k] = value

        return setter

    def _node_positions(self) -> str:
        if self._line is None:
            return "[]"
        return json.dumps(np.round(self._line.positions, 4).tolist())

    def _output_getter(self, idx: int):
        return lambda: self._out[idx]

    def get_real(self, vrs):
        key = tuple(vrs)
        fetch = self._output_vrs.get(key)
        if fetch is not None:
            return fetch()
        get = self._real_get
        values = [float(get[vr]()) for vr in vrs]
        if all(vr in self._output_getters for vr in vrs):
            self._output_vrs[key] = self._fetcher([self._output_getters[vr] for vr in vrs])
        return values

    def _fetcher(self, idx: list[int]):
        """Outputs at these indices of the line's output array: a slice when consecutive
        (e.g. Fx, Fy, Fz), else a gather. Reads ``self._out`` when called (it is replaced
        when the line is built)."""
        if idx == list(range(idx[0], idx[0] + len(idx))):
            a, b = idx[0], idx[0] + len(idx)
            return lambda: self._out[a:b].tolist()
        where = np.array(idx)
        return lambda: self._out.take(where).tolist()

    def real_regions(self):
        """The fast path of the moorcosim runtime (docs/fmus.md): the inputs, which it writes
        when finite, and the outputs, which it reads. The arrays stay the same until the next
        call other than do_step and the Real accessors (the line's outputs replace the
        placeholder at initialisation, and the runtime asks again then)."""
        return ([(vr, a, True) for vr, a in regions(self._input_index, self._in)]
                + [(vr, a, False) for vr, a in regions(self._output_getters, self._out)])

    # -- the buffer interface of the moorcosim runtime (fmus/c/pyfmi2.c): memoryviews of bytes
    # over the master's arrays; False means fmi2Error
    def set_real_buffer(self, vrs, values) -> bool:
        if vrs == self._input_vr_bytes:
            if math.isfinite(sum(values.cast("d"))):
                self._in_bytes[:] = values
                return True
        failure = self._failure
        self.set_real(list(vrs.cast("I")), list(values.cast("d")))
        return self._failure == failure

    def get_real_buffer(self, vrs, out) -> bool:
        key = vrs.tobytes()
        span = self._buffer_spans.get(key)
        if span is None:
            idx = [self._output_getters.get(vr) for vr in vrs.cast("I")]
            if None not in idx and idx == list(range(idx[0], idx[0] + len(idx))):
                span = self._buffer_spans[key] = (8 * idx[0], 8 * (idx[0] + len(idx)))
        if span is not None:
            out[:] = self._out_bytes[span[0]:span[1]]
            return True
        dst = out.cast("d")
        for i, v in enumerate(self.get_real(list(vrs.cast("I")))):
            dst[i] = v
        return True

    def set_real(self, vrs, values):
        if vrs == self._input_vrs:
            # a non-finite sum (nan, inf, overflow) falls through to the per-value check
            if math.isfinite(sum(values)):
                self._in[:] = values
                return
        put = self._real_set
        for vr, value in zip(vrs, values, strict=True):
            put[vr](value)

    # ---------------------------------------------------------------------- life cycle
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._start_time = float(start_time)

    def exit_initialization_mode(self):
        """Build the line at the fairlead inputs' values: the outputs hold its statics."""
        try:
            source = self.line_file.strip() or default_line_path(bundled_package(self.resources))
            line = load_line(source, fairlead=tuple(self._pos))
            self._line = Line(line, dt_internal=self.dt_internal,
                              current_speed=self.current_speed, current_dir=self.current_dir,
                              ramp_time=self.ramp_time, planar=self.planar,
                              start_time=self._start_time)
            self._out = self._line.outputs
            self._out_bytes = memoryview(self._out).cast("B")
            self.log(f"{line.name or 'line'}: {line.n_elements} elements, anchor at "
                     f"({self._line.anchor_position[0]:.2f}, "
                     f"{self._line.anchor_position[1]:.2f}) m, static fairlead tension "
                     f"{self._line.tension_fairlead:.1f} N", Fmi2Status.ok)
            return True
        except MoorcosimError as exc:
            self._error(f"cannot set up the line: {exc}")
        except Exception as exc:  # never let an exception reach pythonfmu (it would be fatal)
            self._error(f"cannot set up the line (internal error): {exc!r}")
        return False  # fmi2Error with the moorcosim runtime (pythonfmu's ignores it)

    def do_step(self, current_time, step_size):
        if self._failure:
            self.log(self._failure, Fmi2Status.error)
            return False
        if self._line is None:
            self._error("doStep called before the line was initialised")
            return False
        try:
            self._line.step(current_time, step_size, self._pos, self._vel)
            return True
        except MoorcosimError as exc:
            self.log(str(exc), Fmi2Status.error)
        except Exception as exc:
            self.log(f"internal error in the line step: {exc!r}", Fmi2Status.error)
        return False

    def _error(self, message: str) -> None:
        """Log an error; the instance refuses to step from now on (fmi2Discard)."""
        self._failure = message
        self.log(message, Fmi2Status.error)

    def log(self, msg: str, status=Fmi2Status.ok, category=None, debug=None):
        """FMI log messages are printf formats for C masters: escape '%'."""
        super().log(msg.replace("%", "%%"), status, category)

    # --------------------------------------------------------------------------- state
    def _get_fmu_state(self):
        line = self._line.get_state() if self._line is not None else None
        return {"line": line, "pos": self._pos.copy(), "vel": self._vel.copy(),
                "failure": self._failure}

    def _set_fmu_state(self, state):
        if state["line"] is not None and self._line is not None:
            self._line.set_state(state["line"])
        self._in[:3] = state["pos"]
        self._in[3:] = state["vel"]
        self._failure = state["failure"]
