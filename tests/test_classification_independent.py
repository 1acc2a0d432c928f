"""Hand-worked cases for the classification helpers: the claim rules at their boundaries,
classifier construction, MDI ranking, the bootstrap's level and the evaluation's edge cases."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from sklearn.ensemble import RandomForestClassifier

from hapsal.classification import claims
from hapsal.classification.evaluation import bootstrap_ci, evaluate, mcnemar_paired
from hapsal.classification.models import decimate, fit_predict, make_classifier
from hapsal.classification.selection import mdi_ranking


def test_claim_rules_at_their_boundaries():
    assert claims.LOSO_TOLERANCE_PCT == 5.0
    assert claims.HT_HR_MIN_CONFUSION == 0.10
    assert claims.beats(0.9, 0.8, 0.049, 0.05) is True
    assert claims.beats(0.9, 0.8, 0.05, 0.05) is False  # p must be below alpha
    assert claims.beats(0.8, 0.8, 0.001, 0.05) is False  # equal accuracy does not beat
    assert claims.beats(0.9, 0.8, 0.07, alpha=0.1) is True
    assert claims.loso_close(80.0, 85.0) is True and claims.loso_close(80.0, 75.0) is True
    assert claims.loso_close(80.0, 85.01) is False
    assert claims.top4_torque(["M_S_tau_x", "M_TE_tau_y", "M_NE_tau_z", "M_S_tau_yz",
                               "M_S_F_xy"]) is True
    assert claims.top4_torque(["M_S_tau_x", "M_S_F_xy", "M_S_tau_y", "M_S_tau_z"]) is False
    # >= max(10 %, 2 x WPB) for both force-only sets
    assert claims.force_sets_confuse({"FSB": 0.10, "FPB": 0.12, "WPB": 0.05}) is True
    assert claims.force_sets_confuse({"FSB": 0.099, "FPB": 0.5, "WPB": 0.01}) is False
    assert claims.force_sets_confuse({"FSB": 0.19, "FPB": 0.3, "WPB": 0.1}) is False
    assert claims.force_sets_confuse({"FSB": 0.2, "FPB": 0.2, "WPB": 0.1}) is True
    assert claims.PAIRS["plane > space"] == [("FPB", "FSB"), ("TPB", "TSB"), ("WPB", "WSB")]
    assert len(claims.PAIRS["wrench > single modality"]) == 4


def test_ht_hr_confusion_hand_worked():
    classes = ["HT", "CT", "HR", "CR"]
    counts = [[6, 1, 3, 0],   # HT -> HR 3/10
              [0, 5, 0, 0],
              [1, 0, 3, 0],   # HR -> HT 1/4
              [0, 0, 0, 2]]
    assert claims.ht_hr_confusion(counts, classes) == pytest.approx(0.5 * (0.3 + 0.25))
    # the class order is read from ``classes``, not assumed
    perm = [2, 1, 0, 3]
    c = np.asarray(counts)[np.ix_(perm, perm)]
    assert claims.ht_hr_confusion(c, [classes[i] for i in perm]) == pytest.approx(0.275)


def test_make_classifier_defaults_and_overrides():
    rf = make_classifier("RF", None, 3)
    assert isinstance(rf, RandomForestClassifier)
    p = rf.get_params()
    assert (p["n_estimators"], p["criterion"], p["max_depth"], p["n_jobs"],
            p["random_state"]) == (100, "entropy", None, 1, 3)
    rf2 = make_classifier("rf", {"n_estimators": 7, "random_state": 99}, 5)
    assert rf2.get_params()["n_estimators"] == 7 and rf2.get_params()["random_state"] == 5
    svm = make_classifier("svm", {"C": 2.0}, 1)
    assert [n for n, _ in svm.steps] == ["scaler", "svc"]
    sp = svm.named_steps["svc"].get_params()
    assert (sp["kernel"], sp["C"], sp["gamma"], sp["random_state"]) == ("rbf", 2.0, "scale", 1)
    mlp = make_classifier("mlp", {"hidden_layer_sizes": [8, 4]}, 2)
    mp = mlp.named_steps["mlp"].get_params()
    assert mp["hidden_layer_sizes"] == (8, 4) and mp["max_iter"] == 300
    assert make_classifier("mlp", None, 2).named_steps["mlp"].hidden_layer_sizes == (64, 32)
    with pytest.raises(ValueError, match=r"classification.svm: unknown parameter\(s\) \['trees'\]"):
        make_classifier("svm", {"trees": 3}, 0)
    with pytest.raises(ValueError, match=r"classifier kind 'knn' is unknown: use one of rf, svm"):
        make_classifier("knn", None, 0)


def test_mdi_ranking_hand_made_importances():
    class _Forest:
        feature_importances_ = np.array([0.1, 0.5, 0.1, 0.3])

    r = mdi_ranking(_Forest(), ["a", "b", "c", "d"])
    assert list(r.columns) == ["rank", "feature", "importance_pct"]
    assert list(r["feature"]) == ["b", "d", "a", "c"]  # ties keep the given order
    assert list(r["rank"]) == [1, 2, 3, 4]
    np.testing.assert_allclose(r["importance_pct"], [50.0, 30.0, 10.0, 10.0])

    class _Pipe:
        steps = [("scaler", object()), ("rf", _Forest())]

    assert list(mdi_ranking(_Pipe(), list("abcd"))["feature"]) == ["b", "d", "a", "c"]
    with pytest.raises(ValueError, match=r"4 importances but 3 feature names"):
        mdi_ranking(_Forest(), ["a", "b", "c"])

    class _Zero:
        feature_importances_ = np.zeros(2)

    with pytest.raises(ValueError, match="all importances are zero"):
        mdi_ranking(_Zero(), ["a", "b"])
    with pytest.raises(ValueError, match=r"mdi_ranking: object has no fitted random forest"):
        mdi_ranking(object(), ["a"])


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


def test_fit_predict_errors_and_decimate_rates():
    df = pd.DataFrame({"subject": ["S"] * 4, "trial": ["T"] * 4, "f": [0.0, 1, 2, 3],
                       "label": ["A", "A", "B", "B"]})
    with pytest.raises(ValueError, match=r"empty train \(0\) or test \(4\)"):
        fit_predict(make_classifier("rf", {"n_estimators": 2}, 0), df.iloc[:0], df, ["f"])
    with pytest.raises(ValueError, match=r"training set: missing column\(s\) \['g'\]"):
        fit_predict(make_classifier("rf", {"n_estimators": 2}, 0), df, df, ["g"])
    # per-row source rates: a 100 Hz trial next to a 50 Hz trial, both thinned to 50 Hz
    two = pd.DataFrame({"subject": ["S"] * 8, "trial": ["T1"] * 4 + ["T2"] * 4,
                        "x": range(8)})
    out = decimate(two, [100.0] * 4 + [50.0] * 4, 50)
    assert list(out["x"]) == [0, 2, 4, 5, 6, 7]
    with pytest.raises(ValueError, match=r"subject S trial T2 was recorded at 50 Hz"):
        decimate(two, [100.0] * 4 + [50.0] * 4, 100)
    with pytest.raises(ValueError, match=r"4 source rates for 8 rows"):
        decimate(two, [100.0] * 4, 50)
    with pytest.raises(ValueError, match="rates must be positive"):
        decimate(two, 100.0, 0)
    assert list(decimate(two, 100.0, 25)["x"]) == [0, 4]  # every 4th row of each trial
