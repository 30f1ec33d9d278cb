"""Cost of the MooringLine FMU per communication step against calling MooringLine directly.

Builds MooringLine.fmu, extracts it once, and steps the default line (thesis Table 5.1, 88
elements) with the fairlead on a slow 20 m circle for ``--steps`` communication steps of
0.01 s, for 1 and 9 instances: (a) MooringLine.step called directly, (b) through fmpy's
FMU2Slave API (setReal, doStep, getReal), (c) through fmpy's low-level fmi2 functions with
preallocated ctypes arrays (what the orchestrator does). The FMI share is (b or c) minus (a).
Last line: ``fmu_us_per_step=<one instance, fmpy API> direct_us_per_step=<direct call>``.
Usage: ``python benchmarks/fmu_overhead.py [--steps N]``.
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

sys.path.insert(0, str(Path(__file__).parent))
from line_step import machine  # noqa: E402

from moorcosim.mooring import MooringLine, load_line  # noqa: E402
from moorcosim.mooring.line import default_line_path  # noqa: E402
from moorcosim_fmus.build import build_fmu  # noqa: E402

INPUTS = ["fairlead_x", "fairlead_y", "fairlead_z", "fairlead_vx", "fairlead_vy", "fairlead_vz"]
OUTPUTS = ["Fx", "Fy", "Fz", "tension_fairlead", "tension_anchor", "anchor_pos_x",
           "anchor_pos_y", "laid_length", "residual"]
DT = 0.01


def motion(n: int, x0: np.ndarray):
    t = np.arange(n) * DT
    w = 2 * math.pi / 200.0
    pos = np.tile(x0, (n, 1))
    pos[:, 0] += 20 * np.sin(w * t)
    pos[:, 1] += 20 * (1 - np.cos(w * t))
    vel = np.zeros((n, 3))
    vel[:, 0] = 20 * w * np.cos(w * t)
    vel[:, 1] = 20 * w * np.sin(w * t)
    return pos, vel


def run_direct(n_inst: int, pos, vel) -> float:
    lines = [MooringLine(load_line(default_line_path())) for _ in range(n_inst)]
    for ml in lines:
        ml.step(0.0, DT, pos[0], vel[0])
    t0 = time.perf_counter()
    for k in range(1, len(pos)):
        for ml in lines:
            ml.step(k * DT, DT, pos[k], vel[k])
    return (time.perf_counter() - t0) / (len(pos) - 1) * 1e6


def _instances(fmu_path: Path, unzip: str, n_inst: int):
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    out = []
    for i in range(n_inst):
        f = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="MooringLine",
                      instanceName=f"line{i}")
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        out.append(f)
    return out, [vr[n] for n in INPUTS], [vr[n] for n in OUTPUTS]


def run_fmpy(fmu_path: Path, unzip: str, n_inst: int, pos, vel) -> float:
    fmus, ivr, ovr = _instances(fmu_path, unzip, n_inst)
    for f in fmus:
        f.setReal(ivr, [*pos[0], *vel[0]])
        f.doStep(0.0, DT)
    t0 = time.perf_counter()
    for k in range(1, len(pos)):
        values = [*pos[k], *vel[k]]
        for f in fmus:
            f.setReal(ivr, values)
            f.doStep(k * DT, DT)
            f.getReal(ovr)
    el = (time.perf_counter() - t0) / (len(pos) - 1) * 1e6
    for f in fmus:
        f.terminate()
        f.freeInstance()
    return el


def run_lowlevel(fmu_path: Path, unzip: str, n_inst: int, pos, vel) -> float:
    fmus, ivr, ovr = _instances(fmu_path, unzip, n_inst)
    vr_in = (ctypes.c_uint * len(ivr))(*ivr)
    vr_out = (ctypes.c_uint * len(ovr))(*ovr)
    values = (ctypes.c_double * len(ivr))()
    outs = (ctypes.c_double * len(ovr))()
    vals_np = np.ctypeslib.as_array(values)
    for f in fmus:
        f.setReal(ivr, [*pos[0], *vel[0]])
        f.doStep(0.0, DT)
    t0 = time.perf_counter()
    for k in range(1, len(pos)):
        vals_np[:3] = pos[k]
        vals_np[3:] = vel[k]
        for f in fmus:
            f.fmi2SetReal(f.component, vr_in, len(ivr), values)
            f.fmi2DoStep(f.component, k * DT, DT, 1)
            f.fmi2GetReal(f.component, vr_out, len(ovr), outs)
    el = (time.perf_counter() - t0) / (len(pos) - 1) * 1e6
    for f in fmus:
        f.terminate()
        f.freeInstance()
    return el


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    args = ap.parse_args()
    print(f"machine: {machine()}")
    x0 = np.array(load_line(default_line_path()).fairlead)
    pos, vel = motion(args.steps, x0)
    with tempfile.TemporaryDirectory() as tmp:
        fmu_path = build_fmu("MooringLine", Path(tmp))
        unzip = extract(str(fmu_path), unzipdir=str(Path(tmp) / "unzipped"))
        rows = []
        for n_inst in (1, 9):
            direct = run_direct(n_inst, pos, vel)
            api = run_fmpy(fmu_path, unzip, n_inst, pos, vel)
            low = run_lowlevel(fmu_path, unzip, n_inst, pos, vel)
            rows.append((n_inst, direct, api, low))
    print(f"{args.steps} communication steps of {DT} s, Table 5.1 line (88 elements)")
    print(f"{'instances':>9} {'direct us/step':>15} {'fmpy API us/step':>17} "
          f"{'low-level us/step':>18} {'FMI us per FMU (API / low-level)':>34}")
    for n_inst, direct, api, low in rows:
        print(f"{n_inst:9d} {direct:15.1f} {api:17.1f} {low:18.1f} "
              f"{(api - direct) / n_inst:16.2f} / {(low - direct) / n_inst:.2f}")
    one = rows[0]
    print(f"fmu_us_per_step={one[2]:.2f} direct_us_per_step={one[1]:.2f}")


if __name__ == "__main__":
    main()
