"""The line files shipped with the package, for tests (import: ``from linefiles import ...``)."""

from __future__ import annotations

from pathlib import Path

from moorcosim.mooring.linefile import parse_text
from moorcosim.shipped import shipped_file

LINES = shipped_file("lines")


def line_path(name: str) -> Path:
    return LINES / f"{name}.toml"


def line_dict(name: str) -> dict:
    """A shipped line file as a dict, to be modified by a test."""
    return parse_text(line_path(name).read_text())
