"""The vessel: MMG horizontal motions with current, wind, wave drift and mooring forces, and
linear heave/roll/pitch from hydrodynamic tables (thesis 2.5-2.7, 3.3). docs/vessel.md."""

from .definition import VesselDefinition, default_vessel_path, load_vessel, vessel_from_dict
from .environment import Environment
from .model import LOAD_NAMES, STATE_NAMES, Vessel, VesselState

__all__ = [
    "LOAD_NAMES",
    "STATE_NAMES",
    "Environment",
    "Vessel",
    "VesselDefinition",
    "VesselState",
    "default_vessel_path",
    "load_vessel",
    "vessel_from_dict",
]
