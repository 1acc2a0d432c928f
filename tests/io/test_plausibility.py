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


# ------------------------------------------------------------------ the checks one by one
# Hand-made arrays, in-process (the CLI tests above run ``hapsal torque`` in a subprocess):
# each check's threshold is pinned on both sides of its boundary and its text word for word.

def test_the_supported_rate_range_includes_both_ends():
    assert plausibility.check_sample_rate_range(100.0, 100.0, 2000.0) is None
    assert plausibility.check_sample_rate_range(2000.0, 100.0, 2000.0) is None
    assert plausibility.check_sample_rate_range(99.5, 100.0, 2000.0) == (
        "sample_rate_hz", "99.5 Hz is outside the supported 100-2000 Hz",
        "check the declared rate (Hz, not kHz) in the sidecar or import.yaml")
    assert plausibility.check_sample_rate_range(2000.5, 100.0, 2000.0)[1] == \
        "2000.5 Hz is outside the supported 100-2000 Hz"


def test_a_trial_lasting_exactly_the_minimum_passes_and_a_shorter_one_is_named():
    t = np.array([0.25, 0.75, 1.75])  # lasts 1.5 s: last minus first timestamp
    assert plausibility.check_min_duration(t, 1.5) is None
    assert plausibility.check_min_duration(t, 1.75) == (
        "time", "trial lasts 1.5 s (3 samples), shorter than the minimum 1.75 s",
        "export the whole trial (a truncated file?), or lower io.checks.min_duration in "
        "import.yaml if such short trials are intended")


def test_time_gap_rounds_the_step_to_samples_and_allows_exactly_max_samples():
    # at 4 Hz a step of 1.75 s is 7 sample periods: 6 samples skipped after row 2
    t = np.array([0.0, 0.25, 0.5, 2.25, 2.5])
    assert plausibility.check_time_gaps(t, 4.0, 6) is None
    assert plausibility.check_time_gaps(t, 4.0, 5) == (
        "time: row 3",
        "time gap of 1.75 s between time[2] = 0.5 s and time[3] = 2.25 s skips 6 samples "
        "at 4 Hz (allowed 5)",
        "re-export the missing samples, or raise io.checks.time_gap.max_samples")
    # a step of 2.6 periods rounds to 3 (2 skipped), not down to 2 (1 skipped)
    jitter = np.array([0.0, 0.25, 0.9, 1.15])
    assert plausibility.check_time_gaps(jitter, 4.0, 1)[1].endswith(
        "skips 2 samples at 4 Hz (allowed 1)")
    assert plausibility.check_time_gaps(jitter, 4.0, 2) is None


def test_range_allows_the_limit_itself_and_counts_the_samples_beyond_it():
    t = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    at_limit = np.array([0.0, 2.0, -2.0, 1.0, 0.0])
    assert plausibility.check_range(at_limit, "S_Ty", 2.0, t, "src") is None
    beyond = np.array([0.0, 1.0, -2.5, 2.25, 2.0])  # |-2.5| and 2.25 exceed +-2
    assert plausibility.check_range(beyond, "S_Ty", 2.0, t, "ATI Mini40/SI-40-2") == (
        "column S_Ty: row 2",
        "-2.5 N*m at time 1.0 s is outside the sensor's calibrated range +-2 N*m "
        "(ATI Mini40/SI-40-2; 2 sample(s) outside)",
        "check the declared unit of this column, or declare the sensor's calibration "
        "(sensors.<K>.calibration or range_force_n / range_torque_nm in the sidecar or "
        "import.yaml)")
    field, problem, _ = plausibility.check_range(np.array([0.0, 41.0]), "E_Fz", 40.0,
                                                 t[:2], "x")
    assert field == "column E_Fz: row 1"
    assert problem == ("41 N at time 0.5 s is outside the sensor's calibrated range +-40 N "
                       "(x; 1 sample(s) outside)")


def test_saturation_needs_min_samples_identical_values_at_fraction_of_the_limit():
    t = np.arange(12) * 0.5
    # rows 2-5: four samples at exactly 0.9 x 2 N*m = -1.8; rows 8-10: three at the limit
    v = np.array([0.0, 0.1, -1.8, -1.8, -1.8, -1.8, 0.3, 0.2, 2.0, 2.0, 2.0, 0.0])
    assert plausibility.check_saturation(v, "E_Tx", 2.0, t, 4, 0.9, "src") == (
        "column E_Tx: row 2",
        "saturated: 4 identical samples of -1.8 N*m from time 1.0 s, at 90% of the "
        "calibrated range +-2 N*m (src; 4 saturated sample(s) in this channel)",
        "re-record with a larger calibration, or accept it with "
        "io.checks.saturation.policy: warn")
    # with min_samples = 3 the plateau at the limit counts too: 4 + 3 saturated samples
    assert plausibility.check_saturation(v, "E_Tx", 2.0, t, 3, 0.9, "src")[1].endswith(
        "(src; 7 saturated sample(s) in this channel)")
    # a plateau just under fraction x limit, or one sample short, is no saturation
    assert plausibility.check_saturation(v, "E_Tx", 2.0, t, 5, 0.9, "src") is None
    assert plausibility.check_saturation(v, "E_Tx", 2.0, t, 4, 0.91, "src") is None
    # only the plateau at the limit (rows 8-10) is left with fraction 0.95
    field, problem, _ = plausibility.check_saturation(v, "E_Fx", 2.0, t, 3, 0.95, "src")
    assert field == "column E_Fx: row 8"
    assert problem.startswith("saturated: 3 identical samples of 2 N from time 4.0 s, at "
                              "100% of the calibrated range +-2 N (src; 3 saturated")
    assert plausibility.check_saturation(np.array([]), "E_Fx", 2.0, t[:0], 1, 0.0, "s") is None


def test_a_single_sample_run_and_the_last_run_are_plateaus_too():
    # a run at the very end and one of length 1 (min_samples = 1): the run bounds are exact
    t = np.arange(5) * 1.0
    v = np.array([0.5, 0.5, 3.0, 1.0, 1.0])
    assert plausibility.check_saturation(v, "E_Fy", 3.0, t, 1, 1.0, "s")[0] == \
        "column E_Fy: row 2"
    field, problem, _ = plausibility.check_saturation(v, "E_Fy", 1.0, t, 2, 1.0, "s")
    assert field == "column E_Fy: row 3"
    assert problem.startswith("saturated: 2 identical samples of 1 N from time 3.0 s")


# ------------------------------------------------------------------ sensor limits
def test_sensor_limits_default_to_the_studys_calibration():
    force, torque, source = plausibility.sensor_limits(None, None, "hhi", "E")
    assert force.tolist() == [40.0, 40.0, 120.0] and torque.tolist() == [2.0, 2.0, 2.0]
    assert source == "ATI Mini40/SI-40-2 (default)"
    force, torque, source = plausibility.sensor_limits({}, None, "hri", "R")
    assert force.tolist() == [145.0, 145.0, 290.0] and torque.tolist() == [5.0, 5.0, 5.0]
    assert source == "ATI Mini45/SI-145-5 (default)"


def test_the_sidecar_entry_wins_over_io_sensors_and_a_range_over_a_calibration():
    cfg = _io()
    cfg["sensors"]["hhi"]["S"] = {"range_force_n": [10, 20, 30], "range_torque_nm": [1, 2, 3]}
    default = typed_io(cfg).sensors.hhi.S
    # io.sensors alone (a sidecar entry without calibration or range does not count)
    force, torque, source = plausibility.sensor_limits({"calibration": None}, default,
                                                       "hhi", "S")
    assert force.tolist() == [10.0, 20.0, 30.0] and torque.tolist() == [1.0, 2.0, 3.0]
    assert source == "io.sensors.S range"
    force, torque, source = plausibility.sensor_limits({"calibration": "Mini40/SI-20-1"},
                                                       default, "hhi", "S")
    assert (force.tolist(), torque.tolist()) == ([20.0, 20.0, 60.0], [1.0, 1.0, 1.0])
    assert source == "ATI Mini40/SI-20-1"
    both = {"calibration": "Mini40/SI-20-1", "range_force_n": [7, 8, 9],
            "range_torque_nm": [0.5, 0.5, 0.75]}
    force, torque, source = plausibility.sensor_limits(both, default, "hhi", "S")
    assert (force.tolist(), torque.tolist()) == ([7.0, 8.0, 9.0], [0.5, 0.5, 0.75])
    assert source == "sidecar sensors.S range"
    # the shipped io.sensors names a calibration
    shipped = typed_io(_io()).sensors.hhi.E
    assert plausibility.sensor_limits(None, shipped, "hhi", "E")[2] == "ATI Mini40/SI-40-2"


def _limit_error(entry) -> str:
    with pytest.raises(HapsalInputError) as err:
        plausibility.sensor_limits(entry, None, "hhi", "S", "rec/T01.json")
    return str(err.value)


@pytest.mark.parametrize("given", ["range_force_n", "range_torque_nm"])
def test_a_force_range_without_a_torque_range_is_an_error(given):
    assert _limit_error({given: [1, 2, 3]}) == (
        "rec/T01.json: sidecar sensors.S: range_force_n and range_torque_nm go together. "
        "Fix: give both (N and N*m, per axis x, y, z).")


@pytest.mark.parametrize("field, value, shown", [
    ("range_force_n", [1, 2], "[1, 2]"),
    ("range_force_n", "abc", "'abc'"),
    ("range_torque_nm", [1, 0, 3], "[1, 0, 3]"),
    ("range_torque_nm", [1, -2, 3], "[1, -2, 3]"),
    ("range_torque_nm", [1, float("inf"), 3], "[1, inf, 3]"),
    ("range_torque_nm", [1, float("nan"), 3], "[1, nan, 3]"),
    ("range_force_n", [40, None, 120], "[40, None, 120]"),  # a JSON null
    ("range_force_n", ["40", "x", "120"], "['40', 'x', '120']"),
], ids=["two_numbers", "text", "zero", "negative", "inf", "nan", "null", "text_entry"])
def test_a_declared_range_must_be_three_positive_numbers(field, value, shown):
    entry = {"range_force_n": [40, 40, 120], "range_torque_nm": [2, 2, 2], field: value}
    assert _limit_error(entry) == (
        f"rec/T01.json: sidecar sensors.S.{field}: must be 3 positive numbers (x, y, z), got "
        f"{shown}. Fix: write the calibrated range per axis from the sensor's datasheet.")


def test_an_unknown_calibration_lists_the_known_ones():
    assert _limit_error({"calibration": "Mini40/SI-99"}) == (
        "rec/T01.json: sidecar sensors.S.calibration: unknown calibration 'Mini40/SI-99'. "
        "Fix: use one of ['Mini40/SI-20-1', 'Mini40/SI-40-2', 'Mini40/SI-80-4', "
        "'Mini45/SI-145-5', 'Mini45/SI-290-10', 'Mini45/SI-580-20'] or give range_force_n "
        "and range_torque_nm.")


# ------------------------------------------------------------------ run_checks in-process
RANGE_FIX = ("Fix: check the declared unit of this column, or declare the sensor's "
             "calibration (sensors.<K>.calibration or range_force_n / range_torque_nm in the "
             "sidecar or import.yaml).")


def _checks(**checks):
    """The typed ``io.checks`` of the shipped config with ``checks`` updated."""
    return typed_io(_io(**checks)).checks


def _short_trial() -> pd.DataFrame:
    """A valid 5.99 s pHHI trial at 100 Hz (600 samples; the 5 s minimum holds)."""
    return trial_frame(n=600, rate_hz=100.0)


def _problem(frame, meta, checks, study="hhi", **kw) -> str:
    with pytest.raises(HapsalInputError) as err:
        plausibility.run_checks(frame, meta, study, "rec/T01.parquet", checks, **kw)
    return str(err.value)


def test_run_checks_warns_or_raises_per_policy_with_the_whole_line():
    df = _short_trial()
    df.loc[10, "E_Tz"] = 3.0  # beyond the 2 N*m of the default SI-40-2
    df.loc[20, "S_Fz"] = -130.0  # beyond its 120 N (z)
    meta = {"sample_rate_hz": 100.0}
    first = ("rec/T01.parquet: column E_Tz: row 10: 3 N*m at time 0.1 s is outside the "
             "sensor's calibrated range +-2 N*m (ATI Mini40/SI-40-2 (default); 1 sample(s) "
             f"outside). {RANGE_FIX}")
    second = ("rec/T01.parquet: column S_Fz: row 20: -130 N at time 0.2 s is outside the "
              "sensor's calibrated range +-120 N (ATI Mini40/SI-40-2 (default); 1 sample(s) "
              f"outside). {RANGE_FIX}")
    assert _problem(df, meta, None) == first  # no io.checks: the defaults (range: error)
    assert plausibility.run_checks(df, meta, "hhi", "rec/T01.parquet",
                                   _checks(range={"policy": "warn"})) == [first, second]
    assert plausibility.run_checks(df, meta, "hhi", "rec/T01.parquet",
                                   _checks(range={"policy": "off"})) == []
    # io.sensors (the typed defaults) names the calibration: no "(default)"
    shipped = typed_io(_io()).sensors.hhi
    assert _problem(df, meta, None, sensor_defaults=shipped).startswith(
        "rec/T01.parquet: column E_Tz: row 10: 3 N*m at time 0.1 s is outside the sensor's "
        "calibrated range +-2 N*m (ATI Mini40/SI-40-2; 1 sample(s) outside)")


def test_each_channel_is_checked_against_its_own_axis_limit():
    df = _short_trial()
    cols = [f"S_{a}" for a in ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")]
    df[cols] = 0.0
    limits = [10, 20, 30, 1, 2, 3]
    for row, (col, lim) in enumerate(zip(cols, limits, strict=True), start=1):
        df.loc[row, col] = lim + 0.5  # half a unit beyond this axis' limit only
    meta = {"sample_rate_hz": 100.0, "sensors": {"S": {"range_force_n": [10, 20, 30],
                                                       "range_torque_nm": [1, 2, 3]}}}
    warnings = plausibility.run_checks(df, meta, "hhi", "f", _checks(range={"policy": "warn"}))
    assert [w.split(" is outside")[0] for w in warnings] == [
        "f: column S_Fx: row 1: 10.5 N at time 0.01 s",
        "f: column S_Fy: row 2: 20.5 N at time 0.02 s",
        "f: column S_Fz: row 3: 30.5 N at time 0.03 s",
        "f: column S_Tx: row 4: 1.5 N*m at time 0.04 s",
        "f: column S_Ty: row 5: 2.5 N*m at time 0.05 s",
        "f: column S_Tz: row 6: 3.5 N*m at time 0.06 s",
    ]
    assert [w.split("calibrated range ")[1].split(" (")[0] for w in warnings] == [
        "+-10 N", "+-20 N", "+-30 N", "+-1 N*m", "+-2 N*m", "+-3 N*m"]
    assert all("(sidecar sensors.S range; 1 sample(s) outside)" in w for w in warnings)


def test_run_checks_passes_the_configured_saturation_thresholds():
    df = _short_trial()
    df.loc[100:104, "E_Fx"] = 40.0  # 5 samples held at the 40 N limit (inside the range)
    meta = {"sample_rate_hz": 100.0}
    (warning,) = plausibility.run_checks(df, meta, "hhi", "f", None)
    assert warning == (
        "f: column E_Fx: row 100: saturated: 5 identical samples of 40 N from time 1.0 s, at "
        "100% of the calibrated range +-40 N (ATI Mini40/SI-40-2 (default); 5 saturated "
        "sample(s) in this channel). Fix: re-record with a larger calibration, or accept it "
        "with io.checks.saturation.policy: warn.")
    assert plausibility.run_checks(df, meta, "hhi", "f",
                                   _checks(saturation={"min_samples": 6})) == []
    assert plausibility.run_checks(df, meta, "hhi", "f",
                                   _checks(saturation={"fraction": 1.01})) == []
    assert plausibility.run_checks(df, meta, "hhi", "f",
                                   _checks(saturation={"policy": "off"})) == []
    assert _problem(df, meta, _checks(saturation={"policy": "error"})).startswith(
        "rec/T01.parquet: column E_Fx: row 100: saturated: 5 identical samples")
    # range off, saturation on: the limits are still read
    assert len(plausibility.run_checks(df, meta, "hhi", "f",
                                       _checks(range={"policy": "off"}))) == 1


def test_run_checks_takes_the_rate_and_gap_settings_from_the_config():
    df = _short_trial().drop(index=range(200, 210)).reset_index(drop=True)  # 10 lost
    meta = {"sample_rate_hz": 100.0}
    assert _problem(df, meta, None) == (
        "rec/T01.parquet: time: row 200: time gap of 0.11 s between time[199] = 1.99 s and "
        "time[200] = 2.1 s skips 10 samples at 100 Hz (allowed 5). Fix: re-export the "
        "missing samples, or raise io.checks.time_gap.max_samples.")
    assert plausibility.run_checks(df, meta, "hhi", "f", _checks(time_gap={"max_samples": 10})) \
        == []
    assert plausibility.run_checks(df, meta, "hhi", "f", None, time_from_rate=True) == []
    assert plausibility.run_checks(df, meta, "hhi", "f",
                                   _checks(time_gap={"policy": "off"})) == []
    # the declared rate is checked against io.checks.sample_rate (min_hz, max_hz)
    ok = _short_trial()
    assert _problem(ok, {"sample_rate_hz": "2500"}, None, time_from_rate=True) == (
        "rec/T01.parquet: sample_rate_hz: 2500 Hz is outside the supported 100-2000 Hz. Fix: "
        "check the declared rate (Hz, not kHz) in the sidecar or import.yaml.")
    assert plausibility.run_checks(ok, {"sample_rate_hz": 2500.0}, "hhi", "f",
                                   _checks(sample_rate={"max_hz": 3000}),
                                   time_from_rate=True) == []
    assert _problem(ok, {"sample_rate_hz": 100.0}, _checks(sample_rate={"min_hz": 120}))\
        .startswith("rec/T01.parquet: sample_rate_hz: 100 Hz is outside the supported "
                    "120-2000 Hz")
    assert plausibility.run_checks(ok, {"sample_rate_hz": 50.0}, "hhi", "f",
                                   _checks(sample_rate={"policy": "off"}),
                                   time_from_rate=True) == []


def test_the_minimum_duration_is_the_studys_own():
    from io_data import make_frame

    hri = make_frame("hri", n=250)  # 1.992 s at 125 Hz: the pHRI minimum is 2 s
    hri["rot_y"] = 1.0  # tilted by 57 deg: the tilt checks are pHHI only
    meta = {"sample_rate_hz": 125.0}
    assert _problem(hri, meta, None, study="hri") == (
        "rec/T01.parquet: time: trial lasts 1.992 s (250 samples), shorter than the minimum "
        "2 s. Fix: export the whole trial (a truncated file?), or lower "
        "io.checks.min_duration in import.yaml if such short trials are intended.")
    assert plausibility.run_checks(hri, meta, "hri", "f",
                                   _checks(min_duration={"hri": 1.992})) == []
    assert plausibility.run_checks(hri, meta, "hri", "f",
                                   _checks(min_duration={"policy": "off"})) == []
    hhi = _short_trial()  # 5.99 s
    assert _problem(hhi, {"sample_rate_hz": 100.0}, _checks(min_duration={"hhi": 6.0}))\
        .startswith("rec/T01.parquet: time: trial lasts 5.99 s (600 samples), shorter than "
                    "the minimum 6 s.")


def test_run_checks_passes_the_tilt_settings_and_the_declared_orientation():
    df = _short_trial()
    df["rot_y"] = np.where(df["time"] < 1.0, np.radians(15.0), 0.0)  # tilted for 1 s
    meta = {"sample_rate_hz": 100.0,
            "orientation": {"format": "quaternion_wxyz", "columns": ["a", "b", "c", "d"]}}
    # the 4 s rest window is mostly level: passes; a 1.5 s window is mostly tilted
    assert plausibility.run_checks(df, meta, "hhi", "f", None) == []
    assert _problem(df, meta, _checks(rest_tilt={"window_s": 1.5})).startswith(
        "rec/T01.parquet: orientation quaternion_wxyz ['a', 'b', 'c', 'd']: the object is "
        "tilted by 15 deg from level (median over the first 1.5 s, while it rests on the "
        "table before the start beep; allowed 10 deg). Fix: check the quaternion component "
        "order")
    assert plausibility.run_checks(df, meta, "hhi", "f",
                                   _checks(rest_tilt={"window_s": 1.5, "max_deg": 15.5})) == []
    assert plausibility.run_checks(df, meta, "hhi", "f",
                                   _checks(rest_tilt={"window_s": 1.5, "policy": "off"})) == []
    # carry tilt: 100 of 600 samples tilted, so the 90th percentile is 15 deg
    warned = plausibility.run_checks(
        df, meta, "hhi", "f", _checks(carry_tilt={"percentile": 90.0, "max_deg": 12.0,
                                                  "policy": "warn"}))
    assert warned == [
        "f: orientation quaternion_wxyz ['a', 'b', 'c', 'd']: the object tilts by 15 deg from "
        "level during the trial (the 90th percentile; allowed 12 deg): the task turns it "
        "about the vertical only, so a yaw is being read as a tilt. Fix: check the quaternion "
        "component order (quaternion_wxyz: scalar first, quaternion_xyzw: scalar last) or the "
        "Euler convention (intrinsic x-y-z, rot_x = yaw about the vertical object x-axis) and "
        "the columns' order in orientation.columns; or set io.checks.carry_tilt.policy: off "
        "if the object was really tilted."]
    assert plausibility.run_checks(
        df, meta, "hhi", "f", _checks(carry_tilt={"percentile": 80.0, "max_deg": 12.0})) == []
    assert plausibility.run_checks(
        df, meta, "hhi", "f", _checks(carry_tilt={"percentile": 90.0, "max_deg": 15.5})) == []
    assert plausibility.run_checks(
        df, meta, "hhi", "f", _checks(carry_tilt={"percentile": 90.0, "max_deg": 12.0,
                                                  "policy": "off"})) == []


def test_checks_a_config_leaves_out_take_the_defaults_which_stay_unchanged():
    from hapsal.io.plausibility import DEFAULT_CHECKS, _merged_checks

    before = copy.deepcopy(DEFAULT_CHECKS)
    cfg = _io()
    cfg["checks"] = {"saturation": {"min_samples": 3}}
    merged = _merged_checks(typed_io(cfg).checks)
    assert merged == {**before, "saturation": {"policy": "warn", "min_samples": 3,
                                               "fraction": 0.9}}
    assert DEFAULT_CHECKS == before  # the override went into a copy
    assert _merged_checks(None) == before
    cfg["checks"] = {"rest_tilt": {"policy": "loud"}}
    with pytest.raises(HapsalInputError) as err:
        _merged_checks(typed_io(cfg).checks)
    assert str(err.value) == ("<config>: io.checks.rest_tilt.policy: 'loud' is not a policy. "
                              "Fix: use one of ['error', 'warn', 'off'].")


def test_a_plateau_from_the_first_sample_is_found():
    t = np.arange(6) * 0.5
    v = np.array([2.0, 2.0, 2.0, 0.5, 0.25, 0.0])  # rows 0-2 held at the 2 N*m limit
    field, problem, _ = plausibility.check_saturation(v, "S_Tz", 2.0, t, 3, 0.9, "src")
    assert field == "column S_Tz: row 0"
    assert problem.startswith("saturated: 3 identical samples of 2 N*m from time 0.0 s")


def test_the_tilt_limits_are_inclusive():
    a = 0.25  # rad about the horizontal object y-axis, on every sample
    tilt = float(np.degrees(np.arccos(np.cos(a))))  # 14.3 deg
    frame = pd.DataFrame({"time": np.arange(10) * 0.5, "rot_x": 1.0, "rot_y": a, "rot_z": 0.0})
    assert plausibility.check_rest_tilt(frame, 2.0, tilt, None) is None
    assert plausibility.check_carry_tilt(frame, tilt, 99.0, None) is None
    assert plausibility.check_rest_tilt(frame, 2.0, tilt - 1e-9, None) is not None
    assert plausibility.check_carry_tilt(frame, tilt - 1e-9, 99.0, None) is not None


def test_the_rest_window_counts_from_the_first_sample_and_includes_its_end():
    # tilted by 20 deg at t = 1 s and 2 s, level at 0 s and 3 s: the median over the
    # first 2 s (three samples, the one at exactly 2 s included) is the tilted one
    a = np.radians(20.0)
    frame = pd.DataFrame({"time": [10.0, 11.0, 12.0, 13.0], "rot_x": 0.0,
                          "rot_y": [0.0, a, a, 0.0], "rot_z": 0.0})
    assert plausibility.rest_tilt_deg(frame, 2.0) == pytest.approx(20.0, abs=1e-9)
    # over 3 s the two level samples even out: the median cos is (1 + cos 20 deg) / 2
    assert plausibility.rest_tilt_deg(frame, 3.0) == pytest.approx(
        np.degrees(np.arccos((1 + np.cos(a)) / 2)), abs=1e-9)
    field, problem, fix = plausibility.check_rest_tilt(frame, 2.0, 10.0, {
        "format": "matrix", "columns": ["m1", "m2"]})
    assert field == "orientation matrix ['m1', 'm2']"
    assert problem == ("the object is tilted by 20 deg from level (median over the first 2 s, "
                       "while it rests on the table before the start beep; allowed 10 deg)")
    assert fix == (
        "check the quaternion component order (quaternion_wxyz: scalar first, "
        "quaternion_xyzw: scalar last) or the Euler convention (intrinsic x-y-z, rot_x = yaw "
        "about the vertical object x-axis) and the columns' order in orientation.columns; or "
        "set io.checks.rest_tilt.policy: off if the object did not start level")


def test_a_bad_sensor_entry_met_by_run_checks_names_the_trial_file():
    meta = {"sample_rate_hz": 100.0, "sensors": {"S": {"calibration": "bogus"}}}
    assert _problem(_short_trial(), meta, None).startswith(
        "rec/T01.parquet: sidecar sensors.S.calibration: unknown calibration 'bogus'. Fix: use "
        "one of ['Mini40/SI-20-1'")
