"""The tables shipped with the package are what the solver computes today (not stale): the
default (unified interaction correction, far-field drift) and the thesis-method table
(`--method strip --drift sectional`, docs/hydro.md)."""

from __future__ import annotations

import numpy as np
import pytest

from moorcosim.hydro.hulls import load_hull
from moorcosim.hydro.tables import compute_tables, read_tables
from moorcosim.vessel.definition import default_vessel_path, load_vessel


@pytest.mark.parametrize("table, method, drift", [
    ("default", "unified", "far-field"), ("esso_osaka_tables_thesis", "strip", "sectional")])
def test_shipped_tables_match_the_solver(table, method, drift):
    from moorcosim.shipped import shipped_file

    path = (load_vessel(default_vessel_path()).table_file if table == "default"
            else shipped_file("vessels", f"{table}.nc"))
    shipped = read_tables(path)
    assert shipped.attrs["strip_method"] == method
    assert shipped.sizes["omega"] == 200 and shipped.sizes["wave_direction"] == 36
    lol = np.array([0.5, 1.0, 1.6])
    fresh = compute_tables(load_hull("default"), lol, np.array([0.0, 90.0, 180.0, 230.0]),
                           method=method, drift=drift)
    assert shipped.attrs.get("drift_form", "far-field") == drift
    sel = shipped.isel(omega=[int(np.argmin(abs(shipped["lambda_over_L"].values - x)))
                              for x in lol])
    np.testing.assert_allclose(sel["lambda_over_L"].values, lol, rtol=1e-12)
    for name in ("added_mass", "radiation_damping"):
        np.testing.assert_allclose(sel[name].values, fresh[name].values, rtol=1e-8, atol=1e-6)
    deg = np.degrees(shipped["wave_direction"].values)
    cols = [int(np.argmin(abs(deg - d))) for d in (0.0, 90.0, 180.0, 230.0)]
    for name in ("excitation_force", "drift_force_y", "drift_moment_z"):
        a = sel[name].isel(wave_direction=cols).values
        b = fresh[name].values
        np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-6 * np.max(np.abs(b)))
    np.testing.assert_allclose(shipped["hydrostatic_stiffness"].values,
                               fresh["hydrostatic_stiffness"].values, rtol=1e-10)


def test_shipped_capytaine_table_is_what_capytaine_computes():
    """The 3-D table (docs/waves.md 7.2) is not stale: one frequency (0.5 rad/s) in head seas
    solved again by Capytaine through ``capytaine_tables`` (the lid, the same mesh) and read
    the same way, against the shipped file."""
    pytest.importorskip("capytaine")
    from moorcosim.hydro.capytaine_compare import capytaine_tables
    from moorcosim.shipped import shipped_file

    hull = load_hull("default")
    shipped = read_tables(shipped_file("vessels", "esso_osaka_tables_capytaine.nc"))
    assert shipped.sizes["omega"] == 59 and shipped.sizes["wave_direction"] == 36
    assert "Capytaine" in shipped.attrs["method"] and int(shipped.attrs["drift_available"]) == 0
    fresh = read_tables(capytaine_tables(hull, wave_direction_deg=[180.0], omega=np.array([0.5]),
                                         lid=True), L_pp=hull.L_pp)
    i = int(np.argmin(abs(shipped["omega"].values - 0.5)))
    j = int(np.argmin(abs(np.degrees(shipped["wave_direction"].values) - 180.0)))
    for name in ("added_mass", "radiation_damping"):
        a, b = shipped[name].isel(omega=i).values, fresh[name].isel(omega=0).values
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-6 * np.max(np.abs(b)))
    a = shipped["excitation_force"].isel(omega=i, wave_direction=j).values
    b = fresh["excitation_force"].isel(omega=0, wave_direction=0).values
    np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-6 * np.max(np.abs(b)))
