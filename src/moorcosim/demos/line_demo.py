"""Demo: one line under the circular fairlead motion of thesis 4.4.1, with a tension plot.

Runs the Table 4.1 single line (or any line file) with the fairlead on the 450 m circle,
writes ``tension.csv`` and ``tension.png`` to the output folder and prints where they are.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from ..mooring import MooringLine, load_line
from ..mooring.prescribed import CircularMotion
from ..shipped import shipped_file


def default_line_path() -> str:
    return str(shipped_file("lines", "table41_single.toml"))


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--line", default=default_line_path(), help="line file (default: Table 4.1)")
    p.add_argument("--duration", type=float, default=1500.0, help="simulated time, s")
    p.add_argument("--dt", type=float, default=0.01, help="time step, s")
    p.add_argument("--out", default="results/demo-line", help="output folder")


def run(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    line = load_line(args.line)
    ml = MooringLine(line, dt_internal=args.dt)
    bearing = math.atan2(ml.anchor_position[1] - line.fairlead[1],
                         ml.anchor_position[0] - line.fairlead[0])
    motion = CircularMotion(np.array(line.fairlead), bearing)
    n = int(round(args.duration / args.dt))
    t = np.arange(n + 1) * args.dt
    tension = np.empty(n + 1)
    tension[0] = ml.tension_fairlead
    shapes = [(0.0, ml.positions)]
    start = time.perf_counter()
    for k in range(n):
        ml.step(t[k], args.dt, motion.position(t[k]), motion.velocity(t[k]))
        tension[k + 1] = ml.tension_fairlead
        if (k + 1) % int(round(100.0 / args.dt)) == 0:
            shapes.append((t[k + 1], ml.positions))
    wall = time.perf_counter() - start
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(out / "tension.csv", np.column_stack([t, tension]), delimiter=",",
               header="time_s,fairlead_tension_N", comments="")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax1.plot(t, tension / 1e3)
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("fairlead tension (kN)")
    ax1.set_title(line.name or Path(args.line).name)
    ax1.grid(alpha=0.3)
    for ts, pos in shapes:
        ax2.plot(pos[:, 0], pos[:, 1], lw=0.8, label=f"{ts:.0f} s")
    ax2.set_xlabel("x (m)")
    ax2.set_ylabel("y (m)")
    ax2.set_aspect("equal")
    ax2.set_title("line seen from above every 100 s")
    fig.tight_layout()
    fig.savefig(out / "tension.png", dpi=110)
    print(f"{n} steps in {wall:.1f} s (real-time factor {args.duration / wall:.0f}); "
          f"max fairlead tension {tension.max() / 1e3:.1f} kN")
    print(f"results: {out / 'tension.csv'}, plot: {out / 'tension.png'}")
    return 0
