"""Time to generate the full default hydrodynamic table (thesis Table 2.4 grid).

The ESSO OSAKA parametric hull (``moorcosim tables --hull default``): lambda/L 0.01-2.00 step
0.01 (200 wavelengths) x 36 headings, method ``unified``; the numba kernels are compiled (or
loaded from the cache) before the timing by a one-frequency warm-up. Prints the machine, the
time per frequency at a few wavelengths and, last line, ``tables_s=<seconds>``. BLAS runs
single-threaded (set OPENBLAS_NUM_THREADS to override).
Usage: ``python benchmarks/tables.py [--coarse] [--hull SPEC] [--out FILE]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

# one core, as a case runs on one core: multi-threaded BLAS on these small matrices only
# spin-waits when the machine's two cores are shared (measured 214 s instead of about 80 s)
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from line_step import machine  # noqa: E402

from moorcosim.hydro.hulls import load_hull  # noqa: E402
from moorcosim.hydro.tables import compute_tables, table_grid, write_tables  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hull", default="default")
    ap.add_argument("--coarse", action="store_true", help="the coarse test grid instead")
    ap.add_argument("--out", default=None, help="also write the table file")
    args = ap.parse_args()
    hull = load_hull(args.hull)
    lol, dirs = table_grid(args.coarse)
    print(f"machine: {machine()}")
    print(f"hull: {hull.name}, {len(hull.stations)} stations; grid {len(lol)} lambda/L x "
          f"{len(dirs)} headings")
    compute_tables(hull, np.array([1.0]), np.array([0.0, 90.0]))  # compile / load the cache
    marks: list[tuple[int, float]] = []

    def progress(i: int, n: int, elapsed: float) -> None:
        marks.append((i, elapsed))

    t0 = time.perf_counter()
    ds = compute_tables(hull, lol, dirs, progress=progress)
    total = time.perf_counter() - t0
    el = np.array([m[1] for m in marks])
    dt = np.diff(np.concatenate([[0.0], el]))
    for j in (0, len(lol) // 10, len(lol) // 2, len(lol) - 1):
        print(f"  lambda/L = {lol[j]:.2f}: {dt[j]:.3f} s")
    if args.out:
        write_tables(ds, args.out)
        print(f"wrote {args.out}")
    print(f"tables_s={total:.1f}")


if __name__ == "__main__":
    main()
