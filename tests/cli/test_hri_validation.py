"""Tests of ``hapsal.cli.hri_validation`` (src/hapsal/cli/hri_validation.py), by behaviour."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import pandas as pd
import pytest
import yaml
from recorded_data import hri_trial

from hapsal.cli import main

# ------------------------------------------------------------------------------------------
# Stages read exactly the files they are given (issue 14): the paper comparison by role,
# the Chapter 3 figure and the online-quality table with their ground truth on the command
# line. A file lying where the workflow would put it, but not given, is not read.

ROOT = Path(__file__).resolve().parents[2]


# ----------------------------------------------------------------------------- Figure 3.9
def test_online_quality_needs_one_truth_per_trial(tmp_path, capsys):
    trial = hri_trial(tmp_path / "V01", "T1", truth=True)
    cfg = json.dumps(yaml.safe_load((ROOT / "config/sections/twin_hri.yaml").read_text())[
        "twin_hri"])
    with pytest.raises(SystemExit):
        main(["online-quality", "--params-json", cfg, "--inputs", str(trial), str(trial),
              "--truth", str(trial.with_name("T1.truth.csv")), "--out", str(tmp_path / "q.csv"),
              "--per-trial", str(tmp_path / "p.csv")])
    err = capsys.readouterr().err.strip()
    assert err.startswith("hapsal: error: --truth has 1 file(s) for 2 trial(s). Fix: ")
    assert not (tmp_path / "q.csv").exists()


# ------------------------------------------------------------------------------------------
# ``hapsal cohort-redraws --report``: the cohort re-draws' own markdown report
# (results/cohort_redraws_hri.md in the workflow), written from the summary it also saves.

def test_cohort_redraws_writes_its_report_from_the_summary(tmp_path, monkeypatch):
    import hapsal.hri.cohorts as cohorts
    import hapsal.hri.online as online

    per = pd.DataFrame([
        {"cohort": r, "kind": "statement", "metric": "F_H_AVE", "scenario": "ES1", "A": "C3",
         "B": "C1", "relation": "<", "holds": r == 1, "value": float("nan")}
        for r in (1, 2)
    ] + [
        {"cohort": r, "kind": "reduction", "metric": "P_AVE", "scenario": "all", "A": "C3",
         "B": "C2", "relation": "", "holds": None, "value": v}
        for r, v in ((1, 10.0), (2, 20.0))
    ])
    seen = {}

    def fake(cfg, subjects, R, classifier, alpha):  # the simulation is tested elsewhere
        seen.update(subjects=subjects, R=R, alpha=alpha)
        return per

    monkeypatch.setattr(cohorts, "cohort_redraws", fake)
    monkeypatch.setattr(online.OnlineClassifier, "from_bundle",
                        classmethod(lambda cls, bundle, cfg: None))
    model = tmp_path / "model.pkl"
    model.write_bytes(pickle.dumps({}))
    report = tmp_path / "out" / "cohort_redraws_hri.md"
    main(["cohort-redraws", "--subjects", "RV01:3001", "--model", str(model), "--alpha",
          "0.01", "--out", str(tmp_path / "per.csv"), "--summary", str(tmp_path / "s.csv"),
          "--report", str(report)])
    assert seen == {"subjects": [("RV01", 3001)], "R": 5, "alpha": 0.01}
    text = report.read_text()
    assert "| F_H_AVE | ES1 | C3 vs C1: lower | 1 of 2 |" in text
    assert "| P_AVE | C3 vs C2 | 15.00 | 10.00 | 20.00 |" in text
    assert len(pd.read_csv(tmp_path / "s.csv")) == 2


def test_deviations_writes_the_summary_and_trials_of_the_variants_asked(tmp_path):
    out, trials = tmp_path / "t" / "deviations_hri.csv", tmp_path / "trials.csv"
    cfg = tmp_path / "one_rep.yaml"  # 1 repetition: 2 variants x 3 scenarios x 3 conditions
    cfg.write_text("twin_hri:\n  deviations:\n    repetitions: 1\n")
    main(["deviations", "--config", str(cfg), "--subjects", "RV01:3001",
          "--variants", "old", "fix_q_start", "--out", str(out), "--trials-out", str(trials)])
    table, per = pd.read_csv(out), pd.read_csv(trials)
    assert len(per) == 18 and set(per["condition"]) == {"C1", "C2", "C3_oracle"}
    assert table[["variant", "window"]].values.tolist() == [
        [v, w] for v in ("old", "fix_q_start")
        for w in ("trial_end", "target_reached", "speed")]
    assert (table["trials"] == 9).all()
    assert (table.loc[table["variant"] == "old", "F_H_AVE_effect_vs_old_pp"] == 0).all()
    prov = json.loads(Path(f"{out}.prov.json").read_text())
    assert prov["stage"] == "deviations"
