"""Run MooringLine.fmu with fmpy.simulate_fmu and an input table of fairlead motion.

Builds the FMU (into build/fmus unless --fmu is given), makes a table of the circular fairlead
motion of thesis 4.4.1 for the Table 4.1 line, simulates, and writes the fairlead tension to
``results/line-fmu/tension.csv`` and ``tension.png``.

    .venv/bin/python examples/line_fmu_simulate.py [--duration 600] [--fmu PATH]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

from moorcosim.mooring import MooringLine, load_line
from moorcosim.mooring.prescribed import CircularMotion
from moorcosim.shipped import shipped_file

INPUTS = ["fairlead_x", "fairlead_y", "fairlead_z", "fairlead_vx", "fairlead_vy", "fairlead_vz"]


def input_table(line_file: str, duration: float, dt: float) -> np.ndarray:
    """Structured array (time + the six fairlead inputs) of the circular motion."""
    ml = MooringLine(load_line(line_file))  # only to place the anchor and start the circle
    mot = CircularMotion(np.array(ml.definition.fairlead), math.pi)
    t = np.arange(0.0, duration + dt / 2, dt)
    pos = np.array([mot.position(tk) for tk in t])
    vel = np.array([mot.velocity(tk) for tk in t])
    table = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in INPUTS])
    table["time"] = t
    for j, name in enumerate(INPUTS):
        table[name] = (pos if j < 3 else vel)[:, j % 3]
    return table


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--fmu", help="an existing MooringLine.fmu (default: build one)")
    ap.add_argument("--out", default="results/line-fmu")
    args = ap.parse_args()
    if args.fmu:
        fmu = Path(args.fmu)
    else:
        from moorcosim_fmus.build import build_fmu

        fmu = build_fmu("MooringLine", Path("build/fmus"))
    line_file = str(shipped_file("lines", "table41_single.toml"))
    dt = 0.01
    table = input_table(line_file, args.duration, dt)
    # the inputs' start values are the initial fairlead position
    start = {"line_file": line_file, **{n: float(table[n][0]) for n in INPUTS}}
    res = simulate_fmu(str(fmu), start_values=start, input=table, step_size=dt,
                       stop_time=args.duration, output_interval=dt,
                       output=["tension_fairlead", "Fx", "Fy", "Fz", "laid_length"])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(out / "tension.csv", np.column_stack([res["time"], res["tension_fairlead"]]),
               delimiter=",", header="time_s,fairlead_tension_N", comments="")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(res["time"], res["tension_fairlead"] / 1e3)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("fairlead tension (kN)")
    ax.set_title("MooringLine.fmu under fmpy.simulate_fmu: Table 4.1 line, circular motion")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "tension.png", dpi=110)
    print(f"max fairlead tension {res['tension_fairlead'].max() / 1e3:.1f} kN")
    print(f"results: {out / 'tension.csv'}, plot: {out / 'tension.png'}")


if __name__ == "__main__":
    main()
