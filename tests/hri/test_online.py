"""Tests of ``hapsal.hri.online`` (src/hapsal/hri/online.py), by behaviour."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from forest_data import ScriptedModel, synthetic_forest
from sklearn.ensemble import RandomForestClassifier
from sklearn.linear_model import LogisticRegression
from twin_data import hri_config

from hapsal import protocol
from hapsal.features.sets import plane_based_names
from hapsal.hri.online import FastForest, NumpyForest, OnlineClassifier, label_code, to_onnx_bytes

# ------------------------------------------------------------------------------------------
# Chapter 3 controller pieces: admittance (3.1), APF (3.2), target estimation, voting,
# online forest, task metrics.

# ------------------------------------------------------------------ online forest
@pytest.fixture(scope="module")
def forest():
    return synthetic_forest(900, 600, 50, n_trees=100)  # unseen rows plus training rows


def test_numpy_forest_equals_sklearn_exactly(forest):
    rf, X = forest
    nf = NumpyForest(rf)
    np.testing.assert_array_equal(nf.predict(X), rf.predict(X))
    P = np.array([nf.predict_proba_one(x) for x in X[:60]])
    np.testing.assert_array_equal(P, rf.predict_proba(X[:60]))


def test_fast_forest_equals_sklearn(forest):
    rf, X = forest
    ff = FastForest(rf)
    np.testing.assert_array_equal(ff.predict(X), rf.predict(X))
    assert [ff.predict_one(x) for x in X[:40]] == list(rf.predict(X[:40]))
    assert ff.agreement(rf, X) == 1.0


def test_online_classifier_codes_voting_and_inactive():
    feats = []
    oc = OnlineClassifier(ScriptedModel(["CD"]), feature_fn=lambda *w: feats.append(w) or
                          np.zeros(30))
    w = (np.ones(3), np.zeros(3), -np.ones(3), np.zeros(3))
    assert oc.step(*w, active=False) == (0, 0) and not feats  # inactive: nothing computed
    out = [oc.step(*w) for _ in range(20)]
    assert out[0] == (2, 0) and out[19] == (2, 2)
    oc.reset()
    assert oc.step(*w) == (2, 0)
    assert label_code("CP") == 3 and label_code(np.int64(1)) == 1
    with pytest.raises(ValueError, match="WH, CD, CP"):
        label_code("XX")


def test_online_classifier_from_bundle(forest):
    from hapsal.features.sets import plane_based_names

    rf, X = forest
    names = plane_based_names(("H", "R"))
    feats = names[::-1]  # the model's columns in another order
    oc = OnlineClassifier.from_bundle({"model": rf, "features": feats, "classes": None},
                                      hri_config({"controller": {"vote_window": 4,
                                                                 "vote_hop": 2}}))
    x = np.arange(30.0)
    oc.feature_fn = lambda *w: x
    np.testing.assert_array_equal(oc.features(*[np.zeros(3)] * 4), x[::-1])
    assert oc.voter.window == 4 and isinstance(oc.model, FastForest)
    with pytest.raises(ValueError, match="plane-based"):
        OnlineClassifier.from_bundle({"model": rf, "features": ["M_EE_F"]})



# ------------------------------------------------------------------------------------------
# pHRI tests written against surviving mutants (issue 14, point 6).
#
# Hand-worked values for the admittance law (eq. 3.1), the APF (eq. 3.2), the target
# estimation and voting (3.1.3, 3.2.2.1.1), the controller's role switch (Figure 3.3), the
# task metrics (3.2.2.1.1) and the online forest.  The forest here has 8 trees so that its ONNX
# conversion takes about a second: ``benchmarks/mutation.py`` runs these instead of the
# 100-tree forest tests (the ``forest`` fixture of tests/hri/test_online.py).

# ------------------------------------------------------------------ online forest
@pytest.fixture(scope="module")
def small_forest():
    return synthetic_forest(400, 250, 40, n_trees=8, max_depth=7)


def _count_tree(tree, samples=True):
    """A copy of a fitted sklearn tree whose ``value`` holds class counts (sklearn < 1.4
    stored counts, not fractions) and, optionally, no ``missing_go_to_left``."""
    counts = tree.value * tree.weighted_n_node_samples[:, None, None]
    ns = dict(node_count=tree.node_count, children_left=tree.children_left,
              children_right=tree.children_right, feature=tree.feature,
              threshold=tree.threshold, max_depth=tree.max_depth,
              value=counts if samples else tree.value)
    return SimpleNamespace(tree_=SimpleNamespace(**ns))


def test_numpy_forest_equals_sklearn_on_a_small_forest(small_forest):
    rf, X = small_forest
    nf = NumpyForest(rf)
    assert nf.n_features_in_ == 30 and list(nf.classes_) == list(rf.classes_)
    assert nf._n_trees == 8 and nf._depth == max(e.tree_.max_depth for e in rf.estimators_)
    np.testing.assert_array_equal(nf.predict(X), rf.predict(X))
    assert nf.predict(X).dtype == rf.classes_.dtype
    P = np.array([nf.predict_proba_one(x) for x in X[:80]])
    np.testing.assert_array_equal(P, rf.predict_proba(X[:80]))
    assert [nf.predict_one(x) for x in X[:30]] == list(rf.predict(X[:30]))
    np.testing.assert_array_equal(nf.predict(X[0]), rf.predict(X[:1]))  # 1-D row
    with pytest.raises(ValueError, match=r"^NumpyForest: sample has 29 features, model "
                                         r"expects 30$"):
        nf.predict_proba_one(X[0, :29])


def test_numpy_forest_reads_count_valued_trees_like_fraction_valued_ones(small_forest):
    rf, X = small_forest
    fake = SimpleNamespace(estimators_=[_count_tree(e.tree_) for e in rf.estimators_],
                           classes_=rf.classes_, n_features_in_=30, n_outputs_=1)
    nf = NumpyForest(fake)
    P = np.array([nf.predict_proba_one(x) for x in X[:60]])
    np.testing.assert_allclose(P, rf.predict_proba(X[:60]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(P.sum(axis=1), 1.0)
    # a tree with an empty node (count 0) must not divide by zero
    t = _count_tree(rf.estimators_[0].tree_).tree_
    t.value = t.value.copy()
    t.value[0] = 0.0
    one = NumpyForest(SimpleNamespace(estimators_=[SimpleNamespace(tree_=t)],
                                      classes_=rf.classes_, n_features_in_=30))
    assert np.isfinite(one._proba).all() and (one._proba[0] == 0).all()
    assert not one._mgl.any() and one._mgl.dtype == bool  # no missing_go_to_left: all right


def test_numpy_forest_sends_missing_values_where_sklearn_does():
    rng = np.random.default_rng(4)
    X = rng.normal(size=(300, 4))
    y = np.where(X[:, 0] > 0, "CD", "WH")
    X[rng.random(300) < 0.2, 0] = np.nan  # missing values seen in training
    y[np.isnan(X[:, 0])] = "CP"
    rf = RandomForestClassifier(5, max_depth=4, random_state=0, n_jobs=1).fit(X, y)
    nf = NumpyForest(rf)
    Xt = rng.normal(size=(60, 4))
    Xt[::3, 0] = np.nan
    np.testing.assert_array_equal(nf.predict(Xt), rf.predict(Xt))
    assert set(nf.predict(Xt[::3])) == {"CP"}


def test_check_forest_errors():
    with pytest.raises(ValueError, match=r"^online: the model must be a fitted sklearn "
                                         r"RandomForestClassifier \(no estimators_/classes_\)"):
        NumpyForest(RandomForestClassifier())
    with pytest.raises(ValueError, match=r"estimators_/classes_"):
        NumpyForest(SimpleNamespace(estimators_=[]))  # no classes_
    with pytest.raises(ValueError, match=r"estimators_/classes_"):
        FastForest(SimpleNamespace(classes_=np.array(["WH"])))  # no estimators_
    multi = SimpleNamespace(estimators_=[], classes_=[], n_outputs_=2)
    for cls in (NumpyForest, FastForest):
        with pytest.raises(ValueError, match=r"^online: only single-output forests"):
            cls(multi)


def test_fast_forest_equals_sklearn_on_a_small_forest(small_forest):
    rf, X = small_forest
    ff = FastForest(rf)
    assert ff.n_features_in_ == 30 and list(ff.classes_) == ["CD", "CP", "WH"]
    np.testing.assert_array_equal(ff.predict(X), rf.predict(X))
    np.testing.assert_array_equal(ff.predict(X[0]), rf.predict(X[:1]))  # 1-D row
    assert [ff.predict_one(x) for x in X[:40]] == list(rf.predict(X[:40]))
    assert ff.agreement(rf, X) == 1.0
    # against another model the agreement is the plain fraction of equal labels
    other = SimpleNamespace(predict=lambda A: np.where(np.arange(len(A)) < 10,
                                                       rf.predict(A), "none"))
    assert ff.agreement(other, X[:40]) == pytest.approx(10 / 40)
    # float32 rounding, as sklearn: a value just above a threshold that rounds onto it
    t = rf.estimators_[0].tree_
    thr, feat = t.threshold[0], t.feature[0]
    x = X[0].copy()
    x[feat] = np.nextafter(np.float32(thr), np.float32(np.inf)).astype(np.float64) - 1e-12
    assert ff.predict_one(x) == rf.predict(x[None, :])[0]
    # the ONNX bytes can be converted once and reused
    from hapsal.hri.online import to_onnx_bytes

    again = FastForest(rf, to_onnx_bytes(rf))
    np.testing.assert_array_equal(again.predict(X), rf.predict(X))


def test_online_classifier_from_bundle_backends_order_and_voting(small_forest):
    rf, X = small_forest
    names = plane_based_names(("H", "R"))
    feats = names[::-1]  # the model's columns in another order
    cfg = hri_config({"controller": {"vote_window": 4, "vote_hop": 2}})
    oc = OnlineClassifier.from_bundle({"model": rf, "features": feats}, cfg)
    assert isinstance(oc.model, FastForest)
    assert (oc.voter.window, oc.voter.hop) == (4, 2)
    np.testing.assert_array_equal(oc.feature_index, np.arange(30)[::-1])
    x = np.arange(30.0)
    oc.feature_fn = lambda *w: x
    np.testing.assert_array_equal(oc.features(*[np.zeros(3)] * 4), x[::-1])
    # the numpy backend reads the same buffer; without cfg the paper's 20/10 buffer
    bare = OnlineClassifier.from_bundle({"model": rf, "features": names},
                                        cfg, backend="numpy")
    assert isinstance(bare.model, NumpyForest) and (bare.voter.window, bare.voter.hop) == (4, 2)
    dflt = OnlineClassifier.from_bundle({"model": rf, "features": names}, backend="numpy")
    assert (dflt.voter.window, dflt.voter.hop) == (20, 10)
    # a config without the controller's keys is an error naming the key, not the 20/10
    # default (issue 24)
    from hapsal.config import ConfigError

    with pytest.raises(ConfigError, match=r"twin_hri\.controller: not passed by the rule"):
        OnlineClassifier.from_bundle({"model": rf, "features": names}, hri_config({}),
                                     backend="numpy")
    np.testing.assert_array_equal(dflt.feature_index, np.arange(30))
    # the same predictions as the forest on the reordered features
    dflt.feature_fn = lambda *w: X[3]
    assert dflt.step(*[np.zeros(3)] * 4)[0] == label_code(rf.predict(X[3:4])[0])
    # other partner names map onto the same 30 columns
    ab = OnlineClassifier.from_bundle({"model": rf, "features": plane_based_names(("A", "B"))},
                                      backend="numpy", partners=("A", "B"))
    np.testing.assert_array_equal(ab.feature_index, np.arange(30))


def test_online_classifier_from_bundle_other_models_and_errors():
    rng = np.random.default_rng(2)
    X = rng.normal(size=(90, 30))
    y = np.array(["WH", "CD", "CP"])[np.argmax(X[:, :3], axis=1)]
    lr = LogisticRegression(max_iter=500).fit(X, y)
    names = plane_based_names(("H", "R"))
    oc = OnlineClassifier.from_bundle({"model": lr, "features": names})
    assert oc.model.model is lr
    assert [oc.model.predict_one(x) for x in X[:10]] == list(lr.predict(X[:10]))
    for bad in (None, {"features": names}, {"model": lr}, [lr, names]):
        with pytest.raises(ValueError, match=r"^OnlineClassifier\.from_bundle: bundle must be "
                                             r"a dict with 'model' and 'features'"):
            OnlineClassifier.from_bundle(bad)
    with pytest.raises(ValueError, match=r"features \['M_EE_F', 'x'\] are not plane-based"):
        OnlineClassifier.from_bundle({"model": lr, "features": ["M_EE_F", names[0], "x"]})


def test_online_classifier_features_nan_value_and_codes():
    w = (np.ones(3), np.zeros(3), -np.ones(3), np.zeros(3))
    x = np.array([1.0, np.nan, np.inf, -2.0])
    model = ScriptedModel(["WH", "CD", "CD"])
    oc = OnlineClassifier(model, feature_fn=lambda *a: x, window=3, hop=2,
                          feature_index=[3, 1, 2], nan_value=-9.0)
    np.testing.assert_array_equal(oc.features(*w), [-2.0, -9.0, -9.0])
    assert (oc.voter.window, oc.voter.hop) == (3, 2)
    out = [oc.step(*w) for _ in range(5)]
    assert out == [(1, 0), (2, 0), (2, 2), (1, 2), (2, 2)]
    np.testing.assert_array_equal(model.seen[0], [-2.0, -9.0, -9.0])
    plain = OnlineClassifier(ScriptedModel(["CP"]), feature_fn=lambda *a: x)
    f = plain.features(*w)
    assert np.isnan(f[1]) and np.isinf(f[2]) and f.dtype == float  # kept when no nan_value
    assert (plain.voter.window, plain.voter.hop) == (20, 10)
    assert plain.step(*w, active=False) == (0, 0)
    assert label_code(0) == 0 and label_code(3) == 3 and label_code(np.int32(2)) == 2
    assert label_code("WH") == 1 and label_code("CD") == 2
    for bad in (4, -1, "wh", None):
        with pytest.raises(ValueError, match=r"^OnlineClassifier: model label .* is not one "
                                             r"of WH, CD, CP \(or codes 1-3\); retrain"):
            label_code(bad)


def test_online_classifier_default_features_are_the_plane_metrics():
    from hapsal.features.metrics import online_plane_features

    oc = OnlineClassifier(ScriptedModel(["WH"]))
    assert oc.feature_fn is online_plane_features
    w = (np.array([3.0, 1.0, 0.5]), np.array([0.1, -0.2, 0.3]),
         np.array([-1.0, 2.0, 0.0]), np.array([0.0, 0.4, -0.1]))
    np.testing.assert_array_equal(oc.features(*w), np.asarray(online_plane_features(*w)))
    assert math.isfinite(float(oc.features(*w)[0]))



# ------------------------------------------------------------------------------------------
# The online forest is exact where it matters (issue 14, point 6: surviving mutants).
#
# * float32 rounding: sklearn compares ``float32(x) <= thr`` with a float64 ``thr``; a value
#   just above ``thr`` whose float32 is below it goes left. A tree on the two values 0.1 and
#   0.15 has ``thr = (float32(0.1) + float32(0.15)) / 2``, and ``nextafter(thr, inf)`` is
#   such a value.
# * missing values go where sklearn's ``missing_go_to_left`` sends them (left here).
# * ONNX bytes given with a bundle are the ones used (converted once, at training time).

def _forest(seed: int, flip: bool):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(200, 30))
    y = np.where((X[:, 0] > 0) != flip, "CD", "WH")
    return RandomForestClassifier(3, max_depth=3, random_state=0, n_jobs=1).fit(X, y), X


def test_float32_rounding_sends_a_value_just_above_the_threshold_left():
    rf = RandomForestClassifier(1, bootstrap=False, random_state=0).fit(
        np.array([[0.1], [0.15]]), np.array(["WH", "CD"]))
    thr = rf.estimators_[0].tree_.threshold[0]
    assert thr == pytest.approx(0.125, abs=1e-8)
    v = np.nextafter(thr, np.inf)
    assert v > thr and np.float32(v) <= thr  # float64 says right, float32 says left
    assert rf.predict([[v]])[0] == "WH"
    assert NumpyForest(rf).predict_one([v]) == "WH"
    ff = FastForest(rf)
    assert ff.predict_one([v]) == "WH"
    assert list(ff.predict([[v], [0.2], [0.1]])) == ["WH", "CD", "WH"]


def test_missing_values_follow_missing_go_to_left():
    rng = np.random.default_rng(4)
    X = rng.normal(size=(300, 4))
    y = np.where(X[:, 0] > 0, "CD", "WH")
    X[rng.random(300) < 0.2, 0] = np.nan
    y[np.isnan(X[:, 0])] = "WH"  # missing values belong with the left (x <= thr) side
    rf = RandomForestClassifier(5, max_depth=4, random_state=0, n_jobs=1).fit(X, y)
    root = rf.estimators_[0].tree_
    assert root.feature[0] == 0 and root.missing_go_to_left[0]  # the case under test
    Xt = np.column_stack([np.full(6, np.nan), rng.normal(size=(6, 3))])
    nf = NumpyForest(rf)
    assert list(rf.predict(Xt)) == ["WH"] * 6
    assert list(nf.predict(Xt)) == ["WH"] * 6
    np.testing.assert_array_equal(np.array([nf.predict_proba_one(x) for x in Xt]),
                                  rf.predict_proba(Xt))


def test_given_onnx_bytes_are_used_and_the_feature_message():
    rf_a, X = _forest(1, False)
    rf_b, _ = _forest(1, True)  # the opposite labels
    bytes_b = to_onnx_bytes(rf_b)
    names = plane_based_names(("H", "R"))
    oc = OnlineClassifier.from_bundle({"model": rf_a, "features": names, "onnx": bytes_b})
    np.testing.assert_array_equal(oc.model.predict(X[:20]), rf_b.predict(X[:20]))
    assert (oc.model.predict(X[:20]) != rf_a.predict(X[:20])).all()
    bad = ["a", "b", "c", "d", "e", "f"] + names[:3]
    with pytest.raises(ValueError) as e:
        OnlineClassifier.from_bundle({"model": rf_a, "features": bad})
    assert str(e.value) == ("OnlineClassifier.from_bundle: features ['a', 'b', 'c', 'd', 'e'] "
                            "are not plane-based (WPB) metrics; the online loop computes only "
                            "the 30 WPB features -- train the C3 model on the WPB set")


def test_onnx_graph_is_pinned_double_input_no_zipmap():
    """The conversion pins opset 17 and a double input and leaves out ZipMap, so the bytes
    (and the thresholds, kept in float64) do not change with the skl2onnx default."""
    import onnx

    rf, _ = _forest(2, False)
    m = onnx.load_from_string(to_onnx_bytes(rf))
    assert {o.domain: o.version for o in m.opset_import}[""] == 17
    assert [n.op_type for n in m.graph.node] == ["TreeEnsembleClassifier"]  # no ZipMap
    assert m.graph.input[0].type.tensor_type.elem_type == onnx.TensorProto.DOUBLE
    assert [o.name for o in m.graph.output] == ["label", "probabilities"]
    assert to_onnx_bytes(rf) == to_onnx_bytes(rf)  # deterministic bytes



# ------------------------------------------------------------------------------------------
# ``hapsal.protocol`` holds Tables 2.1 and 3.1, the behaviour codes and the feature-set
# names once; everything else reads them from there (issue 14).

def test_behaviour_codes_round_trip_through_the_online_classifier():
    from hapsal.hri.online import label_code

    assert [label_code(b) for b in protocol.HRI_BEHAVIOURS] == [1, 2, 3]
    assert protocol.BEHAVIOUR_CODES[None] == 0
