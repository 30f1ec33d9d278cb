"""The co-simulation through the FMUs gives the in-process run's time series."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from small_cases import write_case

from moorcosim.cases import load_case
from moorcosim_orchestrator.run import run_case


@pytest.mark.parametrize("coupling", ["gauss-seidel", "jacobi"])
def test_fmu_cosimulation_equals_the_inprocess_run(tmp_path, coupling):
    """Two lines, wind and current, 20 s: every recorded channel equal to 1e-9 relative."""
    case = load_case(write_case(tmp_path, duration=20.0, coupling=coupling,
                                lines=[((160.0, -11.0), -30.0), ((160.0, 11.0), 30.0)]))
    data = {}
    for mode in ("inprocess", "fmu"):
        result = run_case(case, tmp_path / mode, mode=mode, progress=False)
        assert result.status == "completed", result.message
        data[mode] = xr.open_dataset(tmp_path / mode / "timeseries.nc")
    a, b = data["inprocess"], data["fmu"]
    assert a.attrs["stopped_at"] == b.attrs["stopped_at"] == pytest.approx(20.0)
    for name in a.data_vars:
        if name.startswith("shape_"):
            continue  # the FMU hands shapes over rounded to 0.1 mm: checked below
        x, y = a[name].values, b[name].values
        scale = max(float(np.max(np.abs(x))), 1e-30)
        assert np.max(np.abs(x - y)) <= 1e-9 * scale, name
    assert a["shape_1"].shape == b["shape_1"].shape
    np.testing.assert_allclose(a["shape_1"].values, b["shape_1"].values, atol=1e-4)  # 0.1 mm
    for ds in data.values():
        ds.close()
