"""The fixed-step master algorithm (DESIGN.md; thesis: vessel, then lines, every 0.01 s).

Gauss-Seidel (default, the thesis's order): the vessel advances from t to t + dt under the
lines' forces at t; then each line advances from t to t + dt with its fairlead starting at the
vessel's fairlead position at t and moving at (x(t + dt) - x(t)) / dt, so that it ends exactly
where the vessel has put it; the lines' new forces drive the vessel's next step.

Jacobi: vessel and lines advance together from the values at t (lines: x(t) and the vessel's
fairlead velocity v(t)); a line then ends at x(t) + v(t) dt, within O(a dt^2) of the vessel.

The loop is the same for the FMU co-simulation and the in-process runner (``units.py``).
"""

from __future__ import annotations

import numpy as np

from .units import LineUnit, VesselUnit


class CouplingLoop:
    """Steps a vessel and its lines; ``observe(k, t)`` is called after every step."""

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
        for i, ln in enumerate(lines):
            self.forces[i] = ln.force()
        self.pos, self.vel = vessel.initial()
        self._vel_gs = np.zeros((n, 3))
        self.step_index = 0

    @property
    def time(self) -> float:
        return self.step_index * self.dt

    def step(self) -> None:
        """One communication step t -> t + dt."""
        t = self.step_index * self.dt
        dt = self.dt
        pos0, forces = self.pos, self.forces
        pos1, vel1 = self.vessel.step(t, dt, forces)
        if self.jacobi:
            vin = self.vel
        else:
            vin = self._vel_gs
            np.subtract(pos1, pos0, out=vin)
            vin /= dt
        for i, ln in enumerate(self.lines):
            forces[i] = ln.step(t, dt, pos0[i], vin[i])
        pos0[:] = pos1
        self.vel[:] = vel1
        self.step_index += 1
