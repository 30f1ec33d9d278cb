"""Wind forces by Fujiwara et al. (1998), eq. 2.117-2.124: signs, symmetry, relative wind."""

from __future__ import annotations

import math

import pytest
from vessel_tables import esso  # noqa: F401

from moorcosim.constants import RHO_AIR
from moorcosim.vessel.wind import FUJIWARA_1998, fujiwara_coefficients, wind_force


def force(esso, u=0.0, v=0.0, psi=0.0, speed=10.0, dir_from=0.0, x_G=None):  # noqa: F811
    q_at = 0.5 * esso.rho_air * esso.A_T
    q_al = 0.5 * esso.rho_air * esso.A_L
    return wind_force(u, v, psi, speed, dir_from, esso.fujiwara, q_at, q_al, esso.L_oa,
                      esso.x_G if x_G is None else x_G)


def test_head_wind_pushes_the_vessel_astern(esso):  # noqa: F811
    X, Y, N = force(esso, dir_from=0.0)
    assert X < 0.0
    assert Y == pytest.approx(0.0, abs=1e-9) and N == pytest.approx(0.0, abs=1e-6)


def test_wind_from_astern_pushes_the_vessel_ahead(esso):  # noqa: F811
    X, _, _ = force(esso, dir_from=math.pi)
    assert X > 0.0


def test_wind_from_port_pushes_the_vessel_to_starboard(esso):  # noqa: F811
    _, Y, _ = force(esso, dir_from=math.pi / 2)
    assert Y < 0.0
    _, Y, _ = force(esso, dir_from=-math.pi / 2)  # and from starboard to port
    assert Y > 0.0


def test_wind_direction_is_earth_fixed(esso):  # noqa: F811
    """A vessel turned 90 deg to port has the wind from 90 deg (earth) dead ahead."""
    a = force(esso, psi=math.pi / 2, dir_from=math.pi / 2)
    b = force(esso, psi=0.0, dir_from=0.0)
    assert a == pytest.approx(b, rel=1e-12, abs=1e-9)


def test_mirror_symmetry(esso):  # noqa: F811
    """Wind from starboard at angle -a gives the mirror image of wind from port at +a."""
    for a in (0.3, 1.0, 2.0, 2.9):
        X1, Y1, N1 = force(esso, dir_from=a)
        X2, Y2, N2 = force(esso, dir_from=-a)
        assert X2 == pytest.approx(X1, rel=1e-12)
        assert Y2 == pytest.approx(-Y1, rel=1e-12)
        assert N2 == pytest.approx(-N1, rel=1e-12)


def test_moment_moves_to_G_by_eq_2_120(esso):  # noqa: F811
    """N about G = N about midship - Y * (distance of G forward of midship)."""
    _, Y, N_mid = force(esso, dir_from=1.0, x_G=0.0)
    _, _, N_G = force(esso, dir_from=1.0)
    assert N_G == pytest.approx(N_mid - Y * esso.x_G, rel=1e-12)


def test_dynamic_pressure_scaling(esso):  # noqa: F811
    """Forces scale with V^2 and with the areas of eq. 2.119 (air density 1.271 kg/m3)."""
    X1, Y1, _ = force(esso, speed=5.0, dir_from=0.8)
    X2, Y2, _ = force(esso, speed=10.0, dir_from=0.8)
    assert X2 == pytest.approx(4 * X1, rel=1e-12) and Y2 == pytest.approx(4 * Y1, rel=1e-12)
    assert esso.rho_air == pytest.approx(RHO_AIR) == pytest.approx(0.1296 * 9.80665)


def test_ship_speed_makes_apparent_wind(esso):  # noqa: F811
    """Moving ahead at 3 m/s in still air is a 3 m/s head wind at rest."""
    a = force(esso, u=3.0, speed=0.0)
    b = force(esso, speed=3.0, dir_from=0.0)
    assert a == pytest.approx(b, rel=1e-12, abs=1e-9)
    # and drifting with the wind cancels it
    c = force(esso, u=-4.0, speed=4.0, dir_from=0.0)
    assert c == (0.0, 0.0, 0.0)


def test_coefficients_are_the_regressions_of_eq_2_122(esso):  # noqa: F811
    """X0 by hand from the data file's coefficients and Table 3.4 (eq. 2.122, first row)."""
    c = FUJIWARA_1998["x0"]
    x0 = (c[0] + c[1] * esso.B * esso.H_BR / esso.A_T + c[2] * esso.C / esso.H_C
          + c[3] * esso.A_OD / esso.L_oa**2)
    assert esso.fujiwara[0] == pytest.approx(x0, rel=1e-12)
    n3 = FUJIWARA_1998["n3"]
    N3 = (n3[0] + n3[1] * esso.C_BR / esso.L_oa + n3[2] * esso.A_T / (esso.B * esso.H_BR)
          + n3[3] * esso.A_L / esso.A_T)
    assert esso.fujiwara[9] == pytest.approx(N3, rel=1e-12)


def test_regression_rows_match_the_regressor_counts():
    with pytest.raises(ValueError, match="x0"):
        bad = dict(FUJIWARA_1998, x0=(1.0, 2.0))
        fujiwara_coefficients(343.0, 53.0, 343.0, 2606.6, 1450.5, 6.12, -107.0, 37.6, 3.95,
                              table=bad)
