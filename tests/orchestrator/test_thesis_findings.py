"""The thesis's Chapter-3 and Chapter-5 findings on shortened runs of its own cases.

Each case runs in process (the co-simulation gives the same numbers, test_cosimulation.py)
at dt = 0.02 s, shortened: Chapter 3 for 3000 s with the loads ramped in over 500 s, Chapter 5
for 5000 s with a 2500 s ramp (instead of 5500 s in 17 100 s): the turret-moored vessel must
have time to weathervane as the loads and their directions rise, or the soft 23 kN lines reach
their end. The comparisons use the part after the ramp. docs/cases.md shows full-length runs.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from small_cases import REPO

from moorcosim.cases import load_case
from moorcosim_orchestrator.run import run_case

DT = 0.02
SHORT = {"chapter3": (3000.0, 500.0), "chapter5": (5000.0, 2500.0)}  # duration, ramp


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("findings")

    @cache
    def run(rel: str) -> tuple[dict, Path]:
        duration, ramp = SHORT[rel.split("/")[0]]
        case = load_case(REPO / "cases" / rel).shortened(duration, ramp, DT)
        out = folder / case.name
        r = run_case(case, out, mode="inprocess", progress=False)
        assert r.status == "completed", r.message
        return json.loads((out / "summary.json").read_text()), out

    return run


def after_ramp(out: Path, name: str) -> np.ndarray:
    ds = xr.open_dataset(out / "timeseries.nc")
    values = ds[name].where(ds["time"] > ds.attrs["ramp_time"], drop=True).values
    ds.close()
    return values


# Chapter 3, case 2: lambda/L = 0.5, waves from 30 deg, current 1 kn from 30 deg, no wind
def test_spread_mooring_carries_more_lateral_force_than_turret_mooring(results):
    """Thesis 3.5.4: with the current at 30 deg the spread-moored vessel (SM) keeps its heading
    and its lines take the lateral load; the turret-moored one (SP) turns into the weather."""
    _, sm = results("chapter3/SM-2.toml")
    _, sp = results("chapter3/SP-2.toml")
    y_sm = np.abs(after_ramp(sm, "Y_mooring")).mean()
    y_sp = np.abs(after_ramp(sp, "Y_mooring")).mean()
    assert y_sm > 2.0 * y_sp
    # the turret-moored vessel turns into the weather much more than the spread-moored one
    assert abs(after_ramp(sp, "yaw")).mean() > 2.0 * abs(after_ramp(sm, "yaw")).mean()


def test_excursion_shrinks_from_single_to_double_to_turret_mooring(results):
    s = {c: results(f"chapter3/{c}-2.toml")[0]["max_offset_after_ramp"]
         for c in ("SL", "DL", "SP")}
    assert s["SL"] > s["DL"] > s["SP"]


def test_waves_at_60_deg_roll_the_vessel_more_than_at_30_deg(results):
    """Thesis 3.5.4: the larger the beam component of the waves, the larger the roll. Spread
    mooring holds the heading, so the wave direction alone changes (SM-17: waves from 30 deg,
    SM-21: from 60 deg; lambda/L = 1, current from ahead, no wind)."""
    _, a = results("chapter3/SM-17.toml")
    _, b = results("chapter3/SM-21.toml")
    roll30 = np.abs(after_ramp(a, "roll")).max()
    roll60 = np.abs(after_ramp(b, "roll")).max()
    assert roll60 > 1.3 * roll30 > 0.0


# Chapter 5: nine lines in three groups (I: lines 1-3 around 0 deg, II: 4-6 around 120,
# III: 7-9 around 240 deg)
def _group_tension(summary: dict) -> np.ndarray:
    t = [summary["lines"][f"line{i}"]["after_ramp"]["max"] for i in range(1, 10)]
    return np.array([max(t[0:3]), max(t[3:6]), max(t[6:9])])


def test_collinear_loads_in_line_with_group_II_load_group_II_most(results):
    """Case 4A: wave, wind and current from 120 deg, in line with group II."""
    summary, _ = results("chapter5/5-4A.toml")
    g = _group_tension(summary)
    assert np.argmax(g) == 1


def test_loads_between_groups_I_and_II_are_shared_by_both(results):
    """Case 3A: from 60 deg, between groups I and II: both carry the load, III much less."""
    summary, _ = results("chapter5/5-3A.toml")
    g = _group_tension(summary)
    assert 0.5 < g[0] / g[1] < 2.0
    assert min(g[0], g[1]) > g[2]
