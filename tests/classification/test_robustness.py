"""Twin sensitivity tables (hapsal.classification.robustness): the segmentation's kappa
per variant (issue 22), on hand-worked agreement tables."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
import pytest
from classification_data import claim_case

from hapsal.classification import robustness as cs
from hapsal.classification.claims import PAIRS
from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.twin import variants as ts

CLASSES = ["HT", "CT", "HR", "CR"]


def _segments(rows):
    return pd.DataFrame(rows, columns=["t_start", "t_end", "behaviour"])


def _table():
    """10 frames: truth 5 HT then 5 CT; auto 5 HT, 3 CT, 2 pause.

    p_o = 8/10; p_e = (5*5 + 5*3 + 0*2) / 100 = 0.4 -> kappa = (0.8 - 0.4) / 0.6 = 2/3.
    """
    time = np.arange(10) + 0.5
    truth = _segments([(0.0, 5.0, "HT"), (5.0, 10.0, "CT")])
    auto = _segments([(0.0, 5.0, "HT"), (5.0, 8.0, "CT")])
    return agreement_table([agreement(time, auto, truth, CLASSES)])


def test_segmentation_kappa_is_the_pooled_hand_worked_value() -> None:
    assert cs.segmentation_kappa(_table()) == pytest.approx(2 / 3)


def test_segmentation_kappa_rejects_a_table_with_several_kappas() -> None:
    table = _table()
    table.loc[0, "kappa"] = 0.1
    with pytest.raises(ValueError, match="2 different kappa values.*Fix: rebuild"):
        cs.segmentation_kappa(table)


def _variants():
    design = pd.DataFrame({"variant": ["001", "002"], "block": "lhs", "base": [0, 1],
                           "p": [1.0, 2.0]})
    acc = pd.DataFrame({"variant": ["001", "002"], "run": "WPB",
                        "accuracy_pct": [80.0, 90.0]})
    claims = pd.DataFrame({"variant": ["001", "002"], "claim": "plane > space",
                           "criterion": "all pairs", "holds": [True, False]})
    return design, acc, claims


def test_variants_table_ends_with_the_kappa_of_each_variant() -> None:
    design, acc, claims = _variants()
    out = cs.variants_table(design, acc, claims, {"002": 2 / 3})
    assert list(out.columns)[-1] == "segmentation_kappa"
    assert math.isnan(out.loc[0, "segmentation_kappa"])  # variant 001 has none
    assert out.loc[1, "segmentation_kappa"] == pytest.approx(2 / 3)
    assert list(out["acc_WPB"]) == [80.0, 90.0]


def test_variants_table_without_kappa_has_no_kappa_column() -> None:
    out = cs.variants_table(*_variants())
    assert "segmentation_kappa" not in out.columns
    assert list(out.columns) == ["variant", "block", "base", "p", "acc_WPB",
                                 "holds:plane > space | all pairs"]


def _sidecar(subject: str, trial: str, ended: str, duration_s: float = 20.0) -> dict:
    # the fields hapsal.twin.hhi.simulate.finish_trial writes (a subset)
    return {"subject": subject, "trial": trial, "scenario": "Sc2",
            "twin": {"ended": ended, "duration_s": duration_s, "conflict_mode": "compromise"}}


def test_twin_trial_endings_lists_each_trial_sorted_and_counts_the_capped_ones() -> None:
    sidecars = {"S02/T01.json": _sidecar("S02", "T01", "cap", 60.0),
                "S01/T02.json": _sidecar("S01", "T02", "script", 24.5),
                "S01/T01.json": _sidecar("S01", "T01", "script")}
    out = cs.twin_trial_endings(sidecars)
    assert list(out.columns) == list(cs.TWIN_TRIAL_COLUMNS)
    assert list(zip(out["subject"], out["trial"], out["ended"], strict=True)) == [
        ("S01", "T01", "script"), ("S01", "T02", "script"), ("S02", "T01", "cap")]
    assert list(out["duration_s"]) == [20.0, 24.5, 60.0]
    assert cs.capped_trials(out) == 1
    assert cs.capped_trials(out.iloc[:2]) == 0


@pytest.mark.parametrize("meta", [{"subject": "S01"},  # recorded: no twin block
                                  {"twin": {"ended": "timeout"}}])
def test_twin_trial_endings_name_the_file_and_field_of_a_sidecar_without_an_ending(meta) -> None:
    with pytest.raises(ValueError, match=r"^raw/S01/T03\.json: field twin\.ended is .*Fix: "):
        cs.twin_trial_endings({"raw/S01/T03.json": meta})


def test_variants_table_counts_each_variants_trials_and_capped_trials() -> None:
    design, acc, claims = _variants()
    ends = {"001": cs.twin_trial_endings({"a": _sidecar("S01", "T01", "script"),
                                          "b": _sidecar("S01", "T02", "cap")}),
            "002": cs.twin_trial_endings({"c": _sidecar("S01", "T01", "script")})}
    out = cs.variants_table(design, acc, claims, {"001": 0.8, "002": 0.7}, ends)
    assert list(out.columns)[-3:] == ["segmentation_kappa", "twin_trials",
                                      "twin_capped_trials"]
    assert list(out["twin_trials"]) == [2, 1]
    assert list(out["twin_capped_trials"]) == [1, 0]
    with pytest.raises(ValueError, match=r"variant\(s\) \['002'\]"):
        cs.variants_table(design, acc, claims, None, {"001": ends["001"]})



# ------------------------------------------------------------------------------------------
# Hand-worked cases for hapsal.classification found by mutation testing (issue 14, point 6).
#
# Each test pins a value, a text or an order that the other classification tests left free:
# the twin-sensitivity summary and variant table, the stage functions (dataset, row cap,
# comparison), the split guards and their error texts, the claim rules at their boundaries.
# Expected values are worked by hand in the comments, not recomputed with the code's formula.

def test_variants_table_joins_design_accuracy_and_claims() -> None:
    # integer variant ids in the design, strings in the results: joined as text
    design = pd.DataFrame({"variant": [1, 2], "block": ["A", "B"], "base": [0, 0],
                           "p": [0.5, 1.5]})
    accuracy = pd.DataFrame({"variant": ["1", "1", "2", "2"],
                             "run": ["WPB", "FSB", "WPB", "FSB"],
                             "accuracy_pct": [90.0, 50.0, 80.0, 55.0]})
    claims = pd.DataFrame({"variant": ["1", "1", "2", "2"],
                           "claim": ["z claim", "a claim", "z claim", "a claim"],
                           "criterion": ["rule", "pairs", "rule", "pairs"],
                           "holds": [1, 0, 0, 1]})  # 0/1, turned into booleans
    out = cs.variants_table(design, accuracy, claims)
    expected = pd.DataFrame({
        "variant": ["1", "2"], "block": ["A", "B"], "base": [0, 0], "p": [0.5, 1.5],
        "acc_WPB": [90.0, 80.0], "acc_FSB": [50.0, 55.0],
        "holds:z claim | rule": [True, False], "holds:a claim | pairs": [False, True],
    })
    pd.testing.assert_frame_equal(out, expected, check_names=False)
    assert list(out.columns) == list(expected.columns)


def test_loso_mean_pct_one_fold_and_none() -> None:
    assert cs.loso_mean_pct([0.8]) == pytest.approx(80.0)  # one fold is enough
    with pytest.raises(ValueError, match=r"^loso_mean_pct: no L1O folds\.$"):
        cs.loso_mean_pct([])


def test_variant_tables_name_the_missing_feature_set() -> None:
    sets = ["FSB", "FPB", "TSB", "TPB", "WSB"]  # WPB missing (the last one checked)
    runs = pd.DataFrame({"split": "v7", "feature_set": sets, "accuracy": 0.5})
    with pytest.raises(ValueError, match=r"^variant v7: feature set\(s\) \['WPB'\] missing "
                                         r"from the runs\.$"):
        cs.variant_tables("v7", runs, pd.DataFrame(), [0.5], 0.05)


def test_variant_tables_name_the_variant_in_both_tables() -> None:
    runs, pairs = claim_case()
    runs, pairs = runs[runs["split"] == "a"], pairs[pairs["split"] == "a"]
    accuracy, claims = cs.variant_tables("a", runs, pairs, [0.80, 0.90], 0.2)
    assert list(accuracy.columns) == ["variant", "run", "accuracy_pct"]
    assert accuracy["variant"].tolist() == ["a"] * 7
    assert accuracy["accuracy_pct"].tolist() == pytest.approx([60, 70, 50, 40, 80, 85, 85])
    assert list(claims.columns) == ["variant", "claim", "criterion", "holds"]
    assert claims["variant"].tolist() == ["a"] * 14
    # one split: a claim holds when it holds in that split (FPB > FSB yes, TPB > TSB no)
    assert claims["holds"].tolist()[:2] == [True, False]


def test_claim_fractions_counts_are_integers() -> None:
    claims = pd.DataFrame({"claim": ["b", "a", "b", "a"], "criterion": "r",
                           "holds": [True, False, True, True]})
    f = cs.claim_fractions(claims)
    assert list(f["claim"]) == ["b", "a"]  # first-seen order, not sorted
    assert f["holds_in"].tolist() == [2, 1] and f["holds_in"].dtype == np.int64
    assert f["m"].tolist() == [2, 2] and f["m"].dtype == np.int64
    assert f["fraction"].tolist() == [1.0, 0.5]


def test_accuracy_spread_two_and_one_variant() -> None:
    acc = pd.DataFrame({"variant": ["1", "2", "1"], "run": ["WPB", "WPB", "FSB"],
                        "accuracy_pct": [90.0, 94.0, 50.0]})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # one variant: NaN without numpy's ddof warning
        s = cs.accuracy_spread(acc)
    assert list(s.columns) == ["run", "m", "mean_pct", "sd_pct", "min_pct", "max_pct"]
    # WPB: 90, 94 -> mean 92, deviations -+2, sd = sqrt(8 / 1)
    assert s.iloc[0].tolist()[:3] == ["WPB", 2, 92.0]
    assert s.loc[0, "sd_pct"] == pytest.approx(np.sqrt(8.0))
    assert s.loc[1, "run"] == "FSB" and s.loc[1, "m"] == 1 and np.isnan(s.loc[1, "sd_pct"])


def test_rank_correlations_need_three_varying_variants() -> None:
    # three variants, accuracy and parameter ranges below 1: rho of ranks (1,2,3) vs (1,3,2)
    # = 1 - 6 * (0 + 1 + 1) / (3 * 8) = 0.5
    design = pd.DataFrame({"variant": ["1", "2", "3"], "p": [0.1, 0.2, 0.3],
                           "c": [1.0, 1.0, 1.0]})
    acc = pd.DataFrame({"variant": ["1", "2", "3"] * 2, "run": ["WPB"] * 3 + ["FSB"] * 3,
                        "accuracy_pct": [90.0, 90.6, 90.3, 50.0, 50.0, 50.0]})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # constant sides are skipped, not passed to scipy
        r = cs.rank_correlations(design, acc, ["p", "c"])
    assert list(r.columns) == ["run", "parameter", "m", "spearman_rho", "spearman_pvalue"]
    assert r["run"].tolist() == ["WPB", "WPB", "FSB", "FSB"]
    assert r["m"].tolist() == [3, 3, 3, 3] and r["spearman_rho"].dtype == float
    assert r.loc[0, "spearman_rho"] == pytest.approx(0.5)
    # scipy's t approximation: t = 0.5 sqrt(1 / 0.75) = 1/sqrt(3) with 1 dof (Cauchy):
    # p = 1 - 2 atan(1/sqrt(3)) / pi = 1 - 2 (pi/6) / pi = 2/3
    assert r.loc[0, "spearman_pvalue"] == pytest.approx(2.0 / 3.0)
    assert r.loc[1:, ["spearman_rho", "spearman_pvalue"]].isna().all().all()
    # two variants: a rank correlation of two points is only its sign -> NaN
    two = cs.rank_correlations(design.iloc[:2], acc[acc["variant"] != "3"], ["p"])
    assert two["spearman_rho"].isna().all() and two["m"].tolist() == [2, 2]
    assert two["spearman_rho"].dtype == float and two["spearman_pvalue"].dtype == float


def test_sobol_notes_and_the_base_size_limit() -> None:
    lhs = pd.DataFrame({"variant": ["1"], "block": ["lhs"], "base": [0], "p": [0.5]})
    acc = pd.DataFrame({"variant": ["1"], "run": ["WPB"], "accuracy_pct": [90.0]})
    table, note = cs.sobol_first_order(lhs, acc, ["p"], 4, 1)
    cols = ["run", "parameter", "sobol_s1", "sobol_s1_low", "sobol_s1_high", "sobol_st"]
    assert list(table.columns) == cols and table.empty
    assert note == ("not computed: the design is a Latin hypercube (twin_sensitivity.method: "
                    "lhs); Sobol indices need method: sobol")
    ranges = {"x1": [0.0, 1.0], "x2": [0.0, 1.0]}
    design = ts.draw_variants(ranges, 8 * 4, 3, "sobol")  # base n = 8
    acc = pd.DataFrame({"variant": design["variant"], "run": "WPB",
                        "accuracy_pct": 4.0 * design["x1"] + design["x2"]})
    table, note = cs.sobol_first_order(design, acc, list(ranges), 9, 1)
    assert list(table.columns) == cols and table.empty
    assert note == "not computed: Saltelli base n = 8 < 9 (raise twin_sensitivity.m)"
    table, note = cs.sobol_first_order(design, acc, list(ranges), 8, 1, n_resamples=9)
    assert note == "computed from a Saltelli design with n = 8"  # n == min_base is enough
    assert list(table.columns) == cols and table["parameter"].tolist() == ["x1", "x2"]
    assert table["run"].tolist() == ["WPB", "WPB"]
    assert table[["sobol_s1", "sobol_st"]].notna().all().all()


def test_sobol_default_resamples_are_999() -> None:
    ranges = {"x1": [0.0, 1.0], "x2": [0.0, 1.0]}
    design = ts.draw_variants(ranges, 8 * 4, 3, "sobol")
    acc = pd.DataFrame({"variant": design["variant"], "run": "WPB",
                        "accuracy_pct": 4.0 * design["x1"] + design["x2"] ** 2})
    default, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 5)
    explicit, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 5, n_resamples=999)
    other, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 5, n_resamples=1000)
    pd.testing.assert_frame_equal(default, explicit)
    assert not default.equals(other)


def test_sobol_interval_is_the_2_5_and_97_5_percentile_of_s1() -> None:
    """Two replicates a, b: the interval is a + 0.025 (b - a) .. a + 0.975 (b - a); one
    replicate gives the first of them (the same seeded draws)."""
    ranges = {"x1": [0.0, 1.0], "x2": [0.0, 1.0]}
    design = ts.draw_variants(ranges, 8 * 4, 3, "sobol")
    acc = pd.DataFrame({"variant": design["variant"], "run": "WPB",
                        "accuracy_pct": 4.0 * design["x1"] + design["x2"] ** 2})
    one, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 2, n_resamples=1)
    two, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 2, n_resamples=2)
    first = one["sobol_s1_low"].to_numpy()
    assert (one["sobol_s1_high"].to_numpy() == first).all()
    lo, hi = two["sobol_s1_low"].to_numpy(), two["sobol_s1_high"].to_numpy()
    assert (hi > lo).all()
    frac = 0.025 / 0.95  # (lo - min) / (hi - lo)
    ok_min = np.isclose((lo - first) / (hi - lo), frac)
    ok_max = np.isclose((first - hi) / (hi - lo), frac)
    assert (ok_min | ok_max).all()


def test_sobol_interval_brackets_s1_not_st_with_an_interaction() -> None:
    """y = x1 x2 on [0, 1]^2: V = 1/9 - 1/16 = 7/144, V1 = V2 = 1/48: S1 = 3/7, ST = 4/7."""
    ranges = {"x1": [0.0, 1.0], "x2": [0.0, 1.0]}
    design = ts.draw_variants(ranges, 256 * 4, 3, "sobol")
    acc = pd.DataFrame({"variant": design["variant"], "run": "WPB",
                        "accuracy_pct": design["x1"] * design["x2"]})
    table, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 1, n_resamples=99)
    assert table["sobol_s1"].to_numpy() == pytest.approx([3 / 7, 3 / 7], abs=0.05)
    assert table["sobol_st"].to_numpy() == pytest.approx([4 / 7, 4 / 7], abs=0.05)
    assert (table["sobol_s1_low"] <= table["sobol_s1"]).all()
    assert (table["sobol_s1"] <= table["sobol_s1_high"]).all()
    assert (table["sobol_s1_high"] < 4 / 7).all()


def test_parameter_sensitivity_keeps_every_rank_row() -> None:
    rho = pd.DataFrame({"run": ["WPB", "WPB"], "parameter": ["p", "q"], "m": [3, 3],
                        "spearman_rho": [0.5, -1.0], "spearman_pvalue": [1.0, 0.0]})
    sobol = pd.DataFrame({"run": ["WPB"], "parameter": ["q"], "sobol_s1": [0.25],
                          "sobol_s1_low": [0.1], "sobol_s1_high": [0.4], "sobol_st": [0.3]})
    out = cs.parameter_sensitivity(rho, sobol, "some computed")
    assert out["parameter"].tolist() == ["p", "q"]  # p has no Sobol row and stays
    assert np.isnan(out.loc[0, "sobol_s1"]) and out.loc[1, "sobol_st"] == 0.3
    assert out["sobol_note"].tolist() == ["some computed", ""]
    empty = pd.DataFrame(columns=["run", "parameter", "sobol_s1", "sobol_s1_low",
                                  "sobol_s1_high", "sobol_st"])  # object columns
    out = cs.parameter_sensitivity(rho, empty, "not computed")
    assert len(out) == 2 and out["sobol_note"].tolist() == ["not computed"] * 2
    for c in ("sobol_s1", "sobol_s1_low", "sobol_s1_high", "sobol_st"):
        assert out[c].dtype == np.float64



# ------------------------------------------------------------------------------------------
# Twin sensitivity analysis (issue 13): drawing the variants, building their twin config,
# and the summary across variants on hand-made tables.

# ------------------------------------------------------------------ summary
def _hand_made():
    design = pd.DataFrame({"variant": ["001", "002", "003", "004"], "block": "lhs",
                           "base": range(4), "p": [1.0, 2.0, 3.0, 4.0],
                           "q": [4.0, 1.0, 3.0, 2.0]})
    # WPB rises with p (rho(p) = +1); FSB falls with p (rho = -1)
    acc = pd.DataFrame({"variant": np.repeat(design["variant"], 2).to_numpy(),
                        "run": ["WPB", "FSB"] * 4,
                        "accuracy_pct": [90.0, 60.0, 91.0, 58.0, 93.0, 57.0, 96.0, 50.0]})
    claims = pd.DataFrame({"variant": np.repeat(design["variant"], 2).to_numpy(),
                           "claim": ["plane > space", "L1O close"] * 4,
                           "criterion": ["all pairs", "rule"] * 4,
                           "holds": [True, True, False, True, True, True, False, True]})
    return design, acc, claims


def test_claim_fractions_count_the_variants() -> None:
    _, _, claims = _hand_made()
    f = cs.claim_fractions(claims)
    assert list(f["claim"]) == ["plane > space", "L1O close"]
    assert list(f["holds_in"]) == [2, 4] and list(f["m"]) == [4, 4]
    assert list(f["fraction"]) == [0.5, 1.0]


def test_accuracy_spread_hand_worked() -> None:
    _, acc, _ = _hand_made()
    s = cs.accuracy_spread(acc).set_index("run")
    assert s.loc["WPB", "mean_pct"] == pytest.approx(92.5)
    # deviations -2.5, -1.5, 0.5, 3.5: sum of squares 21, / 3 -> sd sqrt(7)
    assert s.loc["WPB", "sd_pct"] == pytest.approx(np.sqrt(7.0))
    assert (s.loc["FSB", "min_pct"], s.loc["FSB", "max_pct"]) == (50.0, 60.0)


def test_rank_correlation_known_values() -> None:
    design, acc, _ = _hand_made()
    r = cs.rank_correlations(design, acc, ["p", "q"]).set_index(["run", "parameter"])
    assert r.loc[("WPB", "p"), "spearman_rho"] == pytest.approx(1.0)
    assert r.loc[("FSB", "p"), "spearman_rho"] == pytest.approx(-1.0)
    # ranks of q: 4,1,3,2 against 1,2,3,4: d^2 = 9+1+0+4 = 14 -> rho = 1 - 6*14/(4*15) = -0.4
    assert r.loc[("WPB", "q"), "spearman_rho"] == pytest.approx(-0.4)


def test_sobol_not_computed_for_lhs_and_says_so() -> None:
    design, acc, _ = _hand_made()
    table, note = cs.sobol_first_order(design, acc, ["p", "q"], 4, 1)
    assert table.empty and "Latin hypercube" in note
    sens = cs.parameter_sensitivity(cs.rank_correlations(design, acc, ["p", "q"]), table, note)
    assert sens["sobol_s1"].isna().all() and (sens["sobol_note"] == note).all()


def test_variant_tables_apply_the_claim_rules() -> None:
    """One variant: WPB beats everything with p < 0.05, FSB/FPB confuse HT and HR, L1O far."""
    sets = ["FSB", "FPB", "TSB", "TPB", "WSB", "WPB"]
    accs = {"FSB": 0.50, "FPB": 0.60, "TSB": 0.40, "TPB": 0.65, "WSB": 0.70, "WPB": 0.90}
    conf = {"FSB": 0.3, "FPB": 0.2, "TSB": 0.1, "TPB": 0.1, "WSB": 0.05, "WPB": 0.05}
    runs = pd.DataFrame({"split": "001", "feature_set": sets, "accuracy": [accs[s] for s in sets],
                         "n_train": 800, "n_test": 400,
                         "ht_hr_confusion": [conf[s] for s in sets],
                         "mdi_top4": ["M_a_tau_x;M_b_tau_y;M_c_tau_z;M_d_F_x"
                                      if s == "WPB" else "" for s in sets]})
    pairs = pd.DataFrame([{"split": "001", "a": a, "b": b, "accuracy_a": accs[a],
                           "accuracy_b": accs[b], "pvalue": 0.001}
                          for members in PAIRS.values() for a, b in members])
    accuracy, claims = cs.variant_tables("001", runs, pairs, [0.80, 0.82], alpha=0.05)
    assert accuracy.set_index("run").loc["L1O_WPB", "accuracy_pct"] == pytest.approx(81.0)
    assert accuracy.set_index("run").loc["WPB", "accuracy_pct"] == pytest.approx(90.0)
    c = claims.set_index(["claim", "criterion"])["holds"]
    assert c[("plane > space", "all pairs")] and c[("wrench > single modality", "all pairs")]
    assert c[("force-only sets confuse HT and HR", ">= 10% and >= 2 x WPB (both sets)")]
    # 81% vs 90%: 9 points apart; the criterion text does not depend on the variant's value
    assert not c[("L1O is close to the trial split (WPB)",
                  "L1O within 5 points of the split's WPB")]
    top = [k for k in c.index if k[0].startswith("Top four")]
    assert not c[top[0]]  # the fourth feature is a force metric
