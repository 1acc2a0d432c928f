"""Tests of the raw-data I/O layer (hapsal.io: schema, readers, validate, atomic)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import scipy.io
import yaml

from hapsal.io import atomic, readers, validate
from hapsal.io.schema import (
    CANONICAL_UNITS,
    PARTNERS,
    HapsalInputError,
    required_columns,
)

ROOT = Path(__file__).resolve().parents[1]
RATE = {"hhi": 1000.0, "hri": 125.0}


def _rot_x(angle: float) -> list[list[float]]:
    c, s = np.cos(angle), np.sin(angle)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def make_frame(study: str = "hhi", n: int = 50, seed: int = 0) -> pd.DataFrame:
    """Canonical frame with deterministic random channel values at the study rate.

    Scales are those of a handled object (forces ~5 N, torques ~0.1 N*m, pose ~1 cm /
    0.1 rad), well inside the sensors' calibrated ranges.
    """
    rng = np.random.default_rng(seed)
    cols = required_columns(study)
    scale = np.array([5.0 if "_F" in c else 0.1 if "_T" in c else 0.01 for c in cols])
    data = rng.normal(size=(n, len(cols))) * scale
    data[:, 0] = np.arange(n) / RATE[study]
    return pd.DataFrame(data, columns=cols)


def make_sidecar(study: str = "hhi", units: dict | None = None) -> dict:
    first, second = PARTNERS[study]
    return {
        "study": study,
        "subject": "s01",
        # no "trial": it is the file name (trial.parquet, struct.mat, ...)
        "scenario": "Sc4" if study == "hhi" else "TS1",
        "sample_rate_hz": RATE[study],
        "units": dict(units)
        if units is not None
        else {c: CANONICAL_UNITS[c] for c in required_columns(study)},
        "sensors": {
            first: {"position_m": [0.0, 0.0, 0.17], "rotation_sensor_to_object": _rot_x(0.5)},
            second: {"position_m": [0.0, 0.0, -0.17], "rotation_sensor_to_object": _rot_x(-0.5)},
        },
        "source": "simulated",
    }


def write_trial(
    tmp_path: Path,
    df: pd.DataFrame,
    suffix: str = ".parquet",
    sidecar: dict | None = None,
    study: str = "hhi",
) -> Path:
    path = tmp_path / f"trial{suffix}"
    if suffix == ".parquet":
        atomic.write_parquet(df, path)
    elif suffix == ".csv":
        df.to_csv(path, index=False)
    else:
        raise AssertionError(suffix)
    atomic.write_json(
        sidecar if sidecar is not None else make_sidecar(study), path.with_suffix(".json")
    )
    return path


@pytest.fixture(scope="module")
def io_cfg() -> dict:
    """The shipped io section with the minimum-duration check off: the tests here use
    4-50-sample frames (that check, like the other plausibility checks, is tested with
    full-length trials in tests/test_plausibility.py)."""
    cfg = yaml.safe_load((ROOT / "config/sections/io.yaml").read_text())["io"]
    cfg["checks"]["min_duration"].update(hhi=0.0, hri=0.0)
    return cfg


# ----------------------------------------------------------------------------- schema / config
def test_required_columns_and_units():
    cols = required_columns("hhi")
    assert cols[:2] == ["time", "E_Fx"] and cols[7:9] == ["S_Fx", "S_Fy"]
    assert cols[-6:] == ["pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z"]
    assert len(cols) == 1 + 12 + 6 and len(required_columns("hri")) == 19
    assert required_columns("hri")[1] == "H_Fx" and required_columns("hri")[7] == "R_Fx"
    assert CANONICAL_UNITS["E_Tz"] == "N*m" and CANONICAL_UNITS["rot_x"] == "rad"
    assert CANONICAL_UNITS["time"] == "s" and CANONICAL_UNITS["R_Fy"] == "N"
    assert issubclass(HapsalInputError, ValueError)
    with pytest.raises(HapsalInputError, match="unknown study"):
        required_columns("xyz")


def test_config_matches_schema(io_cfg):
    import jsonschema

    schema = yaml.safe_load((ROOT / "workflow/schemas/sections/io.schema.yaml").read_text())
    jsonschema.validate({"io": io_cfg}, schema)
    assert io_cfg["gap_policy"] == "error" and io_cfg["max_gap_samples"] == 5
    assert io_cfg["rate_tolerance"] == 0.01
    for study in PARTNERS:
        assert io_cfg["units"][study] == {c: CANONICAL_UNITS[c] for c in required_columns(study)}
    bad = {"io": {**io_cfg, "gap_policy": "zero"}}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)


# ----------------------------------------------------------------------------- happy paths
def test_load_trial_parquet_roundtrip(tmp_path, io_cfg):
    df = make_frame("hhi")
    path = write_trial(tmp_path, df)
    frame, meta = readers.load_trial(path, "hhi", io_cfg)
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
    frame, _ = readers.load_trial(path, "hhi", io_cfg)
    np.testing.assert_array_equal(frame.to_numpy(), df.to_numpy())


def test_load_trial_hri_keeps_ctrl_and_drops_extras(tmp_path, io_cfg):
    df = make_frame("hri", n=40)
    df.insert(0, "Unnamed: 0", np.arange(40))  # a pandas index written by mistake
    df["ctrl_mode"] = np.r_[np.zeros(20), np.ones(20)]
    df["ctrl_target_x"] = np.nan  # no target estimate yet: allowed in ctrl_*
    path = write_trial(tmp_path, df, ".csv", study="hri")
    frame, meta = readers.load_trial(path, "hri", io_cfg)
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
    frame, meta = readers.load_trial(path, "hhi", cfg)
    np.testing.assert_allclose(frame["time"], [0.0, 0.001, 0.002, 0.003], rtol=1e-15)
    np.testing.assert_allclose(frame["E_Fx"], [1.5, -0.25, 0.0, 0.002], rtol=1e-15)
    assert frame["S_Tz"].iloc[0] == pytest.approx(0.1, rel=1e-15)
    assert frame["pos_y"].iloc[0] == pytest.approx(0.0125, rel=1e-15)
    np.testing.assert_allclose(frame["rot_x"], [np.pi / 2, np.pi, -np.pi / 4, 0.0], rtol=1e-15)
    assert meta["units_declared"]["rot_x"] == "deg" and meta["units"]["rot_x"] == "rad"


def test_mat_roundtrip_equals_parquet(tmp_path, io_cfg):
    df = make_frame("hhi", n=30, seed=3)
    ref_path = write_trial(tmp_path, df)
    ref, _ = readers.load_trial(ref_path, "hhi", io_cfg)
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
        frame, _ = readers.load_trial(path, "hhi", io_cfg)
        pd.testing.assert_frame_equal(frame, ref, check_exact=True)


# ----------------------------------------------------------------------------- error cases
def test_missing_channel_csv(tmp_path, io_cfg):
    path = write_trial(tmp_path, make_frame("hhi").drop(columns=["S_Fy", "rot_z"]), ".csv")
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", io_cfg)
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
        readers.load_trial(path, "hhi", io_cfg)


def test_corrupted_mat_and_unsupported_suffix(tmp_path):
    bad = tmp_path / "x.mat"
    bad.write_bytes(b"MATLAB 5.0" + b"\x01" * 50)
    with pytest.raises(HapsalInputError, match="x.mat: file: cannot read MATLAB.*re-export"):
        readers.read_table(bad)
    with pytest.raises(HapsalInputError, match="unsupported file type '.xlsx'"):
        readers.read_table(tmp_path / "x.xlsx")
    with pytest.raises(HapsalInputError, match="file not found"):
        readers.read_table(tmp_path / "missing.csv")


def test_duplicated_timestamps(tmp_path, io_cfg):
    df = make_frame("hhi")
    df.loc[10, "time"] = df.loc[9, "time"]
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", io_cfg)
    msg = str(err.value)
    assert "time: row 10: duplicated timestamp" in msg
    assert "time[9] = 0.009 s, time[10] = 0.009 s" in msg


def test_decreasing_timestamps(tmp_path, io_cfg):
    df = make_frame("hhi")
    df.loc[20, "time"] = 0.0185
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", io_cfg)
    msg = str(err.value)
    assert "time: row 20: decreasing timestamp" in msg
    assert "time[19] = 0.019 s, time[20] = 0.0185 s" in msg


def test_rate_off_by_five_percent(tmp_path, io_cfg):
    df = make_frame("hhi")
    df["time"] = np.arange(len(df)) / 950.0  # recorded at 950 Hz, declared 1000 Hz
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", io_cfg)
    msg = str(err.value)
    assert "measured sample rate 950 Hz" in msg and "declared sample_rate_hz 1000 Hz" in msg
    # 0.5 % off is within the 1 % tolerance.
    df["time"] = np.arange(len(df)) / 1005.0
    path = write_trial(tmp_path, df)
    readers.load_trial(path, "hhi", io_cfg)


def test_nan_run_policies(tmp_path, io_cfg):
    df = make_frame("hhi", n=30)
    df.loc[10:12, "S_Fz"] = np.nan  # run of 3
    df.loc[20, "E_Tx"] = np.inf
    path = write_trial(tmp_path, df)
    # "error": earliest run reported with column, first row and run length.
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", io_cfg)
    msg = str(err.value)
    assert "column S_Fz: row 10: 3 consecutive non-finite value(s) (NaN first)" in msg
    assert "io.gap_policy: interpolate" in msg and "2 column(s): ['E_Tx', 'S_Fz']" in msg
    # "interpolate": short interior runs are bridged linearly in time.
    cfg = {**io_cfg, "gap_policy": "interpolate"}
    frame, meta = readers.load_trial(path, "hhi", cfg)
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
        readers.load_trial(path, "hhi", {**cfg, "max_gap_samples": 2})
    # A gap touching the end cannot be interpolated.
    df2 = make_frame("hhi", n=30)
    df2.loc[29, "pos_x"] = np.nan
    path2 = write_trial(tmp_path, df2)
    with pytest.raises(HapsalInputError, match="column pos_x: row 29: .*start/end"):
        readers.load_trial(path2, "hhi", cfg)


def test_nan_time_never_interpolated(tmp_path, io_cfg):
    df = make_frame("hhi")
    df.loc[5, "time"] = np.nan
    path = write_trial(tmp_path, df)
    with pytest.raises(HapsalInputError, match="time: row 5: non-finite timestamp"):
        readers.load_trial(path, "hhi", {**io_cfg, "gap_policy": "interpolate"})


def test_undeclared_unit(tmp_path, io_cfg):
    units = {c: CANONICAL_UNITS[c] for c in required_columns("hhi") if c not in ("E_Ty", "pos_z")}
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=make_sidecar("hhi", units))
    cfg = {**io_cfg, "units": {"hhi": {}, "hri": {}}}
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", cfg)
    msg = str(err.value)
    assert "units: no unit declared for column(s) ['E_Ty', 'pos_z']" in msg
    assert "io.units.hhi" in msg
    # The config default fills the gap.
    frame, meta = readers.load_trial(path, "hhi", io_cfg)
    assert meta["units_declared"]["E_Ty"] == "N*m"
    # validate_trial on its own also refuses undeclared units.
    with pytest.raises(HapsalInputError, match="no unit declared"):
        validate.validate_trial(frame, {"units": units, "sample_rate_hz": 1000}, "hhi", path)


def test_unknown_and_wrong_dimension_unit(tmp_path, io_cfg):
    units = {**{c: CANONICAL_UNITS[c] for c in required_columns("hhi")}, "E_Fx": "lbf"}
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=make_sidecar("hhi", units))
    with pytest.raises(HapsalInputError) as err:
        readers.load_trial(path, "hhi", io_cfg)
    msg = str(err.value)
    assert "units.E_Fx: unknown unit 'lbf'" in msg and "'mN'" in msg and "'deg'" in msg
    units["E_Fx"] = "mm"
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=make_sidecar("hhi", units))
    with pytest.raises(HapsalInputError, match=r"'mm' is a length, column E_Fx is a force"):
        readers.load_trial(path, "hhi", io_cfg)


def test_validate_trial_rejects_unconverted_units(tmp_path):
    df = make_frame("hhi")
    meta = {
        "units": {**{c: CANONICAL_UNITS[c] for c in df.columns}, "pos_x": "mm"},
        "sample_rate_hz": 1000.0,
    }
    with pytest.raises(HapsalInputError, match="units.pos_x: values are in 'mm'"):
        validate.validate_trial(df, meta, "hhi", "trial.parquet")
    meta["units"]["pos_x"] = "m"
    out = validate.validate_trial(df, meta, "hhi", "trial.parquet")
    np.testing.assert_array_equal(out.to_numpy(), df.to_numpy())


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
    side["sensors"]["S"]["rotation_sensor_to_object"] = _rot_x(1.0)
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
        readers.load_trial(path, "hri", io_cfg)
    # The file name is the trial id downstream (features, trial split): a sidecar naming
    # another trial (a copied sidecar) is an error, not silently two trials of one name.
    atomic.write_json({**make_sidecar("hhi"), "trial": "T01"}, path.with_suffix(".json"))
    with pytest.raises(HapsalInputError, match=r"trial.json: trial: sidecar says 'T01', the "
                       r"file is trial.parquet"):
        readers.load_trial(path, "hhi", io_cfg)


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


def test_non_numeric_value(tmp_path, io_cfg):
    df = make_frame("hhi").astype(object)
    df.loc[7, "E_Fz"] = "overload"
    path = write_trial(tmp_path, df, ".csv")
    with pytest.raises(HapsalInputError, match="column E_Fz: row 7: non-numeric value 'overload'"):
        readers.load_trial(path, "hhi", io_cfg)


# ----------------------------------------------------------------------------- atomic writers
def test_atomic_writers_deterministic_and_clean(tmp_path):
    df = make_frame("hhi", n=200, seed=7)
    df["label"] = ["HT"] * 100 + ["CR"] * 100
    meta = {"seed": 7, "units": {"time": "s"}, "x": 0.1}
    blobs = {}
    for attempt in range(2):
        d = tmp_path / f"run{attempt}"
        atomic.write_parquet(df, d / "t.parquet", metadata=meta)
        atomic.write_json({"b": 0.1, "a": [1, np.float64(1 / 3)], "u": "N·m"}, d / "t.json")
        atomic.write_csv(df, d / "t.csv")
        assert sorted(p.name for p in d.iterdir()) == ["t.csv", "t.json", "t.parquet"]
        blobs[attempt] = {p.name: p.read_bytes() for p in d.iterdir()}
    assert blobs[0] == blobs[1]
    d = tmp_path / "run0"
    assert (d / "t.json").read_text(encoding="utf-8") == (
        '{\n  "a": [\n    1,\n    0.3333333333333333\n  ],\n  "b": 0.1,\n  "u": "N·m"\n}\n'
    )
    back = pq.read_table(d / "t.parquet")
    assert json.loads(back.schema.metadata[b"hapsal"]) == meta
    assert pq.ParquetFile(d / "t.parquet").metadata.row_group(0).column(1).compression == "ZSTD"
    pd.testing.assert_frame_equal(back.to_pandas(), df, check_dtype=False)
    pd.testing.assert_frame_equal(pd.read_csv(d / "t.csv"), df, check_dtype=False)
    np.testing.assert_array_equal(pd.read_csv(d / "t.csv")["E_Fx"].to_numpy(), df["E_Fx"])
    with pytest.raises(ValueError):
        atomic.write_json({"x": float("nan")}, d / "nan.json")
    assert not (d / "nan.json").exists()


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    df = make_frame("hhi", n=20)

    def broken_write_table(table, where, **kwargs):
        Path(where).write_bytes(b"PAR1 partial")
        raise OSError("disk full")

    monkeypatch.setattr(atomic.pq, "write_table", broken_write_table)
    target = tmp_path / "out" / "t.parquet"
    with pytest.raises(OSError, match="disk full"):
        atomic.write_parquet(df, target)
    assert not target.exists() and os.listdir(target.parent) == []
    # An existing target survives a failed overwrite unchanged.
    target.write_bytes(b"old")
    with pytest.raises(OSError, match="disk full"):
        atomic.write_parquet(df, target)
    assert target.read_bytes() == b"old" and os.listdir(target.parent) == ["t.parquet"]

    def broken_to_csv(self, path, **kwargs):
        Path(path).write_text("time,E_Fx\n0.0,")
        raise KeyboardInterrupt

    monkeypatch.setattr(pd.DataFrame, "to_csv", broken_to_csv)
    with pytest.raises(KeyboardInterrupt):
        atomic.write_csv(df, tmp_path / "out" / "t.csv")
    assert os.listdir(target.parent) == ["t.parquet"]


def test_unknown_scenario_in_sidecar(tmp_path, io_cfg):
    side = make_sidecar()
    side["scenario"] = "Sc9"
    path = write_trial(tmp_path, make_frame("hhi"), sidecar=side)
    with pytest.raises(HapsalInputError, match=r"trial.json: scenario: unknown hhi scenario "
                       r"'Sc9'. Fix: use one of Sc1, Sc2"):
        readers.load_trial(path, "hhi", io_cfg)


def test_column_float64_hand_worked():
    from hapsal.io.validate import column_float64

    # numbers written as text, a missing entry and booleans all become float64
    got = column_float64(pd.Series(["1", "2.5", None, "-4e-3"], dtype=object), "E_Fx", "f.csv")
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, [1.0, 2.5, np.nan, -0.004])
    np.testing.assert_array_equal(column_float64(pd.Series([True, False]), "b", "f"), [1.0, 0.0])
    with pytest.raises(HapsalInputError, match="column E_Fy: row 2: non-numeric value 'x'"):
        column_float64(pd.Series(["0", "1", "x", "y"], dtype=object), "E_Fy", "f.csv")


def test_convert_units_scales_only_declared_canonical_columns():
    df = pd.DataFrame({"E_Fx": ["1500", "-250"], "time": [0, 1], "ctrl_mode": [3, 4]})
    out = readers.convert_units(df, {"E_Fx": "mN", "time": "s", "ctrl_mode": "N"}, None)
    np.testing.assert_array_equal(out["E_Fx"].to_numpy(), [1.5, -0.25])
    assert out["time"].dtype == np.float64 and out["time"].tolist() == [0.0, 1.0]
    # ctrl_* columns are unit-free controller outputs: left as they are
    assert out["ctrl_mode"].dtype == df["ctrl_mode"].dtype
    assert df["E_Fx"].tolist() == ["1500", "-250"]  # the input frame is not modified
