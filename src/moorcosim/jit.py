"""numba's on-disk cache, kept honest across files (docs/architecture.md, "numba's cache").

numba caches a compiled function keyed by its own source file only. A kernel module uses index
layouts and inlined functions from other files (``interface.toml``, ``mesh.py``,
``moorcosim.environment``): were one of those edited alone, say an output added to a
declaration, numba would load the machine code compiled with the old offsets. A kernel module
therefore ends with ``guard_cache(globals())``: it fingerprints the source of every
``moorcosim`` module it imports, directly or not (with the declaration file ``<module>.toml``
beside a module, if there is one), and when that fingerprint differs from the
one recorded beside the module's cache, it empties the module's cache index, so its kernels
compile afresh (once) with the current layouts.
"""

from __future__ import annotations

import hashlib
import importlib.util
import re
from pathlib import Path

from numba.core.caching import NullCache

_PACKAGE = "moorcosim"


_FROM = re.compile(r"^from\s+(\S+)\s+import\s+\(?([^)#\n]*)", re.MULTILINE)
_IMPORT = re.compile(r"^import\s+([\w.]+)", re.MULTILINE)


def _imported_modules(path: Path, module: str) -> set[str]:
    """The ``moorcosim`` modules that the file ``path`` (module ``module``) imports at its top
    level (the house style puts imports there; a name on the continuation line of a
    parenthesised ``from . import (...)`` is not seen)."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    text = path.read_text()
    out = set(_IMPORT.findall(text))
    for source, names in _FROM.findall(text):
        level = len(source) - len(source.lstrip("."))
        base = importlib.util.resolve_name(source, package) if level else source
        out.add(base)
        out.update(f"{base}.{n.split()[0]}" for n in names.split(",") if n.strip())
    return {n for n in out if n == _PACKAGE or n.startswith(_PACKAGE + ".")}


_ROOT = Path(__file__).resolve().parent  # this copy of the package (an FMU bundles its own)


def _source_file(module: str) -> Path | None:
    """The file of ``moorcosim.<...>`` in this copy of the package (None: not a module, e.g.
    a name imported from one)."""
    parts = module.split(".")[1:]
    base = _ROOT.joinpath(*parts)
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if parts and path.is_file():
            return path
    return _ROOT / "__init__.py" if not parts else None


def dependency_fingerprint(module: str) -> str:
    """SHA-256 over the source of ``module`` and every ``moorcosim`` module it imports,
    transitively."""
    seen: dict[str, Path] = {}
    todo = [module]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        path = _source_file(name)
        if path is None:
            continue  # a name imported from a module, not a module
        seen[name] = path
        todo.extend(_imported_modules(path, name))
    h = hashlib.sha256()
    for name in sorted(seen):
        # a module's declaration file beside it (``interface.toml``) is part of its source
        for path in (seen[name], seen[name].with_suffix(".toml")):
            if path.is_file():
                h.update(f"{name}:{path.suffix}".encode())
                h.update(b"\0")
                h.update(path.read_bytes())
    return h.hexdigest()


def guard_cache(namespace: dict) -> None:
    """Empty the cache index of the module's cached numba functions when the source it
    depends on has changed since they were cached (see the module docstring)."""
    module = namespace["__name__"]
    own = [d for d in namespace.values() if hasattr(d, "_cache")
           and getattr(getattr(d, "py_func", None), "__module__", None) == module]
    caches = [d._cache for d in own if not isinstance(d._cache, NullCache)]
    if not caches:
        return
    fingerprint = dependency_fingerprint(module)
    try:
        marker = Path(caches[0]._cache_path) / f"{module}.dependencies"
        if marker.is_file() and marker.read_text() == fingerprint:
            return
        for cache in caches:
            cache.flush()
        marker.write_text(fingerprint)
    except (OSError, AttributeError):
        # an unwritable cache folder or another numba: compile in memory rather than load
        # what may be stale
        for d in own:
            d._cache = NullCache()
