"""The FMU cache keeps the current build, the newest few others and anything used lately."""

from __future__ import annotations

import os
import time

from moorcosim_orchestrator.fmu_units import prune_builds


def _build(root, name: str, age_s: float):
    p = root / name
    p.mkdir()
    (p / "MooringLine.fmu").write_bytes(b"x")
    t = time.time() - age_s
    os.utime(p, (t, t))
    return p


def test_old_builds_are_pruned_but_recent_and_current_ones_stay(tmp_path):
    day = 86400.0
    current = _build(tmp_path, "0" * 16, 10 * day)
    olds = [_build(tmp_path, f"{k:016x}", (2 + k) * day) for k in range(1, 7)]
    recent = _build(tmp_path, "f" * 16, 10.0)
    other = tmp_path / "workers"  # not a build folder
    other.mkdir()
    removed = prune_builds(tmp_path, current.name, keep=3, keep_seconds=day)
    # kept: current, the three newest others (recent, olds[0], olds[1]); removed: olds[2:]
    assert sorted(removed) == sorted(olds[2:])
    assert current.is_dir() and recent.is_dir() and other.is_dir()
    assert all(p.is_dir() for p in olds[:2])
    assert not any(p.exists() for p in olds[2:])


def test_a_build_used_within_the_grace_time_is_never_removed(tmp_path):
    builds = [_build(tmp_path, f"{k:016x}", 60.0 * k) for k in range(1, 8)]
    assert prune_builds(tmp_path, "a" * 16, keep=1, keep_seconds=3600.0) == []
    assert all(p.is_dir() for p in builds)
