"""A small synthetic hydrodynamic table in the format of docs/tables-format.md.

Every coefficient is an analytic function (linear in lambda/L, simple in the heading mu), so
the tests can compute the exact reference values without the code under test. Magnitudes are
those of a loaded VLCC (ESSO OSAKA particulars), not computed by any BEM.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from moorcosim.vessel import default_vessel_path, load_vessel

G = 9.80665
RHO = 1025.0
L, B, D, CB = 325.0, 53.0, 22.05, 0.831
VOL = CB * L * B * D
MASS = RHO * VOL
KXX, KYY = 0.35 * B, 0.25 * L
IXX, IYY = MASS * KXX**2, MASS * KYY**2
AW = 0.9 * L * B
GM = 5.0
GML = 0.07 * L**3 * B / VOL
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
IH, IR, IP = 2, 3, 4


def lam_grid(step: float = 0.1) -> np.ndarray:
    return np.round(np.arange(step, 2.0 + 1e-9, step), 10)


def added(lam: float, coupled: bool) -> np.ndarray:
    """6 x 6 added mass [radiating, influenced] (symmetric)."""
    a = np.zeros((6, 6))
    a[0, 0] = 0.05 * MASS
    a[1, 1] = MASS * (0.7 + 0.05 * lam)
    a[5, 5] = IYY * (0.6 + 0.05 * lam)
    a[IH, IH] = MASS * (0.8 + 0.1 * lam)
    a[IR, IR] = IXX * (0.2 + 0.05 * lam)
    a[IP, IP] = IYY * (0.8 + 0.1 * lam)
    a[3, 5] = a[5, 3] = 0.01 * MASS * L * lam
    if coupled:
        a[IH, IP] = a[IP, IH] = 0.02 * MASS * L * lam
    return a


def damping(lam: float, coupled: bool, zeta: float) -> np.ndarray:
    """6 x 6 radiation damping giving roughly ``zeta`` of critical on the diagonal."""
    c = stiffness(coupled)
    a = added(lam, coupled)
    b = np.zeros((6, 6))
    b[IH, IH] = 2 * zeta * math.sqrt(c[IH, IH] * (MASS + a[IH, IH])) * (1 + 0.1 * lam)
    b[IR, IR] = 2 * zeta * math.sqrt(c[IR, IR] * (IXX + a[IR, IR])) * (1 + 0.1 * lam)
    b[IP, IP] = 2 * zeta * math.sqrt(c[IP, IP] * (IYY + a[IP, IP])) * (1 + 0.1 * lam)
    b[3, 5] = b[5, 3] = 1e3 * lam
    if coupled:
        b[IH, IP] = b[IP, IH] = 0.05 * b[IH, IH] * L * lam
    return b


def stiffness(coupled: bool) -> np.ndarray:
    c = np.zeros((6, 6))
    c[IH, IH] = RHO * G * AW
    c[IR, IR] = RHO * G * VOL * GM
    c[IP, IP] = RHO * G * VOL * GML
    if coupled:
        c[IH, IP] = c[IP, IH] = -0.03 * RHO * G * AW * L
    return c


def excitation(lam: float, mu: float) -> np.ndarray:
    """Complex excitation per unit amplitude on the six DOFs (influenced)."""
    e = np.zeros(6, dtype=complex)
    s = 1.0 / (1.0 + lam)
    e[IH] = (RHO * G * AW * (0.3 + 0.2 * lam)
             * complex(1.0 + 0.2 * math.cos(mu), 0.1 * math.sin(mu) + 0.05))
    e[IR] = RHO * G * VOL * B * 0.02 * lam * math.sin(mu) * complex(1.0, 0.3)
    e[IP] = RHO * G * AW * L * 0.05 * (lam + 0.5) * complex(math.cos(mu), 0.2) * s
    e[1] = RHO * G * VOL * 0.01 * math.sin(mu) * complex(0.0, 1.0)
    return e


def drift(lam: float, mu: float) -> tuple[float, float, float]:
    """(drift_force_x, drift_force_y, drift_moment_z) per a^2: a partly reflecting wall.

    The force points along the direction the waves travel (mu from +x, body frame): a wave
    travelling toward -y (mu = 270 deg, coming from port) pushes the hull toward -y.
    """
    refl = 1.0 / (1.0 + lam)  # not linear in lambda/L: tests use grid nodes
    fy = 0.5 * RHO * G * L * math.sin(mu) * abs(math.sin(mu)) * refl
    fx = 0.5 * RHO * G * B * math.cos(mu) * abs(math.cos(mu)) * refl
    mz = 0.05 * L * fy * math.cos(mu)
    return fx, fy, mz


def write_table(path: Path, *, coupled: bool = False, zeta: float = 0.02,
                lam_step: float = 0.1, dir_step_deg: float = 30.0, half: bool = False,
                lam: np.ndarray | None = None) -> Path:
    lam = lam_grid(lam_step) if lam is None else np.asarray(lam, dtype=float)
    omega = np.sqrt(2 * math.pi * G / (lam * L))
    top = 180.0 if half else 360.0 - dir_step_deg
    dirs = np.radians(np.arange(0.0, top + 1e-9, dir_step_deg))
    nw, nd = len(lam), len(dirs)
    am = np.stack([added(x, coupled) for x in lam])
    bd = np.stack([damping(x, coupled, zeta) for x in lam])
    ex = np.array([[excitation(x, m) for m in dirs] for x in lam])
    dr = np.array([[drift(x, m) for m in dirs] for x in lam])
    ds = xr.Dataset(
        {
            "added_mass": (("omega", "radiating_dof", "influenced_dof"), am),
            "radiation_damping": (("omega", "radiating_dof", "influenced_dof"), bd),
            "hydrostatic_stiffness": (("radiating_dof", "influenced_dof"), stiffness(coupled)),
            "excitation_force": (("omega", "wave_direction", "influenced_dof", "complex"),
                                 np.stack([ex.real, ex.imag], axis=-1)),
            "drift_force_x": (("omega", "wave_direction"), dr[..., 0]),
            "drift_force_y": (("omega", "wave_direction"), dr[..., 1]),
            "drift_moment_z": (("omega", "wave_direction"), dr[..., 2]),
        },
        coords={"omega": omega, "lambda_over_L": ("omega", lam), "wave_direction": dirs,
                "radiating_dof": DOFS, "influenced_dof": DOFS, "complex": ["re", "im"]},
        attrs={"rho": RHO, "g": G, "L_pp": L, "B": B, "draught": D, "displacement": VOL,
               "centre_of_gravity": f"10.3025 0 {14.998 - D}", "method": "synthetic (tests)",
               "convention": "docs/tables-format.md", "created_by": "tests/vessel"},
    )
    assert nw == ds.sizes["omega"] and nd == ds.sizes["wave_direction"]
    ds.to_netcdf(path)
    return path


# ----------------------------------------------------------------------------------- fixtures
# (no conftest.py here: tests/conftest.py is imported as "conftest" by the mooring tests)


def run_decay(vessel, dof: str, dt: float, duration: float) -> np.ndarray:
    """The time history of one degree of freedom (heave, roll, pitch: the states z, roll,
    pitch) of a vessel stepped without loads."""
    name = "z" if dof == "heave" else dof
    n = int(round(duration / dt))
    out = np.empty(n + 1)
    out[0] = getattr(vessel.state, name)
    for k in range(n):
        vessel.step(k * dt, dt)
        out[k + 1] = getattr(vessel.state, name)
    return out


def crossing_period(x: np.ndarray, dt: float) -> float:
    """Mean period from the upward zero crossings (linear interpolation between samples)."""
    i = np.nonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    t = (i + x[i] / (x[i] - x[i + 1])) * dt
    assert len(t) >= 3
    return float(np.mean(np.diff(t)))


@pytest.fixture(scope="session")
def esso():
    """The shipped ESSO OSAKA without its table: each test passes the table it means."""
    from dataclasses import replace

    return replace(load_vessel(default_vessel_path()), table_file=None)


@pytest.fixture(scope="session")
def table_path(tmp_path_factory):
    """Uncoupled heave/pitch, 2 % damping, lambda/L 0.1-2.0, headings every 30 deg."""
    return write_table(tmp_path_factory.mktemp("tables") / "synthetic.nc")


@pytest.fixture(scope="session")
def coupled_table_path(tmp_path_factory):
    return write_table(tmp_path_factory.mktemp("tables") / "coupled.nc", coupled=True)


@pytest.fixture(scope="session")
def damped_table_path(tmp_path_factory):
    """10 % damping: transients die out within a few periods (RAO test)."""
    return write_table(tmp_path_factory.mktemp("tables") / "damped.nc", coupled=True, zeta=0.1)


@pytest.fixture(scope="session")
def half_table_path(tmp_path_factory):
    return write_table(tmp_path_factory.mktemp("tables") / "half.nc", half=True)
