"""Tests of ``hapsal.twin.hri`` (src/hapsal/twin/hri/__init__.py), by behaviour."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import yaml
from twin_data import hri_config

# ------------------------------------------------------------------------------------------
# Stage functions called directly (issue 14, point 1): what each hapsal subcommand runs.
#
# Each test feeds a hand-made input to one stage function and checks values worked out by
# hand (row counts, kept samples, labels, counts), not the function's own formula.

ROOT = Path(__file__).resolve().parents[3]


# ----------------------------------------------------------------------------- pHRI twin
def _short_hri_cfg():
    cfg = yaml.safe_load((ROOT / "config/sections/twin_hri.yaml").read_text())["twin_hri"]
    cfg["training"]["order"] = ["TS1", "TS2"]
    cfg["validation"]["order"] = [["ES1", "C1"]]
    cfg["validation"]["extra_conditions"] = []
    return hri_config(cfg)


def test_simulate_subject_hri_runs_the_plan_with_per_trial_seeds():
    from hapsal.twin import hri

    cfg = _short_hri_cfg()
    calls = []

    def seed_of(subject_seed, i):
        calls.append((subject_seed, i))
        return 100 + i

    sims = list(hri.simulate_subject(cfg, "P01", 5, "training", trial_seed=seed_of))
    assert [s.meta["trial"] for s in sims] == ["T01", "T02"]
    assert [s.meta["scenario"] for s in sims] == ["TS1", "TS2"]
    assert [s.meta["seed"] for s in sims] == [100, 101]
    assert (5, hri.subject.FAMILIARISATION_TRIAL) in calls and (5, 1) in calls
    # the same trial simulated on its own, with the same subject and seed, gives the same data
    subj = hri.draw_subject(cfg, 5, seed_of)
    one = hri.simulate_training_trial(cfg, subj, "TS2", "T02", "P01", 101)
    pd.testing.assert_frame_equal(one.data, sims[1].data)
    val = list(hri.simulate_subject(cfg, "P01", 5, "validation"))
    assert [(s.meta["scenario"], s.meta["condition"]) for s in val] == [("ES1", "C1")]
    with pytest.raises(ValueError, match="experiment 'familiarisation'"):
        next(hri.simulate_subject(cfg, "P01", 5, "familiarisation"))
