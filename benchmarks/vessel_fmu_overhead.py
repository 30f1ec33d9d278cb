"""Cost of the Vessel FMU per communication step against calling Vessel.step directly.

Builds Vessel.fmu, extracts it once, and steps ESSO OSAKA with nine fairleads in the thesis
Chapter 3 environment of ``vessel_step.py`` (regular waves, wind, current, ramp, mooring_3d;
the synthetic table of the tests on the thesis grid) under a varying force history, for
``--steps`` communication steps of 0.01 s, as the orchestrator will: all 36 force inputs in one
setReal, one doStep, all outputs in one getReal. Paths: (a) ``Vessel.step`` called directly;
(b) the adapter's Python methods called directly (set_real, do_step, get_real; no FMI), the
adapter's own share; (c) fmpy's FMU2Slave API, reading every Real output (105 values); (d) the
same reading only the motions and the nine used fairleads (9 + 54 values); (e) fmpy's
low-level fmi2 functions with preallocated ctypes arrays, every output. Each figure is the
best of ``--repeat`` runs. Last line:
``vessel_fmu_us_per_step=<(c)> vessel_direct_us_per_step=<(a)>``.
Usage: ``python benchmarks/vessel_fmu_overhead.py [--steps N] [--repeat N]``.
"""

from __future__ import annotations

import argparse
import ctypes
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "vessel"))
from line_step import machine  # noqa: E402
from vessel_tables import write_table  # noqa: E402

from moorcosim.vessel import Environment, Vessel, default_vessel_path, load_vessel  # noqa: E402
from moorcosim_fmus.build import build_fmu  # noqa: E402

DT = 0.01
N_FL = 9
ENV = {"wave_height": 2.0, "wave_lambda_over_L": 1.0, "wave_dir": math.radians(30),
       "wind_speed": 10.0, "wind_dir": math.radians(45), "current_speed": 1852 / 3600,
       "current_dir": math.radians(30), "ramp_time": 5500.0}
HULL = (160.0, 0.0, -22.05)  # thesis Chapter 3 bellmouth: 160 m forward of midship, keel
MOTIONS = ["x", "y", "z", "roll", "pitch", "yaw", "u", "v", "r"]


def force_history(n: int) -> np.ndarray:
    """(n, 9, 3) fairlead forces ON the vessel, earth frame, N: nine lines, slowly varying."""
    t = np.arange(n)[:, None] * DT
    dirs = np.radians([-10, 0, 10, 110, 120, 130, 230, 240, 250])[None, :]
    mag = 2.3e4 * (1.0 + 0.2 * np.sin(0.05 * t + dirs))
    return np.stack([mag * np.cos(dirs), mag * np.sin(dirs), np.full_like(mag, -4.0e5)],
                    axis=-1)


def run_direct(table: str, forces: np.ndarray) -> float:
    vd = load_vessel(default_vessel_path())
    v = Vessel(vd, table, Environment(**ENV), fairleads=[vd.fairlead_from_hull(*HULL)] * N_FL,
               mooring_3d=True)
    v.step(0.0, DT, forces[0])
    t0 = time.perf_counter()
    for k in range(1, len(forces)):
        v.step(k * DT, DT, forces[k])
    return (time.perf_counter() - t0) / (len(forces) - 1) * 1e6


def _start_values(vr: dict, table: str) -> tuple[list, list, list, list]:
    reals = dict(ENV)
    for k in range(1, N_FL + 1):
        reals.update({f"fairlead{k}_xb": HULL[0], f"fairlead{k}_yb": HULL[1],
                      f"fairlead{k}_zb": HULL[2]})
    return ([vr["table_file"]], [table], [vr[n] for n in reals], list(reals.values()))


def run_adapter(unzip: str, table: str, inputs: list, forces) -> float:
    """The slave's Python methods called in-process, without FMI (the adapter's own cost)."""
    sys.path.insert(0, str(Path(unzip) / "resources"))
    from vessel import Vessel as Slave  # the adapter module bundled in the FMU

    s = Slave(instance_name="direct", resources=str(Path(unzip) / "resources"))
    vr = {v.name: v.value_reference for v in s.vars.values()}
    svr, sval, rvr, rval = _start_values(vr, table)
    s.set_string(svr, sval)
    s.set_integer([vr["n_fairleads"]], [N_FL])
    s.set_real(rvr, rval)
    s.set_boolean([vr["mooring_3d"]], [True])
    s.setup_experiment(0.0)
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    ivr = [vr[f"fairlead{k}_F{c}"] for k in range(1, 13) for c in "xyz"]
    ovr = [v.value_reference for v in s.vars.values() if v.causality.name == "output"]
    s.set_real(ivr, inputs[0])
    assert s.do_step(0.0, DT)
    t0 = time.perf_counter()
    for k in range(1, len(inputs)):
        s.set_real(ivr, inputs[k])
        s.do_step(k * DT, DT)
        s.get_real(ovr)
    return (time.perf_counter() - t0) / (len(inputs) - 1) * 1e6


def _instance(fmu_path: Path, unzip: str, table: str):
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="Vessel",
                  instanceName="vessel")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    svr, sval, rvr, rval = _start_values(vr, table)
    f.setString(svr, sval)
    f.setInteger([vr["n_fairleads"]], [N_FL])
    f.setReal(rvr, rval)
    f.setBoolean([vr["mooring_3d"]], [True])
    f.exitInitializationMode()
    ivr = [vr[f"fairlead{k}_F{c}"] for k in range(1, 13) for c in "xyz"]
    outs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    used = MOTIONS + [f"fairlead{k}_{q}" for k in range(1, N_FL + 1)
                      for q in ("x", "y", "z", "vx", "vy", "vz")]
    return f, ivr, [vr[n] for n in outs], [vr[n] for n in used]


def run_fmpy(fmu_path: Path, unzip: str, table: str, inputs: list, which: str) -> float:
    f, ivr, all_vr, used_vr = _instance(fmu_path, unzip, table)
    ovr = all_vr if which == "all" else used_vr
    f.setReal(ivr, inputs[0])
    f.doStep(0.0, DT)
    t0 = time.perf_counter()
    for k in range(1, len(inputs)):
        f.setReal(ivr, inputs[k])
        f.doStep(k * DT, DT)
        f.getReal(ovr)
    el = (time.perf_counter() - t0) / (len(inputs) - 1) * 1e6
    f.terminate()
    f.freeInstance()
    return el


def run_lowlevel(fmu_path: Path, unzip: str, table: str, forces: np.ndarray) -> float:
    f, ivr, ovr, _ = _instance(fmu_path, unzip, table)
    vr_in = (ctypes.c_uint * len(ivr))(*ivr)
    vr_out = (ctypes.c_uint * len(ovr))(*ovr)
    values = (ctypes.c_double * len(ivr))()
    outs = (ctypes.c_double * len(ovr))()
    vals_np = np.ctypeslib.as_array(values)
    f.fmi2SetReal(f.component, vr_in, len(ivr), values)
    f.fmi2DoStep(f.component, 0.0, DT, 1)
    t0 = time.perf_counter()
    for k in range(1, len(forces)):
        vals_np[:3 * N_FL] = forces[k].ravel()
        f.fmi2SetReal(f.component, vr_in, len(ivr), values)
        f.fmi2DoStep(f.component, k * DT, DT, 1)
        f.fmi2GetReal(f.component, vr_out, len(ovr), outs)
    el = (time.perf_counter() - t0) / (len(forces) - 1) * 1e6
    f.terminate()
    f.freeInstance()
    return el


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"machine: {machine()}")
    forces = force_history(args.steps)
    padded = np.zeros((args.steps, 12, 3))
    padded[:, :N_FL] = forces
    inputs = [row.ravel().tolist() for row in padded]  # what a master passes to setReal
    with tempfile.TemporaryDirectory() as tmp:
        lam = np.round(np.arange(0.01, 2.0 + 1e-9, 0.01), 10)
        table = str(write_table(Path(tmp) / "bench.nc", lam=lam, dir_step_deg=10.0))
        fmu_path = build_fmu("Vessel", Path(tmp))
        unzip = extract(str(fmu_path), unzipdir=str(Path(tmp) / "unzipped"))
        md = read_model_description(str(fmu_path))
        n_out = sum(v.causality == "output" and v.type == "Real" for v in md.modelVariables)
        all_label = f"fmpy API, all {n_out} outputs"
        runs = {
            "direct Vessel.step": lambda: run_direct(table, forces),
            "adapter methods, no FMI (all outputs)": lambda: run_adapter(unzip, table, inputs,
                                                                         forces),
            all_label: lambda: run_fmpy(fmu_path, unzip, table, inputs,
                                                          "all"),
            "fmpy API, motions + 9 fairleads (63)": lambda: run_fmpy(fmu_path, unzip, table,
                                                                     inputs, "used"),
            "fmpy low-level ctypes, all outputs": lambda: run_lowlevel(fmu_path, unzip, table,
                                                                      forces),
        }
        best = {name: min(run() for _ in range(args.repeat)) for name, run in runs.items()}
    direct = best["direct Vessel.step"]
    print(f"{args.steps} communication steps of {DT} s, ESSO OSAKA, {N_FL} fairleads, every "
          f"load on; 36 inputs per setReal; best of {args.repeat}")
    print(f"{'path':<40} {'us/step':>8} {'minus direct':>13}")
    for name, us in best.items():
        print(f"{name:<40} {us:8.2f} {us - direct:13.2f}")
    print(f"vessel_fmu_us_per_step={best[all_label]:.2f} "
          f"vessel_direct_us_per_step={direct:.2f}")


if __name__ == "__main__":
    main()
