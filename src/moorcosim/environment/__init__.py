"""Environment: current profile, ramp (waves and wind join later)."""

from .current import current_velocity, power_law_speed
from .ramp import ramp_factor

__all__ = ["current_velocity", "power_law_speed", "ramp_factor"]
