"""Tests of ``hapsal.io.importspec`` (src/hapsal/io/importspec.py), by behaviour."""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import pytest
import yaml
from io_data import FOREIGN_RATE_HZ, spec, typed_io, write_subject
from recorded_data import CONFIG

from hapsal.io.importspec import load_import_spec, sidecar_defaults, subject_io
from hapsal.io.readers import load_trial
from hapsal.io.schema import HapsalInputError

# ------------------------------------------------------------------------------------------
# Per-subject import specs (hapsal.io.importspec): a foreign export read through import.yaml.
#
# The foreign trial (tests/io_data.py) is the kind the issue describes: two 6-axis F/T sensors
# at 120 Hz, the lab's own column names, torques in N*mm, positions in mm, time in ms or no
# time column at all, orientation as a w-last quaternion, and no hapsal sidecar.

@pytest.mark.parametrize("with_time", [True, False], ids=["ms_time_column", "no_time_column"])
def test_foreign_csv_reads_back_to_the_canonical_trial(tmp_path, with_time):
    raw, ref = write_subject(tmp_path / "R01", with_time)
    io_cfg = subject_io(CONFIG["io"], load_import_spec(tmp_path / "R01/import.yaml", "hhi"),
                        tmp_path / "R01/import.yaml")
    frame, meta = load_trial(raw, "hhi", typed_io(io_cfg), subject="R01")
    cols = [c for c in ref.columns if not c.startswith("rot")]
    np.testing.assert_allclose(frame[cols], ref[cols], rtol=1e-12, atol=1e-12)
    # Same rotation as the hand-made Euler angles, the yaw wrapped into (-pi, pi].
    np.testing.assert_allclose(frame[["rot_x", "rot_y", "rot_z"]],
                               ref[["rot_x", "rot_y", "rot_z"]], atol=1e-9)
    assert (frame["rot_x"].diff().abs() > 6).sum() == 1  # the one wrap at +pi
    assert meta["scenario"] == "Sc4" and meta["subject"] == "R01" and meta["trial"] == "T01"
    assert meta["sample_rate_hz"] == FOREIGN_RATE_HZ and meta["warnings"] == []
    assert meta["orientation"] == {"format": "quaternion_xyzw",
                                   "columns": ["qx", "qy", "qz", "qw"]}
    assert meta["time_source"] == ("column" if with_time else "sample_rate")
    assert meta["units_declared"]["rot_x"] == "rad" and meta["units_declared"]["E_Tx"] == "N*mm"
    if not with_time:  # time derived as row / rate: exactly i / 120 s
        np.testing.assert_array_equal(frame["time"], np.arange(720) / 120.0)


def test_sidecar_wins_over_the_spec(tmp_path):
    raw, ref = write_subject(tmp_path / "R01", with_time=True)
    side = {"scenario": "Sc6", "units": {"pos_x": "cm"}}  # a partial sidecar
    (tmp_path / "R01/T01.json").write_text(json.dumps(side))
    df = pd.read_csv(raw)
    df["obj_x"] /= 10.0  # this trial was exported in cm
    df.to_csv(raw, index=False)
    io_cfg = subject_io(CONFIG["io"], load_import_spec(tmp_path / "R01/import.yaml"))
    frame, meta = load_trial(raw, "hhi", typed_io(io_cfg))
    assert meta["scenario"] == "Sc6" and meta["units_declared"]["pos_x"] == "cm"
    np.testing.assert_allclose(frame["pos_x"], ref["pos_x"], rtol=1e-12, atol=1e-15)
    with pytest.raises(HapsalInputError, match="sidecar says 'R01x', the subject sheet row "
                       "is 'R01'"):
        (tmp_path / "R01/T01.json").write_text(json.dumps({**side, "subject": "R01x"}))
        load_trial(raw, "hhi", typed_io(io_cfg), subject="R01")


def test_trial_without_sidecar_or_scenario(tmp_path):
    raw, _ = write_subject(tmp_path / "R01", with_time=True, scenarios={"T02": "Sc5"})
    io_cfg = subject_io(CONFIG["io"], load_import_spec(tmp_path / "R01/import.yaml"))
    with pytest.raises(HapsalInputError, match=r"T01.json: file: sidecar not found.*import.yaml"):
        load_trial(raw, "hhi", typed_io(io_cfg))


def test_subject_io_changes_only_that_subject_and_study():
    io = copy.deepcopy(CONFIG["io"])
    s = {"study": "hhi", "column_map": {"E_Fx": "fx_a"}, "units": {"time": "ms"},
         "sensors": {"S": {"range_force_n": [50, 50, 150], "range_torque_nm": [3, 3, 3]}},
         "gap_policy": "interpolate", "checks": {"min_duration": {"hhi": 3.0}},
         "sample_rate_hz": 120}
    merged = subject_io(io, s, "R01/import.yaml")
    assert io == CONFIG["io"]  # the global section is not modified
    assert merged["column_map"]["hhi"] == {"E_Fx": "fx_a"}
    assert merged["column_map"]["hri"] == io["column_map"]["hri"]
    assert merged["units"]["hhi"]["time"] == "ms" and merged["units"]["hhi"]["E_Fx"] == "N"
    assert merged["units"]["hri"] == io["units"]["hri"]
    # An explicit range replaces the default calibration of that sensor only.
    assert merged["sensors"]["hhi"]["S"] == s["sensors"]["S"]
    assert merged["sensors"]["hhi"]["E"] == io["sensors"]["hhi"]["E"]
    assert merged["gap_policy"] == "interpolate"
    assert merged["checks"]["min_duration"] == {"policy": "error", "hhi": 3.0, "hri": 2.0}
    assert merged["subject"] == {"import_spec": "R01/import.yaml", "sample_rate_hz": 120}
    assert subject_io(io, None) == io
    d = sidecar_defaults(typed_io(merged), "hhi", "R01/T03.csv", "R01")
    assert d["sample_rate_hz"] == 120 and d["scenario"] is None and d["trial"] == "T03"


@pytest.mark.parametrize(("patch", "phrase"), [
    ({"colour_map": {}}, "<top level>: Additional properties are not allowed ('colour_map'"),
    ({"units": {"E_Fx": "lbf"}}, "units.E_Fx: 'lbf' is not one of"),
    ({"study": "hri"}, "study: spec says 'hri', the subject sheet says 'hhi'"),
    ({"column_map": {"Fx": "fx_a"}}, "column_map.Fx: not a canonical hhi column"),
    ({"scenarios": {"T01": "Sc9"}}, "scenarios.T01: unknown hhi scenario 'Sc9'"),
    ({"sample_rate_hz": 50}, "sample_rate_hz: 50 is less than the minimum of 100"),
    ({"sensors": {"X": {}}}, "sensors.X: not a hhi partner"),
    ({"orientation": {"format": "euler_zyx"}}, "orientation.format: 'euler_zyx' is not one of"),
    ({"checks": {"saturation": {"policy": "shout"}}}, "checks.saturation.policy: 'shout'"),
])
def test_bad_spec_is_one_line_naming_the_key(tmp_path, patch, phrase):
    path = tmp_path / "import.yaml"
    path.write_text(yaml.safe_dump({**spec(True), **patch}))
    with pytest.raises(HapsalInputError) as err:
        load_import_spec(path, "hhi")
    msg = str(err.value)
    assert msg.startswith(f"{path}: ") and phrase in msg and "Fix:" in msg and "\n" not in msg


def test_time_source_needs_a_rate_and_bad_yaml(tmp_path):
    path = tmp_path / "import.yaml"
    path.write_text(yaml.safe_dump({"study": "hhi", "time_source": "sample_rate"}))
    with pytest.raises(HapsalInputError, match="time_source: 'sample_rate' needs sample_rate_hz"):
        load_import_spec(path)
    path.write_text("study: hhi\ncolumn_map: {E_Fx: [\n")
    with pytest.raises(HapsalInputError, match=r"import.yaml: file: cannot read YAML"):
        load_import_spec(path)
