"""Both FMUs in a host that has no Python: a plain C master (tests/fmus/c_master.c) started in
a clean environment (``env -i PATH=/usr/bin:/bin``, at most ``MOORCOSIM_PYTHON`` besides),
against fmpy's numbers for the same calls; and what a missing requirement gives.

The C master is compiled here with ``cc``; without a compiler these tests skip, saying so.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import venv
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from moorcosim_fmus.build import build_fmu

HERE = Path(__file__).parent
CLEAN = {"PATH": "/usr/bin:/bin"}
DT = 0.01
LINE_IN = {"fairlead_x": 3.0, "fairlead_y": -2.0, "fairlead_z": -22.05,
           "fairlead_vx": 0.4, "fairlead_vy": 0.3, "fairlead_vz": 0.0}
LINE_RATES = {"fairlead_x": 0.4, "fairlead_y": 0.3}  # the position follows the velocity
LINE_OUT = ["Fx", "Fy", "Fz", "tension_fairlead", "tension_anchor", "laid_length",
            "holding_force"]
VESSEL_OUT = ["x", "y", "yaw", "u", "v", "r", "z", "roll", "pitch"]


@pytest.fixture(scope="module")
def master(tmp_path_factory) -> Path:
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler (cc or gcc) on PATH: the C-host tests need one")
    import fmpy

    exe = tmp_path_factory.mktemp("cmaster") / "c_master"
    proc = subprocess.run([cc, "-O1", "-Wall", "-pthread", "-o", str(exe),
                           str(HERE / "c_master.c"),
                           f"-I{Path(fmpy.__file__).parent / 'c-code'}", "-ldl"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return exe


@pytest.fixture(scope="module")
def fmus(tmp_path_factory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("fmus")
    return {m: build_fmu(m, out) for m in ("MooringLine", "Vessel")}


def _unzip(fmu: Path, where: Path) -> tuple[Path, object]:
    md = read_model_description(str(fmu))
    return Path(extract(str(fmu), unzipdir=str(where))), md


def _vrs(md, names) -> list[int]:
    by = {v.name: v.valueReference for v in md.modelVariables}
    return [by[n] for n in names]


def run_c(master: Path, folder: Path, md, n: int, threads: bool, steps: int,
          inputs: dict[str, float], rates: dict[str, float], outputs: list[str],
          env: dict[str, str]) -> subprocess.CompletedProcess:
    args = [str(master), str(folder), md.coSimulation.modelIdentifier, md.guid, str(n),
            "1" if threads else "0", str(steps), repr(DT),
            ",".join(map(str, _vrs(md, inputs))), ",".join(map(repr, inputs.values())),
            ",".join(map(str, _vrs(md, outputs))),
            ",".join(repr(rates.get(k, 0.0)) for k in inputs)]
    return subprocess.run(args, env=env, capture_output=True, text=True, timeout=600)


def table(proc: subprocess.CompletedProcess, n: int, steps: int) -> np.ndarray:
    """The C master's output as (instance, step, values)."""
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = np.array([[float(x) for x in ln.split()] for ln in proc.stdout.splitlines()])
    assert rows.shape[0] == n * steps, proc.stderr[-3000:]
    return rows[:, 3:].reshape(n, steps, -1)


def run_fmpy(fmu: Path, folder: Path, md, steps: int, inputs, rates, outputs) -> np.ndarray:
    """The same calls as the C master's, through fmpy in this process."""
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(folder),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ref")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    vin, vout = _vrs(md, inputs), _vrs(md, outputs)
    base = np.array(list(inputs.values()))
    rate = np.array([rates.get(k, 0.0) for k in inputs])
    if vin:
        s.setReal(vin, list(base))
    s.exitInitializationMode()
    out = []
    for k in range(steps):
        if vin:
            s.setReal(vin, list(base + rate * k * DT))
        s.doStep(k * DT, DT)
        out.append(s.getReal(vout))
    s.terminate()
    s.freeInstance()
    return np.array(out)


def test_the_line_fmu_runs_in_a_clean_c_host_two_instances_and_threads(master, fmus,
                                                                      tmp_path):
    folder, md = _unzip(fmus["MooringLine"], tmp_path / "line")
    steps = 200
    ref = run_fmpy(fmus["MooringLine"], folder, md, steps, LINE_IN, LINE_RATES, LINE_OUT)
    assert np.ptp(ref[:, 3]) > 1e3  # the fairlead moves: the tension changes
    for n, threads in ((2, False), (3, True)):
        got = table(run_c(master, folder, md, n, threads, steps, LINE_IN, LINE_RATES,
                          LINE_OUT, CLEAN), n, steps)
        for k in range(n):
            np.testing.assert_allclose(got[k], ref, rtol=1e-9, atol=1e-6)


@pytest.mark.slow  # 27 s; the line FMU's test above runs the same C host by default
def test_the_vessel_fmu_runs_in_a_clean_c_host(master, fmus, tmp_path):
    folder, md = _unzip(fmus["Vessel"], tmp_path / "vessel")
    steps = 100
    ref = run_fmpy(fmus["Vessel"], folder, md, steps, {}, {}, VESSEL_OUT)
    got = table(run_c(master, folder, md, 2, False, steps, {}, {}, VESSEL_OUT, CLEAN), 2,
                steps)
    for k in range(2):
        np.testing.assert_allclose(got[k], ref, rtol=1e-9, atol=1e-9)


def test_moorcosim_python_names_the_interpreter(master, fmus, tmp_path):
    folder, md = _unzip(fmus["MooringLine"], tmp_path / "line")
    (folder / "resources" / "moorcosim_python.txt").unlink()  # no record: only the variable
    proc = run_c(master, folder, md, 1, False, 5, LINE_IN, LINE_RATES, LINE_OUT, CLEAN)
    assert proc.returncode == 1 and "MOORCOSIM_PYTHON" in proc.stderr
    env = {**CLEAN, "MOORCOSIM_PYTHON": sys.executable}
    got = table(run_c(master, folder, md, 1, False, 5, LINE_IN, LINE_RATES, LINE_OUT, env),
                1, 5)
    ref = run_fmpy(fmus["MooringLine"], folder, md, 5, LINE_IN, LINE_RATES, LINE_OUT)
    np.testing.assert_allclose(got[0], ref, rtol=1e-9)


def test_a_python_without_the_requirements_is_one_clear_message(master, fmus, tmp_path):
    """A Python of the right version without numpy, scipy and numba (a bare venv): one
    message naming what the FMU needs, what is missing and the variable to set; NULL from
    fmi2Instantiate, no crash."""
    bare = tmp_path / "bare"
    venv.create(bare, with_pip=False)
    folder, md = _unzip(fmus["MooringLine"], tmp_path / "line")
    env = {**CLEAN, "MOORCOSIM_PYTHON": str(bare / "bin" / "python")}
    proc = run_c(master, folder, md, 1, False, 5, LINE_IN, LINE_RATES, LINE_OUT, env)
    assert proc.returncode == 1  # not a signal: the host goes on and reports
    errors = [ln for ln in proc.stderr.splitlines() if "logStatusError" in ln]
    assert len(errors) == 1, proc.stderr
    for word in ("needs Python 3.", "numpy", "scipy", "numba", "lacks", "MOORCOSIM_PYTHON"):
        assert word in errors[0]
    assert "fmi2Instantiate returned NULL" in proc.stderr


def test_a_missing_recorded_python_is_one_clear_message(master, fmus, tmp_path):
    folder, md = _unzip(fmus["MooringLine"], tmp_path / "line")
    record = folder / "resources" / "moorcosim_python.txt"
    text = "".join(ln if not ln.startswith("home=") else "home=/no/such/python\n"
                   for ln in record.read_text().splitlines(keepends=True))
    record.write_text(text)
    proc = run_c(master, folder, md, 1, False, 5, LINE_IN, LINE_RATES, LINE_OUT, CLEAN)
    assert proc.returncode == 1
    assert "is not on this machine" in proc.stderr and "MOORCOSIM_PYTHON" in proc.stderr


def test_the_loader_has_no_python_symbols(fmus, tmp_path):
    """What lets the binary load in any process (docs/fmus.md, "Runtime")."""
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("no nm (binutils) on PATH")
    folder, md = _unzip(fmus["MooringLine"], tmp_path / "line")
    so = folder / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    undefined = subprocess.run([nm, "-D", "--undefined-only", str(so)], capture_output=True,
                               text=True, check=True).stdout.split()
    assert not [s for s in undefined if s.startswith("Py") or s.startswith("_Py")]
    bridge = folder / "binaries" / "linux64" / "moorcosim_bridge.so"
    assert "Py_IsInitialized" in subprocess.run([nm, "-D", str(bridge)], capture_output=True,
                                                text=True, check=True).stdout


@pytest.fixture(scope="module")
def misuse_host(tmp_path_factory) -> Path:
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler (cc or gcc) on PATH: the C-host tests need one")
    import fmpy

    exe = tmp_path_factory.mktemp("cmisuse") / "c_misuse"
    proc = subprocess.run([cc, "-O1", "-Wall", "-o", str(exe), str(HERE / "c_misuse.c"),
                           f"-I{Path(fmpy.__file__).parent / 'c-code'}", "-ldl"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return exe


@pytest.mark.parametrize("model, output", [("Vessel", "x"), ("MooringLine", "Fx")])
def test_misuse_from_a_c_host_is_refused_never_a_crash(misuse_host, fmus, tmp_path, model,
                                                       output):
    """Issue 18: fmi2FreeInstance twice (or NULL arrays) aborted the host with a double free.
    The C host (tests/fmus/c_misuse.c) frees twice, calls a freed instance, passes NULL
    arrays, steps after terminate: every call returns a status (a signal would be a negative
    return code here), each refusal logged, and a new instance runs afterwards."""
    folder, md = _unzip(fmus[model], tmp_path / model)
    proc = subprocess.run([str(misuse_host), str(folder), md.coSimulation.modelIdentifier,
                           md.guid, str(_vrs(md, [output])[0])], env=CLEAN,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    assert proc.stdout.rstrip().endswith("done")
    assert "instantiate without callbacks: instance" in proc.stdout
    err = proc.stderr
    assert "fmi2SetReal refused: nvr = 2 but the value reference array is NULL" in err
    assert "fmi2GetReal refused: nvr = 2 but the value array is NULL" in err
    assert "fmi2DoStep refused: the instance is terminated" in err
    assert "fmi2FreeInstance of an unknown or already freed instance" in err
    assert "fmi2DoStep called with an unknown or freed instance" in err
