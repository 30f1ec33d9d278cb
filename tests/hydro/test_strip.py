"""Strip integration identities: the variants, and the transfer to G (eq. 2.73-2.80)."""

from __future__ import annotations

import copy
import math
import tomllib

import numpy as np
import pytest

from moorcosim.hydro.geometry import hull_from_offsets
from moorcosim.hydro.tables import compute_tables
from moorcosim.shipped import shipped_file

BOX = str(shipped_file("hulls", "box_barge.toml"))


def _box(zg: float) -> object:
    with open(BOX, "rb") as f:
        d = tomllib.load(f)
    d = copy.deepcopy(d)
    d["mass"]["centre_of_gravity"] = [0.0, 0.0, zg]
    return hull_from_offsets(d)


def test_eq_2_55_equals_the_direct_diffraction_in_head_seas() -> None:
    """With sin(beta) = 0 the diffraction heave force of eq. 2.55 (psi_D = -k phi_0 phi_3) and
    of the directly solved psi_D are equal by Green's reciprocity; in beam seas they differ."""
    hull = _box(-1.0)
    lol = np.array([0.3, 0.8])
    a = compute_tables(hull, lol, np.array([90.0, 180.0]), method="strip")
    b = compute_tables(hull, lol, np.array([90.0, 180.0]), method="strip-2.55")
    da = a["diffraction_force"].sel(influenced_dof="Heave").values
    db = b["diffraction_force"].sel(influenced_dof="Heave").values
    assert db[:, 1] == pytest.approx(da[:, 1], rel=1e-3)
    assert np.max(np.abs(db[:, 0] - da[:, 0]) / np.abs(da[:, 0])) > 0.01
    for ds in (a, b, compute_tables(hull, lol, np.array([90.0, 180.0]))):
        assert all(np.all(np.isfinite(ds[v].values)) for v in ds.data_vars)


def test_transfer_to_g() -> None:
    """Moving G down by dz changes the roll-sway terms as the rigid-body transform (the matrix
    form of eq. 2.78-2.80): A42' = A42 + dz A22, A44' = A44 + dz (A24 + A42) + dz^2 A22 (the
    printed eq. 2.78 has x_G for z_G), E4' = E4 + dz E2; heave and pitch are unchanged (G
    moves vertically only)."""
    lol = np.array([0.5, 1.2])
    dirs = np.array([60.0, 90.0])
    z0, z1 = -1.0, -3.0
    d = z1 - z0
    t0 = compute_tables(_box(z0), lol, dirs, method="strip")
    t1 = compute_tables(_box(z1), lol, dirs, method="strip")

    def A(t, i, j):  # force i, motion j
        return t["added_mass"].sel(influenced_dof=i, radiating_dof=j).values

    assert A(t1, "Roll", "Sway") == pytest.approx(A(t0, "Roll", "Sway") + d * A(t0, "Sway",
                                                                               "Sway"))
    assert A(t1, "Roll", "Roll") == pytest.approx(
        A(t0, "Roll", "Roll") + d * (A(t0, "Roll", "Sway") + A(t0, "Sway", "Roll"))
        + d**2 * A(t0, "Sway", "Sway"))
    assert A(t1, "Heave", "Pitch") == pytest.approx(A(t0, "Heave", "Pitch"))
    e0 = t0["excitation_force"]
    e1 = t1["excitation_force"]
    roll = e0.sel(influenced_dof="Roll").values + d * e0.sel(influenced_dof="Sway").values
    assert e1.sel(influenced_dof="Roll").values == pytest.approx(roll, rel=1e-6, abs=1e-6 * np.abs(
        roll).max())
    assert math.isclose(float(t1.attrs["centre_of_gravity"].split()[2]), z1)
