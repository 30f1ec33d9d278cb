"""pyproject.toml lists every sub-package (setuptools installs only those it names)."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _config() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def test_every_folder_with_code_or_data_is_a_listed_package():
    cfg = _config()
    dirs = {name: ROOT / path for name, path in cfg["package-dir"].items() if name}
    dirs["moorcosim"] = ROOT / cfg["package-dir"][""] / "moorcosim"
    found = set()
    for top, folder in dirs.items():
        for f in folder.rglob("*"):
            if f.is_file() and f.suffix in (".py", ".toml", ".nc", ".json") \
                    and "__pycache__" not in f.parts and "c" not in f.relative_to(folder).parts:
                parts = f.parent.relative_to(folder).parts
                found.update(".".join((top, *parts[:k])) for k in range(len(parts) + 1))
    assert found == set(cfg["packages"])


def test_the_console_command_is_the_orchestrator_cli():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["scripts"] == {"moorcosim": "moorcosim_orchestrator.cli:main"}
