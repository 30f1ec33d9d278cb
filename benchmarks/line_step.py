"""Speed of one mooring line: the Table 4.1 single line (80 elements) under the circular motion.

Runs 1500 s of the circular fairlead motion of thesis 4.4.1 (as fixed by the issue) at
dt = 0.01 s through ``MooringLine.step`` (one call per step, as an FMU makes), and prints the
machine, the cost per step and the real-time factor. The fairlead motion is computed before
the timed loop. Usage: ``python benchmarks/line_step.py [--duration S] [--repeat N]``.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np

from moorcosim.mooring import MooringLine, load_line
from moorcosim.mooring.prescribed import CircularMotion
from moorcosim.shipped import shipped_file


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for ln in f:
                if ln.startswith("model name"):
                    cpu = ln.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=1500.0)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    path = shipped_file("lines", "table41_single.toml")
    line = load_line(str(path))
    dt = args.dt
    n = int(round(args.duration / dt))
    mot = CircularMotion(np.array(line.fairlead), math.pi)
    pos = np.array([mot.position(k * dt) for k in range(n)])
    vel = np.array([mot.velocity(k * dt) for k in range(n)])
    print(f"machine: {machine()}")
    print(f"line: {line.name}, {line.n_elements} elements, dt = {dt} s, {args.duration} s")
    best = math.inf
    for r in range(args.repeat):
        ml = MooringLine(line, dt_internal=dt)
        ml.step(0.0, dt, pos[0], vel[0])  # compile / load the numba cache outside the timing
        iters = 0
        t0 = time.perf_counter()
        for k in range(1, n):
            ml.step(k * dt, dt, pos[k], vel[k])
            iters += ml.iterations
        el = time.perf_counter() - t0
        us = el / (n - 1) * 1e6
        best = min(best, us)
        print(f"run {r + 1}: {el:.2f} s wall, {us:.2f} us/step, mean Newton iterations "
              f"{iters / (n - 1):.2f}, final fairlead tension {ml.tension_fairlead:.0f} N")
    print(f"line_step_us={best:.2f} rtf={dt / (best * 1e-6):.0f}")


if __name__ == "__main__":
    main()
