"""pHRI tests written against surviving mutants (issue 14, point 6).

Hand-worked values for the admittance law (eq. 3.1), the APF (eq. 3.2), the target
estimation and voting (3.1.3, 3.2.2.1.1), the controller's role switch (Figure 3.3), the
task metrics (3.2.2.1.1) and the online forest.  The forest here has 8 trees so that its ONNX
conversion takes about a second: ``benchmarks/mutation.py`` runs these instead of the
100-tree forest tests of ``test_hri_control.py`` (which stay in the default suite).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from sklearn.ensemble import RandomForestClassifier
from sklearn.linear_model import LogisticRegression

from hapsal.features.sets import plane_based_names
from hapsal.hri.online import FastForest, NumpyForest, OnlineClassifier, label_code


# ------------------------------------------------------------------ online forest
@pytest.fixture(scope="module")
def small_forest():
    rng = np.random.default_rng(1)
    X = rng.normal(size=(400, 30))
    X[:, 5] = np.round(X[:, 5], 1)  # repeated values: samples exactly on thresholds
    score = X[:, 0] + X[:, 1] * X[:, 2] + 0.5 * rng.normal(size=400)
    y = np.array(["WH", "CD", "CP"])[(score > 0).astype(int) + (X[:, 3] > 0.8)]
    rf = RandomForestClassifier(8, max_depth=7, random_state=0, n_jobs=1).fit(X[:250], y[:250])
    return rf, np.vstack([X[250:], X[:40]])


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


def _count_tree(tree, samples=True):
    """A copy of a fitted sklearn tree whose ``value`` holds class counts (sklearn < 1.4
    stored counts, not fractions) and, optionally, no ``missing_go_to_left``."""
    counts = tree.value * tree.weighted_n_node_samples[:, None, None]
    ns = dict(node_count=tree.node_count, children_left=tree.children_left,
              children_right=tree.children_right, feature=tree.feature,
              threshold=tree.threshold, max_depth=tree.max_depth,
              value=counts if samples else tree.value)
    return SimpleNamespace(tree_=SimpleNamespace(**ns))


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
    cfg = {"twin_hri": {"controller": {"vote_window": 4, "vote_hop": 2}}}
    oc = OnlineClassifier.from_bundle({"model": rf, "features": feats}, cfg)
    assert isinstance(oc.model, FastForest)
    assert (oc.voter.window, oc.voter.hop) == (4, 2)
    np.testing.assert_array_equal(oc.feature_index, np.arange(30)[::-1])
    x = np.arange(30.0)
    oc.feature_fn = lambda *w: x
    np.testing.assert_array_equal(oc.features(*[np.zeros(3)] * 4), x[::-1])
    # the bare twin_hri section works too; without cfg the paper's 20/10 buffer
    bare = OnlineClassifier.from_bundle({"model": rf, "features": names},
                                        cfg["twin_hri"], backend="numpy")
    assert isinstance(bare.model, NumpyForest) and (bare.voter.window, bare.voter.hop) == (4, 2)
    dflt = OnlineClassifier.from_bundle({"model": rf, "features": names}, backend="numpy")
    assert (dflt.voter.window, dflt.voter.hop) == (20, 10)
    assert OnlineClassifier.from_bundle({"model": rf, "features": names}, {},
                                        backend="numpy").voter.window == 20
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


class _Scripted:
    def __init__(self, labels):
        self.labels, self.seen = list(labels), []

    def predict_one(self, x):
        self.seen.append(np.array(x))
        return self.labels[(len(self.seen) - 1) % len(self.labels)]


def test_online_classifier_features_nan_value_and_codes():
    w = (np.ones(3), np.zeros(3), -np.ones(3), np.zeros(3))
    x = np.array([1.0, np.nan, np.inf, -2.0])
    model = _Scripted(["WH", "CD", "CD"])
    oc = OnlineClassifier(model, feature_fn=lambda *a: x, window=3, hop=2,
                          feature_index=[3, 1, 2], nan_value=-9.0)
    np.testing.assert_array_equal(oc.features(*w), [-2.0, -9.0, -9.0])
    assert (oc.voter.window, oc.voter.hop) == (3, 2)
    out = [oc.step(*w) for _ in range(5)]
    assert out == [(1, 0), (2, 0), (2, 2), (1, 2), (2, 2)]
    np.testing.assert_array_equal(model.seen[0], [-2.0, -9.0, -9.0])
    plain = OnlineClassifier(_Scripted(["CP"]), feature_fn=lambda *a: x)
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

    oc = OnlineClassifier(_Scripted(["WH"]))
    assert oc.feature_fn is online_plane_features
    w = (np.array([3.0, 1.0, 0.5]), np.array([0.1, -0.2, 0.3]),
         np.array([-1.0, 2.0, 0.0]), np.array([0.0, 0.4, -0.1]))
    np.testing.assert_array_equal(oc.features(*w), np.asarray(online_plane_features(*w)))
    assert math.isfinite(float(oc.features(*w)[0]))


# ------------------------------------------------------------------ admittance (eq. 3.1)
def test_zoh_pole_and_lag_state():
    from hapsal.hri.admittance import FirstOrderLag, zoh_pole

    assert zoh_pole(0.054, 0.008) == pytest.approx(math.exp(-0.008 / 0.054), rel=1e-15)
    for tau, dt in ((0.054, 0.0), (0.0, 0.008), (-1.0, 0.008), (0.054, -0.008)):
        with pytest.raises(ValueError, match=rf"^zoh_pole: tau \({tau}\) and dt \({dt}\) "
                                             r"must be > 0; fix the config$"):
            zoh_pole(tau, dt)
    lag = FirstOrderLag(2.0, 0.1, 0.01, dim=3)
    assert (lag.gain, lag.tau, lag.dt) == (2.0, 0.1, 0.01)
    assert lag.b == pytest.approx(2.0 * (1 - math.exp(-0.1)), rel=1e-15)
    assert lag.y.shape == (3,) and not lag.y.any()
    y0 = [1, 2, 3]  # integers: the state is still float
    lag.reset(y0)
    assert lag.y.dtype == np.float64 and lag.y.tolist() == [1.0, 2.0, 3.0]
    arr = np.array([0.5, 0.5, 0.5])
    lag.reset(arr)
    arr[0] = 9.0  # the state is a copy
    assert lag.y[0] == 0.5
    # one step from y0 with u = 0 decays by a = exp(-dt/tau)
    np.testing.assert_allclose(lag.step(np.zeros(3)), 0.5 * math.exp(-0.1) * np.ones(3))
    lag.reset()
    assert lag.y.shape == (3,) and lag.y.dtype == np.float64 and not lag.y.any()


def test_admittance_filter_paper_defaults_and_dimension():
    from hapsal.hri.admittance import AdmittanceFilter

    f = AdmittanceFilter()
    assert (f.K_A, f.tau_A, f.gain, f.tau) == (0.0167, 0.054, 0.0167, 0.054)
    assert f.dt == pytest.approx(1 / 125, rel=1e-15) and f.y.shape == (2,)
    assert f.a == pytest.approx(math.exp(-(1 / 125) / 0.054), rel=1e-15)
    # first sample of a 10 N step: V_REF[1] = K_A (1 - a) F
    np.testing.assert_allclose(f.step([10.0, 0.0]), [0.167 * (1 - f.a), 0.0], rtol=1e-14)
    f3 = AdmittanceFilter(0.02, 0.05, 0.01, dim=3)
    assert f3.y.shape == (3,) and (f3.K_A, f3.tau_A) == (0.02, 0.05)


def test_step_response_lengths_and_message():
    from hapsal.hri.admittance import step_response

    empty = step_response(0.0167, 0.054, 0.008, 0, np.array([1.0, 2.0]))
    assert empty.shape == (0, 2)
    one = step_response(0.0167, 0.054, 0.008, 1, 5.0)
    assert one.shape == (1,) and one[0] == 0.0  # V_REF[0] = 0: the step starts at rest
    two = step_response(0.0167, 0.054, 0.008, 2, 5.0)
    assert two[1] == pytest.approx(0.0167 * 5.0 * (1 - math.exp(-0.008 / 0.054)), rel=1e-14)
    with pytest.raises(ValueError, match=r"^step_response: n \(-1\) must be >= 0$"):
        step_response(0.0167, 0.054, 0.008, -1, 5.0)


# ------------------------------------------------------------------ APF (eq. 3.2)
def test_apf_regime_boundary_is_exact_in_floating_point():
    from hapsal.hri.apf import apf_regime

    l, d_s = 0.5, 0.04
    assert apf_regime(l - d_s, l, 0.08, d_s) == 3  # rho_T == l - d_s: the ramp, not the cone
    assert apf_regime(np.nextafter(l - d_s, 0.0), l, 0.08, d_s) == 2


def test_apf_on_the_regime_boundaries_off_the_start_target_line():
    """Off the start-target line the ramp factor m is not 1 at rho_T = l - d_s, so which
    regime owns the boundary changes the force (eq. 3.2 as written)."""
    from hapsal.hri.apf import attractive_force

    target, start = np.array([0.0, 0.0]), np.array([0.5, 0.0])  # l = 0.5
    q = np.array([0.0, 0.5 - 0.04])  # rho_T == l - d_s exactly, 90 deg off the line
    rho_S = math.hypot(0.5, 0.46)
    m = (0.04 - rho_S) / 0.5 + rho_S / 0.04
    np.testing.assert_allclose(attractive_force(q, target, start), [0.0, -10.0 * m],
                               rtol=1e-12)
    # short path (l - d_s = 0.06 < d_t): at rho_T == d_t the quadratic well still wins
    # (|F| = xi d_t = 10 N), not the start ramp (m = 0.02/0.1 + 0.02/0.04 = 0.7); just
    # outside d_t the ramp: rho_S = 0.01, m = (0.04 - 0.01)/0.1 + 0.01/0.04 = 0.55
    start = np.array([0.1, 0.0])
    np.testing.assert_allclose(attractive_force([0.08, 0.0], target, start), [-10.0, 0.0],
                               rtol=1e-12)
    np.testing.assert_allclose(attractive_force([0.09, 0.0], target, start),
                               [-5.5, 0.0], rtol=1e-12)


# ------------------------------------------------------------------ target estimation
def test_ray_circle_tangent_and_start_on_the_circle():
    from hapsal.hri.target import ray_circle_intersection

    # tangent from (-3, 1) along +x to the unit circle: b = -3, c = 9, disc = 0 -> (0, 1)
    np.testing.assert_allclose(ray_circle_intersection([-3.0, 1.0], [1.0, 0.0], [0.0, 0.0],
                                                       1.0), [0.0, 1.0])
    # starting on the circle, pointing out: s = 0 is the hit (the point itself)
    np.testing.assert_allclose(ray_circle_intersection([1.0, 0.0], [1.0, 0.0], [0.0, 0.0],
                                                       1.0), [1.0, 0.0])
    # from inside: the forward root only, at any radius
    np.testing.assert_allclose(ray_circle_intersection([0.0, 0.0], [0.0, -3.0], [0.0, 0.0],
                                                       0.65), [0.0, -0.65])


def test_target_estimator_force_filters_and_angles():
    from hapsal.hri.target import TargetEstimator

    Q = np.zeros(2)
    one = TargetEstimator(n=1, theta_thr=0.08, boundary_radius=1.0)  # n = 1 is valid
    np.testing.assert_allclose(one.update([1.0, 0.0], Q), [1.0, 0.0])  # (1, 0) is a force
    np.testing.assert_allclose(one.update([0.0, 1.0], Q), [0.0, 1.0])
    # a zero force is skipped even with min_force = 0 (its angle is undefined)
    two = TargetEstimator(n=2, theta_thr=0.08, boundary_radius=1.0)
    assert two.update([0.0, 0.0], Q) is None and two.update([1.0, 0.0], Q) is None
    np.testing.assert_allclose(two.update([1.0, 0.0], Q), [1.0, 0.0])
    # min_force compares |F_xy| (both components), a force of exactly min_force counts
    mf = TargetEstimator(n=1, theta_thr=0.08, boundary_radius=1.0, min_force=2.0)
    np.testing.assert_allclose(mf.update([2.0, 0.0], Q), [1.0, 0.0])
    hit = mf.update([1.8, 0.9], Q)  # |F| = 2.01 >= 2 though |F_y| < 2
    np.testing.assert_allclose(hit, np.array([1.8, 0.9]) / math.hypot(1.8, 0.9))
    assert mf.update([1.4, 1.4], Q) is None  # |F| = 1.98 < 2
    # 3-D force and position: only xy is used
    np.testing.assert_allclose(one.update([0.0, 2.0, 50.0], [0.0, 0.0, 3.0]), [0.0, 1.0])


def test_target_estimator_buffer_slides_and_uses_its_threshold():
    from hapsal.hri.target import TargetEstimator

    Q = np.zeros(2)
    est = TargetEstimator(n=2, theta_thr=0.08, boundary_radius=1.0)
    assert est.update([1.0, 0.0], Q) is None
    assert est.update([0.0, 1.0], Q) is None  # 90 deg apart
    np.testing.assert_allclose(est.update([0.0, 1.0], Q), [0.0, 1.0])  # the old angle left
    # the angles are of the force direction: (1, 0.5) and (-1, 0.5) are 2.2 rad apart
    wide = TargetEstimator(n=2, theta_thr=0.5, boundary_radius=1.0)
    wide.update([1.0, 0.5], Q)
    assert wide.update([-1.0, 0.5], Q) is None
    # the estimator's own theta_thr (0.5), not the default 0.08: 0 and 0.3 rad settle
    wide.reset()
    wide.update([1.0, 0.0], Q)
    hit = wide.update([math.cos(0.3), math.sin(0.3)], Q)
    np.testing.assert_allclose(hit, [math.cos(0.3), math.sin(0.3)])
    assert est.base_xy.dtype == np.float64


def test_target_estimator_rejects_each_bad_argument_alone():
    from hapsal.hri.target import TargetEstimator

    for kw in ({"n": 0}, {"theta_thr": 0.0}, {"theta_thr": -0.1}, {"boundary_radius": 0.0},
               {"boundary_radius": -1.0}):
        with pytest.raises(ValueError, match=r"^TargetEstimator: n >= 1, theta_thr > 0 and "
                                             r"boundary_radius > 0 required \(got "):
            TargetEstimator(**kw)


# ------------------------------------------------------------------ voting (3.2.2.1.1)
def test_vote_default_window_20_hop_10_and_empty_majority():
    from hapsal.hri.voting import majority, vote

    stream = ["WH"] * 25 + ["CD"] * 20
    out = vote(stream)
    assert out[:19] == [None] * 19
    assert out[19] == "WH"  # first output after 20 raw predictions
    assert out[28] == "WH" and out[29] == "WH"  # window 10..29: 15 WH, 5 CD
    assert out[38] == "WH" and out[39] == "CD"  # window 20..39: 5 WH, 15 CD
    assert len(out) == 45 and out[44] == "CD"
    with pytest.raises(ValueError, match=r"^majority: empty window$"):
        majority([])
