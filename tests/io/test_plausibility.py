"""Tests of ``hapsal.io.plausibility`` (src/hapsal/io/plausibility.py), by behaviour."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from io_data import typed_io
from recorded_data import (
    CONFIG,
    assert_no_output,
    assert_one_line_error,
    sidecar,
    torque,
    trial_frame,
    write_trial,
)

from hapsal.io import plausibility
from hapsal.io.readers import load_trial
from hapsal.io.schema import SENSOR_CALIBRATIONS, HapsalInputError

# ------------------------------------------------------------------------------------------
# Plausibility checks (hapsal.io.plausibility, io.checks): each has a file that trips it.
#
# Trials are the valid 6 s, 1 kHz recorded pHHI trial of ``recorded_data`` with one defect
# each; ``hapsal torque`` must stop with one ``hapsal: error:`` line naming the file, the
# column/row, the problem and a fix, and leave nothing behind, or (policy ``warn``) pass and
# write the line into the torque sidecar's ``warnings``.

def _io(**checks) -> dict:
    cfg = copy.deepcopy(CONFIG["io"])
    for name, value in checks.items():
        cfg["checks"][name].update(value)
    return cfg


def _run(tmp_path: Path, df: pd.DataFrame, io_cfg: dict | None = None, **meta):
    raw = write_trial(tmp_path / "rec", df, **meta)
    out = tmp_path / "out" / "T01.parquet"
    proc = torque(raw, out, json.dumps(io_cfg if io_cfg is not None else CONFIG["io"]))
    return raw, out, proc


# ------------------------------------------------------------------ saturation
def _clipped(n_clip: int = 40) -> pd.DataFrame:
    df = trial_frame()
    df.loc[3000:3000 + n_clip - 1, "S_Tx"] = -2.0  # clipped at the -2 N*m limit
    return df


def test_shipped_defaults_and_datasheet_ranges():
    checks = CONFIG["io"]["checks"]
    assert checks["min_duration"]["hhi"] == 5.0 and checks["min_duration"]["hri"] == 2.0
    assert checks["time_gap"]["max_samples"] == 5 and checks["range"]["policy"] == "error"
    assert checks["saturation"] == {"policy": "warn", "min_samples": 5, "fraction": 0.9}
    # The code defaults are the shipped ones (a config that leaves checks out behaves alike).
    for name, value in plausibility.DEFAULT_CHECKS.items():
        assert checks[name] == value, name
    assert SENSOR_CALIBRATIONS["Mini40/SI-40-2"] == ((40, 40, 120), (2, 2, 2))
    assert SENSOR_CALIBRATIONS["Mini45/SI-145-5"] == ((145, 145, 290), (5, 5, 5))
    sensors = CONFIG["io"]["sensors"]
    assert sensors["hhi"]["E"]["calibration"] == "Mini40/SI-40-2"
    assert sensors["hri"]["H"]["calibration"] == "Mini45/SI-145-5"
    # The twin models the same SI-40-2 limits it is checked against.
    twin = CONFIG["twin_hhi"]["sensors"]
    assert tuple(twin["range_force_n"]) == SENSOR_CALIBRATIONS["Mini40/SI-40-2"][0]
    assert tuple(twin["range_torque_nm"]) == SENSOR_CALIBRATIONS["Mini40/SI-40-2"][1]


# ------------------------------------------------------------------ range
def test_force_beyond_the_calibrated_range(tmp_path):
    df = trial_frame()
    df.loc[2500, "E_Fx"] = 1e9  # the issue's impossible sample
    raw, out, proc = _run(tmp_path, df)
    assert_one_line_error(proc, str(raw), "column E_Fx: row 2500", "1e+09 N at time 2.5 s",
                          "calibrated range +-40 N (ATI Mini40/SI-40-2", "declared unit")
    assert_no_output(out)


def test_range_follows_the_sidecar_calibration(tmp_path):
    df = trial_frame()
    df.loc[100, "S_Fy"] = 60.0  # beyond SI-40-2 (40 N), inside SI-80-4 (80 N)
    sensors = sidecar()["sensors"]
    raw, out, proc = _run(tmp_path, df)
    assert_one_line_error(proc, "column S_Fy: row 100", "+-40 N")
    sensors["S"]["calibration"] = "Mini40/SI-80-4"
    raw, out, proc = _run(tmp_path, df, sensors=sensors)
    assert proc.returncode == 0, proc.stderr
    sensors["S"] = {**sensors["S"], "range_force_n": [50, 50, 150], "range_torque_nm": [3, 3, 3]}
    raw, out, proc = _run(tmp_path, df, sensors=sensors)  # explicit range wins: 60 > 50
    assert_one_line_error(proc, "column S_Fy: row 100", "+-50 N (sidecar sensors.S range")
    sensors["S"]["calibration"] = "Mini99/XX"
    del sensors["S"]["range_force_n"], sensors["S"]["range_torque_nm"]
    raw, out, proc = _run(tmp_path, df, sensors=sensors)
    assert_one_line_error(proc, "sensors.S.calibration: unknown calibration 'Mini99/XX'")


def test_forces_exported_in_mN_but_declared_N_trip_the_range(tmp_path):
    df = trial_frame()
    df[[c for c in df.columns if "_F" in c]] *= 1000.0  # mN values, sidecar still says N
    raw, out, proc = _run(tmp_path, df)
    assert_one_line_error(proc, "calibrated range +-40 N", "check the declared unit")


def test_saturation_is_a_warning_by_default(tmp_path):
    raw, out, proc = _run(tmp_path, _clipped())
    assert proc.returncode == 0, proc.stderr
    side = json.loads(out.with_suffix(".json").read_text())
    (warning,) = side["warnings"]
    assert warning.startswith(f"{raw}: column S_Tx: row 3000: saturated: 40 identical samples "
                              "of -2 N*m from time 3.0 s, at 100% of the calibrated range")
    lines = [ln for ln in proc.stderr.splitlines()  # the torque stage's counts are info
             if ln.strip() and not ln.startswith("hapsal: info: torque: ")]
    assert lines == [f"hapsal: warning: {warning}"]
    assert len(pd.read_parquet(out)) == 6000  # the trial itself is kept whole


def test_saturation_as_error_and_its_thresholds(tmp_path):
    raw, out, proc = _run(tmp_path, _clipped(), _io(saturation={"policy": "error"}))
    assert_one_line_error(proc, "column S_Tx: row 3000: saturated: 40 identical samples",
                          "io.checks.saturation.policy: warn")
    assert_no_output(out)
    # Four identical samples at the limit are below min_samples = 5: not a plateau.
    raw, out, proc = _run(tmp_path, _clipped(4), _io(saturation={"policy": "error"}))
    assert proc.returncode == 0, proc.stderr
    # A plateau at 80% of the range is below fraction = 0.9: a held value, not clipping.
    df = trial_frame()
    df.loc[3000:3039, "S_Tx"] = -1.6
    raw, out, proc = _run(tmp_path, df, _io(saturation={"policy": "error"}))
    assert proc.returncode == 0, proc.stderr


# ------------------------------------------------------------------ minimum duration
def test_three_sample_trial_is_too_short(tmp_path):
    df = trial_frame(n=3, rate_hz=120.0)  # the issue's 3-sample trial
    raw, out, proc = _run(tmp_path, df, rate_hz=120.0)
    assert_one_line_error(proc, str(raw), "time: trial lasts 0.0166667 s (3 samples), shorter "
                          "than the minimum 5 s", "truncated")
    assert_no_output(out)
    # A 4.9 s trial still is; a custom minimum accepts it.
    df = trial_frame(n=4901)
    raw, out, proc = _run(tmp_path, df)
    assert_one_line_error(proc, "trial lasts 4.9 s (4901 samples)")
    raw, out, proc = _run(tmp_path, df, _io(min_duration={"hhi": 4.0}))
    assert proc.returncode == 0, proc.stderr


# ------------------------------------------------------------------ time gaps
def test_time_gap_longer_than_allowed(tmp_path):
    df = trial_frame().drop(index=range(4000, 4020)).reset_index(drop=True)  # 20 lost samples
    raw, out, proc = _run(tmp_path, df)
    line = assert_one_line_error(
        proc, str(raw), "time: row 4000: time gap of 0.021 s", "skips 20 samples at 1000 Hz "
        "(allowed 5)", "io.checks.time_gap.max_samples")
    assert "time[3999] = 3.999 s and time[4000] = 4.02 s" in line
    assert_no_output(out)
    # Three lost samples are within the allowance; max_samples = 2 rejects them.
    df = trial_frame().drop(index=[4000, 4001, 4002]).reset_index(drop=True)
    raw, out, proc = _run(tmp_path, df)
    assert proc.returncode == 0, proc.stderr
    raw, out, proc = _run(tmp_path, df, _io(time_gap={"max_samples": 2}))
    assert_one_line_error(proc, "skips 3 samples at 1000 Hz (allowed 2)")


# ------------------------------------------------------------------ sample rate range
def test_rate_outside_the_supported_range(tmp_path):
    df = trial_frame(n=500, rate_hz=50.0)  # 10 s at 50 Hz (e.g. a camera-only export)
    raw, out, proc = _run(tmp_path, df, rate_hz=50.0)
    assert_one_line_error(proc, "sample_rate_hz: 50 Hz is outside the supported 100-2000 Hz")
    df = trial_frame(n=30000, rate_hz=5000.0)
    raw, out, proc = _run(tmp_path, df, rate_hz=5000.0)
    assert_one_line_error(proc, "5000 Hz is outside the supported 100-2000 Hz")


# ------------------------------------------------------------------ policies
def test_warn_and_off_policies(tmp_path):
    df = trial_frame()
    df.loc[10, "E_Tz"] = 3.0
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError, match="column E_Tz: row 10"):
        load_trial(path, "hhi", typed_io(CONFIG["io"]))
    frame, meta = load_trial(path, "hhi", typed_io(_io(range={"policy": "warn"})))
    assert len(meta["warnings"]) == 1 and "column E_Tz: row 10: 3 N*m" in meta["warnings"][0]
    assert frame.loc[10, "E_Tz"] == 3.0  # warned, never altered
    _, meta = load_trial(path, "hhi", typed_io(_io(range={"policy": "off"})))
    assert meta["warnings"] == []
    with pytest.raises(HapsalInputError, match=r"io.checks.range.policy: 'loud' is not a policy"):
        load_trial(path, "hhi", typed_io(_io(range={"policy": "loud"})))


def test_check_functions_on_hand_made_arrays():
    t = np.arange(10) / 100.0
    assert plausibility.check_min_duration(t, 0.09) is None
    assert "0.09 s" in plausibility.check_min_duration(t, 0.1)[1]
    gappy = np.r_[t[:5], t[5:] + 0.07]  # 7 samples skipped after row 4
    field, problem, _ = plausibility.check_time_gaps(gappy, 100.0, 5)
    assert field == "time: row 5" and "skips 7 samples" in problem
    assert plausibility.check_time_gaps(gappy, 100.0, 7) is None
    v = np.r_[np.zeros(3), np.full(6, 39.0), np.zeros(3)]
    assert plausibility.check_range(v, "E_Fx", 40.0, np.arange(12.0), "x") is None
    assert plausibility.check_saturation(v, "E_Fx", 40.0, np.arange(12.0), 6, 0.9, "x")[0] \
        == "column E_Fx: row 3"
    assert plausibility.check_saturation(v, "E_Fx", 40.0, np.arange(12.0), 7, 0.9, "x") is None
    assert plausibility.check_saturation(v, "E_Fx", 40.0, np.arange(12.0), 6, 0.99, "x") is None


# ------------------------------------------------------------------ rest tilt (pHHI)
def _quaternion_export(order: list[str]) -> pd.DataFrame:
    """``trial_frame`` with its pose as a quaternion: level, yawed by 0.3 rad about the
    vertical object x-axis; the quaternion columns written in ``order``."""
    from scipy.spatial.transform import Rotation

    df = trial_frame()
    q = Rotation.from_euler("XYZ", [0.3, 0.0, 0.0]).as_quat()  # x, y, z, w
    quat = dict(zip(["qx", "qy", "qz", "qw"], q, strict=True))
    df = df.drop(columns=["rot_x", "rot_y", "rot_z"])
    for name in order:
        df[name] = quat[name]
    return df


def test_quaternion_columns_in_the_wrong_order_trip_the_rest_tilt(tmp_path):
    # declared scalar-first but listed scalar-last: a level object reads as turned by
    # pi - 0.3 rad about z, i.e. tilted by 162.8 deg while it rests on the table
    wrong = {"format": "quaternion_wxyz", "columns": ["qx", "qy", "qz", "qw"]}
    df = _quaternion_export(["qx", "qy", "qz", "qw"])
    raw, out, proc = _run(tmp_path, df, orientation=wrong)
    assert_one_line_error(
        proc, f"{raw}: orientation quaternion_wxyz ['qx', 'qy', 'qz', 'qw']: the object is "
        "tilted by 163 deg from level (median over the first 4 s, while it rests on the "
        "table before the start beep; allowed 10 deg). Fix: check the quaternion component "
        "order (quaternion_wxyz: scalar first, quaternion_xyzw: scalar last) or the Euler "
        "convention")
    assert_no_output(out)
    # the same file read in its real order passes (the 0.3 rad yaw is no tilt) ...
    right = {"format": "quaternion_xyzw", "columns": ["qx", "qy", "qz", "qw"]}
    raw, out, proc = _run(tmp_path, df, orientation=right)
    assert proc.returncode == 0, proc.stderr
    # ... and the check is switchable like the others (the carry tilt sees it too)
    raw, out, proc = _run(tmp_path / "off", df, _io(rest_tilt={"policy": "off"},
                                                    carry_tilt={"policy": "off"}),
                          orientation=wrong)
    assert proc.returncode == 0, proc.stderr


def _yawing_quaternion_export() -> pd.DataFrame:
    """``trial_frame`` resting level for 4 s, then yawing by 1.8 rad (103 deg) about the
    vertical object x-axis; the pose written scalar first as qw, qx, qy, qz."""
    from scipy.spatial.transform import Rotation

    df = trial_frame()
    t = df["time"].to_numpy()
    yaw = 1.8 * np.clip(t - 4.0, 0.0, 1.0)
    q = Rotation.from_euler("XYZ", np.c_[yaw, 0 * yaw, 0 * yaw]).as_quat()  # x, y, z, w
    df = df.drop(columns=["rot_x", "rot_y", "rot_z"])
    for i, name in enumerate(["qx", "qy", "qz", "qw"]):
        df[name] = q[:, i]
    return df


def test_a_scalar_first_quaternion_read_scalar_last_trips_the_carry_tilt(tmp_path):
    # At rest the misread identity is a 180-deg turn about the vertical: no tilt, so the
    # rest check passes; every yaw then reads as a tilt of the same angle (103 deg here).
    df = _yawing_quaternion_export()
    wrong = {"format": "quaternion_xyzw", "columns": ["qw", "qx", "qy", "qz"]}
    raw, out, proc = _run(tmp_path, df, orientation=wrong)
    assert_one_line_error(
        proc, f"{raw}: orientation quaternion_xyzw ['qw', 'qx', 'qy', 'qz']: the object "
        "tilts by 103 deg from level during the trial (the 99th percentile; allowed 60 deg): "
        "the task turns it about the vertical only, so a yaw is being read as a tilt. Fix: "
        "check the quaternion component order")
    assert_no_output(out)
    right = {"format": "quaternion_wxyz", "columns": ["qw", "qx", "qy", "qz"]}
    raw, out, proc = _run(tmp_path / "right", df, orientation=right)
    assert proc.returncode == 0, proc.stderr  # the 103-deg yaw is no tilt
    raw, out, proc = _run(tmp_path / "off", df, _io(carry_tilt={"policy": "off"}),
                          orientation=wrong)
    assert proc.returncode == 0, proc.stderr


def test_carry_tilt_takes_a_percentile_so_a_few_glitches_do_not_count():
    t = np.arange(0, 10.0, 0.01)  # 1,000 samples
    level = pd.DataFrame({"time": t, "rot_x": np.linspace(0, 2.0, t.size), "rot_y": 0.0,
                          "rot_z": 0.0})
    assert plausibility.check_carry_tilt(level, 60.0, 99.0, None) is None  # yaw only
    glitch = level.assign(rot_z=np.where(np.arange(t.size) < 5, np.pi / 2, 0.0))
    assert plausibility.check_carry_tilt(glitch, 60.0, 99.0, None) is None  # 0.5 %
    field, problem, fix = plausibility.check_carry_tilt(glitch, 60.0, 99.7, None)
    assert field == "orientation euler_xyz ['rot_x', 'rot_y', 'rot_z']"
    assert problem.startswith("the object tilts by 90 deg from level during the trial")
    assert fix.endswith("or set io.checks.carry_tilt.policy: off if the object was really "
                        "tilted")


def test_rest_tilt_measures_rotation_about_the_horizontal_axes_only():
    t = np.arange(0, 6.0, 0.01)
    level = pd.DataFrame({"time": t, "rot_x": 2.5, "rot_y": 0.0, "rot_z": 0.0})
    assert plausibility.rest_tilt_deg(level, 4.0) == 0.0  # yaw about the vertical X
    tilted = level.assign(rot_y=np.radians(12.0))
    assert plausibility.rest_tilt_deg(tilted, 4.0) == pytest.approx(12.0)
    assert plausibility.rest_tilt_deg(level.assign(rot_z=np.radians(-8.0)), 4.0) \
        == pytest.approx(8.0)
    field, problem, _ = plausibility.check_rest_tilt(tilted, 4.0, 10.0, None)
    assert field == "orientation euler_xyz ['rot_x', 'rot_y', 'rot_z']"
    assert problem.startswith("the object is tilted by 12 deg from level")
    assert plausibility.check_rest_tilt(tilted, 4.0, 12.5, None) is None
    # only the rest window counts: tilting after the lift (t > 4 s) is the task
    lifted = level.assign(rot_y=np.where(t > 4.0, 1.0, 0.0))
    assert plausibility.check_rest_tilt(lifted, 4.0, 10.0, None) is None
