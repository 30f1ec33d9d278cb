"""Plausibility checks of a case: legal values that are likely wrong, as warnings.

The case file's reader refuses what is impossible or meaningless (a step longer than the run,
a direction beyond one turn, ...); what is legal but beyond what nature or the models make
plausible is reported here, each warning naming the key, the value, the limit and why
(docs/cases.md, "Plausibility checks"). ``moorcosim run`` writes the warnings to its log and
to ``summary.json`` (``warnings``); ``moorcosim cases --check`` prints them. The lines'
discretisation check lives with the lines (``moorcosim.mooring.line.discretisation_warning``).
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..errors import MoorcosimError
from ..vessel.definition import VesselDefinition
from .casefile import Case

MAX_CURRENT_SPEED = 5.0
"""m/s: twice the fastest ocean current, the Gulf Stream (peak surface speeds near 2 m/s,
ESA Eduspace, "Sea surface currents"; up to about 2.5 m/s in other accounts); only tidal
races in a few narrow straits come near it."""

MAX_WIND_SPEED = 70.0
"""m/s: the lower limit of a category-5 tropical cyclone on the Saffir-Simpson scale
(1-minute sustained wind 252 km/h), more than twice Beaufort force 12 (32.7 m/s, WMO); the
case's wind is a mean wind at 10 m, lower than the 1-minute wind of the same storm. The
strongest gust ever measured is 113.3 m/s (3-s gust, Barrow Island 1996; Courtney et al.
2012, Australian Meteorological and Oceanographic Journal 62(1))."""

FAIRLEAD_MARGIN = 5.0
"""m: how far outside the hull's box (|x| <= L_oa/2 from midship, |y| <= B/2, z from the
keel -d to d above the waterline) a fairlead may lie before it is reported (a sponson or an
external turret stands out a few metres; the vessel file has no moulded depth, so d stands
for the freeboard)."""

STEPS_PER_PERIOD = 20.0
"""The communication step is reported when it is longer than the vessel's shortest natural
period (heave, roll, pitch) divided by this: the line forces are held over a step, a lag of
dt/2 on average, so at dt = T/20 the mooring force lags the motion by 9 degrees of its
period; the probe of issue 18 found 20 % more offset and a quarter of the roll at dt = 5 s
against 0.01 s."""


def environment_warnings(case: Case) -> list[str]:
    """Current and wind beyond ``MAX_CURRENT_SPEED`` and ``MAX_WIND_SPEED``."""
    env = case.environment
    out = []
    if env.current_speed > MAX_CURRENT_SPEED:
        key = ("environment.current_speed_kn" if "current_speed_kn"
               in case.raw.get("environment", {}) else "environment.current_speed")
        out.append(f"{key}: a current of {env.current_speed:.3g} m/s is above "
                   f"{MAX_CURRENT_SPEED:g} m/s, twice the fastest ocean current (the Gulf "
                   "Stream, about 2 to 2.5 m/s); check the value and its unit (current_speed "
                   "is in m/s, current_speed_kn in knots)")
    if env.wind_speed > MAX_WIND_SPEED:
        out.append(f"environment.wind_speed: a mean wind of {env.wind_speed:.3g} m/s is above "
                   f"{MAX_WIND_SPEED:g} m/s, the 1-minute wind of a category-5 tropical "
                   "cyclone (Saffir-Simpson); the case's wind is a mean at 10 m, in m/s")
    return out


def fairlead_warnings(case: Case, vessel: VesselDefinition) -> list[str]:
    """Fairleads outside the hull's box by more than ``FAIRLEAD_MARGIN`` (hull coordinates:
    x from midship forward, y from the centreline to port, z from the waterline up)."""
    m = FAIRLEAD_MARGIN
    limits = (("x", 0.5 * vessel.L_oa, "L_oa/2"), ("y", 0.5 * vessel.B, "B/2"))
    out = []
    for i, ln in enumerate(case.lines, start=1):
        x, y, z = ln.fairlead_hull
        beyond = [f"|{axis}| = {abs(v):.4g} m > {name} + {m:g} m = {lim + m:.4g} m"
                  for (axis, lim, name), v in zip(limits, (x, y), strict=True)
                  if abs(v) > lim + m]
        if not -vessel.d - m <= z <= vessel.d + m:
            beyond.append(f"z = {z:.4g} m outside -d - {m:g} m to d + {m:g} m "
                          f"({-vessel.d - m:.4g} to {vessel.d + m:.4g} m)")
        if beyond:
            out.append(f"lines[{i}].fairlead ({ln.name}) = {list(ln.fairlead_hull)}: off the "
                       f"hull of {vessel.name or 'the vessel'} (L_oa {vessel.L_oa:g} m, B "
                       f"{vessel.B:g} m, d {vessel.d:g} m): {'; '.join(beyond)}; hull "
                       "coordinates are x from midship, y from the centreline, z from the "
                       "waterline")
    return out


def natural_periods(ds, vessel: VesselDefinition) -> dict[str, float]:
    """Uncoupled undamped natural periods (s) of heave, roll and pitch from a table dataset:
    T = 2 pi sqrt((M_ii + A_ii(omega_n)) / C_ii) with M = diag(m, I_xx, I_yy) about G (as the
    vessel model, ``Vessel.rigid_body_matrix``) and the added mass at the natural frequency,
    found by fixed-point iteration (linear interpolation in omega, held at the table's ends).
    The free-decay test of docs/vessel.md checks the model against this formula. A motion
    without positive restoring (C_ii <= 0) has no period and is left out."""
    omega = np.asarray(ds["omega"].values, dtype=float)
    order = np.argsort(omega)
    omega = omega[order]
    added = ds["added_mass"]
    C = ds["hydrostatic_stiffness"]
    rigid = {"Heave": vessel.mass, "Roll": vessel.I_xx, "Pitch": vessel.I_yy}
    out = {}
    for dof, M in rigid.items():
        c = float(np.real(C.sel(radiating_dof=dof, influenced_dof=dof).values))
        if not c > 0.0:
            continue
        a = np.real(np.asarray(added.sel(radiating_dof=dof, influenced_dof=dof).values,
                               dtype=complex)).astype(float)[order]
        w = math.sqrt(c / M)
        for _ in range(50):
            w_new = math.sqrt(c / (M + float(np.interp(w, omega, a))))
            if abs(w_new - w) <= 1e-10 * w:
                break
            w = w_new
        out[dof.lower()] = 2.0 * math.pi / w_new
    return out


@lru_cache(maxsize=4)
def _table(table_file: str, stamp: float):
    """A table file's dataset, read once for the checks below (cached: ``cases --check``
    reads one table for many cases; ``stamp``, its mtime, renews it when it changes)."""
    from ..vessel.seakeeping import read_table_file

    return read_table_file(table_file)


@lru_cache(maxsize=16)
def _periods(table_file: str, vessel_file: str, stamp: tuple[float, float]
             ) -> dict[str, float]:
    """``natural_periods`` of a table file and vessel file (cached as ``_table``; ``stamp``,
    the files' mtimes)."""
    from ..vessel.definition import load_vessel

    return natural_periods(_table(table_file, stamp[0]), load_vessel(vessel_file))


def _table_of(case: Case, vessel: VesselDefinition) -> str:
    """The table file a case's vessel uses ("" when it has none)."""
    return case.vessel.table_file or (str(vessel.table_file) if vessel.table_file else "")


def drift_warnings(case: Case, vessel: VesselDefinition) -> list[str]:
    """A case with waves whose table has no mean drift coefficients (e.g. a WAMIT import
    without its .8/.9 file, ``--wamit-drift none``): the drift force would be zero, which
    the run would not otherwise say."""
    env = case.environment
    waves = env.Hs > 0.0 if env.irregular else env.wave_height > 0.0
    table = _table_of(case, vessel)
    if not (waves and table):
        return []
    try:
        # read_tables sets drift_available = 0 (and zero drift) when sway or yaw drift is absent
        if int(_table(table, Path(table).stat().st_mtime).attrs.get("drift_available", 1)):
            return []
    except (MoorcosimError, OSError, ValueError, KeyError):
        return []
    key = "vessel.table_file" if case.vessel.table_file else "vessel.file"
    return [f"{key}: the table {Path(table).name} has no mean drift coefficients "
            "(drift_force_y, drift_moment_z; drift_available = 0): the wave drift force and "
            "moment of this sea are zero; compute a table with drift (moorcosim tables), or "
            "import one with it (WAMIT .8 or .9)"]


def step_warnings(case: Case, vessel: VesselDefinition) -> list[str]:
    """The communication step against the vessel's shortest natural period
    (``STEPS_PER_PERIOD``); nothing when the vessel has no table file (no vertical motions)
    or the table cannot be read (the run reports that)."""
    table = _table_of(case, vessel)
    if not table:
        return []
    try:
        stamp = (Path(table).stat().st_mtime, Path(case.vessel.file).stat().st_mtime)
        periods = _periods(table, case.vessel.file, stamp)
    except (MoorcosimError, OSError, ValueError, KeyError):
        return []
    if not periods:
        return []
    dof, t_min = min(periods.items(), key=lambda kv: kv[1])
    dt = case.simulation.dt
    if dt <= t_min / STEPS_PER_PERIOD:
        return []
    listed = ", ".join(f"{k} {v:.3g} s" for k, v in periods.items())
    return [f"simulation.dt = {dt:g} s: longer than 1/{STEPS_PER_PERIOD:g} of the vessel's "
            f"shortest natural period ({dof}, {t_min:.3g} s; {listed}): limit "
            f"{t_min / STEPS_PER_PERIOD:.3g} s; the lines' forces are held over a step, so "
            "the motions and offsets change with dt: use a smaller dt"]
