"""Tests of ``hapsal.cli.classification`` (src/hapsal/cli/classification.py), by behaviour."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from hapsal.cli import main

# ------------------------------------------------------------------------------------------
# Config keys that used to be validated but ignored now change what the pipeline does
# (issue 14): ``statistics.alpha`` decides significance in the paper comparison and sets the
# Tukey intervals, ``classification.bootstrap.level`` sets the bootstrap intervals, and
# ``figures.forward_marks`` picks the summary rows. Hand-made tables, values worked by hand.

ROOT = Path(__file__).resolve().parents[2]


def _predictions(tmp: Path) -> Path:
    # 4 subjects with 2, 4, 6, 8 errors in 10 samples: subject accuracies 0.8 ... 0.2.
    rows = [{"subject": f"s{i}", "trial": "T1", "time": float(t), "y_true": "A",
             "y_pred": "B" if t < 2 * (i + 1) else "A"} for i in range(4) for t in range(10)]
    d = tmp / "run"
    d.mkdir()
    pd.DataFrame(rows).to_parquet(d / "predictions.parquet")
    return d / "predictions.parquet"


def test_compare_uses_the_bootstrap_level(tmp_path):
    pred = _predictions(tmp_path)
    out = {}
    for level in (0.95, 0.5):
        cls = yaml.safe_load((ROOT / "config/sections/classification.yaml").read_text())
        cls["classification"]["bootstrap"].update(n_boot=200, seed=1, level=level)
        cfg = tmp_path / f"cls{level}.yaml"
        cfg.write_text(yaml.safe_dump(cls))
        main(["compare", "--config", str(cfg), "--names", "r", "--predictions", str(pred),
              "--pairs", "r:r", "--out-dir", str(tmp_path / f"out{level}")])
        out[level] = pd.read_csv(tmp_path / f"out{level}/ci.csv").iloc[0]
    assert out[0.95]["level"] == 0.95 and out[0.5]["level"] == 0.5
    assert out[0.5]["accuracy"] == out[0.95]["accuracy"] == 0.5  # 20 of 40 right
    # The same 200 replicates (same seed): the central 50 % lies inside the central 95 %.
    assert out[0.95]["accuracy_low"] < out[0.5]["accuracy_low"] <= 0.5
    assert 0.5 <= out[0.5]["accuracy_high"] < out[0.95]["accuracy_high"]


def test_compare_without_the_rules_bootstrap_level_stops_naming_the_key(tmp_path, capsys):
    """The stage reads the typed section its rule passed: a key left out is one line naming
    it (no default re-read from the checkout), and nothing is written."""
    pred = _predictions(tmp_path)
    params = json.dumps({"bootstrap": {"n_boot": 50, "seed": 1}})
    with pytest.raises(SystemExit):
        main(["compare", "--params-json", params, "--names", "r", "--predictions", str(pred),
              "--pairs", "r:r", "--out-dir", str(tmp_path / "out")])
    assert capsys.readouterr().err.strip() == (
        "hapsal: error: --params-json: classification.bootstrap.level: not passed by the "
        "rule. Fix: add 'bootstrap.level' to the rule's stage_params('classification', ...) "
        "in workflow/rules/, or run the stage by hand with --config FILE (the whole config).")
    assert not (tmp_path / "out" / "ci.csv").exists()


def test_compare_records_the_bootstrap_section_as_passed(tmp_path):
    """The provenance record holds the passed section as it was given (its keys only, an
    int staying an int), not the typed model's fields."""
    pred = _predictions(tmp_path)
    boot = {"level": 0.9, "seed": 3, "n_boot": 20}
    main(["compare", "--params-json", json.dumps({"bootstrap": boot}), "--names", "r",
          "--predictions", str(pred), "--pairs", "r:r", "--out-dir", str(tmp_path / "out")])
    rec = json.loads((tmp_path / "out/ci.csv.prov.json").read_text())
    assert rec["stage"] == "compare"
    assert rec["config"] == boot
    assert isinstance(rec["config"]["n_boot"], int)
    assert '"n_boot": 20,' in (tmp_path / "out/ci.csv.prov.json").read_text()
    assert pd.read_csv(tmp_path / "out/ci.csv").iloc[0]["n_boot"] == 20


def _two_set_dataset(path: Path) -> tuple[list[str], list[str]]:
    """A pooled dataset with the columns of FSB and FPB; subject S03 is feature-level (its
    space-based columns are empty), so it belongs to FPB's run but not to FSB's."""
    from hapsal.features.sets import feature_set
    from hapsal.io.schema import PARTNERS

    fsb, fpb = (feature_set(s, partners=PARTNERS["hhi"]) for s in ("FSB", "FPB"))
    rng = np.random.default_rng(5)
    rows = []
    for s in ("S01", "S02", "S03"):
        for t in ("T01", "T02", "T03"):
            n = 24
            label = np.array(["HT", "CT", "HR", "CR"] * (n // 4))
            k = pd.Series(label).map({"HT": 0, "CT": 1, "HR": 2, "CR": 3}).to_numpy()
            cols = {c: k + rng.normal(0.0, 1.5, n) for c in dict.fromkeys(fsb + fpb)}
            if s == "S03":
                cols.update({c: np.full(n, np.nan) for c in fsb if c not in fpb})
            rows.append(pd.DataFrame({"subject": s, "trial": t, "time": np.arange(n) / 25.0,
                                      "label": label, **cols}))
    pd.concat(rows, ignore_index=True).to_parquet(path, index=False)
    return fsb, fpb


def test_train_eval_several_feature_sets_equal_one_run_per_set(tmp_path):
    """One process for a split's feature sets (the train_split_hhi job) writes, per set,
    the same bytes as a run of that set alone, and each set keeps its own subject
    exclusion: the feature-level subject is left out of FSB only."""
    from hapsal.config import load_workflow_config

    _two_set_dataset(tmp_path / "dataset.parquet")
    cls = load_workflow_config(ROOT / "config/config.yaml")["classification"]
    cls["models"]["rf"] = {**cls["models"]["rf"], "n_estimators": 5, "n_jobs": 1}
    base = ["train-eval", "--study", "hhi", "--params-json", json.dumps(cls), "--dataset",
            str(tmp_path / "dataset.parquet"), "--model", "rf", "--test-trials", "T03"]
    main([*base, "--feature-set", "FSB", "FPB", "--out-dir", str(tmp_path / "both/{fset}")])
    for fset in ("FSB", "FPB"):
        main([*base, "--feature-set", fset, "--out-dir", str(tmp_path / "alone" / fset)])
        for name in ("predictions.parquet", "metrics.json", "confusion.csv", "mdi.csv"):
            assert (tmp_path / "both" / fset / name).read_bytes() == \
                (tmp_path / "alone" / fset / name).read_bytes(), (fset, name)
    fsb = json.loads((tmp_path / "both/FSB/metrics.json").read_text())
    fpb = json.loads((tmp_path / "both/FPB/metrics.json").read_text())
    assert (fsb["feature_set"], fsb["excluded_subjects"]) == ("FSB", ["S03"])
    assert fpb["feature_set"] == "FPB" and "excluded_subjects" not in fpb  # none left out
    # 2 of 3 subjects x 2 training trials x 24 rows, against 3 x 2 x 24
    assert (fsb["n_train"], fpb["n_train"]) == (96, 144)


def test_train_eval_several_feature_sets_need_fset_in_the_out_dir(tmp_path):
    with pytest.raises(SystemExit) as err:
        main(["train-eval", "--dataset", str(tmp_path / "d.parquet"), "--feature-set", "FSB",
              "FPB", "--out-dir", str(tmp_path / "run")])
    assert err.value.code != 0
