"""Decimation to the classification rate for any recording rate (models.decimate, dataset).

Trials keep their recorded rate through torque and features; the dataset stage thins each
trial from its own rate to ``classification.hhi.rate_hz``. A non-integer ratio keeps the
first row at or after each target-grid point k / rate_hz (no filtering, no upsampling).
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from hapsal.classification.models import decimate
from hapsal.io.atomic import write_parquet


def _trial(subject: str, n: int, rate: float, trial: str = "T01") -> pd.DataFrame:
    return pd.DataFrame({"subject": subject, "trial": trial, "time": np.arange(n) / rate,
                         "label": "HT", "x": np.arange(n, dtype=float)})


def test_non_integer_ratio_keeps_the_first_row_after_each_grid_point():
    df = _trial("A", 1200, 120.0)  # 10 s at 120 Hz -> 50 Hz: ratio 2.4
    out = decimate(df, 120.0, 50.0)
    assert list(out["x"][:8]) == [0, 3, 5, 8, 10, 12, 15, 17]
    assert len(out) == 500  # 50 Hz x 10 s exactly
    grid = np.arange(500) / 50.0
    kept_t = out["time"].to_numpy()
    # The first sample at or after each grid time, i.e. less than one 120 Hz period late.
    np.testing.assert_array_equal(out.index.to_numpy(), np.ceil(grid * 120.0 - 1e-9))
    assert ((kept_t - grid) >= -1e-12).all() and ((kept_t - grid) < 1 / 120.0).all()
    # An integer ratio is every k-th row, as before (k = 20 for 1 kHz -> 50 Hz).
    one_k = _trial("B", 1000, 1000.0)
    assert list(decimate(one_k, 1000.0, 50.0).index) == list(range(0, 1000, 20))
    # Float noise around an integer ratio does not turn it fractional.
    assert list(decimate(one_k, 1000.0000001, 50.0).index) == list(range(0, 1000, 20))


def test_mixed_rates_decimate_each_trial_from_its_own_rate():
    a = _trial("A", 1000, 1000.0)       # 1 s at 1 kHz (simulated)
    b = _trial("R", 240, 120.0)         # 2 s at 120 Hz (recorded)
    df = pd.concat([a, b], ignore_index=True)
    rates = np.r_[np.full(1000, 1000.0), np.full(240, 120.0)]
    out = decimate(df, rates, 50.0)
    counts = out.groupby("subject").size()
    assert counts["A"] == 50 and counts["R"] == 100  # 50 Hz x 1 s and 50 Hz x 2 s
    # One source rate for all would thin the 120 Hz subject 20-fold (6 Hz): the old bug.
    assert decimate(df, 1000.0, 50.0).groupby("subject").size()["R"] == 12
    assert decimate(df, rates, None) is df
    with pytest.raises(ValueError, match=r"subject R trial T01 was recorded at 120 Hz, below "
                       r"it .*set rate_hz to at most 120 Hz or null"):
        decimate(df, rates, 200.0)
    with pytest.raises(ValueError, match="1240 rows"):
        decimate(df, rates[:10], 50.0)


def _hapsal(*args):
    return subprocess.run([sys.executable, "-m", "hapsal.cli", *args],
                          capture_output=True, text=True)


def test_dataset_reads_each_trials_rate_from_its_feature_table(tmp_path):
    sim = pd.concat([_trial("S01", 1000, 1000.0, "T01"), _trial("S01", 500, 1000.0, "T02")],
                    ignore_index=True)
    rec = _trial("R01", 360, 120.0)
    write_parquet(sim, tmp_path / "S01.parquet",
                  metadata={"sample_rate_hz": {"T01": 1000.0, "T02": 1000.0}})
    write_parquet(rec, tmp_path / "R01.parquet", metadata={"sample_rate_hz": {"T01": 120.0}})
    out = tmp_path / "dataset.parquet"
    proc = _hapsal("dataset", "--inputs", str(tmp_path / "S01.parquet"),
                   str(tmp_path / "R01.parquet"), "--source-rate-hz", "1000", "--rate-hz", "50",
                   "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    data = pd.read_parquet(out)
    assert data.groupby(["subject", "trial"]).size().to_dict() == {
        ("R01", "T01"): 150, ("S01", "T01"): 50, ("S01", "T02"): 25}
    prov = json.loads((tmp_path / "dataset.parquet.prov.json").read_text())
    assert prov["config"]["trial_rates_hz"][str(tmp_path / "R01.parquet")] == {"T01": 120.0}
    # A table without recorded rates falls back to --source-rate-hz, else it is an error.
    rec.to_parquet(tmp_path / "old.parquet", index=False)
    assert b"hapsal" not in (pq.read_schema(tmp_path / "old.parquet").metadata or {})
    proc = _hapsal("dataset", "--inputs", str(tmp_path / "old.parquet"), "--rate-hz", "50",
                   "--out", str(tmp_path / "d2.parquet"))
    assert proc.returncode == 2
    assert "old.parquet: trial T01: no sample rate recorded" in proc.stderr
    assert "--source-rate-hz" in proc.stderr and not (tmp_path / "d2.parquet").exists()
    proc = _hapsal("dataset", "--inputs", str(tmp_path / "old.parquet"), "--rate-hz", "40",
                   "--source-rate-hz", "120", "--out", str(tmp_path / "d2.parquet"))
    assert proc.returncode == 0, proc.stderr
    assert len(pd.read_parquet(tmp_path / "d2.parquet")) == 120  # 40 Hz x 3 s
