"""Refinement study of the circular-motion case (thesis 4.4.1; docs/mooring.md, "Refinement").

Runs the Table 4.1 single line under the 450 m circular fairlead motion for 1500 s at the
reference discretisation (80 elements, dt = 0.01 s), with half the time step, with half the
element length, and the equivalent three-segment line, and prints the maximum fairlead
tension of each and its change. Usage: ``python examples/line_refinement.py`` (~1 minute).
"""

from __future__ import annotations

import math

import numpy as np

from moorcosim.mooring import MooringLine, line_from_dict
from moorcosim.mooring.linefile import parse_text
from moorcosim.mooring.prescribed import CircularMotion, drive
from moorcosim.shipped import shipped_file


def line_dict(name: str) -> dict:
    path = shipped_file("lines", f"{name}.toml")
    return parse_text(path.read_text())


def max_tension(d: dict, dt: float) -> float:
    ml = MooringLine(line_from_dict(d), dt_internal=dt)
    mot = CircularMotion(np.array(ml.definition.fairlead), math.pi)
    return float(drive(ml, mot.position, mot.velocity, 1500.0, dt).tension_fairlead.max())


def main() -> None:
    ref = max_tension(line_dict("table41_single"), 0.01)
    fine_mesh = line_dict("table41_single")
    fine_mesh["segments"][0]["elements"] = 160
    rows = [
        ("reference: 80 elements, dt = 0.01 s", ref),
        ("dt = 0.005 s", max_tension(line_dict("table41_single"), 0.005)),
        ("160 elements", max_tension(fine_mesh, 0.01)),
        ("three segments (Table 4.1), 80 elements", max_tension(line_dict("table41_three"), 0.01)),
    ]
    print(f"{'case':45s} {'max fairlead tension (kN)':>26s} {'change':>9s}")
    for name, value in rows:
        print(f"{name:45s} {value / 1e3:26.2f} {100 * (value / ref - 1):+8.3f}%")


if __name__ == "__main__":
    main()
