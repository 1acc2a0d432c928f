"""Tests of the classification toolkit (Sections 2.4.2, 2.5)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from sklearn.ensemble import RandomForestClassifier
from sklearn.metrics import balanced_accuracy_score
from sklearn.pipeline import Pipeline

from hapsal.classification.evaluation import (
    bootstrap_ci,
    confusion_counts,
    evaluate,
    mcnemar_paired,
)
from hapsal.classification.models import (
    decimate,
    fit_predict,
    loso_predictions,
    loso_split,
    make_classifier,
    split_trial_ids,
    split_trials,
)
from hapsal.classification.selection import forward_selection, mdi_ranking

CLASSES = ["HT", "CT", "HR", "CR"]


# ---------------------------------------------------------------- evaluate


def _hand_case():
    y_true = ["HT"] * 4 + ["CT"] * 4 + ["HR"] * 2
    y_pred = ["HT", "HT", "HT", "CT", "CT", "CT", "HT", "HT", "HR", "CR"]
    return y_true, y_pred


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


# ---------------------------------------------------------------- bootstrap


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


# ---------------------------------------------------------------- McNemar


def _paired(n_both: int, b10: int, b01: int, n_none: int):
    y = np.array(["HT"] * (n_both + b10 + b01 + n_none))
    a = np.array(["HT"] * (n_both + b10) + ["CT"] * (b01 + n_none))
    b = np.array(["HT"] * n_both + ["CT"] * b10 + ["HT"] * b01 + ["CT"] * n_none)
    return y, a, b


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


# ---------------------------------------------------------------- models


def test_make_classifier_configurations():
    rf = make_classifier("rf", {"n_jobs": 1}, seed=3)
    assert isinstance(rf, RandomForestClassifier)
    p = rf.get_params()
    assert (p["n_estimators"], p["criterion"], p["max_depth"], p["random_state"]) == (
        100, "entropy", None, 3)
    svm = make_classifier("svm", {"C": 10.0, "gamma": 0.1}, seed=3)
    assert [name for name, _ in svm.steps] == ["scaler", "svc"]
    assert svm.named_steps["svc"].kernel == "rbf" and svm.named_steps["svc"].C == 10.0
    mlp = make_classifier("mlp", {"hidden_layer_sizes": [64, 32], "max_iter": 50}, seed=4)
    assert mlp.named_steps["mlp"].hidden_layer_sizes == (64, 32)
    assert mlp.named_steps["mlp"].random_state == 4
    with pytest.raises(ValueError, match="unknown"):
        make_classifier("knn", {}, seed=0)
    with pytest.raises(ValueError, match="unknown parameter"):
        make_classifier("rf", {"n_trees": 5}, seed=0)


def _dataset(n_subj: int = 3, n_trials: int = 12, n: int = 30, seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for s in range(n_subj):
        for t in range(1, n_trials + 1):
            label = CLASSES[(t - 1) % 4]
            k = CLASSES.index(label)
            for i in range(n):
                rows.append({"subject": f"S{s:02d}", "trial": f"T{t:02d}", "time": i / 1000,
                             "label": label, "f_good": k + 0.1 * rng.normal(),
                             "f_noise": rng.normal(), "f_weak": 0.3 * k + rng.normal()})
    return pd.DataFrame(rows)


def test_rf_is_deterministic_for_a_seed():
    df = _dataset(n_subj=2, n=10)
    train, test = split_trials(df, ["T03", "T06", "T09", "T12"])
    feats = ["f_noise", "f_weak"]
    p1 = fit_predict(make_classifier("rf", {"n_estimators": 10}, 7), train, test, feats)
    p2 = fit_predict(make_classifier("rf", {"n_estimators": 10}, 7), train, test, feats)
    np.testing.assert_array_equal(p1, p2)


def test_split_trials_default_protocol():
    df = _dataset(n=2)
    train, test = split_trials(df, ["T03", "T06", "T09", "T12"])
    assert sorted(test["trial"].unique()) == ["T03", "T06", "T09", "T12"]
    assert len(train["trial"].unique()) == 8 and len(train) + len(test) == len(df)
    assert set(test["subject"]) == set(df["subject"])  # all subjects in both parts
    assert split_trial_ids([f"T{i:02d}" for i in range(1, 13)], test_every=3)[1] == [
        "T03", "T06", "T09", "T12"]
    tr, te = split_trial_ids([f"T{i:02d}" for i in range(1, 33)], test_every=4)
    assert (len(tr), len(te)) == (24, 8)  # pHRI protocol, Section 3.2.1.3
    # an integer test_trials means "every k-th trial"
    _, test_int = split_trials(df, 3)
    assert sorted(test_int["trial"].unique()) == ["T03", "T06", "T09", "T12"]
    with pytest.raises(ValueError, match="not among"):
        split_trials(df, ["T13"])
    with pytest.raises(ValueError, match="test_trials or test_every"):
        split_trials(df, None)


def test_loso_split():
    df = _dataset(n=2)
    train, test = loso_split(df, "S01")
    assert set(test["subject"]) == {"S01"} and "S01" not in set(train["subject"])
    assert len(train) + len(test) == len(df)
    with pytest.raises(ValueError, match="not in the dataset"):
        loso_split(df, "S99")


def test_decimate_keeps_every_kth_row_per_trial():
    df = pd.DataFrame({
        "subject": ["A"] * 45 + ["B"] * 45,
        "trial": ["T01"] * 45 + ["T01"] * 45,
        "time": np.tile(np.arange(45) / 1000.0, 2),
    })
    out = decimate(df, 1000, 50)  # k = 20 -> rows 0, 20, 40 of each trial
    assert len(out) == 6
    np.testing.assert_allclose(out["time"].to_numpy(), [0, 0.02, 0.04] * 2)
    assert list(out.index) == [0, 20, 40, 45, 65, 85]
    assert decimate(df, 1000, None) is df
    assert decimate(df, 125, 125) is df
    with pytest.raises(ValueError, match="never upsampled"):  # non-integer: tests/test_decimate.py
        decimate(df, 125, 250)


def test_decimate_interleaved_groups():
    df = pd.DataFrame({"subject": ["A", "B"] * 4, "trial": ["T01"] * 8, "x": range(8)})
    out = decimate(df, 100, 50)  # k = 2 within each subject's own rows
    assert list(out["x"]) == [0, 1, 4, 5]


def test_loso_predictions_cover_every_subject():
    df = _dataset(n_subj=3, n=5)
    pred = loso_predictions(df, ["f_good"], lambda: make_classifier("rf", {"n_estimators": 5},
                                                                    0))
    assert len(pred) == len(df)
    assert sorted(pred["subject"].unique()) == ["S00", "S01", "S02"]
    assert evaluate(pred["y_true"], pred["y_pred"], CLASSES)["accuracy"] > 0.9


# ---------------------------------------------------------------- selection


def test_mdi_ranking_sums_to_100_and_finds_informative_feature():
    df = _dataset(n_subj=2, n=20)
    feats = ["f_noise", "f_good", "f_weak"]
    rf = make_classifier("rf", {"n_estimators": 20}, seed=1)
    rf.fit(df[feats].to_numpy(), df["label"].to_numpy())
    rank = mdi_ranking(rf, feats)
    assert list(rank.columns) == ["rank", "feature", "importance_pct"]
    assert rank["importance_pct"].sum() == pytest.approx(100.0)
    assert list(rank["rank"]) == [1, 2, 3]
    assert rank["feature"].iloc[0] == "f_good"
    assert rank["importance_pct"].is_monotonic_decreasing
    # a pipeline is searched for its forest step
    from sklearn.preprocessing import StandardScaler

    pipe = Pipeline([("scaler", StandardScaler()), ("rf", make_classifier("rf", {}, 1))])
    pipe.fit(df[feats].to_numpy(), df["label"].to_numpy())
    assert mdi_ranking(pipe, feats)["importance_pct"].sum() == pytest.approx(100.0)
    svm = make_classifier("svm", {}, 0).fit(df[feats].to_numpy(), df["label"].to_numpy())
    with pytest.raises(ValueError, match="no fitted random forest"):
        mdi_ranking(svm, feats)
    with pytest.raises(ValueError, match="importances"):
        mdi_ranking(rf, feats[:2])


def test_forward_selection_adds_in_rank_order():
    df = _dataset(n_subj=2, n=10)
    train, test = split_trials(df, ["T03", "T06", "T09", "T12"])
    ranked = ["f_good", "f_weak", "f_noise"]
    res = forward_selection(train, test, ranked, CLASSES,
                            lambda: make_classifier("rf", {"n_estimators": 10}, 0))
    assert list(res["n_features"]) == [1, 2, 3]
    assert list(res["feature_added"]) == ranked
    assert res["features"].iloc[1] == "f_good;f_weak"
    assert res["accuracy"].iloc[0] > 0.95  # the informative feature alone separates classes
    assert np.allclose(res["accuracy"] + res["ber"], 1.0)  # balanced test set
    res2 = forward_selection(train, test, ranked, CLASSES,
                             lambda: make_classifier("rf", {"n_estimators": 10}, 0),
                             max_features=2)
    assert len(res2) == 2


# ---------------------------------------------------------------- config section


def test_config_section_is_valid_and_usable():
    from pathlib import Path

    import jsonschema
    import yaml

    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((root / "config/sections/classification.yaml").read_text())
    schema = yaml.safe_load(
        (root / "workflow/schemas/sections/classification.schema.yaml").read_text()
    )
    jsonschema.validate(cfg, schema)
    cls = cfg["classification"]
    assert cls["hhi"]["classes"] == CLASSES
    for kind, params in cls["models"].items():
        make_classifier(kind, params, cls["seed"])  # every configured parameter is accepted
    rf = make_classifier("rf", cls["models"]["rf"], cls["seed"])
    assert (rf.n_estimators, rf.criterion, rf.max_depth) == (100, "entropy", None)
    hhi_trials = [f"T{i:02d}" for i in range(1, 13)]
    assert split_trial_ids(hhi_trials, cls["hhi"]["test_trials"])[1] == [
        "T04", "T08", "T10", "T11"]
    hri_trials = [f"T{i:02d}" for i in range(1, 33)]
    assert len(split_trial_ids(hri_trials, cls["hri"]["test_trials"])[1]) == 8
    df = pd.DataFrame({"subject": "A", "trial": "T01", "x": range(100)})
    assert len(decimate(df, 1000, cls["hhi"]["rate_hz"])) == 3  # 25 Hz: rows 0, 40, 80
    rs = cls["hhi"]["repeated_splits"]
    assert rs["n_test_trials"] == 4 and rs["scheme"] == "one_repetition" and rs["k"] >= 1
    assert cls["hhi"]["rate_hz"] in cls["hhi"]["rate_sensitivity_hz"]
    bad = {"classification": {**cls, "models": {**cls["models"], "rf": {"n_estimators": 0}}}}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)
