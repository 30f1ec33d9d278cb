"""Free decay with the shipped NSM tables of ESSO OSAKA (not a synthetic table).

Roll is uncoupled from heave and pitch: its decay period is 2 pi sqrt((I_xx + A44)/C44) within
1 %. Heave and pitch are coupled (G lies 10.3 m forward of midship: A35, C35 are not zero) and
strongly damped, so their decay is checked against the exact solution of the same linear
equations (the clean single-DOF period check is tests/vessel/test_vessel_seakeeping.py, on an
uncoupled table).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from vessel_tables import crossing_period, run_decay

from moorcosim.vessel import Environment, Vessel, VesselState
from moorcosim.vessel.definition import default_vessel_path, load_vessel

DT = 0.05


def _decay(vd, state: VesselState, dof: str, duration: float) -> np.ndarray:
    v = Vessel(vd, None, Environment(wave_lambda_over_L=1.0), initial_state=state,
               horizontal=False)
    return run_decay(v, dof, DT, duration)


def test_roll_decay_period_with_the_shipped_tables():
    vd = load_vessel(default_vessel_path())
    c = Vessel(vd, None, Environment(wave_lambda_over_L=1.0)).coefficients
    T_ref = 2 * math.pi * math.sqrt((vd.I_xx + c.A[1, 1]) / c.C[1, 1])
    x = _decay(vd, VesselState(roll=0.02), "roll", 8 * T_ref)
    assert crossing_period(x, DT) == pytest.approx(T_ref, rel=0.01)


def test_heave_pitch_decay_is_the_exact_solution_with_the_shipped_tables():
    """Heave and pitch released together: the time series equals the exact solution
    x(t) = expm(S t) x0 of (M + A) q'' + B q' + C q = 0 with the same table values (scipy's
    matrix exponential against our RK4), and its damped periods bracket the undamped
    2 pi sqrt((M + A)/C) within a few percent (damping ratios ~0.13)."""
    vd = load_vessel(default_vessel_path())
    c = Vessel(vd, None, Environment(wave_lambda_over_L=1.0)).coefficients
    hp = [0, 2]
    M = np.diag([vd.mass, vd.I_yy]) + c.A[np.ix_(hp, hp)]
    Mi = np.linalg.inv(M)
    S = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-Mi @ c.C[np.ix_(hp, hp)], -Mi @ c.B[np.ix_(hp, hp)]]])
    q0 = np.array([0.5, 0.002, 0.0, 0.0])
    v = Vessel(vd, None, Environment(wave_lambda_over_L=1.0),
               initial_state=VesselState(z=q0[0], pitch=q0[1]), horizontal=False)
    for k in range(int(round(60.0 / DT))):
        v.step(k * DT, DT)
        if (k + 1) % 100 == 0:
            exact = scipy.linalg.expm(S * (k + 1) * DT) @ q0
            assert v.state.z == pytest.approx(exact[0], abs=1e-4 * q0[0])
            assert v.state.pitch == pytest.approx(exact[1], abs=1e-4 * q0[1])
    ev = np.linalg.eigvals(S)
    damped = sorted(2 * math.pi / ev.imag[ev.imag > 0])
    undamped = [2 * math.pi * math.sqrt((M[i, i]) / c.C[hp[i], hp[i]]) for i in (0, 1)]
    assert min(damped) == pytest.approx(min(undamped), rel=0.03)
    assert max(damped) == pytest.approx(max(undamped), rel=0.03)
