"""The line files shipped with the package, for tests (import: ``from linefiles import ...``)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from moorcosim.mooring.linefile import parse_text

LINES = Path(str(resources.files("moorcosim") / "data" / "lines"))


def line_path(name: str) -> Path:
    return LINES / f"{name}.toml"


def line_dict(name: str) -> dict:
    """A shipped line file as a dict, to be modified by a test."""
    return parse_text(line_path(name).read_text())
