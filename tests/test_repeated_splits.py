"""Repeated trial splits (issue 10): the split scheme, the aggregation over splits, the
corrected paired test and the claims "holds in x of K splits"."""

from __future__ import annotations

from math import comb
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import stats

from hapsal.classification import claims
from hapsal.classification.repeated import (
    admissible_splits,
    claim_table,
    corrected_paired_ttest,
    repeated_trial_splits,
    split_summary,
)
from hapsal.segmentation.auto import EXPECTED_HHI

ROOT = Path(__file__).resolve().parents[1]
ORDER = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]
SCENARIO_OF = {f"T{i + 1:02d}": s for i, s in enumerate(ORDER)}
CLASSES = {"HT", "CT", "HR", "CR"}


def _classes(trials):
    return {b for t in trials for b in EXPECTED_HHI[SCENARIO_OF[t]]}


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


# ---------------------------------------------------------------- aggregation
def _runs() -> pd.DataFrame:
    acc = {"FSB": [0.80, 0.90, 1.00, 0.70], "WPB": [0.90, 0.95, 0.99, 0.91]}
    rows = []
    for s, values in acc.items():
        for k, a in enumerate(values):
            rows.append({"split": f"{k + 1:03d}", "feature_set": s, "accuracy": a,
                         "ber": 1.0 - a, "n_train": 200, "n_test": 100})
    return pd.DataFrame(rows)


def test_split_summary_hand_computed():
    out = split_summary(_runs()).set_index("feature_set")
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


# ---------------------------------------------------------------- tables and figures
def _run_dir(root: Path, name: str, acc: float, counts, fset: str = "WPB") -> Path:
    import json

    d = root / name
    d.mkdir(parents=True)
    classes = ["HT", "CT", "HR", "CR"]
    c = np.asarray(counts)
    recall = {k: (float(c[i, i] / c[i].sum()) if c[i].sum() else None)
              for i, k in enumerate(classes)}
    (d / "metrics.json").write_text(json.dumps({
        "feature_set": fset, "n_train": 200, "n_test": int(c.sum()), "accuracy": acc,
        "ber": 1 - acc, "classes": classes, "counts": c.tolist(), "recall": recall}))
    return d


def test_split_runs_and_rate_tables(tmp_path):
    from hapsal.report.summarize import rate_table, split_runs_table

    counts = [[8, 0, 2, 0], [0, 5, 0, 0], [4, 0, 6, 0], [0, 0, 0, 0]]  # no CR in test
    a = _run_dir(tmp_path, "a", 0.76, counts)
    pd.DataFrame({"rank": [2, 1, 3, 4, 5], "feature": ["f2", "f1", "f3", "f4", "f5"]}).to_csv(
        a / "mdi.csv", index=False)
    b = _run_dir(tmp_path, "b", 0.5, counts, "FSB")
    t = split_runs_table(["001", "001"], ["WPB", "FSB"], [a, b], ["T01,T02", "T01,T02"])
    assert list(t["feature_set"]) == ["WPB", "FSB"]
    assert t.loc[0, "mdi_top4"] == "f1;f2;f3;f4" and t.loc[1, "mdi_top4"] == ""
    assert t.loc[0, "ht_hr_confusion"] == pytest.approx(0.5 * (2 / 10 + 4 / 10))
    assert t.loc[0, "recall_HT"] == pytest.approx(0.8) and np.isnan(t.loc[0, "recall_CR"])
    ci = {"accuracy_low": 0.7, "accuracy_high": 0.8, "ber_low": 0.2, "ber_high": 0.3}
    r = rate_table([100, 25], [a, b], [ci, ci])
    assert list(r["rate_hz"]) == [25.0, 100.0]  # sorted by rate
    assert r.loc[1, "accuracy_pct"] == pytest.approx(76.0)
    assert r.loc[1, "accuracy_pct_low"] == pytest.approx(70.0)


def test_robustness_figures_are_written_and_reproducible(tmp_path):
    from hapsal.figures.chapter2 import figure_rate_sensitivity, figure_repeated_splits

    runs = _runs()
    default = pd.DataFrame({"run": ["FSB_rf", "WPB_rf"], "accuracy_pct": [80.0, 93.0],
                            "ber": [0.2, 0.07]})
    rates = pd.DataFrame({"rate_hz": [25.0, 50.0, 100.0], "accuracy_pct": [93.0, 93.5, 93.2],
                          "accuracy_pct_low": [91.0, 92.0, 91.5],
                          "accuracy_pct_high": [95.0, 95.0, 94.8], "ber": [0.07, 0.06, 0.07]})
    digests = []
    for i in range(2):
        figure_repeated_splits(runs, tmp_path / f"s{i}", default)
        figure_rate_sensitivity(rates, tmp_path / f"r{i}", 25.0)
        digests.append([(tmp_path / f"{n}{i}.{e}").read_bytes() for n in "sr" for e in
                        ("png", "pdf")])
    assert all(len(b) > 1000 for b in digests[0])
    assert digests[0] == digests[1]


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
