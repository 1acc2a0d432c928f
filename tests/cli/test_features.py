"""Tests of ``hapsal.cli.features`` (src/hapsal/cli/features.py), by behaviour."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import scipy.io
from classification_data import rate_trial
from io_data import CLASSES, PB, feature_values
from recorded_data import hapsal

from hapsal.features.imported import TABLE_2_4_RANK
from hapsal.io.atomic import write_parquet

# ------------------------------------------------------------------------------------------
# Decimation to the classification rate for any recording rate (models.decimate, dataset).
#
# Trials keep their recorded rate through torque and features; the dataset stage thins each
# trial from its own rate to ``classification.hhi.rate_hz``. A non-integer ratio keeps the
# first row at or after each target-grid point k / rate_hz (no filtering, no upsampling).

def test_dataset_reads_each_trials_rate_from_its_feature_table(tmp_path):
    sim = pd.concat([rate_trial("S01", 1000, 1000.0, "T01"),
                     rate_trial("S01", 500, 1000.0, "T02")], ignore_index=True)
    rec = rate_trial("R01", 360, 120.0)
    write_parquet(sim, tmp_path / "S01.parquet",
                  metadata={"sample_rate_hz": {"T01": 1000.0, "T02": 1000.0}})
    write_parquet(rec, tmp_path / "R01.parquet", metadata={"sample_rate_hz": {"T01": 120.0}})
    out = tmp_path / "dataset.parquet"
    proc = hapsal("dataset", "--inputs", str(tmp_path / "S01.parquet"),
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
    proc = hapsal("dataset", "--inputs", str(tmp_path / "old.parquet"), "--rate-hz", "50",
                  "--out", str(tmp_path / "d2.parquet"))
    assert proc.returncode == 2
    assert "old.parquet: trial T01: no sample rate recorded" in proc.stderr
    assert "--source-rate-hz" in proc.stderr and not (tmp_path / "d2.parquet").exists()
    proc = hapsal("dataset", "--inputs", str(tmp_path / "old.parquet"), "--rate-hz", "40",
                  "--source-rate-hz", "120", "--out", str(tmp_path / "d2.parquet"))
    assert proc.returncode == 0, proc.stderr
    assert len(pd.read_parquet(tmp_path / "d2.parquet")) == 120  # 40 Hz x 3 s


# ------------------------------------------------------------------------------------------
# ``hapsal import-features``: a feature-level subject (the 30 plane-based features of Section
# 2.3 per sample, Table 2.4 order) becomes the stage's features table.

def test_import_features_cli_writes_a_features_table(tmp_path):
    for trial in ("T01", "T02"):
        vals = feature_values(n=50, seed=int(trial[-1]))
        scipy.io.savemat(tmp_path / f"{trial}.mat", {"X": vals[list(TABLE_2_4_RANK)].to_numpy(),
                                                     "label": np.array(["HT"] * 25 + ["CR"] * 25)})
    out = tmp_path / "F01.parquet"
    io = {"subject": {"sample_rate_hz": 100, "time_source": "sample_rate"}}
    proc = subprocess.run(
        [sys.executable, "-m", "hapsal.cli", "import-features", "--params-json", json.dumps(io),
         "--subject", "F01", "--trials", "T01:Sc4", "T02:Sc5", "--inputs",
         str(tmp_path / "T01.mat"), str(tmp_path / "T02.mat"), "--classes", *CLASSES,
         "--out", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    # one INFO line with the counts (2 trials x 50 labelled rows, 25 HT + 25 CR each), then
    # the process's resource line
    counts, resources = proc.stderr.strip().splitlines()
    assert counts == ("hapsal: info: import-features: subject F01: 2 trial(s), "
                      "100 labelled sample(s); rows per class: CR=50, HT=50")
    assert resources.startswith("hapsal: info: import-features: resources: ")
    table = pd.read_parquet(out)
    assert list(table.columns) == ["subject", "trial", "scenario", "time", "label", *PB]
    assert table.groupby("trial")["scenario"].first().to_dict() == {"T01": "Sc4", "T02": "Sc5"}
    assert json.loads(pq.read_schema(out).metadata[b"hapsal"]) == {
        "sample_rate_hz": {"T01": 100.0, "T02": 100.0}}
