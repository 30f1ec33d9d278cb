"""Shared fixtures: the line files shipped with the package."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from moorcosim.mooring.linefile import parse_text

LINES = Path(str(resources.files("moorcosim") / "data" / "lines"))


def line_path(name: str) -> Path:
    return LINES / f"{name}.toml"


def line_dict(name: str) -> dict:
    """A shipped line file as a dict, to be modified by a test."""
    return parse_text(line_path(name).read_text())


@pytest.fixture
def table41_dict() -> dict:
    return line_dict("table41_single")
