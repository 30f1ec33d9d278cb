"""How the line cost grows with elements and with lines.

The Table 4.1 single line (1595 m of chain) meshed with 20, 40, 80, 160 and 320 elements,
one line each, and 1, 3 and 9 lines of 80 elements stepped side by side (one
``MooringLine.step`` call per line and communication step, as the master makes), all under
the circular fairlead motion of thesis 4.4.1, fixed internal step dt = 0.01 s, communication
step ``--comm`` (default 0.1 s, the line FMU's setting in the issue "Speed"; each call takes
comm / dt internal steps in one kernel call), ``--duration`` s (default 200) after a first
step outside the timing. Prints the microseconds per simulated second of each and the
exponents p fitted to cost ~ n^p by least squares in log-log (elements; lines), which a
linear cost puts at 1. Timed in this thread's CPU time (``time.thread_time``), so that the
other jobs of a shared machine are not counted (a core shared with another process still
slows every configuration alike). A step also has a cost independent of the elements (per
internal step the kernel's set-up; per call the Python call and numba's dispatch): it pulls
the elements' exponent below 1 at small counts, so the exponent of the cost above that of a
2-element line is printed too, and the elements' exponent with one call per internal step
(``--comm`` = dt, where the per-call cost counts at every step). Last line:
``elements_exponent=<p> elements_exponent_above_fixed=<p> lines_exponent=<p>
us_per_simulated_s_80=<one line of 80 elements> fixed_us_per_step=<the 2-element line's cost
per internal step> elements_exponent_call_every_step=<p at comm = dt>``.

    .venv/bin/python benchmarks/line_scaling.py [--duration S] [--repeat N] [--comm S]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from line_step import machine  # noqa: E402

from moorcosim.mooring import MooringLine, line_from_dict  # noqa: E402
from moorcosim.mooring.prescribed import CircularMotion  # noqa: E402
from moorcosim.schema import parse_text, read_text_file  # noqa: E402
from moorcosim.shipped import shipped_file  # noqa: E402

DT = 0.01


def line_dict(elements: int) -> dict:
    path = shipped_file("lines", "table41_single.toml")
    d = parse_text(read_text_file(str(path), "line"), str(path))
    d["segments"][0]["elements"] = elements
    return d


def cost(elements: int, n_lines: int, duration: float, repeat: int, comm: float) -> float:
    """Best microseconds per simulated second of ``n_lines`` lines of ``elements``, called
    every ``comm`` s."""
    d = line_dict(elements)
    n = int(round(duration / comm))
    best = math.inf
    for _ in range(repeat):
        lines = [MooringLine(line_from_dict(d), dt_internal=DT) for _ in range(n_lines)]
        mot = CircularMotion(np.array(lines[0].definition.fairlead), math.pi)
        pos = np.array([mot.position(k * comm) for k in range(n + 1)])
        vel = np.array([mot.velocity(k * comm) for k in range(n + 1)])
        for ln in lines:
            ln.step(0.0, comm, pos[0], vel[0])
        t0 = time.thread_time()  # CPU time: a shared machine's other jobs do not count
        for k in range(1, n + 1):
            for ln in lines:
                ln.step(k * comm, comm, pos[k], vel[k])
        best = min(best, (time.thread_time() - t0) / (n * comm) * 1e6)
    return best


def exponent(ns: list[int], costs: list[float]) -> float:
    return float(np.polyfit(np.log(ns), np.log(costs), 1)[0])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=200.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--comm", type=float, default=0.1,
                    help="communication step, s (a multiple of 0.01; default 0.1)")
    args = ap.parse_args()
    comm, dur, rep = args.comm, args.duration, args.repeat
    print(f"machine: {machine()}")
    print(f"Table 4.1 line, circular motion, dt = {DT} s, called every {comm:g} s, "
          f"{dur:g} s, best of {rep}")
    elements = [20, 40, 80, 160, 320]
    c2 = cost(2, 1, dur, rep, comm)
    print(f"  1 line,   2 elements: {c2:8.0f} us per simulated s (the cost per internal step "
          f"that does not grow with the elements: {c2 * DT:.2f} us)", flush=True)
    ce = []
    for ne in elements:
        ce.append(cost(ne, 1, dur, rep, comm))
        print(f"  1 line, {ne:3d} elements: {ce[-1]:8.0f} us per simulated s "
              f"({ce[-1] / ne:.1f} per element)", flush=True)
    counts = [1, 3, 9]
    cl = []
    for nl in counts:
        cl.append(cost(80, nl, dur, rep, comm))
        print(f"  {nl} lines of 80 elements: {cl[-1]:8.0f} us per simulated s "
              f"({cl[-1] / nl:.0f} per line)", flush=True)
    pe, pl = exponent(elements, ce), exponent(counts, cl)
    above = [c - c2 for c in ce]
    pa = exponent([ne - 2 for ne in elements], above) if min(above) > 0 else math.nan
    every = [cost(ne, 1, dur, rep, DT) for ne in elements]
    p1 = exponent(elements, every)
    print(f"  called every internal step ({DT} s): "
          f"{' / '.join(f'{c:.0f}' for c in every)} us per simulated s")
    print(f"fitted exponents: elements {pe:.3f} (above the 2-element line's cost {pa:.3f}; "
          f"called every {DT} s {p1:.3f}), lines {pl:.3f} (linear: 1)")
    print(f"elements_exponent={pe:.3f} elements_exponent_above_fixed={pa:.3f} "
          f"lines_exponent={pl:.3f} us_per_simulated_s_80={ce[2]:.0f} "
          f"fixed_us_per_step={c2 * DT:.2f} elements_exponent_call_every_step={p1:.3f}")


if __name__ == "__main__":
    main()
