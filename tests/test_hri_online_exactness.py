"""The online forest is exact where it matters (issue 14, point 6: surviving mutants).

* float32 rounding: sklearn compares ``float32(x) <= thr`` with a float64 ``thr``; a value
  just above ``thr`` whose float32 is below it goes left. A tree on the two values 0.1 and
  0.15 has ``thr = (float32(0.1) + float32(0.15)) / 2``, and ``nextafter(thr, inf)`` is
  such a value.
* missing values go where sklearn's ``missing_go_to_left`` sends them (left here).
* ONNX bytes given with a bundle are the ones used (converted once, at training time).
"""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.ensemble import RandomForestClassifier

from hapsal.features.sets import plane_based_names
from hapsal.hri.online import FastForest, NumpyForest, OnlineClassifier, to_onnx_bytes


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


def _forest(seed: int, flip: bool):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(200, 30))
    y = np.where((X[:, 0] > 0) != flip, "CD", "WH")
    return RandomForestClassifier(3, max_depth=3, random_state=0, n_jobs=1).fit(X, y), X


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
