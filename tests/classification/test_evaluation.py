"""Tests of ``hapsal.classification.evaluation``, by behaviour.

The module under test: src/hapsal/classification/evaluation.py.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
import pytest
from sklearn.metrics import balanced_accuracy_score

from hapsal.classification.claims import ht_hr_confusion
from hapsal.classification.evaluation import (
    _acc_ber,
    bootstrap_ci,
    confusion_counts,
    evaluate,
    mcnemar_paired,
)

# ------------------------------------------------------------------------------------------
# Tests of the classification toolkit (Sections 2.4.2, 2.5).

CLASSES = ["HT", "CT", "HR", "CR"]


def _hand_case():
    y_true = ["HT"] * 4 + ["CT"] * 4 + ["HR"] * 2
    y_pred = ["HT", "HT", "HT", "CT", "CT", "CT", "HT", "HT", "HR", "CR"]
    return y_true, y_pred


def _pred_df(seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for s in range(8):
        acc = 0.6 + 0.04 * s  # subjects differ: the cluster structure matters
        for _ in range(200):
            t = CLASSES[rng.integers(4)]
            p = t if rng.random() < acc else CLASSES[rng.integers(4)]
            rows.append((f"S{s:02d}", t, p))
    return pd.DataFrame(rows, columns=["subject", "y_true", "y_pred"])


def _paired(n_both: int, b10: int, b01: int, n_none: int):
    y = np.array(["HT"] * (n_both + b10 + b01 + n_none))
    a = np.array(["HT"] * (n_both + b10) + ["CT"] * (b01 + n_none))
    b = np.array(["HT"] * n_both + ["CT"] * b10 + ["HT"] * b01 + ["CT"] * n_none)
    return y, a, b


def test_evaluate_hand_made_confusion():
    y_true, y_pred = _hand_case()
    res = evaluate(y_true, y_pred, CLASSES)
    np.testing.assert_array_equal(
        res["counts"], [[3, 1, 0, 0], [2, 2, 0, 0], [0, 0, 1, 1], [0, 0, 0, 0]]
    )
    assert res["accuracy"] == pytest.approx(0.6)
    # per-class errors 0.25, 0.5, 0.5 over the 3 present classes -> BER = 1.25 / 3
    assert res["ber"] == pytest.approx(1.25 / 3)
    with pytest.warns(UserWarning):
        bal = balanced_accuracy_score(y_true, y_pred)
    assert res["ber"] == pytest.approx(1 - bal)
    assert res["recall"]["HT"] == pytest.approx(0.75)
    assert res["recall"]["HR"] == pytest.approx(0.5)
    assert res["recall"]["CR"] is None
    conf = res["confusion"]
    np.testing.assert_allclose(conf[:3].sum(axis=1), 1.0)
    np.testing.assert_allclose(conf[1], [0.5, 0.5, 0, 0])
    assert np.all(np.isnan(conf[3]))  # no true CR samples -> NaN row
    assert res["support"] == {"HT": 4, "CT": 4, "HR": 2, "CR": 0}
    assert res["n"] == 10


def test_evaluate_perfect_and_unknown_labels():
    res = evaluate(["HT", "CR"], ["HT", "CR"], CLASSES)
    assert res["accuracy"] == 1.0 and res["ber"] == 0.0
    with pytest.raises(ValueError, match="not among classes"):
        evaluate(["HT", "XX"], ["HT", "HT"], CLASSES)
    with pytest.raises(ValueError, match="length"):
        confusion_counts(["HT"], ["HT", "CT"], CLASSES)


def test_bootstrap_ci_contains_estimate_and_is_deterministic():
    df = _pred_df()
    r1 = bootstrap_ci(df, n_boot=500, seed=11, classes=CLASSES)
    r2 = bootstrap_ci(df, n_boot=500, seed=11, classes=CLASSES)
    r3 = bootstrap_ci(df, n_boot=500, seed=12, classes=CLASSES)
    assert r1 == r2
    assert r1["accuracy_low"] != r3["accuracy_low"]
    full = evaluate(df["y_true"], df["y_pred"], CLASSES)
    for key in ("accuracy", "ber"):
        assert r1[key] == pytest.approx(full[key])
        assert r1[f"{key}_low"] < r1[key] < r1[f"{key}_high"]
    assert r1["n_subjects"] == 8


def test_bootstrap_replicate_pools_drawn_subjects():
    # one replicate, reproduced by explicit concatenation of the drawn subjects' rows
    df = _pred_df(1)
    res = bootstrap_ci(df, n_boot=1, seed=5, level=0.5, classes=CLASSES)
    subjects = sorted(df["subject"].unique())
    draw = np.random.default_rng(5).integers(0, len(subjects), size=(1, len(subjects)))[0]
    pooled = pd.concat([df[df["subject"] == subjects[i]] for i in draw])
    ref = evaluate(pooled["y_true"], pooled["y_pred"], CLASSES)
    assert res["accuracy_low"] == pytest.approx(ref["accuracy"])
    assert res["ber_high"] == pytest.approx(ref["ber"])


def test_bootstrap_identical_subjects_collapse_ci():
    one = pd.DataFrame({"y_true": ["HT", "CT", "HR", "CR"], "y_pred": ["HT", "CT", "CT", "CR"]})
    df = pd.concat([one.assign(subject=f"S{i}") for i in range(5)], ignore_index=True)
    res = bootstrap_ci(df, n_boot=50, seed=0)
    assert res["accuracy_low"] == res["accuracy_high"] == pytest.approx(0.75)
    assert res["ber_low"] == pytest.approx(0.25)
    with pytest.raises(ValueError, match="lacks"):
        bootstrap_ci(df.drop(columns=["subject"]), n_boot=10, seed=0)


def test_bootstrap_of_one_subject_has_no_interval():
    # one L1O fold: every replicate redraws the one subject, so the "CI" would be the point
    one = pd.DataFrame({"subject": "S1", "y_true": ["HT", "CT", "HR", "CR"],
                        "y_pred": ["HT", "CT", "CT", "CR"]})
    res = bootstrap_ci(one, n_boot=50, seed=0)
    assert res["accuracy"] == pytest.approx(0.75) and res["ber"] == pytest.approx(0.25)
    assert all(np.isnan(res[k]) for k in ("accuracy_low", "accuracy_high", "ber_low",
                                          "ber_high"))
    assert res["n_subjects"] == 1 and res["n_boot"] == 50


def test_mcnemar_exact_hand_computed():
    # 10 discordant pairs (< 25): exact two-sided binomial, p = 2 * P(X <= 2 | 10, 1/2)
    res = mcnemar_paired(*_paired(30, 8, 2, 5))
    assert (res["b10"], res["b01"]) == (8, 2)
    assert res["exact"] is True
    assert res["statistic"] == 2
    assert res["pvalue"] == pytest.approx(2 * (1 + 10 + 45) / 1024)


def test_mcnemar_chi2_hand_computed():
    # 40 discordant pairs: chi2 = (|10 - 30| - 1)^2 / 40 = 9.025, 1 dof
    res = mcnemar_paired(*_paired(50, 30, 10, 7))
    assert res["exact"] is False
    assert res["statistic"] == pytest.approx(9.025)
    assert res["pvalue"] == pytest.approx(math.erfc(math.sqrt(9.025 / 2)))


def test_mcnemar_no_discordance_and_shape_error():
    res = mcnemar_paired(["HT", "CT"], ["HT", "HT"], ["HT", "HT"])
    assert res["pvalue"] == 1.0 and res["b01"] == res["b10"] == 0
    with pytest.raises(ValueError, match="same test samples"):
        mcnemar_paired(["HT"], ["HT", "CT"], ["HT"])



# ------------------------------------------------------------------------------------------
# Hand-worked cases for the classification helpers: the claim rules at their boundaries,
# classifier construction, MDI ranking, the bootstrap's level and the evaluation's edge cases.

def test_evaluate_absent_class_and_ber_hand_worked():
    res = evaluate(["HT", "HT", "CT", "CT"], ["HT", "CT", "CT", "CT"], ["HT", "CT", "HR"])
    assert res["accuracy"] == pytest.approx(0.75)
    assert res["ber"] == pytest.approx(0.5 * (0.5 + 0.0))  # HR has no true sample: left out
    assert res["recall"] == {"HT": 0.5, "CT": 1.0, "HR": None}
    assert res["support"] == {"HT": 2, "CT": 2, "HR": 0}
    assert res["counts"] == [[1, 1, 0], [0, 2, 0], [0, 0, 0]]
    assert np.isnan(res["confusion"][2]).all() and res["n"] == 4
    assert res["classes"] == ["HT", "CT", "HR"]
    with pytest.raises(ValueError, match="no samples"):
        evaluate([], [], ["HT"])


def test_bootstrap_level_and_arguments():
    rng = np.random.default_rng(0)
    rows = []
    for s in range(6):
        p_ok = 0.5 + 0.08 * s
        for _ in range(20):
            y = "A" if rng.random() < 0.5 else "B"
            rows.append({"subject": f"S{s}", "y_true": y,
                         "y_pred": y if rng.random() < p_ok else ("B" if y == "A" else "A")})
    df = pd.DataFrame(rows)
    wide = bootstrap_ci(df, 400, 1, level=0.99)
    narrow = bootstrap_ci(df, 400, 1, level=0.5)
    assert wide["accuracy_low"] <= narrow["accuracy_low"] <= narrow["accuracy_high"] <= \
        wide["accuracy_high"]
    assert narrow["accuracy_high"] - narrow["accuracy_low"] < \
        wide["accuracy_high"] - wide["accuracy_low"]
    assert (wide["level"], wide["n_boot"], wide["seed"], wide["n_subjects"]) == (0.99, 400, 1, 6)
    assert wide["accuracy"] == pytest.approx((df["y_true"] == df["y_pred"]).mean())
    for bad in ({"n_boot": 0}, {"level": 1.0}, {"level": 0.0}):
        kw = {"n_boot": 10, "level": 0.95} | bad
        with pytest.raises(ValueError, match=r"need n_boot >= 1 and 0 < level < 1"):
            bootstrap_ci(df, kw["n_boot"], 1, level=kw["level"])
    with pytest.raises(ValueError, match="pred_df is empty"):
        bootstrap_ci(df.iloc[:0], 10, 1)


def test_mcnemar_counts_hand_worked():
    y = ["A"] * 6
    a = ["A", "A", "A", "B", "B", "A"]  # right on 0, 1, 2, 5
    b = ["A", "B", "B", "A", "B", "A"]  # right on 0, 3, 5
    r = mcnemar_paired(y, a, b)
    assert (r["b10"], r["b01"], r["n"], r["exact"]) == (2, 1, 6, True)
    assert r["pvalue"] == pytest.approx(1.0)  # exact binomial, 1 vs 2 discordant
    same = mcnemar_paired(y, a, a)
    assert same == {"b01": 0, "b10": 0, "statistic": 0.0, "pvalue": 1.0, "exact": True, "n": 6}



# ------------------------------------------------------------------------------------------
# The unknown-label error names the labels as plain text (found by mutation testing, issue
# 14 point 6): under numpy 2 the labels of ``np.unique`` printed as ``np.str_('X')``.

def test_unknown_label_is_named_plainly() -> None:
    with pytest.raises(ValueError) as err:
        evaluate(["A", "X"], ["A", "A"], ["A", "B"])
    assert str(err.value) == ("y_true: label(s) ['X'] are not among classes ['A', 'B']; fix "
                              "classification.classes or the labels.")



# ------------------------------------------------------------------------------------------
# Hand-worked cases for hapsal.classification found by mutation testing (issue 14, point 6).
#
# Each test pins a value, a text or an order that the other classification tests left free:
# the twin-sensitivity summary and variant table, the stage functions (dataset, row cap,
# comparison), the split guards and their error texts, the claim rules at their boundaries.
# Expected values are worked by hand in the comments, not recomputed with the code's formula.

# ------------------------------------------------------------ evaluation
def test_unknown_labels_name_the_side_and_the_fix() -> None:
    msg = (r"^{}: label\(s\) \[.*'X'.*\] are not among classes \['A', 'B'\]; fix "
           r"classification\.classes or the labels\.$")
    with pytest.raises(ValueError, match=msg.format("y_true")):
        confusion_counts(["A", "X"], ["A", "B"], ["A", "B"])
    with pytest.raises(ValueError, match=msg.format("y_pred")):
        confusion_counts(["A", "B"], ["A", "X"], ["A", "B"])
    with pytest.raises(ValueError, match=r"^evaluate: no samples \(y_true is empty\)\.$"):
        evaluate([], [], ["A", "B"])


def test_labels_as_a_column_vector() -> None:
    # a (n, 1) label column (df[["label"]].to_numpy()) is read as n labels
    counts = confusion_counts(np.array([["A"], ["B"], ["B"]]), ["A", "B", "A"], ["A", "B"])
    assert counts.tolist() == [[1, 0], [1, 1]]


def test_evaluate_a_class_with_one_true_sample() -> None:
    # A: 1 true sample, predicted right; B: 2, one right; C: none (NaN row, recall None)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the 0/0 row of C is NaN without a warning
        res = evaluate(["A", "B", "B"], ["A", "B", "A"], ["A", "B", "C"])
    assert res["recall"] == {"A": 1.0, "B": 0.5, "C": None}
    assert res["confusion"][0].tolist() == [1.0, 0.0, 0.0]
    assert np.isnan(res["confusion"][2]).all()
    assert res["accuracy"] == pytest.approx(2 / 3)
    assert res["ber"] == pytest.approx(1.0 - (1.0 + 0.5) / 2)  # over the 2 present classes


def test_acc_ber_of_no_samples_is_nan_without_warnings() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        acc, ber = _acc_ber(np.zeros((2, 2), dtype=int))
        rate = ht_hr_confusion([[0, 0], [3, 1]], ["HT", "HR"])  # no true HT sample
    assert np.isnan(acc) and np.isnan(ber) and np.isnan(rate)
    # BER over the present classes only, whatever the memory behind the absent ones held
    for _ in range(20):
        junk = np.full((3, 2), 7.0)
        del junk
        _, ber = _acc_ber(np.array([[2, 0, 0], [0, 0, 0], [1, 0, 1]]))
        assert ber == pytest.approx(1.0 - (1.0 + 0.5) / 2)


def test_bootstrap_ci_percentiles_of_two_replicates() -> None:
    # subject A: 1 row, right; B: 3 rows, 1 right. A replicate of draws (A, A) has
    # accuracy 1, (A, B) or (B, A) 2/4, (B, B) 2/6.
    pred = pd.DataFrame({"subject": ["A", "B", "B", "B"], "y_true": ["x", "x", "x", "x"],
                         "y_pred": ["x", "x", "y", "y"]})
    draws = np.random.default_rng(3).integers(0, 2, size=(2, 2))  # the documented draws
    table = {0: 1.0, 1: 0.5, 2: 1.0 / 3.0}  # number of B draws -> accuracy
    a, b = sorted(table[int(d.sum())] for d in draws)
    res = bootstrap_ci(pred, 2, 3, level=0.5)
    # linear percentiles 25 and 75 of two values
    assert res["accuracy_low"] == pytest.approx(a + 0.25 * (b - a))
    assert res["accuracy_high"] == pytest.approx(a + 0.75 * (b - a))
    assert a < b  # the case separates the percentiles
    assert res["accuracy"] == pytest.approx(0.5)  # 2 of 4 rows
    with pytest.raises(ValueError, match=r"^bootstrap_ci: pred_df is empty\.$"):
        bootstrap_ci(pred.iloc[:0], 2, 3)


def test_mcnemar_boundaries() -> None:
    def case(b10: int, b01: int, both: int = 3):
        t = ["x"] * (b10 + b01 + both)
        a = ["x"] * b10 + ["y"] * b01 + ["x"] * both
        b = ["y"] * b10 + ["x"] * b01 + ["x"] * both
        return mcnemar_paired(t, a, b)

    # 25 discordant pairs: chi-square, (|10 - 15| - 1)^2 / 25 = 0.64 = 0.8^2;
    # p = 2 (1 - Phi(0.8)) = 0.4237
    r = case(15, 10)
    assert not r["exact"] and r["statistic"] == pytest.approx(0.64)
    assert r["pvalue"] == pytest.approx(0.42371, abs=1e-5)
    # 24: exact binomial; b01 == b10 != 0 is tested (statistic = min = 2, p capped at 1)
    r = case(2, 2)
    assert r["exact"] and r["statistic"] == 2.0 and r["pvalue"] == 1.0
    assert (r["b01"], r["b10"]) == (2, 2)
    # one discordant pair: statistic min(1, 0) = 0, p = 2 * 0.5 = 1
    r = case(1, 0)
    assert (r["b10"], r["b01"], r["statistic"], r["pvalue"]) == (1, 0, 0.0, 1.0)
    with pytest.raises(ValueError, match=r"must be 1-D arrays over the same test samples\.$"):
        mcnemar_paired(["x"], ["x", "y"], ["x"])
