"""Real values an FMU keeps in numpy arrays, described as regions of value references.

The moorcosim FMU runtime (fmus/c/pyfmi2.c, docs/fmus.md "Fast path") reads and writes such
regions itself, without calling Python: a region is ``(first_vr, array)``, ``array`` a 1-D
C-contiguous float64 view whose element ``i`` is the value of value reference
``first_vr + i``. No FMI code here: it only groups a value-reference map into such runs.
"""

from __future__ import annotations

import numpy as np


def regions(index_of: dict[int, int], array: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """The maximal runs of consecutive value references that map to consecutive elements.

    ``index_of`` maps a value reference to its index in the 1-D ``array``.
    """
    if array.ndim != 1 or array.dtype != np.float64 or not array.flags.c_contiguous:
        raise ValueError("regions need a 1-D C-contiguous float64 array")
    out = []
    run_vr = run_idx = None
    n = 0
    for vr in sorted(index_of):
        idx = index_of[vr]
        if run_vr is not None and vr == run_vr + n and idx == run_idx + n:
            n += 1
            continue
        if run_vr is not None:
            out.append((run_vr, array[run_idx:run_idx + n]))
        run_vr, run_idx, n = vr, idx, 1
    if run_vr is not None:
        out.append((run_vr, array[run_idx:run_idx + n]))
    return out
