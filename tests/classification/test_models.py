"""Decimation restarts at the first row of every (subject, trial) (Section 2.4.2).

Each trial is thinned on its own grid ``k / rate_hz`` from its own first sample, so the
kept rows of a trial never depend on how many rows the trials before it had. The fixtures
pool several subjects with several trials each, of lengths that are not multiples of the
decimation factor, and the same trial name in two subjects; the kept rows are worked out by
hand from the grid (first sample at or after ``k / rate_hz``: index ``ceil(k * ratio)``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from classification_data import (
    CLASSES,
    Spy,
    feature_dataset,
    leak_dataset,
    planted,
    rate_trial,
    two_class_table,
)
from sklearn.ensemble import RandomForestClassifier

from hapsal.classification import models
from hapsal.classification.evaluation import evaluate
from hapsal.classification.models import (
    _stride_fraction,
    decimate,
    estimator_params,
    fit_predict,
    loso_predictions,
    loso_split,
    make_classifier,
    split_trial_ids,
    split_trials,
)
from hapsal.classification.stage import build_dataset
from hapsal.config_models import typed


def _pool(lengths: dict[tuple[str, str], int], rate: float) -> pd.DataFrame:
    """Rows of each (subject, trial) in the given order; ``i`` = position in its trial."""
    parts = [pd.DataFrame({"subject": s, "trial": t, "i": np.arange(n), "time": np.arange(n) / rate,
                           "label": "HT"}) for (s, t), n in lengths.items()]
    return pd.concat(parts, ignore_index=True)


def _kept(df: pd.DataFrame) -> dict[tuple[str, str], list[int]]:
    return {k: g["i"].tolist() for k, g in df.groupby(["subject", "trial"], sort=False)}


LENGTHS = {("S01", "T01"): 7, ("S01", "T02"): 5, ("S02", "T01"): 4, ("S02", "T02"): 8}


def test_integer_factor_keeps_every_third_row_from_each_trials_first_row():
    df = _pool(LENGTHS, 75.0)
    out = decimate(df, 75.0, 25.0)  # factor 3
    # Lengths 7, 5, 4, 8 -> 3, 2, 2, 3 rows; a counter running across trials would keep
    # pooled rows 0, 3, 6, 9, ... i.e. S01/T02 rows 2 and S02/T01 row 2, 5 ...
    assert _kept(out) == {("S01", "T01"): [0, 3, 6], ("S01", "T02"): [0, 3],
                          ("S02", "T01"): [0, 3], ("S02", "T02"): [0, 3, 6]}
    # The kept rows are the original rows (index and values untouched).
    np.testing.assert_array_equal(out.index, [0, 3, 6, 7, 10, 12, 15, 16, 19, 22])


def test_non_integer_ratio_restarts_its_grid_in_every_trial():
    lengths = {("S01", "T01"): 7, ("S01", "T02"): 4, ("S02", "T01"): 11}
    out = decimate(_pool(lengths, 120.0), 120.0, 50.0)  # ratio 2.4: ceil(2.4 k) = 0, 3, 5, 8, 10
    assert _kept(out) == {("S01", "T01"): [0, 3, 5], ("S01", "T02"): [0, 3],
                          ("S02", "T01"): [0, 3, 5, 8, 10]}


def test_interleaved_rows_of_one_subjects_trials_are_counted_per_trial():
    # Rows of T01 and T02 alternate (a pooled table sorted by time only): positions are
    # still counted within each trial, in row order.
    df = _pool({("S01", "T01"): 5, ("S01", "T02"): 5}, 75.0)
    df = df.iloc[[0, 5, 1, 6, 2, 7, 3, 8, 4, 9]]
    out = decimate(df, 75.0, 25.0)
    assert _kept(out) == {("S01", "T01"): [0, 3], ("S01", "T02"): [0, 3]}


def test_build_dataset_thins_each_trial_from_its_own_rate_and_first_row():
    a = _pool({("S01", "T01"): 7, ("S01", "T02"): 7}, 75.0)
    a.loc[a["trial"] == "T02", "time"] = np.arange(7) / 120.0
    # the same trial name in another subject's table, recorded at another rate: each table's
    # rates belong to its own rows
    b = _pool({("S02", "T01"): 11}, 120.0)
    out = build_dataset([(a, {"T01": 75.0, "T02": 120.0}), (b, {"T01": 120.0})], 25.0)
    # 75 -> 25 Hz: every 3rd row; 120 -> 25 Hz: ratio 4.8, ceil(4.8 k) = 0, 5, 10, ...
    assert _kept(out) == {("S01", "T01"): [0, 3, 6], ("S01", "T02"): [0, 5],
                          ("S02", "T01"): [0, 5, 10]}


def test_loso_predictions_come_from_models_that_never_saw_the_subject():
    """Leave-one-subject-out (Section 2.4.2): each subject is predicted by a model fitted on
    the other subjects only. A fully grown tree memorises its training rows (continuous
    features, no ties), so a fold that also trained on the held-out subject would predict
    it perfectly; the reference is an independent fit per fold on the other subjects."""
    from sklearn.tree import DecisionTreeClassifier

    from hapsal.classification.models import loso_predictions

    rng = np.random.default_rng(11)
    n = 30
    df = pd.concat([pd.DataFrame({"subject": s, "trial": t, "time": np.arange(n) / 25.0,
                                  "label": rng.choice(["HT", "HR"], n),
                                  "a": rng.normal(size=n), "b": rng.normal(size=n)})
                    for s in ("S01", "S02", "S03") for t in ("T01", "T02")],
                   ignore_index=True)
    pred = loso_predictions(df, ["a", "b"], lambda: DecisionTreeClassifier(random_state=0))
    assert pred["subject"].tolist() == df["subject"].tolist()  # subject order, all rows once
    for s in ("S01", "S02", "S03"):
        ref = DecisionTreeClassifier(random_state=0).fit(
            df.loc[df["subject"] != s, ["a", "b"]].to_numpy(),
            df.loc[df["subject"] != s, "label"].to_numpy())
        expect = ref.predict(df.loc[df["subject"] == s, ["a", "b"]].to_numpy())
        np.testing.assert_array_equal(pred.loc[pred["subject"] == s, "y_pred"], expect)
    # random labels: a model that never saw the subject is far from perfect on it
    assert (pred["y_pred"] == pred["y_true"]).mean() < 0.75



# ------------------------------------------------------------------------------------------
# Tests of the classification toolkit (Sections 2.4.2, 2.5).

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


def test_rf_is_deterministic_for_a_seed():
    df = feature_dataset(n_subj=2, n=10)
    train, test = split_trials(df, ["T03", "T06", "T09", "T12"])
    feats = ["f_noise", "f_weak"]
    p1 = fit_predict(make_classifier("rf", {"n_estimators": 10}, 7), train, test, feats)
    p2 = fit_predict(make_classifier("rf", {"n_estimators": 10}, 7), train, test, feats)
    np.testing.assert_array_equal(p1, p2)


def test_split_trials_default_protocol():
    df = feature_dataset(n=2)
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
    df = feature_dataset(n=2)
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
    with pytest.raises(ValueError, match="never upsampled"):  # non-integer ratios: see above
        decimate(df, 125, 250)


def test_decimate_interleaved_groups():
    df = pd.DataFrame({"subject": ["A", "B"] * 4, "trial": ["T01"] * 8, "x": range(8)})
    out = decimate(df, 100, 50)  # k = 2 within each subject's own rows
    assert list(out["x"]) == [0, 1, 4, 5]


def test_loso_predictions_cover_every_subject():
    df = feature_dataset(n_subj=3, n=5)
    pred = loso_predictions(df, ["f_good"], lambda: make_classifier("rf", {"n_estimators": 5},
                                                                    0))
    assert len(pred) == len(df)
    assert sorted(pred["subject"].unique()) == ["S00", "S01", "S02"]
    assert evaluate(pred["y_true"], pred["y_pred"], CLASSES)["accuracy"] > 0.9


def test_config_section_is_valid_and_usable():
    from pathlib import Path

    import jsonschema
    import yaml

    root = Path(__file__).resolve().parents[2]
    cfg = yaml.safe_load((root / "config/sections/classification.yaml").read_text())
    schema = yaml.safe_load(
        (root / "workflow/schemas/sections/classification.schema.yaml").read_text()
    )
    jsonschema.validate(cfg, schema)
    cls = cfg["classification"]
    typed_cls = typed("classification", cls)  # what the train-eval stage takes
    assert typed_cls.hhi.classes == CLASSES
    for kind in cls["models"]:
        params = estimator_params(getattr(typed_cls.models, kind))
        assert params == cls["models"][kind]  # the configured keys, MISSING ones left out
        make_classifier(kind, params, typed_cls.seed)  # every configured parameter is accepted
    rf = make_classifier("rf", estimator_params(typed_cls.models.rf), typed_cls.seed)
    assert (rf.n_estimators, rf.criterion, rf.max_depth) == (100, "entropy", None)
    hhi_trials = [f"T{i:02d}" for i in range(1, 13)]
    assert split_trial_ids(hhi_trials, typed_cls.hhi.test_trials)[1] == [
        "T04", "T08", "T10", "T11"]
    hri_trials = [f"T{i:02d}" for i in range(1, 33)]
    assert len(split_trial_ids(hri_trials, typed_cls.hri.test_trials)[1]) == 8
    df = pd.DataFrame({"subject": "A", "trial": "T01", "x": range(250)})
    # 10 Hz from 1 kHz: rows 0, 100, 200; the pHRI forest's 25 Hz from 125 Hz: every 5th
    assert decimate(df, 1000, typed_cls.hhi.rate_hz)["x"].tolist() == [0, 100, 200]
    assert decimate(df, 125, typed_cls.hri.rate_hz)["x"].tolist() == list(range(0, 250, 5))
    rs = typed_cls.hhi.repeated_splits
    assert rs.n_test_trials == 4 and rs.scheme == "one_repetition" and rs.k >= 1
    assert typed_cls.hhi.rate_hz in typed_cls.hhi.rate_sensitivity_hz
    bad = {"classification": {**cls, "models": {**cls["models"], "rf": {"n_estimators": 0}}}}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)



# ------------------------------------------------------------------------------------------
# Hand-worked cases for the classification helpers: the claim rules at their boundaries,
# classifier construction, MDI ranking, the bootstrap's level and the evaluation's edge cases.

def test_estimator_params_of_a_typed_model_do_not_depend_on_the_key_order():
    """The keyword arguments of ``classification.models.rf`` (declared fields and extra
    keys alike) give the same estimator whatever order the config lists them in."""
    given = {"max_train_samples": 50, "n_jobs": 1, "n_estimators": 7, "max_features": 0.5}
    one = typed("classification", {"models": {"rf": given}}).models.rf
    other = typed("classification",
                  {"models": {"rf": dict(reversed(given.items()))}}).models.rf
    assert estimator_params(one) == estimator_params(other) == given  # no MISSING fields
    assert list(one.as_dict()) == list(given)  # the record keeps the config's order
    fitted = []
    for spec in (one, other):
        params = estimator_params(spec)
        assert params.pop("max_train_samples") == 50  # the stage's, not sklearn's
        fitted.append(make_classifier("rf", params, 3).get_params())
    assert fitted[0] == fitted[1]
    assert (fitted[0]["n_estimators"], fitted[0]["max_features"], fitted[0]["criterion"]) == (
        7, 0.5, "entropy")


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



# ------------------------------------------------------------------------------------------
# Hand-worked cases for hapsal.classification found by mutation testing (issue 14, point 6).
#
# Each test pins a value, a text or an order that the other classification tests left free:
# the twin-sensitivity summary and variant table, the stage functions (dataset, row cap,
# comparison), the split guards and their error texts, the claim rules at their boundaries.
# Expected values are worked by hand in the comments, not recomputed with the code's formula.

def _trials_df(n_subj: int = 2, trials=("T1", "T2", "T3", "T4")) -> pd.DataFrame:
    rows = [(f"S{s}", t, i) for s in range(n_subj) for t in trials for i in range(2)]
    return pd.DataFrame(rows, columns=["subject", "trial", "i"])


# ------------------------------------------------------------ models: classifiers, splits
def test_unknown_classifier_parameters_name_the_kind() -> None:
    for kind in ("rf", "mlp", "svm"):
        with pytest.raises(ValueError, match=rf"^classification\.{kind}: unknown "
                                             r"parameter\(s\) \['bogus'\]"):
            make_classifier(kind, {"bogus": 1}, 0)
    assert list(make_classifier("mlp", None, 0).named_steps) == ["scaler", "mlp"]
    assert list(make_classifier("svm", None, 0).named_steps) == ["scaler", "svc"]


def test_split_trial_ids_every_second_and_errors() -> None:
    assert split_trial_ids(["T1", "T2", "T3", "T4"], test_every=2) == (["T1", "T3"],
                                                                       ["T2", "T4"])
    train, test = split_trials(_trials_df(), test_every=2)  # test_every reaches the split
    assert sorted(set(test["trial"])) == ["T2", "T4"] and len(train) == len(test) == 8
    with pytest.raises(ValueError, match=r"^classification\.test_every=1: must be an integer "
                                         r">= 2\.$"):
        split_trial_ids(["T1", "T2"], test_every=1)
    with pytest.raises(ValueError, match=r"^split_trial_ids: give test_trials or "
                                         r"test_every\.$"):
        split_trial_ids(["T1", "T2"])
    with pytest.raises(ValueError, match=r"^trial split: train=\[\], test=\['T1', 'T2'\]; "
                                         r"both must be non-empty — check "
                                         r"classification\.test_trials\.$"):
        split_trial_ids(["T1", "T2"], ["T1", "T2"])


def test_split_and_loso_column_and_subject_errors() -> None:
    df = _trials_df()
    with pytest.raises(ValueError, match=r"^split_trials: missing column\(s\) \['trial'\]; "
                                         r"the dataset needs \['subject', 'trial'\]\.$"):
        split_trials(df.drop(columns="trial"), ["T1"])
    with pytest.raises(ValueError, match=r"^loso_split: missing column\(s\) \['subject'\]"):
        loso_split(df.drop(columns="subject"), "S0")
    with pytest.raises(ValueError, match=r"^loso_split: the dataset has a single subject; "
                                         r"L1O needs >= 2\.$"):
        loso_split(df[df["subject"] == "S0"], "S0")


def test_stride_fraction_of_large_and_non_integer_ratios() -> None:
    # 20 kHz -> 1 Hz: an integer ratio above the 10 000 denominator limit stays exact
    assert _stride_fraction(20000.0, 1.0) == (1, 20000)
    assert _stride_fraction(20000.01, 1.0) == (1, 20000)  # within 1e-6 * k of 20000
    # 1 / 10001.5 is not near an integer ratio: the nearest fraction with q <= 10 000
    assert _stride_fraction(10001.5, 1.0) == (1, 10000)


def test_decimate_rate_checks() -> None:
    df = _trials_df(1, ("T1",)).assign(i=[0, 1])
    msg = r"^decimate: rates must be positive \(source=\[  0\. 100\.\] Hz, target=50\.0 Hz\)\.$"
    with pytest.raises(ValueError, match=msg):
        decimate(df, [0.0, 100.0], 50.0)
    # slow rates (below 1 Hz) are fine: 0.5 Hz -> 0.25 Hz keeps every other row
    four = _trials_df(1, ("T1",))
    four = pd.concat([four, four], ignore_index=True)
    assert decimate(four, 0.5, 0.25).index.tolist() == [0, 2]
    with pytest.raises(ValueError, match=r"^decimate: missing column\(s\) \['subject'\]; the "
                                         r"dataset needs \['subject', 'trial'\]\.$"):
        decimate(df.drop(columns="subject"), 100.0, 50.0)


def test_fit_predict_errors_and_a_single_test_row() -> None:
    df = two_class_table()
    model = make_classifier("rf", {"n_estimators": 3}, 0)
    with pytest.raises(ValueError, match=r"^test set: missing column\(s\) \['b'\]; the dataset "
                                         r"needs \['a', 'b'\]\.$"):
        fit_predict(model, df.assign(b=1.0), df, ["a", "b"], "y")
    one = fit_predict(model, df, df.iloc[1:2], ["a"], "y")  # one test row is a test set
    assert one.tolist() == ["P"]


def test_loso_predictions_columns_label_and_index() -> None:
    df = two_class_table()

    def make():
        return make_classifier("rf", {"n_estimators": 3}, 0)

    out = loso_predictions(df, ["a"], make, label="y")
    assert list(out.columns) == ["subject", "trial", "time", "y_true", "y_pred"]
    assert out.index.tolist() == list(range(16))
    assert out["trial"].tolist() == ["T1"] * 4 + ["T2"] * 4 + ["T1"] * 4 + ["T2"] * 4
    assert out["time"].tolist() == [0.0, 0.01, 0.02, 0.03] * 4
    assert (out["y_pred"] == out["y_true"]).all()  # a = 1 exactly for P
    no_time = loso_predictions(two_class_table(with_time=False), ["a"], make, label="y")
    assert list(no_time.columns) == ["subject", "trial", "y_true", "y_pred"]
    with pytest.raises(ValueError, match=r"^loso_predictions: missing column\(s\) \['label'\]; "
                                         r"the dataset needs \['subject', 'trial', "
                                         r"'label'\]\.$"):
        loso_predictions(df, ["a"], make)



# ------------------------------------------------------------------------------------------
# Decimation to the classification rate for any recording rate (models.decimate, dataset).
#
# Trials keep their recorded rate through torque and features; the dataset stage thins each
# trial from its own rate to ``classification.hhi.rate_hz``. A non-integer ratio keeps the
# first row at or after each target-grid point k / rate_hz (no filtering, no upsampling).

def test_non_integer_ratio_keeps_the_first_row_after_each_grid_point():
    df = rate_trial("A", 1200, 120.0)  # 10 s at 120 Hz -> 50 Hz: ratio 2.4
    out = decimate(df, 120.0, 50.0)
    assert list(out["x"][:8]) == [0, 3, 5, 8, 10, 12, 15, 17]
    assert len(out) == 500  # 50 Hz x 10 s exactly
    grid = np.arange(500) / 50.0
    kept_t = out["time"].to_numpy()
    # The first sample at or after each grid time, i.e. less than one 120 Hz period late.
    np.testing.assert_array_equal(out.index.to_numpy(), np.ceil(grid * 120.0 - 1e-9))
    assert ((kept_t - grid) >= -1e-12).all() and ((kept_t - grid) < 1 / 120.0).all()
    # An integer ratio is every k-th row, as before (k = 20 for 1 kHz -> 50 Hz).
    one_k = rate_trial("B", 1000, 1000.0)
    assert list(decimate(one_k, 1000.0, 50.0).index) == list(range(0, 1000, 20))
    # Float noise around an integer ratio does not turn it fractional.
    assert list(decimate(one_k, 1000.0000001, 50.0).index) == list(range(0, 1000, 20))


def test_mixed_rates_decimate_each_trial_from_its_own_rate():
    a = rate_trial("A", 1000, 1000.0)       # 1 s at 1 kHz (simulated)
    b = rate_trial("R", 240, 120.0)         # 2 s at 120 Hz (recorded)
    df = pd.concat([a, b], ignore_index=True)
    rates = np.r_[np.full(1000, 1000.0), np.full(240, 120.0)]
    out = decimate(df, rates, 50.0)
    counts = out.groupby("subject").size()
    assert counts["A"] == 50 and counts["R"] == 100  # 50 Hz x 1 s and 50 Hz x 2 s
    # One source rate for all would thin the 120 Hz subject 20-fold (6 Hz): the old bug.
    assert decimate(df, 1000.0, 50.0).groupby("subject").size()["R"] == 12
    assert decimate(df, rates, None) is df
    with pytest.raises(ValueError, match=r"subject R trial T01 was recorded at 120 Hz, below "
                       r"it .*set rate_hz to at most 120 Hz or null"):
        decimate(df, rates, 200.0)
    with pytest.raises(ValueError, match="1240 rows"):
        decimate(df, rates[:10], 50.0)



# ------------------------------------------------------------------------------------------
# No-leakage guard on every split (issue 14): no subject/trial on both sides, and
# n_train + n_test == n_total.
#
# Leaks are planted two ways: as bad inputs, and as a one-line bug compiled into a copy of the
# library function (the way a plausible edit would introduce it). ``accuracy > 0.9`` cannot
# see a leak; these tests do, and a spy estimator checks independently of the guard that no
# fitted row is ever predicted.

def test_trial_split_is_disjoint_by_trial_and_complete():
    df = leak_dataset()
    train, test = models.split_trials(df, ["T02", "T04"])
    assert set(train["trial"]) == {"T01", "T03"} and set(test["trial"]) == {"T02", "T04"}
    assert len(train) == len(test) == 18 and len(train) + len(test) == len(df)
    leaky = planted(models.split_trials, "df.loc[~is_test], df.loc[is_test]",
                    "df, df.loc[is_test]")
    with pytest.raises(ValueError, match="trial split: 2 unit"):
        leaky(df, ["T02", "T04"])
    lossy = planted(models.split_trials, "df.loc[~is_test], df.loc[is_test]",
                    "df.loc[~is_test].iloc[1:], df.loc[is_test]")
    with pytest.raises(ValueError, match=r"n_train \(17\) \+ n_test \(18\) != 36"):
        lossy(df, ["T02", "T04"])


def test_trial_ids_split_guard():
    leaky = planted(models.split_trial_ids, "train = [t for t in ids if t not in set(test)]",
                    "train = list(ids)")
    with pytest.raises(ValueError, match=r"trial split \(trial ids\): 1 unit.*T03"):
        leaky(["T01", "T02", "T03"], ["T03"])


def test_loso_split_guard():
    df = leak_dataset()
    train, test = models.loso_split(df, "S01")
    assert set(test["subject"]) == {"S01"} and len(train) == 24 and len(test) == 12
    leaky = planted(models.loso_split, "df.loc[~is_test], df.loc[is_test]",
                    "df, df.loc[is_test]")
    with pytest.raises(ValueError, match=r"L1O split \(held out S01\): 1 unit.*S01"):
        leaky(df, "S01")


def test_loso_predictions_never_predict_a_fitted_row(monkeypatch):
    df = leak_dataset()
    Spy.fitted.clear()
    Spy.leaked.clear()
    pred = models.loso_predictions(df, ["f"], Spy)
    assert len(pred) == len(df) and len(Spy.fitted) == 3
    assert Spy.leaked == [0, 0, 0]  # independent of the guard
    assert [len(s) for s in Spy.fitted] == [24, 24, 24]
    # a leaky fold (training on everything) is caught inside loso_predictions
    monkeypatch.setattr(models, "loso_split",
                        lambda d, s: (d, d[d["subject"].astype(str) == s]))
    with pytest.raises(ValueError, match=r"L1O fold S00: 1 unit"):
        models.loso_predictions(df, ["f"], Spy)


def test_loso_predictions_lost_rows_are_an_error(monkeypatch):
    df = leak_dataset()
    real = models.loso_split
    monkeypatch.setattr(models, "loso_split", lambda d, s: real(d.iloc[1:], s))
    with pytest.raises(ValueError, match=r"L1O fold S00: n_train \(24\) \+ n_test \(11\) != 36"):
        models.loso_predictions(df, ["f"], Spy)
