"""Tests of ``hapsal.segmentation.agreement``, by behaviour.

The module under test: src/hapsal/segmentation/agreement.py.
"""

from __future__ import annotations

import logging
import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from sklearn.exceptions import UndefinedMetricWarning

from hapsal.config_models import typed
from hapsal.io.schema import PARTNERS
from hapsal.segmentation.agreement import agreement, agreement_of_trials, agreement_table
from hapsal.segmentation.auto import expected_sequence, segment_trial
from hapsal.torque.summation import torque_table
from hapsal.twin import hhi

# ------------------------------------------------------------------------------------------
# Tests for hapsal.segmentation (auto segmentation, annotations, labels, agreement).

# --------------------------------------------------------------------------- agreement
def test_agreement_hand_case():
    t = np.arange(10) + 0.5  # frames at 0.5 ... 9.5
    truth = pd.DataFrame({"t_start": [0.0, 5.0], "t_end": [4.0, 8.0], "behaviour": ["HT", "CT"]})
    auto = pd.DataFrame({"t_start": [1.0, 4.0], "t_end": [4.0, 7.0], "behaviour": ["HT", "CT"]})
    # truth: HT HT HT HT P  CT CT CT P P
    # auto : P  HT HT HT CT CT CT P  P P
    r = agreement(t, auto, truth, ["HT", "CT", "HR", "CR"])
    assert r["per_class"]["HT"]["recall"] == pytest.approx(3 / 4)
    assert r["per_class"]["HT"]["precision"] == pytest.approx(1.0)
    assert r["per_class"]["CT"]["recall"] == pytest.approx(2 / 3)
    assert r["per_class"]["CT"]["precision"] == pytest.approx(2 / 3)
    assert np.isnan(r["per_class"]["HR"]["recall"])
    # non-pause frames: 0..7 (8 frames), equal at 1,2,3,5,6 -> 5/8
    assert r["accuracy"] == pytest.approx(5 / 8)
    # hand kappa: p_o = 7/10; marginals truth (HT4, CT3, P3), auto (HT3, CT3, P4)
    p_e = (4 * 3 + 3 * 3 + 3 * 4) / 100
    assert r["kappa"] == pytest.approx((0.7 - p_e) / (1 - p_e))
    tbl = agreement_table([r, r])
    ht = tbl.set_index("class").loc["HT"]
    assert ht["n_truth"] == 8 and ht["n_both"] == 6 and ht["recall"] == pytest.approx(0.75)
    assert tbl["kappa"].iloc[0] == pytest.approx(r["kappa"])



# ------------------------------------------------------------------------------------------
# Conflict segmentation (CT, CR) of pHHI trials (Section 2.1.5; issue 10 item 4).
#
# A conflict's core is strong opposition while the object is static; its extent runs from
# where the opposition rises out of the quiet-hold level (the object deflects into the
# holder's compliance meanwhile) to the yield (the opposition collapses, or the object moves
# again). Checked on hand-built trials and on twin trials whose ground truth is known.

ROOT = Path(__file__).resolve().parents[2]


CFG = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]


# ------------------------------------------------------------------- twin trials
def _twin_agreement(internal_force: bool) -> pd.DataFrame:
    """Sc4 (CR, HT, CT), Sc1 (HR, CT), Sc3 (HR, HT, HT, CR) and Sc6 (CR, HT, HT, CR) of a
    dyad that is not one of the default subjects; ground truth from the agents' intentions.
    Conflicts resolved as instructed (Sec. 2.1.4: the subject yields); ``internal_force``
    False removes the dyad's squeeze (this dyad: +6.4 N along the grasp axis z)."""
    cfg = hhi.load_config(ROOT / "config" / "sections" / "twin_hhi.yaml").as_dict()
    cfg["conflict"]["resolution_probabilities"] = {"subject_yields": 1.0, "compromise": 0.0,
                                                   "hold_weakens": 0.0}
    if not internal_force:
        cfg["internal_force"]["dyad_mean_N"]["sd"] = 0.0
        cfg["internal_force"]["within_trial_sd_N"] = 0.0
    cfg = typed("twin_hhi", cfg, "test")
    seg_cfg = typed("segmentation", CFG)
    sims = hhi.simulate_subject(cfg, "X01", 4242, [("T01", "Sc4"), ("T02", "Sc1"),
                                                     ("T03", "Sc3"), ("T04", "Sc6")])
    res = []
    for sim in sims:
        table = torque_table(sim.data, sim.meta["sensors"], PARTNERS["hhi"])
        seg = segment_trial(table, expected_sequence("hhi", sim.meta["scenario"]), seg_cfg,
                            "hhi")
        res.append(agreement(table["time"].to_numpy(), seg, sim.truth,
                             ["HT", "CT", "HR", "CR"]))
    return agreement_table(res).set_index("class")


@pytest.fixture(scope="module")
def twin_agreement() -> pd.DataFrame:
    return _twin_agreement(internal_force=False)


def test_twin_ct_recalled_with_the_dyads_squeeze():
    assert _twin_agreement(internal_force=True).loc["CT", "recall"] >= 0.75


def test_twin_conflicts_recalled_and_harmony_precise(twin_agreement):
    a = twin_agreement
    assert a.loc["CT", "n_truth"] > 0 and a.loc["CR", "n_truth"] > 0
    assert a.loc["CR", "recall"] >= 0.75
    assert a.loc["CT", "recall"] >= 0.75
    assert a.loc["HT", "precision"] >= 0.9
    assert a.loc["HR", "precision"] >= 0.9
    # conflicts are not grown into harmonious motion
    assert a.loc["CR", "precision"] >= 0.9 and a.loc["CT", "precision"] >= 0.9



# ------------------------------------------------------------------------------------------
# Tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# The stage on one trial's files (annotation / logged events / force patterns, Section 2.1.5,
# 3.2.1.2), what it logs and records as provenance, the event inputs of a raw pHRI trial, and
# the complete text of the input errors (they must name the file, the field and the fix).

# ------------------------------------------------------------------ agreement stage
def test_agreement_of_trials_logs_pooled_numbers(caplog):
    time = np.arange(10) * 0.1
    seg = pd.DataFrame({"t_start": [0.0], "t_end": [0.5], "behaviour": ["HT"]})
    truth = pd.DataFrame({"t_start": [0.0], "t_end": [0.4], "behaviour": ["HT"]})
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.agreement"):
        table = agreement_of_trials([(time, seg, truth, Path("a.csv")),
                                     (time[:5], truth, truth, "b.csv")], ["HT", "CT"])
    # HT: truth 4 + 4, auto 5 + 4, both 4 + 4; non-pause frames 5 + 4, equal 4 + 4
    row = table.set_index("class").loc["HT"]
    assert row[["n_truth", "n_auto", "n_both"]].tolist() == [8, 9, 8]
    assert row["accuracy"] == pytest.approx(8 / 9)
    # pooled kappa over 15 frames (pause, HT): p_o = 14/15, p_e = (8*9 + 7*6)/15^2
    p_o, p_e = 14 / 15, (8 * 9 + 7 * 6) / 15**2
    assert row["kappa"] == pytest.approx((p_o - p_e) / (1 - p_e))
    msgs = [r.getMessage() for r in caplog.records if r.name == "hapsal.segmentation.agreement"]
    assert msgs == [f"agreement: 2 trial(s), 15 frame(s), pooled accuracy {8 / 9:.4f}, "
                    f"kappa {(p_o - p_e) / (1 - p_e):.4f}"]



# ------------------------------------------------------------------------------------------
# More tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# Hand-worked cases for the pooled agreement's degenerate tables (no frames, one frame, one
# class: NaN where a share is undefined, and no division warnings), the error texts, the
# annotation order checks, the stage's event inputs and provenance, the helpers of the
# automatic segmentation (run ids, run ranges, dip split, baseline, conflict growth) and the
# exact thresholds of the candidate masks (Section 2.1.5, 3.2.1.3): every boundary is strict
# (``>``), as documented.

COLS = ["class", "n_truth", "n_auto", "n_both", "recall", "precision", "accuracy", "kappa"]


def _exact(msg: str) -> str:
    return "^" + re.escape(msg) + "$"


# ------------------------------------------------------------------ pooled agreement
def _pooled(cm, labels=("HT", "pause")):
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # the guards avoid 0/0
        return agreement_table([{"labels": list(labels), "confusion": np.array(cm)}])


def test_agreement_table_of_one_frame_truth_ht_auto_pause():
    tbl = _pooled([[0, 1], [0, 0]])  # one result only
    assert tbl.columns.tolist() == COLS
    row = tbl.iloc[0]
    assert row[["class", "n_truth", "n_auto", "n_both"]].tolist() == ["HT", 1, 0, 0]
    assert row["recall"] == 0.0 and np.isnan(row["precision"])
    # one active frame, not equal: accuracy 0; p_o = 0, p_e = (0*1 + 1*0)/1 = 0: kappa 0
    assert row["accuracy"] == 0.0 and row["kappa"] == 0.0


def test_agreement_table_of_only_pause_frames_is_undefined():
    row = _pooled([[0, 0], [0, 5]]).iloc[0]
    assert row[["n_truth", "n_auto", "n_both"]].tolist() == [0, 0, 0]
    # no active frame, no HT frame, one class only (p_e = 1): all shares undefined
    assert np.isnan(row[["recall", "precision", "accuracy", "kappa"]].astype(float)).all()


def test_agreement_table_of_only_ht_frames_has_kappa_undefined():
    row = _pooled([[4, 0], [0, 0]]).iloc[0]
    assert row[["recall", "precision", "accuracy"]].tolist() == [1.0, 1.0, 1.0]
    assert np.isnan(row["kappa"])  # p_o = p_e = 1


def test_agreement_table_of_no_frames():
    row = _pooled([[0, 0], [0, 0]]).iloc[0]
    assert np.isnan(row[["recall", "precision", "accuracy", "kappa"]].astype(float)).all()


def test_agreement_table_without_classes_keeps_its_columns():
    tbl = _pooled([[3]], labels=("pause",))
    assert tbl.empty and tbl.columns.tolist() == COLS


def test_agreement_table_errors_full_text():
    with pytest.raises(ValueError, match=_exact(
            "agreement_table: no per-trial results given; segment at least one trial")):
        agreement_table([])
    a = {"labels": ["HT", "pause"], "confusion": np.zeros((2, 2), int)}
    b = {"labels": ["CT", "pause"], "confusion": np.zeros((2, 2), int)}
    with pytest.raises(ValueError, match=_exact(
            "agreement_table: trials use different class lists; use the same classes")):
        agreement_table([a, b])


def test_agreement_names_a_behaviour_outside_the_classes():
    t = np.arange(4) * 0.5
    auto = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["CR"]})
    truth = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["HT"]})
    with pytest.raises(ValueError, match=_exact(
            "agreement: segment behaviour(s) ['CR'] are not in classes=['HT', 'CT']; pass "
            "the study's behaviour classes")):
        agreement(t, auto, truth, ["HT", "CT"])


def test_agreement_of_pause_only_trial_has_no_accuracy():
    t = np.arange(4) * 0.5
    empty = pd.DataFrame(columns=["t_start", "t_end", "behaviour"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no mean of an empty selection
        warnings.simplefilter("ignore", UndefinedMetricWarning)  # kappa of one class
        r = agreement(t, empty, empty, ["HT"])
    assert np.isnan(r["accuracy"]) and r["n_frames"] == 4
    assert r["confusion"].tolist() == [[0, 0], [0, 4]]


def test_agreement_of_trials_with_one_class(caplog):
    t = np.arange(4) * 0.5
    seg = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["HT"]})
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.agreement"):
        tbl = agreement_of_trials([(t, seg, seg, "a.csv")], ["HT"])
    assert tbl["class"].tolist() == ["HT"] and tbl["accuracy"].tolist() == [1.0]
    # 4 frames, HT 2 / pause 2 in both: p_o = 1, p_e = (2*2 + 2*2)/16 = 1/2, kappa 1
    assert [r.getMessage() for r in caplog.records if r.name.endswith("agreement")] == [
        "agreement: 1 trial(s), 4 frame(s), pooled accuracy 1.0000, kappa 1.0000"]



# ------------------------------------------------------------------------------------------
# Stage functions called directly (issue 14, point 1): what each hapsal subcommand runs.
#
# Each test feeds a hand-made input to one stage function and checks values worked out by
# hand (row counts, kept samples, labels, counts), not the function's own formula.

def _segments(rows):
    return pd.DataFrame(rows, columns=["t_start", "t_end", "behaviour"])


# ----------------------------------------------------------------------------- agreement
def test_agreement_of_trials_pools_frames():
    time = np.arange(10) * 0.1  # 10 frames
    auto = _segments([(0.0, 0.5, "HT")])  # frames 0-4 HT
    truth = _segments([(0.0, 0.4, "HT"), (0.6, 1.0, "CP")])  # 0-3 HT, 6-9 CP
    table = agreement_of_trials([(time, auto, truth, "a.csv"), (time, truth, truth, "b.csv")],
                                ["HT", "CP"]).set_index("class")
    # HT: truth 4 + 4 frames, auto 5 + 4, both 4 + 4; CP: truth 4 + 4, auto 0 + 4
    assert table.loc["HT", ["n_truth", "n_auto", "n_both"]].tolist() == [8, 9, 8]
    assert table.loc["CP", ["n_truth", "n_auto", "n_both"]].tolist() == [8, 4, 4]
    # non-pause frames: trial a 0-4 and 6-9 (9, 4 right), trial b 8 (all right): 12 / 17
    assert table.loc["HT", "accuracy"] == pytest.approx(12 / 17)


# --------------------------------------------------------------------------- by group
def _by_group_trials():
    """Two hand-made trials of 10 frames: a (all right) and b (half its CT missed)."""
    from hapsal.segmentation.agreement import agreement

    time = np.arange(10) * 0.1
    truth = _segments([(0.0, 0.4, "HT"), (0.6, 1.0, "CT")])  # 0-3 HT, 6-9 CT
    half = _segments([(0.0, 0.4, "HT"), (0.8, 1.0, "CT")])  # CT frames 6, 7 missed
    return [agreement(time, truth, truth, ["HT", "CT"]),
            agreement(time, half, truth, ["HT", "CT"])]


def test_agreement_by_group_pools_each_group_and_all_trials():
    from hapsal.segmentation.agreement import GROUP_COLUMNS, agreement_by_group

    a, b = _by_group_trials()
    table = agreement_by_group([a, b, a], ["protocol", "compromise", "protocol"],
                               order=["protocol", "compromise"])
    assert list(table.columns) == GROUP_COLUMNS
    assert list(dict.fromkeys(table["group"])) == ["protocol", "compromise", "all"]
    ct = table[table["class"] == "CT"].set_index("group")
    assert ct["trials"].tolist() == [2, 1, 3]
    assert ct.loc["protocol", "recall"] == pytest.approx(1.0)
    assert ct.loc["compromise", "recall"] == pytest.approx(0.5)
    assert ct.loc["all", "recall"] == pytest.approx(10 / 12)
    # truth CT frames 4 + 4 + 4: the compromise trial holds a third of them and both misses
    assert ct.loc["compromise", "share_of_truth"] == pytest.approx(1 / 3)
    assert ct.loc["compromise", "share_of_misses"] == pytest.approx(1.0)
    assert ct.loc["protocol", "share_of_misses"] == pytest.approx(0.0)
    # the pooled rows are agreement_table of every trial
    pooled = table[table["group"] == "all"].reset_index(drop=True)
    ref = agreement_table([a, b, a])
    pd.testing.assert_frame_equal(pooled[list(ref.columns)], ref)
    # HT is never missed: no miss to share out
    ht = table[table["class"] == "HT"].set_index("group")
    assert ht["share_of_misses"].isna().all()
    assert ht.loc["all", "share_of_truth"] == pytest.approx(1.0)


def test_agreement_by_group_orders_unlisted_groups_by_name():
    from hapsal.segmentation.agreement import agreement_by_group

    a, b = _by_group_trials()
    table = agreement_by_group([a, b, a], ["zeta", "beta", "alpha"], order=["beta", "none"])
    assert list(dict.fromkeys(table["group"])) == ["beta", "alpha", "zeta", "all"]


def test_agreement_by_group_errors_name_the_problem():
    from hapsal.segmentation.agreement import agreement_by_group

    a, b = _by_group_trials()
    with pytest.raises(ValueError, match=r"^agreement_by_group: 2 trial result\(s\) for 1 "
                       r"group label\(s\); give one label per trial$"):
        agreement_by_group([a, b], ["x"])
    with pytest.raises(ValueError, match="a group is named 'all', the name of the pooled rows"):
        agreement_by_group([a, b], ["all", "x"])
