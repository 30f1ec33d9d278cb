"""Fairlead (bellmouth) kinematics from the 6-DOF motion (thesis 3.3, eq. 3.45-3.47).

We use the exact rigid-body transform instead of the thesis's small-angle eq. 3.45 (whose OCR is
also garbled): p = p_G + R r_b and v = v_G + omega x (R r_b), with R = Rz(yaw) Ry(pitch)
Rx(roll) (z-y-x Euler angles; roll about x forward, pitch about y to port, both right-handed
as in the tables) and r_b the body coordinates of the fairlead from G. It keeps the
distance G-fairlead exact at any yaw (eq. 3.45 is linear in the angles only for roll and
pitch; the thesis rotates by the full yaw in eq. 3.47, as we do), costs a few dozen flops, and
agrees with eq. 3.45 to first order in roll and pitch.

p_G = (x0, y0, z_G + heave) with z_G = KG - d the rest height of G above the waterline;
v_G = (u cos psi - v sin psi, u sin psi + v cos psi, heave rate) (eq. 2.96);
omega = r e_z + pitch_rate Rz e_y + roll_rate Rz Ry e_x.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..jit import guard_cache
from .interface import STATE


@njit(cache=True)
def fairlead_kinematics(s: np.ndarray, z_G: float, fl: np.ndarray, pos: np.ndarray,
                        vel: np.ndarray) -> None:
    """Earth-frame positions and velocities (n x 3, written into ``pos``, ``vel``)."""
    psi = s[STATE.yaw]
    phi = s[STATE.roll]
    th = s[STATE.pitch]
    cps = math.cos(psi)
    sps = math.sin(psi)
    cth = math.cos(th)
    sth = math.sin(th)
    cph = math.cos(phi)
    sph = math.sin(phi)
    r00 = cps * cth
    r01 = cps * sth * sph - sps * cph
    r02 = cps * sth * cph + sps * sph
    r10 = sps * cth
    r11 = sps * sth * sph + cps * cph
    r12 = sps * sth * cph - cps * sph
    r20 = -sth
    r21 = cth * sph
    r22 = cth * cph
    u = s[STATE.u]
    v = s[STATE.v]
    vgx = u * cps - v * sps
    vgy = u * sps + v * cps
    vgz = s[STATE.heave_rate]
    # angular velocity, earth frame
    wx = -s[STATE.pitch_rate] * sps + s[STATE.roll_rate] * cps * cth
    wy = s[STATE.pitch_rate] * cps + s[STATE.roll_rate] * sps * cth
    wz = s[STATE.r] - s[STATE.roll_rate] * sth
    gx = s[STATE.x]
    gy = s[STATE.y]
    gz = z_G + s[STATE.z]
    for j in range(fl.shape[0]):
        bx = fl[j, 0]
        by = fl[j, 1]
        bz = fl[j, 2]
        ax = r00 * bx + r01 * by + r02 * bz
        ay = r10 * bx + r11 * by + r12 * bz
        az = r20 * bx + r21 * by + r22 * bz
        pos[j, 0] = gx + ax
        pos[j, 1] = gy + ay
        pos[j, 2] = gz + az
        vel[j, 0] = vgx + wy * az - wz * ay
        vel[j, 1] = vgy + wz * ax - wx * az
        vel[j, 2] = vgz + wx * ay - wy * ax


def rotation_matrix(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (body -> earth)."""
    cz, sz = math.cos(yaw), math.sin(yaw)
    cy, sy = math.cos(pitch), math.sin(pitch)
    cx, sx = math.cos(roll), math.sin(roll)
    Rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    Ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    return Rz @ Ry @ Rx


guard_cache(globals())  # layouts and inlined functions come from other files (moorcosim.jit)
