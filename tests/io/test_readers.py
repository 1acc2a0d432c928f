"""Angle units beside quaternion / matrix orientation columns (``load_trial``, Section 2.1.1
pose; docs/data_formats.md "Orientation").

Quaternions and rotation matrices are unit-free: the Euler angles the importer computes
from them are in rad, whatever unit the sidecar, the config or the import spec declares for
``rot_x rot_y rot_z`` (such a declaration describes Euler columns the file does not have).
A declared angle unit applies once, and only to Euler angles the file itself holds.

The rotations are built by hand (axis quaternions multiplied out, axis matrices
multiplied), so the expected angles are the ones the rows were made from.
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import pytest
import scipy.io
import yaml
from io_data import make_frame, make_sidecar, rot_x, typed_io, write_trial
from recorded_data import CONFIG, sidecar, trial_frame

from hapsal.io import atomic, readers, validate
from hapsal.io.importspec import load_import_spec, subject_io
from hapsal.io.readers import load_trial
from hapsal.io.schema import CANONICAL_UNITS, HapsalInputError, required_columns

N = 6000
_t = np.arange(N) / 1000.0
# a yawed object resting nearly level (a few degrees: io.checks.rest_tilt allows 10)
ANGLES = np.stack([0.3 + 0.2 * np.sin(_t), -0.05 + 0.02 * np.cos(_t), 0.08 + 0.01 * _t], axis=1)
ROT = ["rot_x", "rot_y", "rot_z"]


def _quat_wxyz(a, b, c):
    """(w, x, y, z) of Rx(a) Ry(b) Rz(c): the Hamilton product of the axis quaternions."""
    ca, sa, cb, sb, cc, sc = (np.cos(a / 2), np.sin(a / 2), np.cos(b / 2), np.sin(b / 2),
                              np.cos(c / 2), np.sin(c / 2))
    # qa qb = (ca cb, sa cb, ca sb, sa sb); (qa qb) qc:
    return np.stack([ca * cb * cc - sa * sb * sc, sa * cb * cc + ca * sb * sc,
                     ca * sb * cc - sa * cb * sc, ca * cb * sc + sa * sb * cc], axis=1)


def _matrix(a, b, c):
    def rx(x):
        return np.array([[1, 0, 0], [0, np.cos(x), -np.sin(x)], [0, np.sin(x), np.cos(x)]])

    def ry(x):
        return np.array([[np.cos(x), 0, np.sin(x)], [0, 1, 0], [-np.sin(x), 0, np.cos(x)]])

    def rz(x):
        return np.array([[np.cos(x), -np.sin(x), 0], [np.sin(x), np.cos(x), 0], [0, 0, 1]])

    return np.stack([(rx(p) @ ry(q) @ rz(r)).ravel() for p, q, r in zip(a, b, c, strict=True)])


def _recording(fmt: str):
    df = trial_frame(n=N).drop(columns=ROT)
    a, b, c = ANGLES.T
    if fmt == "quaternion_wxyz":
        df[["q_w", "q_x", "q_y", "q_z"]] = _quat_wxyz(a, b, c)
    elif fmt == "quaternion_xyzw":
        q = _quat_wxyz(a, b, c)
        df[["qx", "qy", "qz", "qw"]] = q[:, [1, 2, 3, 0]]
    else:
        df[[f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]] = _matrix(a, b, c)
    return df


ORIENT = {"quaternion_wxyz": {"format": "quaternion_wxyz"},
          "quaternion_xyzw": {"format": "quaternion_xyzw", "columns": ["qx", "qy", "qz", "qw"]},
          "matrix": {"format": "matrix"}}


def _write(tmp_path, df, units_deg: bool, orientation: dict | None):
    meta = sidecar()
    if units_deg:
        meta["units"].update({c: "deg" for c in ROT})
    else:
        for c in ROT:
            del meta["units"][c]
    if orientation is not None:
        meta["orientation"] = orientation
    df.to_parquet(tmp_path / "T01.parquet", index=False)
    (tmp_path / "T01.json").write_text(json.dumps(meta))
    return tmp_path / "T01.parquet"


@pytest.mark.parametrize("fmt", sorted(ORIENT))
def test_angle_unit_in_the_sidecar_is_not_applied_to_converted_euler_angles(tmp_path, fmt):
    path = _write(tmp_path, _recording(fmt), units_deg=True, orientation=ORIENT[fmt])
    frame, meta = load_trial(path, "hhi", typed_io(CONFIG["io"]))
    np.testing.assert_allclose(frame[ROT].to_numpy(), ANGLES, rtol=0, atol=1e-12)
    assert {c: meta["units_declared"][c] for c in ROT} == dict.fromkeys(ROT, "rad")
    assert meta["orientation"]["format"] == fmt


@pytest.mark.parametrize("fmt", sorted(ORIENT))
def test_angle_unit_in_the_config_is_not_applied_to_converted_euler_angles(tmp_path, fmt):
    io_cfg = copy.deepcopy(CONFIG["io"])
    io_cfg["units"]["hhi"].update({c: "deg" for c in ROT})
    io_cfg.setdefault("orientation", {})["hhi"] = ORIENT[fmt]  # declared in config, not sidecar
    path = _write(tmp_path, _recording(fmt), units_deg=False, orientation=None)
    frame, _ = load_trial(path, "hhi", typed_io(io_cfg))
    np.testing.assert_allclose(frame[ROT].to_numpy(), ANGLES, rtol=0, atol=1e-12)


def test_angle_unit_in_an_import_spec_beside_a_quaternion(tmp_path):
    df = _recording("quaternion_xyzw")
    df.to_csv(tmp_path / "T01.csv", index=False)
    spec = {"study": "hhi", "sample_rate_hz": 1000.0, "time_source": "column",
            "units": dict.fromkeys(ROT, "deg"), "orientation": ORIENT["quaternion_xyzw"],
            "scenarios": {"T01": "Sc1"}}
    meta = sidecar()
    for c in ROT:
        del meta["units"][c]
    (tmp_path / "T01.json").write_text(json.dumps(meta))
    (tmp_path / "import.yaml").write_text(yaml.safe_dump(spec))
    io_cfg = subject_io(CONFIG["io"], load_import_spec(tmp_path / "import.yaml", "hhi"),
                        tmp_path / "import.yaml")
    frame, _ = load_trial(tmp_path / "T01.csv", "hhi", typed_io(io_cfg))
    np.testing.assert_allclose(frame[ROT].to_numpy(), ANGLES, rtol=0, atol=1e-12)


def test_declared_degrees_of_recorded_euler_angles_are_converted_once(tmp_path):
    df = trial_frame(n=N)
    df[ROT] = np.degrees(ANGLES)
    path = _write(tmp_path, df, units_deg=True, orientation={"format": "euler_xyz"})
    frame, meta = load_trial(path, "hhi", typed_io(CONFIG["io"]))
    np.testing.assert_allclose(frame[ROT].to_numpy(), ANGLES, rtol=1e-12, atol=1e-15)
    assert meta["units_declared"]["rot_x"] == "deg"



# ------------------------------------------------------------------------------------------
# Reading a trial (hapsal.io.readers): formats, column maps, units, and every bad input
# stops with a one-line error naming the file, the field, the problem and the fix.
# Frames, sidecars and the io section are built in tests/io_data.py and tests/io/conftest.py.

# ----------------------------------------------------------------------------- happy paths
def test_load_trial_parquet_roundtrip(tmp_path, io_cfg):
    df = make_frame("hhi")
    path = write_trial(tmp_path, df)
    frame, meta = readers.load_trial(path, "hhi", typed_io(io_cfg))
    assert list(frame.columns) == required_columns("hhi")
    assert all(frame.dtypes == np.float64)
    np.testing.assert_array_equal(frame.to_numpy(), df.to_numpy())
    assert meta["scenario"] == "Sc4" and meta["interpolated_gaps"] == []
    assert meta["units"]["E_Tx"] == "N*m"


def test_parquet_with_time_as_index(tmp_path, io_cfg):
    df = make_frame("hhi")
    path = tmp_path / "trial.parquet"
    df.set_index("time").to_parquet(path)
    atomic.write_json(make_sidecar("hhi"), path.with_suffix(".json"))
    frame, _ = readers.load_trial(path, "hhi", typed_io(io_cfg))
    np.testing.assert_array_equal(frame.to_numpy(), df.to_numpy())


def test_load_trial_hri_keeps_ctrl_and_drops_extras(tmp_path, io_cfg):
    df = make_frame("hri", n=40)
    df.insert(0, "Unnamed: 0", np.arange(40))  # a pandas index written by mistake
    df["ctrl_mode"] = np.r_[np.zeros(20), np.ones(20)]
    df["ctrl_target_x"] = np.nan  # no target estimate yet: allowed in ctrl_*
    path = write_trial(tmp_path, df, ".csv", study="hri")
    frame, meta = readers.load_trial(path, "hri", typed_io(io_cfg))
    assert list(frame.columns) == [*required_columns("hri"), "ctrl_mode", "ctrl_target_x"]
    assert frame["ctrl_mode"].sum() == 20.0
    assert meta["dropped_columns"] == ["Unnamed: 0"]


def test_csv_column_map_and_unit_conversion(tmp_path, io_cfg):
    # Recorded export: other names, time in ms, forces in mN, positions in mm, angles in deg.
    cols = required_columns("hhi")
    recorded = {c: f"rec_{c}" for c in cols}
    n = 4
    raw = pd.DataFrame({recorded[c]: np.zeros(n) for c in cols})
    raw["rec_time"] = [0.0, 1.0, 2.0, 3.0]  # ms
    raw["rec_E_Fx"] = [1500.0, -250.0, 0.0, 2.0]  # mN
    raw["rec_S_Tz"] = [100.0, 0, 0, 0]  # N*mm
    raw["rec_pos_y"] = [12.5, 0, 0, 0]  # mm
    raw["rec_rot_x"] = [90.0, 180.0, -45.0, 0.0]  # deg
    units = {
        **{c: CANONICAL_UNITS[c] for c in cols},
        "time": "ms",
        "E_Fx": "mN",
        "S_Tz": "N*mm",
        "pos_y": "mm",
        "rot_x": "deg",
    }
    # Sidecar may declare units under the recorded name too.
    side_units = {**{k: v for k, v in units.items() if k != "rot_x"}, "rec_rot_x": "deg"}
    path = write_trial(tmp_path, raw, ".csv", make_sidecar("hhi", side_units))
    cfg = {**io_cfg, "column_map": {"hhi": recorded, "hri": {}}}
    frame, meta = readers.load_trial(path, "hhi", typed_io(cfg))
    np.testing.assert_allclose(frame["time"], [0.0, 0.001, 0.002, 0.003], rtol=1e-15)
    np.testing.assert_allclose(frame["E_Fx"], [1.5, -0.25, 0.0, 0.002], rtol=1e-15)
    assert frame["S_Tz"].iloc[0] == pytest.approx(0.1, rel=1e-15)
    assert frame["pos_y"].iloc[0] == pytest.approx(0.0125, rel=1e-15)
    np.testing.assert_allclose(frame["rot_x"], [np.pi / 2, np.pi, -np.pi / 4, 0.0], rtol=1e-15)
    assert meta["units_declared"]["rot_x"] == "deg" and meta["units"]["rot_x"] == "rad"


# ----------------------------------------------------------------------------- error cases
def test_missing_channel_csv(tmp_path, io_cfg):
    path = write_trial(tmp_path, make_frame("hhi").drop(columns=["S_Fy", "rot_z"]), ".csv")
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", typed_io(io_cfg))
    msg = str(err.value)
    assert str(path) in msg and "['S_Fy', 'rot_z']" in msg and "io.column_map.hhi" in msg


def test_truncated_parquet(tmp_path, io_cfg):
    path = write_trial(tmp_path, make_frame("hhi", n=500))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(HapsalInputError) as err:
        readers.read_table(path)
    assert str(path) in str(err.value) and "re-export" in str(err.value)
    path.write_bytes(b"PAR1" + b"\x00garbage" * 20)
    with pytest.raises(HapsalInputError, match="cannot read Parquet"):
        readers.load_trial(path, "hhi", typed_io(io_cfg))


def test_corrupted_mat_and_unsupported_suffix(tmp_path):
    bad = tmp_path / "x.mat"
    bad.write_bytes(b"MATLAB 5.0" + b"\x01" * 50)
    with pytest.raises(HapsalInputError, match="x.mat: file: cannot read MATLAB.*re-export"):
        readers.read_table(bad)
    with pytest.raises(HapsalInputError, match="unsupported file type '.xlsx'"):
        readers.read_table(tmp_path / "x.xlsx")
    with pytest.raises(HapsalInputError, match="file not found"):
        readers.read_table(tmp_path / "missing.csv")


@pytest.mark.parametrize("row, t, problem, shown", [
    (10, 0.009, "duplicated", "time[9] = 0.009 s, time[10] = 0.009 s"),
    (20, 0.0185, "decreasing", "time[19] = 0.019 s, time[20] = 0.0185 s"),
], ids=["duplicated", "decreasing"])
def test_non_increasing_timestamp_is_named_with_its_row_and_both_values(
        tmp_path, io_cfg, row, t, problem, shown):
    df = make_frame("hhi")
    df.loc[row, "time"] = t
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", typed_io(io_cfg))
    msg = str(err.value)
    assert f"time: row {row}: {problem} timestamp" in msg
    assert shown in msg


def test_rate_off_by_five_percent(tmp_path, io_cfg):
    df = make_frame("hhi")
    df["time"] = np.arange(len(df)) / 950.0  # recorded at 950 Hz, declared 1000 Hz
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", typed_io(io_cfg))
    msg = str(err.value)
    assert "measured sample rate 950 Hz" in msg and "declared sample_rate_hz 1000 Hz" in msg
    # 0.5 % off is within the 1 % tolerance.
    df["time"] = np.arange(len(df)) / 1005.0
    path = write_trial(tmp_path, df)
    readers.load_trial(path, "hhi", typed_io(io_cfg))


def test_nan_run_policies(tmp_path, io_cfg):
    df = make_frame("hhi", n=30)
    df.loc[10:12, "S_Fz"] = np.nan  # run of 3
    df.loc[20, "E_Tx"] = np.inf
    path = write_trial(tmp_path, df)
    # "error": earliest run reported with column, first row and run length.
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", typed_io(io_cfg))
    msg = str(err.value)
    assert "column S_Fz: row 10: 3 consecutive non-finite value(s) (NaN first)" in msg
    assert "io.gap_policy: interpolate" in msg and "2 column(s): ['E_Tx', 'S_Fz']" in msg
    # "interpolate": short interior runs are bridged linearly in time.
    cfg = {**io_cfg, "gap_policy": "interpolate"}
    frame, meta = readers.load_trial(path, "hhi", typed_io(cfg))
    a, b = df.loc[9, "S_Fz"], df.loc[13, "S_Fz"]
    np.testing.assert_allclose(frame.loc[10:12, "S_Fz"], a + (b - a) * np.array([1, 2, 3]) / 4)
    c, d = df.loc[19, "E_Tx"], df.loc[21, "E_Tx"]
    assert frame.loc[20, "E_Tx"] == pytest.approx((c + d) / 2)
    np.testing.assert_array_equal(
        frame.drop(index=[10, 11, 12, 20]).to_numpy(), df.drop(index=[10, 11, 12, 20]).to_numpy()
    )
    assert {"column": "S_Fz", "row": 10, "length": 3} in meta["interpolated_gaps"]
    assert {"column": "E_Tx", "row": 20, "length": 1} in meta["interpolated_gaps"]
    # A run longer than max_gap_samples is still an error.
    with pytest.raises(HapsalInputError, match=r"column S_Fz: row 10: .*io.max_gap_samples = 2"):
        readers.load_trial(path, "hhi", typed_io({**cfg, "max_gap_samples": 2}))
    # A gap touching the end cannot be interpolated.
    df2 = make_frame("hhi", n=30)
    df2.loc[29, "pos_x"] = np.nan
    path2 = write_trial(tmp_path, df2)
    with pytest.raises(HapsalInputError, match="column pos_x: row 29: .*start/end"):
        readers.load_trial(path2, "hhi", typed_io(cfg))


def test_nan_time_never_interpolated(tmp_path, io_cfg):
    df = make_frame("hhi")
    df.loc[5, "time"] = np.nan
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError, match="time: row 5: non-finite timestamp"):
        readers.load_trial(path, "hhi", typed_io({**io_cfg, "gap_policy": "interpolate"}))


def test_undeclared_unit(tmp_path, io_cfg):
    units = {c: CANONICAL_UNITS[c] for c in required_columns("hhi") if c not in ("E_Ty", "pos_z")}
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=make_sidecar("hhi", units))
    cfg = {**io_cfg, "units": {"hhi": {}, "hri": {}}}
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", typed_io(cfg))
    msg = str(err.value)
    assert "units: no unit declared for column(s) ['E_Ty', 'pos_z']" in msg
    assert "io.units.hhi" in msg
    # The config default fills the gap.
    frame, meta = readers.load_trial(path, "hhi", typed_io(io_cfg))
    assert meta["units_declared"]["E_Ty"] == "N*m"
    # validate_trial on its own also refuses undeclared units.
    with pytest.raises(HapsalInputError, match="no unit declared"):
        validate.validate_trial(frame, {"units": units, "sample_rate_hz": 1000}, "hhi", path)


def test_unknown_and_wrong_dimension_unit(tmp_path, io_cfg):
    units = {**{c: CANONICAL_UNITS[c] for c in required_columns("hhi")}, "E_Fx": "lbf"}
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=make_sidecar("hhi", units))
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", typed_io(io_cfg))
    msg = str(err.value)
    assert "units.E_Fx: unknown unit 'lbf'" in msg and "'mN'" in msg and "'deg'" in msg
    units["E_Fx"] = "mm"
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=make_sidecar("hhi", units))
    with pytest.raises(HapsalInputError, match=r"'mm' is a length, column E_Fx is a force"):
        readers.load_trial(path, "hhi", typed_io(io_cfg))


def test_bad_sidecar_rotation(tmp_path):
    side = make_sidecar("hhi")
    path = tmp_path / "trial.json"
    side["sensors"]["S"]["rotation_sensor_to_object"] = [[1, 0, 0], [0, 1, 1e-3], [0, 0, 1]]
    atomic.write_json(side, path)
    with pytest.raises(HapsalInputError) as err:
        readers.read_sidecar(path)
    msg = str(err.value)
    assert "sensors.S.rotation_sensor_to_object: not a proper rotation" in msg
    assert "det +1" in msg
    side["sensors"]["S"]["rotation_sensor_to_object"] = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]
    atomic.write_json(side, path)  # orthonormal but a reflection (det -1)
    with pytest.raises(HapsalInputError, match="det = -1"):
        readers.read_sidecar(path)
    side["sensors"]["S"]["rotation_sensor_to_object"] = rot_x(1.0)
    side["sensors"]["S"]["position_m"] = [0.0, 0.17]
    atomic.write_json(side, path)
    with pytest.raises(HapsalInputError, match=r"sensors.S.position_m: .*shape \(3,\)"):
        readers.read_sidecar(path)
    side["sensors"]["S"]["position_m"] = [0.0, 0.0, -0.17]
    del side["scenario"]
    atomic.write_json(side, path)
    with pytest.raises(HapsalInputError, match=r"missing key\(s\) \['scenario'\]"):
        readers.read_sidecar(path)
    side["scenario"] = "Sc4"
    atomic.write_json(side, path)
    meta = readers.read_sidecar(tmp_path / "trial.csv")  # trial path -> sibling .json
    assert meta["sensors"]["E"]["position_m"] == [0.0, 0.0, 0.17]


def test_sidecar_study_mismatch(tmp_path, io_cfg):
    path = write_trial(tmp_path, make_frame("hhi"))
    with pytest.raises(HapsalInputError, match="sidecar says 'hhi', pipeline expects 'hri'"):
        readers.load_trial(path, "hri", typed_io(io_cfg))
    # The file name is the trial id downstream (features, trial split): a sidecar naming
    # another trial (a copied sidecar) is an error, not silently two trials of one name.
    atomic.write_json({**make_sidecar("hhi"), "trial": "T01"}, path.with_suffix(".json"))
    with pytest.raises(HapsalInputError, match=r"trial.json: trial: sidecar says 'T01', the "
                       r"file is trial.parquet"):
        readers.load_trial(path, "hhi", typed_io(io_cfg))


def test_non_numeric_value(tmp_path, io_cfg):
    df = make_frame("hhi").astype(object)
    df.loc[7, "E_Fz"] = "overload"
    path = write_trial(tmp_path, df, ".csv")
    with pytest.raises(HapsalInputError, match="column E_Fz: row 7: non-numeric value 'overload'"):
        readers.load_trial(path, "hhi", typed_io(io_cfg))


def test_unknown_scenario_in_sidecar(tmp_path, io_cfg):
    side = make_sidecar()
    side["scenario"] = "Sc9"
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=side)
    with pytest.raises(HapsalInputError, match=r"trial.json: scenario: unknown hhi scenario "
                       r"'Sc9'. Fix: use one of Sc1, Sc2"):
        readers.load_trial(path, "hhi", typed_io(io_cfg))

def test_mat_roundtrip_equals_parquet(tmp_path, io_cfg):
    df = make_frame("hhi", n=30, seed=3)
    ref_path = write_trial(tmp_path, df)
    ref, _ = readers.load_trial(ref_path, "hhi", typed_io(io_cfg))
    cols = list(df.columns)
    layouts = {
        "struct": {"trial": {c: df[c].to_numpy() for c in cols}},
        "flat": {c: df[c].to_numpy() for c in cols},
        "matrix": {"data": df.to_numpy(), "columns": np.array(cols, dtype=object)},
    }
    for name, content in layouts.items():
        path = tmp_path / f"{name}.mat"
        scipy.io.savemat(path, content)
        atomic.write_json(make_sidecar("hhi"), path.with_suffix(".json"))
        frame, _ = readers.load_trial(path, "hhi", typed_io(io_cfg))
        pd.testing.assert_frame_equal(frame, ref, check_exact=True)


def test_column_map_errors():
    df = pd.DataFrame({"a": [1.0], "E_Fx": [2.0]})
    with pytest.raises(HapsalInputError, match="io.column_map.hhi.Fx: not a canonical column"):
        readers.apply_column_map(df, {"Fx": "a"}, "f.csv", study="hhi")
    with pytest.raises(HapsalInputError, match="exist in the file and are also mapped"):
        readers.apply_column_map(df, {"E_Fx": "a"}, "f.csv", study="hhi")
    with pytest.raises(HapsalInputError, match=r"\['a'\] mapped to several"):
        readers.apply_column_map(df, {"E_Fy": "a", "E_Fz": "a"}, "f.csv", study="hhi")
    out = readers.apply_column_map(df, {"E_Fy": "a"}, "f.csv", units={"E_Fy": "kN"}, study="hhi")
    assert list(out.columns) == ["E_Fy", "E_Fx"] and out["E_Fy"].iloc[0] == 1000.0


def test_convert_units_scales_only_declared_canonical_columns():
    df = pd.DataFrame({"E_Fx": ["1500", "-250"], "time": [0, 1], "ctrl_mode": [3, 4]})
    out = readers.convert_units(df, {"E_Fx": "mN", "time": "s", "ctrl_mode": "N"}, None)
    np.testing.assert_array_equal(out["E_Fx"].to_numpy(), [1.5, -0.25])
    assert out["time"].dtype == np.float64 and out["time"].tolist() == [0.0, 1.0]
    # ctrl_* columns are unit-free controller outputs: left as they are
    assert out["ctrl_mode"].dtype == df["ctrl_mode"].dtype
    assert df["E_Fx"].tolist() == ["1500", "-250"]  # the input frame is not modified


# ------------------------------------------------------------------------------------------
# Third-party exports (issue: errors must name the file the bad value came from, and CSV
# layout problems must say what is wrong). R01 is io_data's foreign export read through its
# import.yaml, with no sidecar.
def _foreign(tmp_path, **extra):
    from io_data import io_section, write_subject

    raw, _ = write_subject(tmp_path / "R01", with_time=True, **extra)
    spec_path = tmp_path / "R01/import.yaml"
    return raw, spec_path, subject_io(io_section(), load_import_spec(spec_path, "hhi"),
                                      spec_path)


def _error(raw, io_cfg) -> str:
    with pytest.raises(HapsalInputError) as err:
        load_trial(raw, "hhi", typed_io(io_cfg), subject="R01")
    return str(err.value)


def test_a_bad_rotation_from_the_import_spec_names_the_import_spec(tmp_path):
    from io_data import TWIN_SENSORS

    mirrored = {"position_m": [0, 0, -0.17], "calibration": "Mini40/SI-40-2",
                "rotation_sensor_to_object": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}
    raw, spec_path, io_cfg = _foreign(tmp_path, sensors={"E": TWIN_SENSORS["E"],
                                                         "S": mirrored})
    assert not raw.with_suffix(".json").exists()
    assert _error(raw, io_cfg) == (
        f"{spec_path}: sensors.S.rotation_sensor_to_object: not a proper rotation "
        "(max|R^T R - I| = 0, det = -1; tolerance 1e-06). Fix: write an orthonormal matrix "
        "with det +1 mapping sensor to object frame.")
    # the same matrix in a sidecar is named there
    (raw.with_suffix(".json")).write_text(json.dumps({"sensors": {"S": mirrored}}))
    assert _error(raw, io_cfg).startswith(
        f"{raw.with_suffix('.json')}: sensors.S.rotation_sensor_to_object: not a proper")


def test_a_wrong_dimension_unit_names_the_file_that_declared_it(tmp_path):
    from io_data import spec

    units = {**spec(True)["units"], "E_Tx": "mm"}
    raw, spec_path, io_cfg = _foreign(tmp_path, units=units)
    assert _error(raw, io_cfg) == (
        f"{spec_path}: units.E_Tx: unit 'mm' is a length, column E_Tx is a torque. Fix: "
        "declare one of ['N*m', 'N*mm', 'N.m', 'Nm', 'Nmm', 'N·m', 'mN*m', 'mNm'].")
    raw.with_suffix(".json").write_text(json.dumps({"units": {"E_Tx": "cm"}}))
    assert _error(raw, io_cfg).startswith(
        f"{raw.with_suffix('.json')}: units.E_Tx: unit 'cm' is a length")


def test_a_mapped_column_missing_from_the_file_names_the_import_spec_entry(tmp_path):
    from io_data import FOREIGN

    raw, spec_path, io_cfg = _foreign(tmp_path, column_map={**FOREIGN, "E_Fy": "fy_A"})
    msg = _error(raw, io_cfg)
    assert msg.startswith(f"{raw}: column 'fy_A': not in the file, but column_map.E_Fy in "
                          f"{spec_path} maps E_Fy to it (file has: t_ms, fx_a, fy_a, ")
    assert msg.endswith(f"Fix: correct column_map.E_Fy in {spec_path} to the file's name "
                        "for E_Fy, or re-export the file with a column 'fy_A'.")


def test_a_channel_missing_without_a_map_entry_points_to_the_import_spec(tmp_path):
    from io_data import FOREIGN

    raw, spec_path, io_cfg = _foreign(tmp_path, column_map={
        k: v for k, v in FOREIGN.items() if k != "E_Fy"})
    msg = _error(raw, io_cfg)
    assert msg.startswith(f"{raw}: columns: missing required channel(s) ['E_Fy'] (file has:")
    assert msg.endswith(f"Fix: map them in {spec_path} under column_map (<canonical>: "
                        "<recorded name>), or re-export the file with these columns.")


@pytest.mark.parametrize("case", ["rate", "time_unit"])
def test_the_rate_check_names_where_the_rate_and_time_unit_were_declared(tmp_path, case):
    from io_data import spec

    extra = ({"sample_rate_hz": 240.0} if case == "rate"
             else {"units": {**spec(True)["units"], "time": "s"}})
    raw, spec_path, io_cfg = _foreign(tmp_path, **extra)
    assert _error(raw, io_cfg).endswith(
        f"Fix: correct sample_rate_hz in {spec_path}, or the time column's unit (units.time "
        f"in {spec_path}).")
    # a rate the sidecar declares is named there
    raw.with_suffix(".json").write_text(json.dumps({"sample_rate_hz": 240.0}))
    assert f"Fix: correct sample_rate_hz in {raw.with_suffix('.json')}, or" in _error(
        raw, io_cfg)


def _csv_lines(raw) -> list[str]:
    return raw.read_text().splitlines()


def test_a_preamble_before_the_csv_header_is_named_with_the_lines_to_delete(tmp_path):
    raw, _, io_cfg = _foreign(tmp_path)
    lines = _csv_lines(raw)
    raw.write_text("# LabX FT-logger v2.3 export\n# date: 2024-05-01\n" + "\n".join(lines))
    assert _error(raw, io_cfg) == (
        f"{raw}: file: lines 1-2: the header is not on line 1: 2 line(s) before it "
        "('# LabX FT-logger v2.3 export'...) have [1] field(s), the rows have 20. Fix: "
        "declare them in the subject's import.yaml (csv: {skip_rows: 2}), or delete the 2 "
        "line(s) before the column names.")


def test_a_semicolon_separated_csv_with_decimal_commas_is_named_as_such(tmp_path):
    raw, _, io_cfg = _foreign(tmp_path)
    df = pd.read_csv(raw)
    df.to_csv(raw, sep=";", decimal=",", index=False)
    msg = _error(raw, io_cfg)
    assert msg.startswith(f"{raw}: file: line 1: the header is separated by ';', not ',': "
                          "the file reads as one column ('t_ms;fx_a;")
    assert msg.endswith("Fix: declare the layout in the subject's import.yaml (csv: {sep: "
                        "';', decimal: ','}), or re-export the trial as comma-separated "
                        "values with '.' as the decimal point.")


def test_a_declared_csv_layout_reads_the_same_trial_as_plain_csv(tmp_path):
    """import.yaml ``csv``: a preamble (skip_rows), ';' fields and decimal commas read to
    the same canonical frame as the comma-separated export of the same samples."""
    raw, _, io_cfg = _foreign(tmp_path)
    plain, _ = load_trial(raw, "hhi", typed_io(io_cfg), subject="R01")
    df = pd.read_csv(raw)
    df.to_csv(raw, sep=";", decimal=",", index=False)
    raw.write_text("# LabX FT-logger v2.3 export\n# date: 2024-05-01\n" + raw.read_text())
    io_cfg["subject"]["csv"] = {"sep": ";", "decimal": ",", "skip_rows": 2}
    got, _ = load_trial(raw, "hhi", typed_io(io_cfg), subject="R01")
    pd.testing.assert_frame_equal(got, plain)
    # a truncated last row is still found with the declared separator
    lines = raw.read_text().splitlines()
    raw.write_text("\n".join(lines[:-1] + [";".join(lines[-1].split(";")[:17])]))
    assert "(the last line): incomplete: 17 of the header's 20 fields" in _error(raw, io_cfg)


def test_the_import_spec_accepts_a_csv_layout_and_rejects_an_unknown_separator(tmp_path):
    from io_data import write_subject

    write_subject(tmp_path / "R01", with_time=True, csv={"sep": ";", "decimal": ","})
    spec = load_import_spec(tmp_path / "R01/import.yaml", "hhi")
    assert spec["csv"] == {"sep": ";", "decimal": ","}
    write_subject(tmp_path / "R02", with_time=True, csv={"sep": ":"})
    with pytest.raises(HapsalInputError, match=r"import\.yaml: csv\.sep: ':' is not one of"):
        load_import_spec(tmp_path / "R02/import.yaml", "hhi")


def test_a_truncated_last_csv_row_is_named_not_reported_as_a_nan_gap(tmp_path):
    raw, _, io_cfg = _foreign(tmp_path)
    lines = _csv_lines(raw)
    raw.write_text("\n".join(lines[:-1] + [",".join(lines[-1].split(",")[:17])]))
    assert _error(raw, io_cfg) == (
        f"{raw}: row {len(lines) - 2} (the last line): incomplete: 17 of the header's 20 "
        "fields (the file is truncated). Fix: re-export the trial from the recording "
        "software, or delete its incomplete last line.")


def test_a_csv_whose_rows_carry_an_unnamed_index_field_still_reads(tmp_path):
    """Rows one field longer than the header (pandas reads the first as the index) are no
    preamble: the header check leaves them alone."""
    df = pd.DataFrame({"a": [1.0, 2.0, 3.0], "b": [4.0, 5.0, 6.0]})
    path = tmp_path / "x.csv"
    path.write_text("a,b\n" + "".join(f"{i / 2},{r.a},{r.b}\n" for i, r in df.iterrows()))
    assert readers.read_table(path).columns.tolist() == ["index", "a", "b"]
