"""Provenance of the package: version and a hash of its source, to tell two builds apart.

An FMU bundles a copy of this package and records its hash; when the FMU is instantiated in a
process that already holds another copy of ``moorcosim`` (all Python FMUs in one process share
``sys.modules``), the hashes are compared and a mismatch fails loudly.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from . import __version__

_SUFFIXES = (".py", ".toml", ".json", ".nc")
_cache: dict[Path, str] = {}
_file_cache: dict[Path, str] = {}


def source_hash(package_dir: Path | None = None) -> str:
    """SHA-256 over the relative paths and contents of the package's source and data files."""
    root = Path(package_dir) if package_dir is not None else Path(__file__).parent
    root = root.resolve()
    if root in _cache:
        return _cache[root]
    h = hashlib.sha256()
    for f in sorted(p for p in root.rglob("*") if p.suffix in _SUFFIXES and p.is_file()
                    and "__pycache__" not in p.parts):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(f.read_bytes())
        h.update(b"\0")
    _cache[root] = h.hexdigest()
    return _cache[root]


def describe() -> dict[str, str]:
    """Version, source hash and location of the loaded package."""
    here = Path(__file__).parent.resolve()
    return {"version": __version__, "source_hash": source_hash(here), "location": str(here)}


BUNDLE_FILE = "moorcosim_bundle.json"
"""Written into an FMU's resources by the build step: what it bundles."""


def file_hash(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def loaded_file_hash(path: Path) -> str:
    """``file_hash`` of a loaded module's file, remembered for the life of the process.

    A master may delete the folder it extracted the first FMU to and instantiate the FMU
    again from a new folder, while the module in ``sys.modules`` still names the first
    folder's file: the hash is that of the code that was loaded, taken while it existed.
    """
    key = Path(path).resolve()
    if key not in _file_cache:
        _file_cache[key] = file_hash(key)
    return _file_cache[key]


def bundle_record(*slave_files: Path) -> dict:
    """What an FMU built now bundles: this package and its slave's files (the adapter first,
    then what it imports from beside it)."""
    info: dict = describe()
    info.pop("location")
    info["adapter"] = Path(slave_files[0]).name
    info["slave_files"] = {Path(f).name: file_hash(f) for f in slave_files}
    return info


def check_bundle(resources: Path, *loaded_files: Path) -> None:
    """Raise RuntimeError if the loaded package or slave files are not the ones this FMU
    bundles.

    ``resources`` is the FMU instance's own resources folder; ``loaded_files`` the files of
    the slave's modules as loaded in this process (the adapter and its base). No record there
    (the adapter run from a source checkout) means nothing to check.
    """
    record_path = Path(resources) / BUNDLE_FILE
    if not record_path.is_file():
        return
    record = json.loads(record_path.read_text())
    loaded = describe()
    problems = []
    if record.get("source_hash") != loaded["source_hash"]:
        problems.append(f"it bundles moorcosim {record.get('version')} (source "
                        f"{str(record.get('source_hash'))[:12]}) but this process already runs "
                        f"moorcosim {loaded['version']} (source {loaded['source_hash'][:12]}) "
                        f"from {loaded['location']}")
    recorded = record.get("slave_files", {})
    for f in loaded_files:
        if recorded.get(Path(f).name) != loaded_file_hash(f):
            problems.append(f"its {Path(f).name} differs from the one already loaded in this "
                            f"process ({f})")
    if problems:
        raise RuntimeError(
            "FMU built from a different moorcosim than the one loaded: " + "; ".join(problems)
            + ". Python FMUs in one process share modules: use FMUs built from one version, or "
              "run them in separate processes.")
