"""Tests of ``hapsal.hri.handover_sensitivity`` (src/hapsal/hri/handover_sensitivity.py), by
behaviour: the summary table worked by hand, and one tiny twin run (1 subject, 1 scenario)."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
from twin_data import hri_config

from hapsal.config import load_workflow_config
from hapsal.hri.handover_sensitivity import SEED_OFFSET, _summary, handover_sensitivity
from hapsal.hri.online import OnlineClassifier

NAN = float("nan")


def _trials():
    rows = [  # condition, forced time, measured hand-over, F_H_AVE, P_AVE
        ("C1", NAN, NAN, 10.0, 2.0), ("C1", NAN, NAN, 14.0, 4.0),
        ("C3_oracle", NAN, 1.0, 9.0, 1.0), ("C3_oracle", NAN, 3.0, 9.0, 2.0),
        ("C3_oracle", 2.0, 2.0, 6.0, 3.0),
        ("C3", 0.5, 0.5, 12.0, 0.0),
    ]
    return pd.DataFrame(rows, columns=["condition", "forced_handover_s", "handover_s",
                                       "F_H_AVE", "P_AVE"])


def test_summary_rows_are_reductions_against_the_c1_mean_by_hand():
    table = _summary(_trials())
    # C1 means: F_H_AVE (10 + 14) / 2 = 12, P_AVE (2 + 4) / 2 = 3; groups sorted by
    # condition, then the measured hand-over (no forced time) before the forced times
    assert table[["condition", "handover"]].values.tolist() == [
        ["C3", "forced"], ["C3_oracle", "measured"], ["C3_oracle", "forced"]]
    np.testing.assert_array_equal(table["forced_handover_s"], [0.5, NAN, 2.0])
    assert table["trials"].tolist() == [1, 2, 1]
    # measured hand-overs 1 s and 3 s: median 2, quartiles 1.5 and 2.5 (linear)
    assert table.loc[1, ["handover_median_s", "handover_q25_s", "handover_q75_s"]].tolist() \
        == [2.0, 1.5, 2.5]
    assert table["F_H_AVE"].tolist() == [12.0, 9.0, 6.0]
    assert table["P_AVE"].tolist() == [0.0, 1.5, 3.0]
    assert (table["F_H_AVE_C1"] == 12.0).all() and (table["P_AVE_C1"] == 3.0).all()
    # (12 - 12) / 12, (12 - 9) / 12, (12 - 6) / 12; (3 - 0) / 3, (3 - 1.5) / 3, (3 - 3) / 3
    assert table["F_H_AVE_reduction_vs_C1_pct"].tolist() == [0.0, 25.0, 50.0]
    assert table["P_AVE_reduction_vs_C1_pct"].tolist() == [100.0, 50.0, 0.0]


class _Const:
    def predict_one(self, x):
        return "WH"


@pytest.fixture(scope="module")
def tiny_run():
    cfg = copy.deepcopy(load_workflow_config()["twin_hri"])
    cfg["validation"]["scenarios"] = {"ES1": cfg["validation"]["scenarios"]["ES1"]}
    cfg = hri_config(cfg)
    return handover_sensitivity(cfg, [("RV01", 3001)], [2.0], repetitions=1,
                                online_classifier=OnlineClassifier(_Const())), cfg


def test_each_condition_runs_measured_and_at_each_forced_time_after_one_c1(tiny_run):
    (table, trials), _ = tiny_run
    assert trials[["condition", "forced_handover_s"]].fillna(-1).values.tolist() == [
        ["C1", -1], ["C3_oracle", -1], ["C3_oracle", 2.0], ["C3", -1], ["C3", 2.0]]
    assert (trials["subject"] == "RV01").all() and (trials["scenario"] == "ES1").all()
    assert (trials["repetition"] == 1).all()
    # a forced first hand-over is at the forced time; the follower never turns proactive
    assert trials.loc[trials["forced_handover_s"] == 2.0, "handover_s"].tolist() == [2.0, 2.0]
    assert np.isnan(trials.loc[0, "handover_s"])
    assert trials[["F_H_AVE", "P_AVE", "V_AVE", "TCT"]].gt(0).all().all()
    assert trials["parked"].isin([True, False]).all()
    pd.testing.assert_frame_equal(table, _summary(trials))
    assert len(table) == 4 and SEED_OFFSET == 5000


def test_without_a_classifier_only_the_oracle_is_run(tiny_run):
    (_, with_forest), cfg = tiny_run
    table, trials = handover_sensitivity(cfg, [("RV01", 3001)], [2.0])
    assert trials["condition"].tolist() == ["C1", "C3_oracle", "C3_oracle"]
    # the same trial seeds (SEED_OFFSET + index): the shared rows are the same trials
    pd.testing.assert_frame_equal(trials, with_forest.iloc[:3])
    assert table["condition"].tolist() == ["C3_oracle", "C3_oracle"]
