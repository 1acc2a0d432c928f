"""The twin sensitivity analysis runs as Snakemake jobs of the default run's Chapter 2
rules (one orchestrator, issue 24): per variant the same shell commands on the variant's
paths, the variant's twin config as the twin's param, and no argv re-drive of the CLI."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pandas as pd
import pytest
import yaml
from workflow_copy import copy_repo, snakemake

from hapsal.twin.variants import variant_config

ROOT = Path(__file__).resolve().parents[2]


def test_no_stage_is_driven_through_the_cli_main() -> None:
    src = ROOT / "src/hapsal"
    hits = [str(p.relative_to(src)) for p in src.rglob("*.py")
            if re.search(r"\bmain\(\[", p.read_text())]
    assert hits == [], hits


def _snakemake(work: Path, *args: str) -> str:
    return snakemake(work, *args, "--cores", "1").stdout


@pytest.mark.slow  # one dry run of the tiny DAG
def test_the_default_dag_schedules_no_twin_sensitivity_job(tmp_path: Path) -> None:
    # the comparison reads the sensitivity summary only when a twin_sensitivity run left
    # one (an input decided at DAG-build time), so the default run never starts that run
    work = copy_repo(tmp_path)
    out = _snakemake(work, "-n", "--quiet", "rules")
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", out, re.M))
    assert jobs["paper_comparison"] == "1" and jobs["matched_sequences_hhi"] == "1"
    assert [r for r in jobs if r.startswith("twin_sensitivity")] == []
    assert not (work / "results/sensitivity").exists()
    # a summary left by an earlier run is read as it is on disk, even when that run is out of
    # date (here its design is newer than the summary, so Snakemake would re-run it): the
    # sensitivity jobs that made it are not looked up
    claims = work / "results/sensitivity/claims.csv"
    claims.parent.mkdir(parents=True)
    claims.write_text("claim,criterion,holds_in,m,fraction\nplane > space,all pairs,1,2,0.5\n")
    design = claims.with_name("design.csv")
    design.write_text("variant\n001\n")
    os.utime(claims, (1e9, 1e9))
    out = _snakemake(work, "-n", "-p")
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", out, re.M))
    assert [r for r in jobs if r.startswith("twin_sensitivity")] == []
    (cmp_,) = re.findall(r"^Shell command: (hapsal paper-comparison .*)$", out, re.M)
    assert " twin_sensitivity_claims_hhi=results/sensitivity/claims.csv " in cmp_


@pytest.mark.slow  # the design job and one dry run of the tiny DAG
def test_each_variant_is_the_chapter2_rules_with_its_own_twin_config(tmp_path: Path) -> None:
    work = copy_repo(tmp_path)
    _snakemake(work, "results/sensitivity/design.csv")
    design = pd.read_csv(work / "results/sensitivity/design.csv", dtype={"variant": str})
    out = _snakemake(work, "twin_sensitivity", "-n", "-p")
    counts = dict(re.findall(r"^(twin_sensitivity_\w+)\s+(\d+)$", out, re.M))
    # 2 variants x 2 dyads; 6 feature sets and 2 folds per variant; the design exists
    assert {k: int(v) for k, v in counts.items()} == {
        "twin_sensitivity_simulate_hhi": 4,
        "twin_sensitivity_torque_hhi": 4, "twin_sensitivity_segment_hhi": 4,
        "twin_sensitivity_features": 4, "twin_sensitivity_dataset": 2,
        "twin_sensitivity_train_rf_hhi": 12, "twin_sensitivity_loso_fold_hhi": 4,
        "twin_sensitivity_segmentation_agreement": 2, "twin_sensitivity_variant": 2,
        "twin_sensitivity_summary": 1}
    shells = re.findall(r"^Shell command: (.*)$", out, re.M)
    sims = [s for s in shells if s.startswith("hapsal simulate-hhi")]
    assert len(sims) == 4
    twin0 = yaml.safe_load((work / "config/sections/twin_hhi.yaml").read_text())["twin_hhi"]
    names = [c for c in design.columns if c not in ("variant", "block", "base")]
    for variant in ("001", "002"):
        (cmd,) = [s for s in sims if f"/variants/{variant}/raw/hhi/S01" in s]
        twin = json.loads(re.search(r"--params-json '(.*?)' --subject", cmd).group(1))
        row = design[design["variant"] == variant].iloc[0]
        # the twin simulates exactly the design's row (as the variant's twin_hhi.json says)
        assert twin == variant_config(twin0, {k: float(row[k]) for k in names})
        assert twin["dyad"]["subject"]["reaction_time_s"]["mean"] == float(
            row["dyad.subject.reaction_time_s"])
    # the variant command reads how each of its simulated trials ended (twin_trials.csv)
    (var1,) = [s for s in shells if s.startswith("hapsal twin-sensitivity-variant")
               and "--variant 001 " in s]
    sidecars = re.search(r"--sidecars (.*?) --out-dir", var1).group(1).split()
    assert sorted(sidecars) == [f"results/sensitivity/variants/001/raw/hhi/{s}/{t}.json"
                                for s in ("S01", "S02") for t in ("T01", "T02")]
    # the variant's runs are the default rule's train-eval on the variant's dataset
    trains = [s for s in shells if s.startswith("hapsal train-eval")
              and "/variants/001/hhi/dataset.parquet" in s]
    assert sorted(re.search(r"--feature-set (\w+)", s).group(1) for s in trains
                  if "--held-out" not in s) == sorted(["FSB", "FPB", "TSB", "TPB", "WSB", "WPB"])
