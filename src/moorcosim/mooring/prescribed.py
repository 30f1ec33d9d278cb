"""Prescribed fairlead motions for line-alone verification (thesis 4.4.1).

The thesis shows its circular top motion only in a figure (Fig. 4.12-4.13). The issue
"Mooring-line physics" fixes it: the fairlead runs counter-clockwise (seen from above) round a
horizontal circle of radius 225 m whose centre lies 225 m from the static fairlead position at
right angles to the anchor direction, so that its first motion is straight away from the
anchor; period 500 s; the angular speed ramps in over 50 s as 0.5 (1 - cos(pi t / 50)).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


class CircularMotion:
    """Horizontal circular fairlead motion; ``position(t)`` and ``velocity(t)`` in the earth frame.

    ``anchor_bearing`` is the direction from the fairlead to the anchor (rad, from +x
    counter-clockwise).
    """

    def __init__(self, start: np.ndarray, anchor_bearing: float, radius: float = 225.0,
                 period: float = 500.0, ramp: float = 50.0) -> None:
        self.start = np.asarray(start, dtype=float).copy()
        self.radius = radius
        self.omega = 2.0 * math.pi / period
        self.ramp = ramp
        away = -np.array([math.cos(anchor_bearing), math.sin(anchor_bearing)])
        # counter-clockwise: velocity = rot(+90 deg) of the radius vector (centre -> point)
        self._r0 = np.array([away[1], -away[0]])
        self.centre = self.start[:2] - radius * self._r0

    def angle(self, t: float) -> float:
        if t <= 0.0:
            return 0.0
        if t < self.ramp:
            return self.omega * (0.5 * t - self.ramp / (2.0 * math.pi)
                                 * math.sin(math.pi * t / self.ramp))
        return self.omega * (t - 0.5 * self.ramp)

    def angular_speed(self, t: float) -> float:
        if t <= 0.0:
            return 0.0
        if t < self.ramp:
            return self.omega * 0.5 * (1.0 - math.cos(math.pi * t / self.ramp))
        return self.omega

    def position(self, t: float) -> np.ndarray:
        th = self.angle(t)
        c, s = math.cos(th), math.sin(th)
        r = np.array([c * self._r0[0] - s * self._r0[1], s * self._r0[0] + c * self._r0[1]])
        return np.array([*(self.centre + self.radius * r), self.start[2]])

    def velocity(self, t: float) -> np.ndarray:
        th = self.angle(t)
        c, s = math.cos(th), math.sin(th)
        # d/dt of rot(th) r0 = th' * rot(th + 90 deg) r0
        rx = c * self._r0[0] - s * self._r0[1]
        ry = s * self._r0[0] + c * self._r0[1]
        w = self.angular_speed(t) * self.radius
        return np.array([-w * ry, w * rx, 0.0])


@dataclass(frozen=True)
class PrescribedRun:
    """Time series of a line driven by a prescribed fairlead motion."""

    time: np.ndarray  # (n + 1,) s, starting at the initial state
    force: np.ndarray  # (n + 1, 3) N on the vessel
    tension_fairlead: np.ndarray  # (n + 1,) N
    tension_anchor: np.ndarray  # (n + 1,) N
    positions: list[tuple[float, np.ndarray]]  # snapshots (time, node positions)


def drive(line, position: Callable[[float], np.ndarray],
          velocity: Callable[[float], np.ndarray], duration: float, dt: float,
          snapshot_every: float = 0.0,
          on_step: Callable[[int, float], None] | None = None) -> PrescribedRun:
    """Step a ``MooringLine`` from its current time over ``duration`` with the fairlead at
    ``position(t)``, ``velocity(t)`` given at the start of each step (first-order hold)."""
    n = int(round(duration / dt))
    t0 = line.time
    times = t0 + dt * np.arange(n + 1)
    force = np.empty((n + 1, 3))
    tf = np.empty(n + 1)
    ta = np.empty(n + 1)
    force[0], tf[0], ta[0] = line.force, line.tension_fairlead, line.tension_anchor
    snaps = [(t0, line.positions)]
    every = int(round(snapshot_every / dt)) if snapshot_every > 0 else 0
    for k in range(n):
        t = times[k]
        line.step(t, dt, position(t), velocity(t))
        force[k + 1], tf[k + 1], ta[k + 1] = line.force, line.tension_fairlead, line.tension_anchor
        if every and (k + 1) % every == 0:
            snaps.append((times[k + 1], line.positions))
        if on_step is not None:
            on_step(k, times[k + 1])
    return PrescribedRun(times, force, tf, ta, snaps)
