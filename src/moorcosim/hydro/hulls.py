"""Where a hull comes from: ``default``, an offsets file or a particulars file (CLI --hull)."""

from __future__ import annotations

import tomllib
from pathlib import Path

from ..errors import InputError
from .geometry import Hull, hull_from_offsets
from .parametric import default_particulars, parametric_hull, particulars_from_dict


def load_hull(spec: str) -> Hull:
    """``default`` (ESSO OSAKA parametric approximation) or a TOML file.

    A file with ``[[station]]`` tables is an offsets file; otherwise it holds particulars
    (L_pp, B, d, Cb, ...) for the parametric generator.
    """
    if spec == "default":
        return parametric_hull(default_particulars())
    p = Path(spec)
    if not p.is_file():
        raise InputError("hull", spec, "'default' or the path of an offsets or particulars "
                         "TOML file")
    try:
        with open(p, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise InputError("hull", spec, f"a valid TOML file ({e})") from None
    if "station" in data:
        return hull_from_offsets(data, str(p))
    return parametric_hull(particulars_from_dict(data, str(p)))
