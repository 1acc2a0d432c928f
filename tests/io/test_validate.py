"""Tests of ``hapsal.io.validate`` (src/hapsal/io/validate.py), by behaviour."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from io_data import make_frame

from hapsal.io import validate
from hapsal.io.schema import CANONICAL_UNITS, HapsalInputError

# ------------------------------------------------------------------------------------------
# Tests of the raw-data I/O layer (hapsal.io: schema, readers, validate, atomic).

def test_column_float64_hand_worked():
    from hapsal.io.validate import column_float64

    # numbers written as text, a missing entry and booleans all become float64
    got = column_float64(pd.Series(["1", "2.5", None, "-4e-3"], dtype=object), "E_Fx", "f.csv")
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, [1.0, 2.5, np.nan, -0.004])
    np.testing.assert_array_equal(column_float64(pd.Series([True, False]), "b", "f"), [1.0, 0.0])
    with pytest.raises(HapsalInputError, match="column E_Fy: row 2: non-numeric value 'x'"):
        column_float64(pd.Series(["0", "1", "x", "y"], dtype=object), "E_Fy", "f.csv")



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


def test_a_gap_error_names_the_file_column_and_where_to_set_the_policy():
    # a recorded subject's mapped column: the error names the file's own column name and
    # the subject's import.yaml, where its gap policy can be set
    from hapsal.io.validate import apply_gap_policy

    df = pd.DataFrame({"time": np.arange(6) * 0.01, "S_Fz": [0, 1, np.nan, 3, 4, 5.0]})
    where = "gap_policy in the subject's import.yaml (or io.gap_policy for every subject)"
    with pytest.raises(HapsalInputError) as err:
        apply_gap_policy(df, ["S_Fz"], "rec/T01.csv", source_names={"S_Fz": "fb_z"},
                         policy_where=where)
    msg = str(err.value)
    assert msg.startswith("rec/T01.csv: column S_Fz (file column fb_z): row 2: ")
    assert f"set {where}: interpolate" in msg
    # an unmapped column keeps its one name
    with pytest.raises(HapsalInputError, match=r"^rec/T01.csv: column S_Fz: row 2: "):
        apply_gap_policy(df, ["S_Fz"], "rec/T01.csv")


# ------------------------------------------------------------------------------------------
# Each check on hand-made input, its whole error text (file, field, problem, fix).

def _error(fn, *args, **kwargs) -> str:
    with pytest.raises(HapsalInputError) as err:
        fn(*args, **kwargs)
    return str(err.value)


def test_canonical_columns_keep_recorded_ctrl_order_for_hri_only():
    from hapsal.io.schema import required_columns

    cols = ["ctrl_b", "time", "ctrl_a", "other"]
    assert validate.canonical_columns(cols, "hri") == [*required_columns("hri"), "ctrl_b",
                                                       "ctrl_a"]
    assert validate.canonical_columns(cols, "hhi") == required_columns("hhi")


def test_missing_channels_are_listed_with_the_files_columns_and_the_fix():
    df = pd.DataFrame({"time": [0.0], "E_Fx": [1.0], **{f"x{i}": [0.0] for i in range(45)}})
    msg = _error(validate.check_required_columns, df.drop(columns="E_Fx"), "hhi", "f.csv")
    shown = ", ".join(["time", *(f"x{i}" for i in range(39))])  # the first 40 columns
    assert msg == (
        "f.csv: columns: missing required channel(s) ['E_Fx', 'E_Fy', 'E_Fz', 'E_Tx', "
        "'E_Ty', 'E_Tz', 'S_Fx', 'S_Fy', 'S_Fz', 'S_Tx', 'S_Ty', 'S_Tz', 'pos_x', 'pos_y', "
        f"'pos_z', 'rot_x', 'rot_y', 'rot_z'] (file has: {shown}). Fix: map them with "
        "io.column_map.hhi.<canonical>: <recorded name> in config/sections/io.yaml, or "
        "re-export the file with these columns.")
    assert _error(validate.check_required_columns, df, "hri", "f.csv", "map them in "
                  "R01/import.yaml").endswith("). Fix: map them in R01/import.yaml.")


def test_units_must_be_declared_known_and_canonical():
    from hapsal.io.schema import required_columns

    units = {c: CANONICAL_UNITS[c] for c in required_columns("hhi")}
    assert validate.check_units({**units, "E_Tx": "Nm", "S_Tz": "N·m"}, "hhi", "f") is None
    assert _error(validate.check_units, {k: u for k, u in units.items()
                                         if k not in ("time", "rot_z")}, "hhi", "f.csv") == (
        "f.csv: units: no unit declared for column(s) ['time', 'rot_z']. Fix: declare them "
        "in the sidecar 'units' or in config io.units.hhi.")
    assert _error(validate.check_units, None, "hri", "f.csv").endswith(
        "Fix: declare them in the sidecar 'units' or in config io.units.hri.")
    assert _error(validate.check_units, {**units, "E_Fx": "lbf"}, "hhi", "f.csv") == (
        "f.csv: units.E_Fx: unknown unit 'lbf'. Fix: use one of ['N', 'N*m', 'N*mm', 'N.m', "
        "'Nm', 'Nmm', 'N·m', 'cm', 'deg', 'kN', 'm', 'mN', 'mN*m', 'mNm', 'mm', 'mrad', 'ms', "
        "'rad', 's', 'us'].")
    # the right dimension at another scale, and a canonical unit of another dimension
    assert _error(validate.check_units, {**units, "pos_z": "mm"}, "hhi", "f.csv") == (
        "f.csv: units.pos_z: values are in 'mm', canonical unit is 'm'. Fix: convert with "
        "hapsal.io.readers.convert_units (load_trial does this).")
    assert _error(validate.check_units, {**units, "E_Fx": "N*m"}, "hhi", "f.csv").startswith(
        "f.csv: units.E_Fx: values are in 'N*m', canonical unit is 'N'.")


def test_time_needs_two_finite_strictly_increasing_samples():
    assert validate.check_time(np.array([0.0, 0.5]), "f.csv") is None
    assert _error(validate.check_time, np.array([0.25]), "f.csv") == (
        "f.csv: time: only 1 sample(s). Fix: export the whole trial (>= 2 samples).")
    assert _error(validate.check_time, np.array([0.0, 0.5, np.inf, np.nan]), "f.csv") == (
        "f.csv: time: row 2: non-finite timestamp inf. Fix: re-export the file; timestamps "
        "are never interpolated.")
    assert _error(validate.check_time, np.array([0.0, 0.5, 0.5, 0.25]), "f.csv") == (
        "f.csv: time: row 2: duplicated timestamp (time[1] = 0.5 s, time[2] = 0.5 s); time "
        "must be strictly increasing. Fix: re-export the file without repeated/reordered "
        "samples, or check the time unit.")
    assert _error(validate.check_time, np.array([0.0, 0.5, 0.75, 0.25]), "f.csv").startswith(
        "f.csv: time: row 3: decreasing timestamp (time[2] = 0.75 s, time[3] = 0.25 s);")


@pytest.mark.parametrize("declared, shown", [
    (None, "None"), ("fast", "'fast'"), (0, "0"), (-125.0, "-125.0"), (float("inf"), "inf"),
    (float("nan"), "nan"),
], ids=["none", "text", "zero", "negative", "inf", "nan"])
def test_an_invalid_declared_rate_is_named(declared, shown):
    assert _error(validate.check_sample_rate, np.arange(5) / 100.0, declared, "f.csv") == (
        f"f.csv: sample_rate_hz: invalid declared sample rate {shown}. Fix: set "
        "sample_rate_hz in the sidecar to a positive number (Hz).")


def test_the_rate_uses_the_median_step_and_its_tolerance_is_inclusive():
    # steps 0.5, 0.25, 0.25, 0.25, 2.0 s: the median step is 0.25 s (4 Hz) despite the gap
    t = np.array([0.0, 0.5, 0.75, 1.0, 1.25, 3.25])
    assert validate.check_sample_rate(t, "4", "f.csv") == 4.0
    assert validate.check_sample_rate(t, 5.0, "f.csv", tolerance=0.2) == 4.0  # 20 % off
    assert _error(validate.check_sample_rate, t, 5.0, "f.csv", tolerance=0.1) == (
        "f.csv: time: measured sample rate 4 Hz (median dt 0.25 s) differs from declared "
        "sample_rate_hz 5 Hz by 20% (tolerance 10%). Fix: correct sample_rate_hz in the "
        "sidecar, or the time column's unit.")
    where = {"sample_rate_hz": "sample_rate_hz in R01/import.yaml",
             "units.time": "units.time in R01/import.yaml"}
    assert _error(validate.check_sample_rate, t, 8.0, "f.csv", declared_in=where).endswith(
        "by 50% (tolerance 1%). Fix: correct sample_rate_hz in R01/import.yaml, or the time "
        "column's unit (units.time in R01/import.yaml).")


def test_nonfinite_runs_give_start_and_length_of_each_run():
    starts, lengths = validate.nonfinite_runs(np.array([np.nan, 1.0, np.inf, -np.inf, 2.0,
                                                        np.nan]))
    assert starts.tolist() == [0, 2, 5] and lengths.tolist() == [1, 2, 1]
    starts, lengths = validate.nonfinite_runs(np.array([1.0, 2.0]))
    assert starts.tolist() == [] and lengths.tolist() == []


def _gappy() -> pd.DataFrame:
    """8 samples at 4 Hz; S_Fz has a 2-sample interior gap, E_Tx a 1-sample inf gap."""
    return pd.DataFrame({
        "time": np.arange(8) * 0.25,
        "E_Tx": [0.0, 1.0, 2.0, 3.0, 4.0, np.inf, 6.0, 7.0],
        "S_Fz": [0.0, 1.0, np.nan, np.nan, 10.0, 5.0, 6.0, 7.0],
    })


def test_interpolation_bridges_gaps_of_up_to_max_gap_samples_linearly_in_time():
    df = _gappy()
    out = validate.apply_gap_policy(df, ["E_Tx", "S_Fz"], "f.csv", "interpolate", 2)
    assert out["S_Fz"].tolist() == [0.0, 1.0, 4.0, 7.0, 10.0, 5.0, 6.0, 7.0]
    assert out["E_Tx"].tolist() == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    assert np.isnan(df.loc[2, "S_Fz"])  # the input is left as it was
    # uneven times: the fill follows time, not the row number
    uneven = _gappy().assign(time=[0.0, 0.25, 0.5, 0.75, 2.5, 2.75, 3.0, 3.25])
    out = validate.apply_gap_policy(uneven, ["S_Fz"], "f.csv", "interpolate", 2)
    np.testing.assert_allclose(out["S_Fz"].to_numpy()[:5], [0.0, 1.0, 2.0, 3.0, 10.0],
                               rtol=1e-15)
    assert _error(validate.apply_gap_policy, df, ["E_Tx", "S_Fz"], "f.csv", "interpolate",
                  1) == (
        "f.csv: column S_Fz: row 2: 2 consecutive non-finite value(s) (NaN first) at time "
        "0.5 s; the gap is longer than io.max_gap_samples = 1. Fix: re-export the samples, or "
        "raise io.max_gap_samples if bridging this gap by linear interpolation is acceptable.")


def test_a_gap_at_the_start_or_end_is_never_interpolated():
    for row, time in ((0, "0.0"), (7, "1.75")):
        df = _gappy()
        df.loc[row, "E_Tx"] = -np.inf
        assert _error(validate.apply_gap_policy, df, ["E_Tx"], "f.csv", "interpolate",
                      5) == (
            f"f.csv: column E_Tx: row {row}: 1 consecutive non-finite value(s) (inf first) "
            f"at time {time} s; the gap touches the start/end of the recording. Fix: "
            "re-export the samples, or raise io.max_gap_samples if bridging this gap by "
            "linear interpolation is acceptable.")


def test_the_error_policy_names_the_earliest_gap_and_every_affected_column():
    msg = _error(validate.apply_gap_policy, _gappy(), ["E_Tx", "S_Fz"], "f.csv", "error", 3)
    assert msg == (
        "f.csv: column S_Fz: row 2: 2 consecutive non-finite value(s) (NaN first) at time "
        "0.5 s (non-finite values in 2 column(s): ['E_Tx', 'S_Fz']). Fix: re-export the "
        "samples, or set io.gap_policy: interpolate to bridge gaps of up to "
        "io.max_gap_samples (= 3) samples linearly.")
    # a tie on the first row goes to the first column in the given (canonical) order
    tie = _gappy().assign(E_Tx=[0.0, 1.0, np.inf, 3.0, 4.0, 5.0, 6.0, 7.0])
    assert _error(validate.apply_gap_policy, tie, ["E_Tx", "S_Fz"], "f.csv").startswith(
        "f.csv: column E_Tx: row 2: 1 consecutive non-finite value(s) (inf first) at time "
        "0.5 s")
    finite = _gappy().fillna(0.0).replace(np.inf, 0.0)
    pd.testing.assert_frame_equal(
        validate.apply_gap_policy(finite, ["E_Tx", "S_Fz"], "f.csv"), finite)


def test_the_gap_settings_themselves_are_checked():
    assert _error(validate.apply_gap_policy, _gappy(), ["S_Fz"], "f.csv", "fill") == (
        "<config>: io.gap_policy: unknown gap policy 'fill'. Fix: use one of "
        "['error', 'interpolate'].")
    assert _error(validate.apply_gap_policy, _gappy(), ["S_Fz"], "f.csv", "interpolate",
                  -1) == "<config>: io.max_gap_samples: must be >= 0. Fix: set a non-negative int."
    # 0 is allowed: every gap is then too long
    assert "is longer than io.max_gap_samples = 0" in _error(
        validate.apply_gap_policy, _gappy(), ["E_Tx"], "f.csv", "interpolate", 0)


def test_validate_trial_passes_its_settings_to_the_checks():
    df = make_frame("hhi", n=20)
    meta = {"units": {c: CANONICAL_UNITS[c] for c in df.columns}, "sample_rate_hz": 1000.0}
    df.loc[5:6, "S_Fz"] = np.nan
    out = validate.validate_trial(df, meta, "hhi", "t.csv", "interpolate", 2)
    assert out["S_Fz"].iloc[5] == pytest.approx(df["S_Fz"].iloc[4]
                                                + (df["S_Fz"].iloc[7] - df["S_Fz"].iloc[4]) / 3)
    assert "io.max_gap_samples = 1" in _error(validate.validate_trial, df, meta, "hhi",
                                              "t.csv", "interpolate", 1)
    msg = _error(validate.validate_trial, df, meta, "hhi", "t.csv",
                 source_names={"S_Fz": "fz_b"}, policy_where="gap_policy in R01/import.yaml")
    assert msg.startswith("t.csv: column S_Fz (file column fz_b): row 5: ")
    assert "set gap_policy in R01/import.yaml: interpolate" in msg
    # a 1.5 % rate error passes a 2 % tolerance only; the declared place reaches the fix
    slow = make_frame("hhi", n=20).assign(time=np.arange(20) / 985.0)
    assert validate.validate_trial(slow, meta, "hhi", "t.csv", rate_tolerance=0.02) is not None
    msg = _error(validate.validate_trial, slow, {
        **meta, "declared_in": {"sample_rate_hz": "sample_rate_hz in R01/import.yaml"}},
        "hhi", "t.csv")
    assert msg.endswith("Fix: correct sample_rate_hz in R01/import.yaml, or the time column's "
                        "unit.")
    # time is checked before the rate: a repeated timestamp is named as such
    rep = make_frame("hhi", n=20)
    rep.loc[3, "time"] = rep.loc[2, "time"]
    assert "time: row 3: duplicated timestamp" in _error(validate.validate_trial, rep, meta,
                                                         "hhi", "t.csv")


def test_a_later_run_that_is_too_long_is_the_one_named():
    df = pd.DataFrame({"time": np.arange(8) * 0.25,
                       "S_Fz": [0.0, np.nan, 2.0, 3.0, np.nan, np.nan, 6.0, 7.0]})
    assert _error(validate.apply_gap_policy, df, ["S_Fz"], "f.csv", "interpolate", 1).startswith(
        "f.csv: column S_Fz: row 4: 2 consecutive non-finite value(s) (NaN first) at time 1.0 s; "
        "the gap is longer than io.max_gap_samples = 1.")


def test_gap_defaults_bridge_five_samples_and_name_io_gap_policy():
    def run(n_gap: int) -> pd.DataFrame:
        df = pd.DataFrame({"time": np.arange(12) * 0.25, "S_Fz": np.arange(12.0)})
        df.loc[3:2 + n_gap, "S_Fz"] = np.nan
        return df

    assert _error(validate.apply_gap_policy, run(1), ["S_Fz"], "f.csv") == (
        "f.csv: column S_Fz: row 3: 1 consecutive non-finite value(s) (NaN first) at time "
        "0.75 s (non-finite values in 1 column(s): ['S_Fz']). Fix: re-export the samples, or "
        "set io.gap_policy: interpolate to bridge gaps of up to io.max_gap_samples (= 5) "
        "samples linearly.")
    out = validate.apply_gap_policy(run(5), ["S_Fz"], "f.csv", "interpolate")
    np.testing.assert_allclose(out["S_Fz"], np.arange(12.0), rtol=1e-15)
    assert "io.max_gap_samples = 5" in _error(validate.apply_gap_policy, run(6), ["S_Fz"],
                                              "f.csv", "interpolate")


def test_a_declared_rate_below_one_hertz_is_valid():
    t = np.arange(4) * 2.0  # one sample every 2 s
    assert validate.check_sample_rate(t, 0.5, "f.csv") == 0.5


def test_validate_trial_errors_name_the_file():
    df = make_frame("hhi", n=20)
    units = {c: CANONICAL_UNITS[c] for c in df.columns}
    meta = {"units": units, "sample_rate_hz": 1000.0}
    path = "rec/T01.csv"
    assert _error(validate.validate_trial, df.drop(columns="pos_y"), meta, "hhi",
                  path).startswith(f"{path}: columns: missing required channel(s) ['pos_y']")
    text = df.astype(object)
    text.loc[4, "E_Fy"] = "ovl"
    assert _error(validate.validate_trial, text, meta, "hhi", path).startswith(
        f"{path}: column E_Fy: row 4: non-numeric value 'ovl'.")
    assert _error(validate.validate_trial, df, {**meta, "units": {**units, "rot_x": "deg"}},
                  "hhi", path).startswith(f"{path}: units.rot_x: values are in 'deg'")
    rep = df.copy()
    rep.loc[3, "time"] = rep.loc[2, "time"]
    assert _error(validate.validate_trial, rep, meta, "hhi", path).startswith(
        f"{path}: time: row 3: duplicated timestamp")
    assert _error(validate.validate_trial, df, {**meta, "sample_rate_hz": 900.0}, "hhi",
                  path).startswith(f"{path}: time: measured sample rate 1000 Hz")
    gap = df.copy()
    gap.loc[7, "E_Tx"] = np.nan
    assert _error(validate.validate_trial, gap, meta, "hhi", path).endswith(
        "Fix: re-export the samples, or set io.gap_policy: interpolate to bridge gaps of up to "
        "io.max_gap_samples (= 5) samples linearly.")
    gap.loc[7:12, "E_Tx"] = np.nan  # 6 samples: one more than the default bridges
    assert "io.max_gap_samples = 5" in _error(validate.validate_trial, gap, meta, "hhi", path,
                                              "interpolate")


def test_numbers_written_as_integer_text_still_become_float64():
    from hapsal.io.validate import column_float64

    got = column_float64(pd.Series(["1", "2"], dtype=object), "ctrl_mode", "f.csv")
    assert got.dtype == np.float64 and got.tolist() == [1.0, 2.0]
    assert _error(column_float64, pd.Series(["1", "on"], dtype=object), "ctrl_mode",
                  "f.csv") == (
        "f.csv: column ctrl_mode: row 1: non-numeric value 'on'. Fix: re-export the file "
        "with numeric values (ctrl_* modes encoded as numbers).")
