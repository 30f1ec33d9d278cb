"""The vessel file: the shipped ESSO OSAKA data, the added-mass estimates, validation."""

from __future__ import annotations

import math

import pytest
from vessel_tables import esso  # noqa: F401

from moorcosim.errors import InputError
from moorcosim.mooring.linefile import parse_text
from moorcosim.vessel import default_vessel_path, load_vessel, vessel_from_dict


def esso_dict() -> dict:
    return parse_text(default_vessel_path().read_text())


def test_esso_osaka_is_the_thesis_data(esso):  # noqa: F811
    """Tables 3.3, 3.4, 3.5 of the thesis, typed in again here."""
    assert (esso.L_oa, esso.L_pp, esso.B, esso.d, esso.Cb) == (343.0, 325.0, 53.0, 22.05, 0.831)
    assert (esso.KG, esso.x_G) == (14.998, 10.3025)
    assert (esso.A_T, esso.A_L, esso.A_OD, esso.C, esso.C_BR, esso.H_BR, esso.H_C) == (
        343.0, 2606.614, 1450.550, 6.120, -107.020, 37.600, 3.950)
    assert esso.kijima == (0.3439, -0.2339, 0.0569, 0.6056, 0.1214, 0.4731,
                           0.1342, -0.0519, 0.0120, -0.0206, -0.0695, -0.1561)
    assert esso.mass == pytest.approx(1025.0 * 0.831 * 325.0 * 53.0 * 22.05)


def test_added_masses_are_plausible(esso):  # noqa: F811
    """Cross-checks of the Clarke (1983) estimates against independent references:
    - the 2-D low-frequency sway added mass of a flat plate of span 2d (the hull's mirror
      image in the free surface), rho pi d^2 / 2 per metre, with a 3-D/fullness factor
      between 0.8 and 1.4;
    - yaw: a uniform strip distribution gives m_y L^2 / 12, an upper bound; the fine ends of
      a real hull carry less (Motora's charts: about 0.6 of it for full hulls);
    - surge: a few percent to 12 % of the mass (Motora's chart range for full hulls)."""
    strip = 1025.0 * math.pi * esso.d**2 / 2 * esso.L_pp
    assert 0.8 < esso.m_y / strip < 1.4
    assert 0.5 < esso.i_zz / (esso.m_y * esso.L_pp**2 / 12) < 1.0
    assert 0.03 < esso.m_x / esso.mass < 0.12


def test_unknown_or_missing_keys_are_named():
    d = esso_dict()
    d["particulars"]["Lpp"] = 325.0
    with pytest.raises(InputError, match="particulars.Lpp"):
        vessel_from_dict(d)
    d = esso_dict()
    del d["hull"]["kijima"]["N_r"]
    with pytest.raises(InputError, match="hull.kijima.N_r"):
        vessel_from_dict(d)
    d = esso_dict()
    d["particulars"]["Cb"] = 1.2
    with pytest.raises(InputError, match="particulars.Cb"):
        vessel_from_dict(d)
    d = esso_dict()
    d["hull"]["X_uu"] = 0.02
    with pytest.raises(InputError, match="hull.X_uu"):
        vessel_from_dict(d)


def test_added_mass_values_and_methods():
    d = esso_dict()
    d["added_mass"] = {"method": "values", "m_x": 1.0e7, "m_y": 2.0e8, "i_zz": 1.0e12}
    v = vessel_from_dict(d)
    assert (v.m_x, v.m_y, v.i_zz) == (1.0e7, 2.0e8, 1.0e12)
    d["added_mass"] = {"method": "values", "m_x": 1.0e7}
    with pytest.raises(InputError, match="added_mass.m_y"):
        vessel_from_dict(d)
    d["added_mass"] = {"method": "guess"}
    with pytest.raises(InputError, match="added_mass.method"):
        vessel_from_dict(d)


def test_muto_nodes_given_explicitly_must_respect_symmetry():
    d = esso_dict()
    row = [0.0, 0.1, 0.5, 0.0, -0.07, 0.1]
    d["hull"]["muto"] = {"method": "nodes",
                         "nodes": {"45": row, "90": row, "135": row, "180": row}}
    with pytest.raises(InputError, match="hull.muto.nodes.180"):
        vessel_from_dict(d)
    d["hull"]["muto"]["nodes"]["180"] = [0.0, -0.01, 0.0, 0.0, -0.1, 0.0]
    v = vessel_from_dict(d)
    assert v.muto[0].tolist() == row


def test_text_and_relative_table_path(tmp_path):
    text = default_vessel_path().read_text()
    assert 'table_file = "esso_osaka_tables.nc"' in text
    text = text.replace('table_file = "esso_osaka_tables.nc"', 'table_file = "tables/x.nc"')
    p = tmp_path / "ship.toml"
    p.write_text(text)
    v = load_vessel(p)
    assert v.table_file == tmp_path / "tables" / "x.nc"
    v2 = load_vessel(text)
    assert v2.L_pp == 325.0
    with pytest.raises(InputError, match="vessel_file"):
        load_vessel(tmp_path / "missing.toml")
