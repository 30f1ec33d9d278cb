"""The automatic internal step (``dt_internal = 0``, kernels.advance_auto, docs/mooring.md 5).

The reference is the fixed 0.01-s step of the thesis (the converged run: halving it changes
the maximum tension of the circular motion by less than 1e-5, docs/mooring.md 9), sampled at
the same communication points as the automatic run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from linefiles import line_dict

from moorcosim.errors import ConvergenceError, InputError
from moorcosim.mooring import MooringLine, line_from_dict
from moorcosim.mooring.prescribed import CircularMotion

DT_COMM = 0.1  # the line's communication step in these runs


def circular(d: dict, dt_internal: float, duration: float = 1500.0, dt: float = DT_COMM,
             **options):
    """Fairlead tension at the communication points under the circular motion of thesis
    4.4.1 (as fixed by the issue), and the accepted internal steps taken."""
    ml = MooringLine(line_from_dict(d), dt_internal=dt_internal, **options)
    b = math.atan2(ml.anchor_position[1] - ml.definition.fairlead[1],
                   ml.anchor_position[0] - ml.definition.fairlead[0])
    mot = CircularMotion(np.array(ml.definition.fairlead), b)
    n = int(round(duration / dt))
    tension = np.empty(n + 1)
    tension[0] = ml.tension_fairlead
    steps = 0
    for k in range(n):
        t = k * dt
        ml.step(t, dt, mot.position(t), mot.velocity(t))
        tension[k + 1] = ml.tension_fairlead
        steps += ml.outputs["internal_steps"]
    return tension, steps


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x)))


@pytest.mark.parametrize("name", ["table41_single", "table42"])
def test_automatic_step_keeps_max_and_rms_tension_within_1_percent_of_the_0_01_s_run(name):
    """Acceptance of issue 17 on R1 (Table 4.1) and R2 (Table 4.2, clump, dragging anchor):
    1500 s of the circular motion, the line called every 0.1 s; maximum and rms fairlead
    tension, and the rms of its fluctuation about the mean, within 1 % of the fixed 0.01-s
    run. The automatic run must also have chosen steps well above 0.01 s on average."""
    d = line_dict(name)
    ref, ref_steps = circular(d, 0.01)
    auto, steps = circular(d, 0.0)
    assert ref_steps == 150_000
    assert auto.max() == pytest.approx(ref.max(), rel=0.01)
    assert rms(auto) == pytest.approx(rms(ref), rel=0.01)
    assert rms(auto - auto.mean()) == pytest.approx(rms(ref - ref.mean()), rel=0.01)
    assert 1500.0 / steps > 0.03  # mean automatic step, s


def test_a_tighter_tolerance_takes_smaller_steps():
    d = line_dict("table41_single")
    _, loose = circular(d, 0.0, duration=300.0, tolerance_tension=1e-2)
    _, tight = circular(d, 0.0, duration=300.0, tolerance_tension=1e-4)
    assert tight > 1.5 * loose


def test_newton_failure_halves_the_step_instead_of_refusing_it():
    """With three Newton iterations allowed, the fixed 0.1-s step fails (at 240 s); the
    automatic step subdivides where it must and runs through, close to the 0.01-s run."""
    d = line_dict("table41_single")
    d["solver"] = {"max_iterations": 3}
    with pytest.raises(ConvergenceError):
        circular(d, 0.1, duration=300.0)
    auto, _ = circular(d, 0.0, duration=300.0)
    ref, _ = circular(line_dict("table41_single"), 0.01, duration=300.0)
    assert auto.max() == pytest.approx(ref.max(), rel=0.01)


def test_failure_at_the_smallest_step_raises_and_keeps_the_last_good_state():
    d = line_dict("table41_single")
    d["solver"] = {"tolerance": 1e-18}  # below rounding: no step can converge
    ml = MooringLine(line_from_dict(d), dt_internal=0.0)
    p = np.array(ml.definition.fairlead)
    v = np.array([2.0, 0.0, 0.0])
    good = None
    with pytest.raises(ConvergenceError, match="halved down to") as err:
        for k in range(200):
            good = ml.get_state()
            ml.step(0.1 * k, 0.1, p + v * 0.1 * k, v)
    assert good.time <= ml.time < err.value.time
    assert err.value.time - ml.time <= 0.1 / 2 ** 12 * 1.0001  # the smallest step
    assert np.all(np.isfinite(ml.positions))
    assert np.all(np.isfinite(ml.outputs.array))


def test_state_round_trip_is_exact_with_the_automatic_step():
    ml = MooringLine(line_from_dict(line_dict("table41_single")), dt_internal=0.0)
    mot = CircularMotion(np.array(ml.definition.fairlead), math.pi)
    for k in range(300):
        ml.step(0.1 * k, 0.1, mot.position(0.1 * k), mot.velocity(0.1 * k))
    saved = ml.get_state()
    first = []
    for k in range(300, 400):
        ml.step(0.1 * k, 0.1, mot.position(0.1 * k), mot.velocity(0.1 * k))
        first.append(ml.force.copy())
    ml.set_state(saved)
    for k in range(300, 400):
        ml.step(0.1 * k, 0.1, mot.position(0.1 * k), mot.velocity(0.1 * k))
        np.testing.assert_array_equal(ml.force, first[k - 300])


def test_automatic_step_at_rest_stays_at_rest_with_large_steps():
    ml = MooringLine(line_from_dict(line_dict("table51")), dt_internal=0.0)
    p = np.array(ml.definition.fairlead)
    t0 = ml.tension_fairlead
    for k in range(600):
        ml.step(float(k), 1.0, p, np.zeros(3))
    assert ml.tension_fairlead == pytest.approx(t0, rel=1e-4)
    assert ml.outputs["internal_step_min"] >= 0.1  # grown from 0.01 s


def test_automatic_step_is_the_same_for_steps_given_in_float_seconds_or_nanoseconds():
    """A host that keeps time in integer nanoseconds (OSP's libcosim) hands the FMU steps
    such as 0.03 - 0.02 = 0.009999999999999998 where fmpy hands 0.01; the automatic step
    splits dt into dt / 2^k, so it puts dt on the nanosecond grid first (line._on_ns_grid):
    both runs must be bit-identical."""
    d = line_dict("table41_single")
    a, b = (MooringLine(line_from_dict(d), dt_internal=0.0) for _ in range(2))
    mot = CircularMotion(np.array(a.definition.fairlead), math.pi)
    ns = 10_000_000
    odd = 0
    for k in range(300):
        t = k * 0.01
        a.step(a.time, 0.01, mot.position(t), mot.velocity(t))
        t0, t1 = k * ns / 1e9, (k + 1) * ns / 1e9
        odd += (t1 - t0) != 0.01
        b.step(t0, t1 - t0, mot.position(t), mot.velocity(t))  # the same input, another dt
    assert odd > 50  # the nanosecond host's steps really differ from 0.01 in the last bits
    assert np.array_equal(a.tensions, b.tensions)
    assert np.array_equal(a.positions, b.positions)


def test_fixed_step_reports_its_internal_steps():
    ml = MooringLine(line_from_dict(line_dict("table41_single")), dt_internal=0.01)
    ml.step(0.0, 0.05, np.array(ml.definition.fairlead), np.zeros(3))
    assert ml.outputs["internal_steps"] == 5
    assert ml.outputs["internal_step_min"] == 0.01


@pytest.mark.parametrize(("key", "value"), [("dt_internal", -0.01),
                                            ("tolerance_tension", 0.0),
                                            ("tolerance_tension", 1.5),
                                            ("tolerance_tension", math.nan)])
def test_bad_automatic_step_options_name_the_field(key, value):
    with pytest.raises(InputError, match=key):
        MooringLine(line_from_dict(line_dict("table41_single")), **{key: value})


def test_automatic_step_refuses_a_non_positive_dt():
    ml = MooringLine(line_from_dict(line_dict("table41_single")), dt_internal=0.0)
    with pytest.raises(InputError, match="dt"):
        ml.step(0.0, 0.0, np.array(ml.definition.fairlead), np.zeros(3))
