"""Files shipped inside the package (``moorcosim/data``): default line, vessel and tables."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def shipped_file(*parts: str, package_dir: Path | None = None) -> Path:
    """``moorcosim/data/<parts>`` of the loaded package, or of the copy at ``package_dir``.

    An FMU passes its own bundled copy (``<resources>/moorcosim``): the loaded package in
    ``sys.modules`` may come from a folder a master has since deleted (fmpy extracts each
    ``simulate_fmu`` call to a fresh temporary folder and removes it afterwards).
    """
    root = Path(package_dir) if package_dir is not None else Path(str(resources.files("moorcosim")))
    return root.joinpath("data", *parts)
