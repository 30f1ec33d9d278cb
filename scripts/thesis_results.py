"""Full-length runs of the cases behind the thesis's findings, and the figures of docs/cases.md.

Runs each case below at its full length (17 100 s, 5 500 s ramp, dt = 0.01 s) unless it has
already been run (results/thesis/<case>/summary.json with status completed), then draws
docs/figures/findings-*.png and prints the table of docs/cases.md, "Results next to the
thesis's findings". The in-process runner is used for speed; it gives the co-simulation's
numbers (tests/orchestrator/test_cosimulation.py).

    .venv/bin/python scripts/thesis_results.py [--mode fmu] [--only SP-2 ...]
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from moorcosim.cases import load_case
from moorcosim_orchestrator.run import run_case

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "results" / "thesis"
FIGURES = REPO / "docs" / "figures"
CASES = {
    "SL-2": "chapter3/SL-2.toml", "DL-2": "chapter3/DL-2.toml",
    "SP-2": "chapter3/SP-2.toml", "SM-2": "chapter3/SM-2.toml",
    "SM-17": "chapter3/SM-17.toml", "SM-21": "chapter3/SM-21.toml",
    "5-3A": "chapter5/5-3A.toml", "5-4A": "chapter5/5-4A.toml",
}


def ensure(name: str, mode: str) -> Path:
    out = RESULTS / name
    summary = out / "summary.json"
    if summary.is_file() and json.loads(summary.read_text()).get("status") == "completed":
        return out
    case = load_case(REPO / "cases" / CASES[name])
    result = run_case(case, out, mode=mode, progress=True)
    if result.status != "completed":
        raise SystemExit(f"{name}: {result.message}")
    from moorcosim_orchestrator.plots import plot_results

    plot_results(out)
    return out


def after_ramp(out: Path) -> xr.Dataset:
    ds = xr.open_dataset(out / "timeseries.nc")
    return ds.where(ds["time"] > ds.attrs["ramp_time"], drop=True)


def _finish(fig, axes, name: str, title: str | None = None) -> None:
    """Legend and grid on every axis, the title on the first, then write the figure."""
    import matplotlib.pyplot as plt

    for ax in axes:
        ax.legend()
        ax.grid(alpha=0.3)
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(FIGURES / name, dpi=100)
    plt.close(fig)


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ap = argparse.ArgumentParser()
    ap.add_argument("--mode", default="inprocess", choices=("inprocess", "fmu"))
    ap.add_argument("--only", nargs="*", help="run only these cases")
    args = ap.parse_args()
    names = args.only or list(CASES)
    outs = {n: ensure(n, args.mode) for n in names}
    if args.only:
        return
    FIGURES.mkdir(parents=True, exist_ok=True)
    rows = []

    # 1. lateral mooring force, turret against spread (current from 30 deg, case 2)
    fig, ax = plt.subplots(figsize=(9, 4))
    lat = {}
    for n in ("SP-2", "SM-2"):
        ds = xr.open_dataset(outs[n] / "timeseries.nc")
        ax.plot(ds["time"], ds["Y_mooring"] / 1e3, lw=0.8, label=f"{n}: Y of the mooring")
        lat[n] = float(np.abs(after_ramp(outs[n])["Y_mooring"]).mean())
    ax.axvline(5500, color="k", lw=0.5, ls="--")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("lateral mooring force (kN)")
    _finish(fig, [ax], "findings-sp-sm-lateral.png", title="Chapter 3, case 2 (current and "
            "waves from 30 deg): turret SP vs spread SM")
    rows.append(("With current at 30 deg, spread mooring carries a larger lateral mooring force "
                 "than turret mooring", f"mean abs Y_mooring after the ramp: SM-2 "
                 f"{lat['SM-2'] / 1e3:.0f} kN, SP-2 {lat['SP-2'] / 1e3:.0f} kN",
                 lat["SM-2"] > lat["SP-2"]))

    # 2. excursion SL > DL > SP (case 2)
    fig, ax = plt.subplots(figsize=(7, 7))
    exc = {}
    for n in ("SL-2", "DL-2", "SP-2"):
        ds = xr.open_dataset(outs[n] / "timeseries.nc")
        ax.plot(ds["x"], ds["y"], lw=0.8, label=n)
        exc[n] = json.loads((outs[n] / "summary.json").read_text())["max_offset_after_ramp"]
    ax.set_aspect("equal")
    ax.set_xlabel("x0 of G (m)")
    ax.set_ylabel("y0 of G (m)")
    _finish(fig, [ax], "findings-excursion.png", title="Chapter 3, case 2: trajectories of G")
    rows.append(("Horizontal excursion shrinks from SL to DL to SP",
                 "max offset after the ramp: " + ", ".join(f"{n} {v:.0f} m"
                                                            for n, v in exc.items()),
                 exc["SL-2"] > exc["DL-2"] > exc["SP-2"]))

    # 3. roll, waves from 60 against 30 deg (spread mooring holds the heading)
    fig, ax = plt.subplots(figsize=(9, 4))
    roll = {}
    for n, chi in (("SM-17", 30), ("SM-21", 60)):
        ds = xr.open_dataset(outs[n] / "timeseries.nc")
        ax.plot(ds["time"], np.degrees(ds["roll"]), lw=0.6, label=f"{n}: waves from {chi} deg")
        roll[n] = math.degrees(float(np.abs(after_ramp(outs[n])["roll"]).max()))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("roll (deg)")
    _finish(fig, [ax], "findings-roll.png", title="Chapter 3, spread mooring, lambda/L = 1: roll")
    rows.append(("Waves at 60 deg give larger roll than at 30 deg",
                 f"max roll after the ramp: SM-17 (30 deg) {roll['SM-17']:.2f} deg, SM-21 "
                 f"(60 deg) {roll['SM-21']:.2f} deg", roll["SM-21"] > roll["SM-17"]))

    # 4-5. Chapter 5 group tensions
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    groups = {}
    for ax, n in zip(axes, ("5-4A", "5-3A"), strict=True):
        ds = xr.open_dataset(outs[n] / "timeseries.nc")
        for i in range(9):
            ax.plot(ds["time"], ds["tension_fairlead"][:, i] / 1e6, lw=0.6,
                    color=("C0", "C1", "C2")[i // 3], label=f"group {'I II III'.split()[i // 3]}"
                    if i % 3 == 0 else None)
        s = json.loads((outs[n] / "summary.json").read_text())
        t = [s["lines"][f"line{i}"]["after_ramp"]["max"] for i in range(1, 10)]
        groups[n] = [max(t[0:3]), max(t[3:6]), max(t[6:9])]
        ax.set_title(f"{n}: fairlead tension per line")
        ax.set_xlabel("time (s)")
    axes[0].set_ylabel("tension (MN)")
    _finish(fig, axes, "findings-chapter5-groups.png")
    g4, g3 = groups["5-4A"], groups["5-3A"]
    rows.append(("Collinear Case 4A: the largest tension is in group II (lines 4-6)",
                 "max tension after the ramp, groups I/II/III: " + " / ".join(
                     f"{v / 1e6:.2f}" for v in g4) + " MN", int(np.argmax(g4)) == 1))
    rows.append(("Case 3A: groups I and II share the load",
                 "max tension after the ramp, groups I/II/III: " + " / ".join(
                     f"{v / 1e6:.2f}" for v in g3) + " MN",
                 0.5 < g3[0] / g3[1] < 2 and min(g3[:2]) > g3[2]))

    print("| thesis finding | our full-length result | holds |")
    print("|---|---|---|")
    for finding, result, holds in rows:
        print(f"| {finding} | {result} | {'yes' if holds else 'NO'} |")


if __name__ == "__main__":
    main()
