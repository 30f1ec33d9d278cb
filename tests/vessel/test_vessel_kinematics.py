"""Fairlead kinematics (thesis 3.3) by the exact rigid-body transform."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vessel_tables import esso  # noqa: F401

from moorcosim.vessel import Vessel, VesselState
from moorcosim.vessel.kinematics import fairlead_kinematics, rotation_matrix

FL = np.array([[160.0, 0.0, -15.0], [0.0, -26.5, -15.0], [-160.0, 20.0, -15.0]])


def kin(state: VesselState, z_G: float = -7.0):
    pos = np.zeros_like(FL)
    vel = np.zeros_like(FL)
    fairlead_kinematics(state.to_array(), z_G, FL, pos, vel)
    return pos, vel


def test_pure_yaw_rotates_the_fairleads_about_G():
    """Turned 90 deg to port, the bow fairlead (160 m ahead) lies 160 m along +y."""
    pos, _ = kin(VesselState(x=10.0, y=-5.0, yaw=math.pi / 2))
    assert pos[0] == pytest.approx([10.0, 155.0, -22.0], abs=1e-12)
    assert pos[1] == pytest.approx([10.0 + 26.5, -5.0, -22.0], abs=1e-12)


def test_pitch_bow_down_and_roll_port_up():
    """Positive pitch (about +y, to port) lowers the bow; positive roll (about +x) raises
    the port side: the right-handed DOFs of the tables."""
    pos, _ = kin(VesselState(pitch=0.01))
    assert pos[0, 2] < -22.0
    assert pos[0, 2] + 22.0 == pytest.approx(-160.0 * math.sin(0.01) + 15.0 * (1 - math.cos(0.01)))
    pos, _ = kin(VesselState(roll=0.01))
    assert pos[2, 2] > -22.0  # y = +20 (port) goes up
    assert pos[1, 2] < -22.0  # y = -26.5 (starboard) goes down


def test_rigid_distances_are_kept_at_large_angles():
    s = VesselState(x=3.0, y=4.0, yaw=2.5, z=1.0, roll=0.2, pitch=-0.15)
    pos, _ = kin(s)
    for i in range(3):
        for j in range(i):
            assert np.linalg.norm(pos[i] - pos[j]) == pytest.approx(np.linalg.norm(FL[i] - FL[j]))
    R = rotation_matrix(2.5, -0.15, 0.2)
    assert np.allclose(R @ R.T, np.eye(3))
    assert pos == pytest.approx(np.array([3.0, 4.0, -6.0]) + FL @ R.T)


def test_velocity_is_the_time_derivative_of_position():
    """Constant rates: central differences of the positions give the velocities."""
    s0 = dict(x=1.0, y=2.0, yaw=0.4, z=0.3, roll=0.05, pitch=-0.03)
    rates = dict(yaw=0.002, z=0.1, roll=-0.01, pitch=0.02)
    u_e = np.array([0.7, -0.2])  # earth velocity of G, held constant

    def at(t):
        d = dict(s0)
        for k, r in rates.items():
            d[k] = s0[k] + r * t
        d["x"] = s0["x"] + u_e[0] * t
        d["y"] = s0["y"] + u_e[1] * t
        c, s = math.cos(d["yaw"]), math.sin(d["yaw"])
        d["u"], d["v"] = c * u_e[0] + s * u_e[1], -s * u_e[0] + c * u_e[1]
        d["r"], d["heave_rate"] = rates["yaw"], rates["z"]
        d["roll_rate"], d["pitch_rate"] = rates["roll"], rates["pitch"]
        return VesselState(**d)

    h = 1e-4
    _, vel = kin(at(0.0))
    fd = (kin(at(h))[0] - kin(at(-h))[0]) / (2 * h)
    assert vel == pytest.approx(fd, rel=1e-6, abs=1e-8)


def test_vessel_reports_fairleads_at_rest_from_the_hull_data(esso):  # noqa: F811
    """Bellmouth at the keel (thesis 3.5.2): 160 m forward of midship, z = -d."""
    fb = esso.fairlead_from_hull(160.0, 0.0, -esso.d)
    v = Vessel(esso, fairleads=[fb])
    assert v.fairlead_positions[0] == pytest.approx([160.0 - esso.x_G, 0.0, -esso.d])
    assert fb[2] == pytest.approx(-esso.KG)
