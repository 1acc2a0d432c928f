"""Tests of the workflow (Snakefile, workflow/rules): twin sensitivity."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pandas as pd
import pytest
import yaml
from workflow_copy import copy_repo, snakemake

# ------------------------------------------------------------------------------------------
# End to end: `snakemake twin_sensitivity` on the tiny config (2 variants), and the
# default target `all` without any twin-sensitivity job.

def _snakemake(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return snakemake(cwd, *args)


@pytest.mark.slow
def test_all_has_no_twin_sensitivity_job(tmp_path: Path) -> None:
    work = copy_repo(tmp_path / "dry")
    out = _snakemake(work, "-n", "--cores", "1").stdout
    assert "twin_sensitivity" not in out
    assert "rule twin_sensitivity" in _snakemake(work, "twin_sensitivity", "-n",
                                                 "--cores", "1").stdout


@pytest.mark.slow
def test_twin_sensitivity_target_on_the_tiny_config(tmp_path: Path) -> None:
    work = copy_repo(tmp_path / "sens")
    _snakemake(work, "twin_sensitivity", "--cores", "2")
    r = work / "results" / "sensitivity"
    sec = yaml.safe_load((work / "config/sections/twin_sensitivity.yaml").read_text())
    params = sec["twin_sensitivity"]["parameters"]
    m = 2  # config/test/config.yaml
    design = pd.read_csv(r / "design.csv", dtype={"variant": str})
    assert list(design["variant"]) == ["001", "002"]
    for k, (lo, hi) in params.items():
        assert design[k].between(lo, hi).all()
    claims = pd.read_csv(r / "claims.csv")
    assert (claims["m"] == m).all() and claims["holds_in"].between(0, m).all()
    assert (claims["fraction"] == claims["holds_in"] / m).all()
    # one row per rule row of the claims table (no per-variant criterion text)
    assert not claims.duplicated(["claim", "criterion"]).any()
    assert {"plane > space", "wrench > single modality",
            "Top four MDI features are torque features"} <= set(claims["claim"])
    acc = pd.read_csv(r / "accuracy.csv").set_index("run")
    assert list(acc.index) == ["FSB", "FPB", "TSB", "TPB", "WSB", "WPB", "L1O_WPB"]
    assert (acc["min_pct"] <= acc["mean_pct"]).all() and (acc["mean_pct"] <= acc["max_pct"]).all()
    assert acc["min_pct"].between(0, 100).all() and acc["max_pct"].between(0, 100).all()
    # the summary's spread is that of the per-variant tables
    per = pd.concat([pd.read_csv(r / f"variants/{v}/accuracy.csv") for v in ("001", "002")])
    assert acc.loc["WPB", "max_pct"] == per.loc[per["run"] == "WPB", "accuracy_pct"].max()
    sens = pd.read_parquet(r / "parameter_sensitivity.parquet")
    assert len(sens) == 7 * len(params)
    assert sens["sobol_s1"].isna().all() and sens["sobol_note"].str.contains("Latin").all()
    variants = pd.read_parquet(r / "variants.parquet")
    assert len(variants) == m and "acc_WPB" in variants
    # how each variant's 2 dyads x 2 trials ended (config/test: S01, S02; Sc4, Sc5)
    for row in variants.itertuples():
        ends = pd.read_csv(r / f"variants/{row.variant}/twin_trials.csv")
        assert list(zip(ends["subject"], ends["trial"], ends["scenario"], strict=True)) == [
            ("S01", "T01", "Sc4"), ("S01", "T02", "Sc5"),
            ("S02", "T01", "Sc4"), ("S02", "T02", "Sc5")]
        assert set(ends["ended"]) <= {"script", "cap"}
        assert row.twin_trials == 4
        assert row.twin_capped_trials == (ends["ended"] == "cap").sum()
    for ext in ("png", "pdf"):
        assert (r / f"fig_twin_sensitivity.{ext}").stat().st_size > 1000
    text = (r / "summary.md").read_text()
    assert "holds in" in text and f"of {m} twin variants" in text
    assert "## Twin trials that ran into the duration cap" in text
    # the variant's twin config differs from the default exactly in the drawn parameters
    twin = yaml.safe_load((work / "config/sections/twin_hhi.yaml").read_text())["twin_hhi"]
    v1 = json.loads((r / "variants/001/twin_hhi.json").read_text())
    y = v1["twin_hhi"]["dyad"]["subject"]["yield_time_s"]
    y0 = twin["dyad"]["subject"]["yield_time_s"]
    shift = v1["values"]["dyad.subject.yield_time_s"] - y0["mean"]
    assert y["min"] == pytest.approx(y0["min"] + shift)
    assert v1["twin_hhi"]["object"] == twin["object"]
