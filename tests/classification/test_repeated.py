"""Tests of ``hapsal.classification.repeated``, by behaviour.

The module under test: src/hapsal/classification/repeated.py.
"""

from __future__ import annotations

import warnings
from math import comb
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from classification_data import claim_case, planted, split_runs
from scipy import stats

from hapsal.classification import claims, repeated
from hapsal.classification.repeated import (
    admissible_splits,
    claim_table,
    corrected_paired_ttest,
    repeated_trial_splits,
    split_summary,
)
from hapsal.segmentation.auto import EXPECTED_HHI

# ------------------------------------------------------------------------------------------
# Hand-worked cases for hapsal.classification found by mutation testing (issue 14, point 6).
#
# Each test pins a value, a text or an order that the other classification tests left free:
# the twin-sensitivity summary and variant table, the stage functions (dataset, row cap,
# comparison), the split guards and their error texts, the claim rules at their boundaries.
# Expected values are worked by hand in the comments, not recomputed with the code's formula.

ROOT = Path(__file__).resolve().parents[2]


def _t2_pvalue(t: float) -> float:
    """Two-sided p of Student's t with 2 dof: 1 - t / sqrt(t^2 + 2) (closed form)."""
    return 1.0 - abs(t) / np.sqrt(t * t + 2.0)


# ------------------------------------------------------------ repeated splits, claim table
@pytest.mark.parametrize("diff", [[0.3] * 10, [0.1] * 3, [0.1] * 10])
def test_corrected_paired_ttest_of_equal_differences_is_not_testable(diff) -> None:
    # the rounded mean of ten 0.3s leaves var ~ 1e-33 > 0: it must not give t ~ 1e16
    res = corrected_paired_ttest(diff, 0.5)
    assert res["mean_diff"] == pytest.approx(diff[0]) and res["df"] == len(diff) - 1
    assert np.isnan(res["t"]) and np.isnan(res["pvalue"])


def test_corrected_paired_ttest_small_k() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "mean of empty slice" / ddof warnings
        none = corrected_paired_ttest([], 0.5)
        one = corrected_paired_ttest([0.1], 0.5)
        same = corrected_paired_ttest([0.1, 0.1], 0.5)
    assert np.isnan(none["mean_diff"]) and none["df"] == 0
    assert np.isnan(none["t"]) and np.isnan(none["pvalue"])
    assert one["mean_diff"] == 0.1 and one["df"] == 0 and np.isnan(one["t"])
    assert same["df"] == 1 and np.isnan(same["t"]) and np.isnan(same["pvalue"])
    # K = 2: d = 0.1, 0.3 -> mean 0.2, var 0.02; t = 0.2 / sqrt((1/2 + 1/2) 0.02) = sqrt(2);
    # 1 dof (Cauchy): p = 1 - 2 atan(sqrt 2) / pi
    two = corrected_paired_ttest([0.1, 0.3], 1.0 / 2.0)
    assert two["df"] == 1 and two["t"] == pytest.approx(np.sqrt(2.0))
    assert two["pvalue"] == pytest.approx(1.0 - 2.0 * np.arctan(np.sqrt(2.0)) / np.pi)


def test_claim_table_full_hand_worked() -> None:
    runs, pairs = claim_case()
    out = claim_table(runs, pairs, loso_pct=88.0, alpha=0.2)
    assert list(out.columns) == ["claim", "criterion", "holds_in", "k", "mean_diff_pct", "t",
                                 "df", "pvalue", "verdict"]
    p, w, f = "plane > space", "wrench > single modality", "force-only sets confuse HT and HR"
    rows = [
        # FPB - FSB = .1 .2 .3: t = .2 / sqrt((1/3 + .5) .01) = 2.19; p (2 dof) = .16 < .2
        (p, "FPB > FSB", 3, "holds"),
        # TPB - TSB = -.1 -.2 -.3: p = .16 < .2 but the mean is negative
        (p, "TPB > TSB", 0, "does not hold"),
        (p, "WPB > WSB", 2, "holds"),  # p = 0.5 in split b; d = .05 .15 .10 -> t = 2.19
        (p, "all pairs", 0, "no test"),
        (w, "WSB > FSB", 3, "not testable"),  # constant difference 0.2: no variance
        (w, "WSB > TSB", 3, "not testable"),
        (w, "WPB > FPB", 2, "does not hold"),  # equal in c; d = .15 .15 0: p = 1/3
        (w, "WPB > TPB", 3, "holds"),
        (w, "all pairs", 2, "no test"),
        (f, "FSB vs WPB HT<->HR confusion", 1, "does not hold"),  # d = .25, 0, -.02
        (f, "FPB vs WPB HT<->HR confusion", 2, "does not hold"),  # d = .15, 0, .20
        (f, ">= 10% and >= 2 x WPB (both sets)", 1, "no test"),  # only split a
        ("L1O is close to the trial split (WPB)",
         "L1O 88.00% within 5 points of the split's WPB", 2, "no test"),  # 85, 95, 90
        ("Top four MDI features are torque features", "WPB forest of the split", 2,
         "no test"),
    ]
    got = list(zip(out["claim"], out["criterion"], out["holds_in"], out["verdict"],
                   strict=True))
    assert got == rows
    assert out["k"].tolist() == [3] * 14 and out["df"].tolist() == [2] * 14
    r = out.set_index("criterion")
    t1 = 0.2 / np.sqrt((1 / 3 + 0.5) * 0.01)
    assert r.loc["FPB > FSB", "t"] == pytest.approx(t1)
    assert r.loc["FPB > FSB", "pvalue"] == pytest.approx(_t2_pvalue(t1))
    assert r.loc["FPB > FSB", "mean_diff_pct"] == pytest.approx(20.0)
    assert r.loc["TPB > TSB", "t"] == pytest.approx(-t1)
    # WPB - FPB: mean .1, var ((.05)^2 + (.05)^2 + (.1)^2) / 2 = .0075: t = .1 / sqrt(.00625)
    assert r.loc["WPB > FPB", "t"] == pytest.approx(0.1 / np.sqrt(0.00625))
    assert r.loc["WPB > FPB", "pvalue"] == pytest.approx(1.0 / 3.0)
    assert r.loc["WSB > FSB", "mean_diff_pct"] == pytest.approx(20.0)
    assert r.loc["FSB vs WPB HT<->HR confusion", "mean_diff_pct"] == pytest.approx(23.0 / 3.0)
    assert r.loc["FPB vs WPB HT<->HR confusion", "mean_diff_pct"] == pytest.approx(35.0 / 3.0)
    no_test = out[out["verdict"] == "no test"]
    assert no_test[["mean_diff_pct", "t", "pvalue"]].isna().all().all()


def test_claim_table_p_equal_to_alpha_does_not_hold() -> None:
    runs, pairs = claim_case()
    t1 = 0.2 / np.sqrt((1 / 3 + 0.5) * 0.01)
    d = np.array([0.7, 0.8, 0.9]) - 0.6
    alpha = corrected_paired_ttest(d, 0.5)["pvalue"]  # the row's own p: not below it
    assert alpha == pytest.approx(_t2_pvalue(t1))
    out = claim_table(runs, pairs, None, alpha).set_index("criterion")
    assert out.loc["FPB > FSB", "verdict"] == "does not hold"
    assert not any(c.startswith("L1O") for c in out.index)  # loso_pct None: no L1O row


def test_claim_table_duplicate_pair_rows_are_an_error() -> None:
    runs, pairs = claim_case()
    pairs = pd.concat([pairs, pairs.iloc[:1]], ignore_index=True)  # FPB > FSB twice in a
    with pytest.raises(ValueError, match=r"^claim_table: pairs table: pair FPB > FSB repeated "
                                         r"for split\(s\) a; give exactly one row \(split, "):
        claim_table(runs, pairs, 88.0, 0.2)


def test_split_summary_small_k_and_level() -> None:
    table = pd.DataFrame({"split": ["1", "2", "1"], "feature_set": ["A", "A", "B"],
                          "accuracy": [0.5, 0.7, 0.9], "ber": [0.5, 0.3, 0.1]})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = split_summary(table, level=0.5)
    assert list(out.columns) == [
        "feature_set", "k", "accuracy_mean", "accuracy_sd", "accuracy_p_low",
        "accuracy_p_high", "ber_mean", "ber_sd", "ber_p_low", "ber_p_high", "level"]
    a, b = out.iloc[0], out.iloc[1]
    # two splits: sd = sqrt(2 * 0.1^2 / 1); 25th / 75th linear percentiles of 0.5, 0.7
    assert a["accuracy_sd"] == pytest.approx(np.sqrt(0.02))
    assert (a["accuracy_p_low"], a["accuracy_p_high"]) == pytest.approx((0.55, 0.65))
    assert a["level"] == 0.5 and b["k"] == 1 and np.isnan(b["ber_sd"])
    with pytest.raises(ValueError, match=r"^split_summary: table lacks column\(s\) \['ber'\]"):
        split_summary(table.drop(columns="ber"))


# ------------------------------------------------------------ repeated-split scheme
def test_admissible_splits_limits_and_messages() -> None:
    scen = {"T1": "s1", "T2": "s2", "T3": "s3"}
    # X and Y occur in two trials each (must be on both sides), Z in one (need not)
    exp = {"s1": ["X", "Y"], "s2": ["X"], "s3": ["Y", "Z"]}
    assert admissible_splits(scen, exp, 1, "trials") == [["T1"]]
    with pytest.raises(ValueError, match=r"^classification\.hhi\.repeated_splits\."
                                         r"n_test_trials=3: must be at least 1 and below the "
                                         r"number of trials \(3\)\.$"):
        admissible_splits(scen, exp, 3, "trials")
    with pytest.raises(ValueError, match=r"^repeated splits: scenario\(s\) \['s3'\] have no "
                                         r"expected behaviours\.$"):
        admissible_splits(scen, {"s1": ["X"], "s2": ["X"]}, 1, "trials")
    with pytest.raises(ValueError, match=r"unknown; use one of one_repetition, trials\.$"):
        admissible_splits(scen, exp, 1, "random")
    # two scenarios performed twice, two test trials: exactly enough repeated scenarios
    twice = {"T1": "a", "T2": "b", "T3": "a", "T4": "b"}
    pool = admissible_splits(twice, {"a": ["X"], "b": ["Y"]}, 2, "one_repetition")
    assert pool == [["T1", "T2"], ["T1", "T4"], ["T2", "T3"], ["T3", "T4"]]


def test_repeated_trial_splits_defaults_and_limits() -> None:
    import yaml

    order = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]
    scen = {f"T{i + 1:02d}": s for i, s in enumerate(order)}
    assert repeated_trial_splits(scen, EXPECTED_HHI, 3, 5) == repeated_trial_splits(
        scen, EXPECTED_HHI, 3, 5, "one_repetition", 4)
    assert len(repeated_trial_splits(scen, EXPECTED_HHI, 1, 5)) == 1  # k = 1 is allowed
    twice = {"T1": "a", "T2": "b", "T3": "a", "T4": "b"}
    exp = {"a": ["X"], "b": ["Y"]}
    every = repeated_trial_splits(twice, exp, 4, 0, "one_repetition", 2)  # k = the pool
    assert sorted(every) == [["T1", "T2"], ["T1", "T4"], ["T2", "T3"], ["T3", "T4"]]
    with pytest.raises(ValueError, match=r"^classification\.hhi\.repeated_splits\.k=0: scheme "
                                         r"'one_repetition' with 2 test trials has 4 "
                                         r"admissible splits; choose 1 <= k <= 4\.$"):
        repeated_trial_splits(twice, exp, 0, 0, "one_repetition", 2)



# ------------------------------------------------------------------------------------------
# Repeated trial splits (issue 10): the split scheme, the aggregation over splits, the
# corrected paired test and the claims "holds in x of K splits".

ORDER = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]


SCENARIO_OF = {f"T{i + 1:02d}": s for i, s in enumerate(ORDER)}


CLASSES = {"HT", "CT", "HR", "CR"}


def _classes(trials):
    return {b for t in trials for b in EXPECTED_HHI[SCENARIO_OF[t]]}


# ---------------------------------------------------------------- aggregation
def _claim_inputs() -> tuple[pd.DataFrame, pd.DataFrame]:
    """Hand table: 3 splits; TPB loses to TSB in split 3, WPB > WSB has p = 0.2 in split 1,
    every other pair p = 0.001."""
    sets = ["FSB", "FPB", "TSB", "TPB", "WSB", "WPB"]
    base = {"FSB": 0.6, "FPB": 0.7, "TSB": 0.5, "TPB": 0.65, "WSB": 0.75, "WPB": 0.9}
    rows = []
    for k in range(3):
        for s in sets:
            a = base[s] + (0.0 if s in ("FSB", "FPB") else 0.01 * k)
            if s == "TPB" and k == 2:
                a = 0.40  # TPB loses to TSB in split 3
            rows.append({"split": f"{k + 1:03d}", "feature_set": s, "accuracy": a,
                         "n_train": 200, "n_test": 100,
                         "ht_hr_confusion": {"FSB": 0.3, "FPB": 0.2, "WPB": 0.05}.get(s, 0.1),
                         "mdi_top4": "M_ES_tau_y;M_ES_tau_x;M_EE_tau_y;M_TE_tau_x"
                         if k else "M_ES_tau_y;M_ES_F_xy;M_EE_tau_y;M_TE_tau_x"})
    runs = pd.DataFrame(rows)
    acc = runs.set_index(["split", "feature_set"])["accuracy"]
    pairs = pd.DataFrame([
        {"split": k, "a": a, "b": b, "accuracy_a": acc[(k, a)], "accuracy_b": acc[(k, b)],
         # WPB > WSB not significant in split 1
         "pvalue": 0.2 if (k, a, b) == ("001", "WPB", "WSB") else 0.001}
        for k in ("001", "002", "003") for m in claims.PAIRS.values() for a, b in m])
    return runs, pairs


# ---------------------------------------------------------------- split scheme
def test_one_repetition_scheme_count_and_structure():
    pool = admissible_splits(SCENARIO_OF, EXPECTED_HHI, 4, "one_repetition")
    # 4 of 6 scenarios x one of 2 repetitions each; CT occurs only in Sc1 and Sc4, so the
    # 16 splits of {Sc2, Sc3, Sc5, Sc6} have no CT in test and are not admissible.
    assert len(pool) == comb(6, 4) * 2**4 - 2**4 == 224
    assert ["T04", "T08", "T10", "T11"] in pool  # the default split of the paper table
    for test in pool:
        train = sorted(set(SCENARIO_OF) - set(test))
        assert len(test) == 4 and not set(test) & set(train)
        assert len({SCENARIO_OF[t] for t in test}) == 4  # one repetition per scenario
        assert {SCENARIO_OF[t] for t in train} == set(ORDER)  # the other one trains
        assert _classes(test) == CLASSES and _classes(train) == CLASSES


def test_repeated_splits_are_distinct_admissible_and_deterministic():
    a = repeated_trial_splits(SCENARIO_OF, EXPECTED_HHI, 20, 7, "one_repetition", 4)
    b = repeated_trial_splits(SCENARIO_OF, EXPECTED_HHI, 20, 7, "one_repetition", 4)
    c = repeated_trial_splits(SCENARIO_OF, EXPECTED_HHI, 20, 8, "one_repetition", 4)
    assert a == b and a != c
    assert len({tuple(t) for t in a}) == 20
    pool = admissible_splits(SCENARIO_OF, EXPECTED_HHI, 4, "one_repetition")
    assert all(t in pool for t in a)
    with pytest.raises(ValueError, match="224 admissible"):
        repeated_trial_splits(SCENARIO_OF, EXPECTED_HHI, 225, 7, "one_repetition", 4)


def test_trials_scheme_and_classes_that_cannot_be_split():
    pool = admissible_splits(SCENARIO_OF, EXPECTED_HHI, 4, "trials")
    assert all(_classes(t) == CLASSES and _classes(sorted(set(SCENARIO_OF) - set(t)))
               == CLASSES for t in pool)
    assert ["T03", "T06", "T09", "T12"] in pool  # the alternative split of the issue
    assert ["T01", "T05", "T10", "T11"] not in pool  # Sc5, Sc1, Sc5, Sc1 in test: no CR
    assert len(pool) < comb(12, 4)
    # Two trials Sc4 (CR HT CT) and Sc5 (HR HT HT HR): only HT occurs in both, so only HT
    # must be on both sides and both one-trial splits are admissible.
    tiny = {"T01": "Sc4", "T02": "Sc5"}
    assert admissible_splits(tiny, EXPECTED_HHI, 1, "trials") == [["T01"], ["T02"]]
    with pytest.raises(ValueError, match="performed at least twice"):
        admissible_splits(tiny, EXPECTED_HHI, 1, "one_repetition")
    with pytest.raises(ValueError, match="unknown"):
        admissible_splits(tiny, EXPECTED_HHI, 1, "random")


def test_split_summary_hand_computed():
    out = split_summary(split_runs()).set_index("feature_set")
    r = out.loc["FSB"]
    assert r["k"] == 4
    assert r["accuracy_mean"] == pytest.approx(0.85)
    # deviations +-0.05, +-0.15 -> var = (2 * 0.0025 + 2 * 0.0225) / 3
    assert r["accuracy_sd"] == pytest.approx(np.sqrt(0.05 / 3))
    # linear percentiles of 0.7, 0.8, 0.9, 1.0 at positions 0.075 and 2.925
    assert r["accuracy_p_low"] == pytest.approx(0.7075)
    assert r["accuracy_p_high"] == pytest.approx(0.9925)
    assert r["ber_mean"] == pytest.approx(0.15)
    assert r["ber_p_low"] == pytest.approx(1.0 - 0.9925)
    assert list(out.index) == ["FSB", "WPB"]


def test_corrected_paired_ttest_hand_computed_and_reduces_to_plain_ttest():
    d = [0.02, 0.04, 0.06]
    res = corrected_paired_ttest(d, 0.5)
    # mean 0.04, var 0.0004: t = 0.04 / sqrt((1/3 + 1/2) * 0.0004)
    t = 0.04 / np.sqrt((1 / 3 + 0.5) * 0.0004)
    assert res["t"] == pytest.approx(t) and res["df"] == 2
    assert res["pvalue"] == pytest.approx(2 * stats.t.sf(t, 2))
    plain = stats.ttest_1samp(d, 0.0)
    res0 = corrected_paired_ttest(d, 0.0)  # no overlap correction = the ordinary test
    assert res0["t"] == pytest.approx(plain.statistic)
    assert res0["pvalue"] == pytest.approx(plain.pvalue)
    assert np.isnan(corrected_paired_ttest([0.1, 0.1], 0.5)["pvalue"])
    assert np.isnan(corrected_paired_ttest([0.1], 0.5)["t"])


def test_claim_table_counts_splits_by_the_default_rule():
    runs, pairs = _claim_inputs()
    out = claim_table(runs, pairs, loso_pct=86.5, alpha=0.05).set_index(["claim", "criterion"])
    assert out.loc[("plane > space", "FPB > FSB"), "holds_in"] == 3
    assert out.loc[("plane > space", "TPB > TSB"), "holds_in"] == 2
    assert out.loc[("plane > space", "WPB > WSB"), "holds_in"] == 2
    assert out.loc[("plane > space", "all pairs"), "holds_in"] == 1  # only split 2
    assert out.loc[("wrench > single modality", "all pairs"), "holds_in"] == 3
    # constant differences: no variance, not testable; FPB - FSB = 0.1 in every split
    assert out.loc[("plane > space", "FPB > FSB"), "verdict"] == "not testable"
    assert out.loc[("plane > space", "FPB > FSB"), "mean_diff_pct"] == pytest.approx(10.0)
    conf = out.xs("force-only sets confuse HT and HR")
    assert conf.loc[">= 10% and >= 2 x WPB (both sets)", "holds_in"] == 3
    loso = out.xs("L1O is close to the trial split (WPB)")
    assert loso["holds_in"].iloc[0] == 2  # 90, 91, 92 % vs 86.5 %: within 5 points in two
    assert out.xs("Top four MDI features are torque features")["holds_in"].iloc[0] == 2


@pytest.mark.parametrize(("alpha", "wpb_wsb", "plane_all", "fpb_fsb"), [
    (0.05, 2, 1, 3),    # p = 0.2 in split 1 is not significant at 5%
    (0.25, 3, 2, 3),    # ... but is at 25%: only TPB's loss in split 3 breaks "all pairs"
    (0.001, 0, 0, 0),   # p = 0.001 is not below 0.001: no pair holds anywhere
])
def test_claim_verdicts_follow_statistics_alpha(alpha, wpb_wsb, plane_all, fpb_fsb):
    """statistics.alpha is the level of the "A beats B" rule (hapsal.classification.claims)."""
    runs, pairs = _claim_inputs()
    out = claim_table(runs, pairs, 86.5, alpha).set_index(["claim", "criterion"])
    assert out.loc[("plane > space", "WPB > WSB"), "holds_in"] == wpb_wsb
    assert out.loc[("plane > space", "all pairs"), "holds_in"] == plane_all
    assert out.loc[("plane > space", "FPB > FSB"), "holds_in"] == fpb_fsb
    # the rules that use no p-value do not depend on alpha
    conf = out.xs("force-only sets confuse HT and HR")
    assert conf.loc[">= 10% and >= 2 x WPB (both sets)", "holds_in"] == 3


def test_claim_table_names_a_pair_missing_or_repeated_for_a_split():
    """A pair absent for a split is a one-line ValueError naming pair, split and fix (not a
    bare KeyError from .loc); a repeated row is named the same way."""
    runs, pairs = _claim_inputs()
    gone = pairs[~((pairs["split"] == "002") & (pairs["a"] == "TPB") & (pairs["b"] == "TSB"))]
    with pytest.raises(ValueError, match=r"pair TPB > TSB missing for split\(s\) 002; give "
                                         r"exactly one row") as err:
        claim_table(runs, gone, 86.5, 0.05)
    assert "\n" not in str(err.value)
    twice = pd.concat([pairs, pairs[(pairs["split"] == "003") & (pairs["a"] == "WPB")
                                    & (pairs["b"] == "WSB")]])
    with pytest.raises(ValueError, match=r"pair WPB > WSB repeated for split\(s\) 003"):
        claim_table(runs, twice, 86.5, 0.05)



# ------------------------------------------------------------------------------------------
# No-leakage guard on every split (issue 14): no subject/trial on both sides, and
# n_train + n_test == n_total.
#
# Leaks are planted two ways: as bad inputs, and as a one-line bug compiled into a copy of the
# library function (the way a plausible edit would introduce it). ``accuracy > 0.9`` cannot
# see a leak; these tests do, and a spy estimator checks independently of the guard that no
# fitted row is ever predicted.

def test_repeated_splits_guard():
    order = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]
    scenario_of = {f"T{i + 1:02d}": s for i, s in enumerate(order)}
    for test in repeated.repeated_trial_splits(scenario_of, EXPECTED_HHI, 5, 3):
        assert len(test) == 4 and set(test) <= set(scenario_of)
    leaky = planted(repeated.repeated_trial_splits,
                    "train = [t for t in trials if t not in test]", "train = list(trials)")
    with pytest.raises(ValueError, match=r"repeated split 0: 4 unit"):
        leaky(scenario_of, EXPECTED_HHI, 5, 3)
