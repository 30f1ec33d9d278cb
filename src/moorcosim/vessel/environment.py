"""The environment the vessel sees: one regular wave, a uniform wind, a surface current.

Field names equal the vessel FMU's parameter names (issue 4). Directions are those the wave,
wind and current come FROM, in rad, earth frame, counter-clockwise from x0 (docs/conventions.md).

Ramp (thesis 3.5.1: "the magnitude of all external forces ... including their directions are
increased gradually"): over ``ramp_time`` the wave amplitude, the wind speed and the current
speed are multiplied by ``moorcosim.environment.ramp_factor`` (the same factor the mooring lines
apply to their current speed, so the vessel and the lines see the same current at every
instant). With ``ramp_directions`` the three directions are multiplied by the same factor too,
i.e. they turn from 0 (coming from ahead of the initial heading) to their final value; the
default is False because the thesis gives no start direction (docs/vessel.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..errors import InputError


@dataclass(frozen=True)
class Environment:
    wave_height: float = 0.0  # m, crest to trough
    wave_lambda_over_L: float = 1.0  # lambda / L_pp (used when wave_period == 0)
    wave_period: float = 0.0  # s; > 0 overrides wave_lambda_over_L
    wave_dir: float = 0.0  # rad, coming from
    wind_speed: float = 0.0  # m/s
    wind_dir: float = 0.0  # rad, coming from
    current_speed: float = 0.0  # m/s, surface
    current_dir: float = 0.0  # rad, coming from
    ramp_time: float = 0.0  # s
    ramp_directions: bool = False
    wave_phase: float = 0.0  # rad, phase of the wave at the earth origin at t = 0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "ramp_directions":
                if not isinstance(v, bool):
                    raise InputError(f.name, v, "must be true or false")
                continue
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise InputError(f.name, v, "must be a finite number")
        for name in ("wave_height", "wave_period", "wind_speed", "current_speed", "ramp_time"):
            if getattr(self, name) < 0.0:
                raise InputError(name, getattr(self, name), "must be >= 0")
        if self.wave_period == 0.0 and self.wave_lambda_over_L <= 0.0:
            raise InputError("wave_lambda_over_L", self.wave_lambda_over_L,
                             "must be > 0 (or give wave_period > 0)")
