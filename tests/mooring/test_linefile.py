"""Line-file validation: every error names the key, the value and what is allowed."""

from __future__ import annotations

import json

import pytest
from linefiles import line_dict, line_path

from moorcosim.errors import InputError
from moorcosim.mooring import line_from_dict, load_line


def _fails(d: dict, key: str, *phrases: str) -> InputError:
    with pytest.raises(InputError) as exc:
        line_from_dict(d)
    msg = str(exc.value)
    assert key in msg, msg
    for p in phrases:
        assert p in msg, msg
    return exc.value


def test_shipped_files_load():
    for name in ("table41_single", "table41_three", "table42", "table51"):
        line = load_line(line_path(name))
        assert line.total_length > 0


@pytest.mark.parametrize("field", ["length", "mass_per_length", "diameter", "EA", "elements"])
@pytest.mark.parametrize("value", [0, -5.0])
def test_non_positive_segment_values(field, value):
    d = line_dict("table41_three")
    seg = d["segments"][1]
    if field == "EA":
        seg.pop("E")
    seg[field] = int(value) if field == "elements" else value
    key = f"segments[2].{field}"
    if field == "elements":
        _fails(d, key, str(int(value)), ">= 1")
    else:
        _fails(d, key, str(float(value)), "> 0")


def test_non_positive_masses_of_anchor_and_joint():
    d = line_dict("table42")
    d["anchor"]["mass"] = -1.0
    _fails(d, "anchor.mass", "-1.0", "> 0")
    d = line_dict("table42")
    d["joints"][0]["mass"] = 0.0
    _fails(d, "joints[1].mass", "0.0", "> 0")


@pytest.mark.parametrize("z, word", [(-400.0, "above"), (-600.0, "below")])
def test_anchor_off_the_seabed(z, word):
    d = line_dict("table41_single")
    d.pop("pretension")
    d["anchor"].update(x=-1150.0, y=0.0, z=z)
    _fails(d, "anchor.z", str(z), word, "-500.0")


def test_fairlead_below_the_seabed_or_above_the_surface():
    d = line_dict("table41_single")
    d["fairlead"]["z"] = -501.0
    _fails(d, "fairlead.z", "-501.0", "below the seabed")
    d["fairlead"]["z"] = 3.0
    _fails(d, "fairlead.z", "3.0", "above the surface")


def test_line_too_short_says_both_lengths():
    d = line_dict("table41_single")
    d.pop("pretension")
    d["anchor"].update(x=-1700.0, y=0.0)
    err = _fails(d, "segments", "1595.000 m", "too short")
    assert "1765.909 m" in str(err)  # sqrt(1700^2 + 477.95^2): the distance is named too


def test_unknown_soil():
    d = line_dict("table41_single")
    d["seabed"]["soil"] = "clay"
    _fails(d, "seabed.soil", "'clay'", "sand", "mud")


def test_custom_soil_factors():
    d = line_dict("table41_single")
    d["seabed"] = {"lambda_a": 5.0, "lambda_c": 0.5}
    line = line_from_dict(d)
    assert (line.soil.lambda_a, line.soil.lambda_c) == (5.0, 0.5)


@pytest.mark.parametrize("where", ["", "anchor", "segments", "joints", "solver"])
def test_unknown_keys(where):
    d = line_dict("table42")
    target = {"": d, "anchor": d["anchor"], "segments": d["segments"][0],
              "joints": d["joints"][0], "solver": d.setdefault("solver", {})}[where]
    target["colour"] = "red"
    _fails(d, "colour", "unknown key", "allowed")


@pytest.mark.parametrize("after", [0, 3, 7])
def test_joint_index_out_of_range(after):
    d = line_dict("table42")
    d["joints"][0]["after_segment"] = after
    _fails(d, "joints[1].after_segment", str(after), "1 to 2")


def test_either_anchor_position_or_pretension():
    d = line_dict("table41_single")
    d["anchor"].update(x=-1150.0, y=0.0)
    _fails(d, "pretension", "not both")
    d = line_dict("table41_single")
    d.pop("pretension")
    _fails(d, "anchor.x", "required")


def test_wrong_types_and_missing_keys():
    d = line_dict("table41_single")
    d["segments"][0]["length"] = "long"
    _fails(d, "segments[1].length", "'long'", "number")
    d = line_dict("table41_single")
    d.pop("depth")
    _fails(d, "depth", "required")
    d = line_dict("table41_single")
    d["segments"] = []
    _fails(d, "segments", "non-empty")


def test_json_text_and_E_or_EA():
    d = line_dict("table41_single")
    line = load_line(json.dumps(d))
    seg = d["segments"][0]
    EA = seg.pop("E") * line.segments[0].area
    seg["EA"] = EA
    assert load_line(json.dumps(d)).segments[0].EA == pytest.approx(line.segments[0].EA)
    seg["E"] = 2e11
    _fails(d, "segments[1].E", "not both")


def test_unreadable_file_and_broken_text(tmp_path):
    with pytest.raises(InputError, match="cannot be read"):
        load_line(tmp_path / "missing.toml")
    with pytest.raises(InputError, match="not valid TOML or JSON"):
        load_line("depth = = 5\n[anchor\n")


def test_fairlead_override_is_validated():
    d = line_dict("table41_single")
    line = line_from_dict(d, fairlead=(10.0, 5.0, -30.0))
    assert line.fairlead == (10.0, 5.0, -30.0)
    with pytest.raises(InputError, match="fairlead.z"):
        line_from_dict(d, fairlead=(0.0, 0.0, -800.0))
