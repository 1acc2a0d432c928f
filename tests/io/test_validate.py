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
