"""The fixed-step master algorithm (docs/architecture.md, "The life of one communication
step"; the thesis: vessel, then lines, every 0.01 s).

Gauss-Seidel (default, the thesis's order): the vessel advances from t to t + dt under the
lines' forces at t; then each line advances from t to t + dt with its fairlead starting at the
vessel's fairlead position at t and moving at (x(t + dt) - x(t)) / dt, so that it ends exactly
where the vessel has put it; the lines' new forces drive the vessel's next step.

Jacobi: vessel and lines advance together from the values at t (lines: x(t) and the vessel's
fairlead velocity v(t)); a line then ends at x(t) + v(t) dt, within O(a dt^2) of the vessel.

The loop is the same for the FMU co-simulation and the in-process runner (``units.py``). The
exchanged values live in two arrays of the loop: ``line_inputs`` (n, 6: fairlead position and
velocity per line) and ``forces`` (n, 3: force on the vessel per line). Each unit is bound to
its rows once (an FMU unit's ctypes buffers alias them), so a step copies nothing per line.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .units import LineUnit, VesselUnit


class CouplingLoop:
    """Steps a vessel and its lines, one communication step at a time."""

    def __init__(self, vessel: VesselUnit, lines: list[LineUnit], dt: float,
                 coupling: str = "gauss-seidel") -> None:
        if coupling not in ("gauss-seidel", "jacobi"):
            raise ValueError(f"coupling = {coupling!r}: must be gauss-seidel or jacobi")
        self.vessel = vessel
        self.lines = lines
        self.dt = dt
        self.jacobi = coupling == "jacobi"
        n = len(lines)
        self.forces = np.zeros((n, 3))
        self.line_inputs = np.zeros((n, 6))
        for i, ln in enumerate(lines):
            ln.bind(self.line_inputs[i], self.forces[i])
        vessel.bind(self.forces, need_velocities=self.jacobi)
        self.pos, self.vel = vessel.initial()
        self.step_index = 0

    @property
    def time(self) -> float:
        return self.step_index * self.dt

    def step(self) -> None:
        """One communication step t -> t + dt."""
        t = self.step_index * self.dt
        dt = self.dt
        pos1, vel1 = self.vessel.step(t, dt)
        _line_inputs(self.line_inputs, self.pos, self.vel, pos1, vel1, dt, self.jacobi)
        for ln in self.lines:
            ln.advance(t, dt)
        self.step_index += 1


@njit(cache=True)
def _line_inputs(inputs, pos, vel, pos1, vel1, dt, jacobi):
    """Lines' inputs for the step from the vessel's fairleads at t (pos, vel) and t + dt
    (pos1, vel1): position at t; velocity v(t) (Jacobi) or (x(t + dt) - x(t)) / dt
    (Gauss-Seidel). Then pos, vel <- the values at t + dt."""
    for i in range(inputs.shape[0]):
        for k in range(3):
            inputs[i, k] = pos[i, k]
            inputs[i, 3 + k] = vel[i, k] if jacobi else (pos1[i, k] - pos[i, k]) / dt
            pos[i, k] = pos1[i, k]
            vel[i, k] = vel1[i, k]
