"""Chapter 3 controller pieces: admittance (3.1), APF (3.2), target estimation, voting,
online forest, task metrics."""

from __future__ import annotations

import numpy as np
import pytest
from forest_data import synthetic_forest

from hapsal.hri.admittance import AdmittanceFilter, FirstOrderLag, step_response
from hapsal.hri.apf import apf_regime, attractive_force
from hapsal.hri.online import FastForest, NumpyForest, OnlineClassifier, label_code
from hapsal.hri.target import TargetEstimator, force_direction_settled, ray_circle_intersection
from hapsal.hri.task_metrics import task_metrics
from hapsal.hri.voting import VotingBuffer, majority, vote

K_A, TAU_A, DT = 0.0167, 0.054, 1 / 125


# ------------------------------------------------------------------ admittance (eq. 3.1)
def test_admittance_step_matches_closed_form_at_samples():
    F = np.array([10.0, -4.0])
    filt = AdmittanceFilter(K_A, TAU_A, DT)
    v = [np.zeros(2)] + [filt.step(F).copy() for _ in range(49)]
    t = np.arange(50) * DT
    closed = K_A * F[None, :] * (1 - np.exp(-t / TAU_A))[:, None]
    np.testing.assert_allclose(np.array(v), closed, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(step_response(K_A, TAU_A, DT, 50, F), closed, rtol=1e-12,
                               atol=1e-15)
    # DC gain: after 20 tau_A the output is K_A F
    for _ in range(200):
        filt.step(F)
    np.testing.assert_allclose(filt.y, K_A * F, rtol=1e-9)


def test_first_order_lag_and_bad_tau():
    lag = FirstOrderLag(1.0, 0.03, DT)
    y1 = lag.step(np.array([1.0, 0.0]))
    assert y1[0] == pytest.approx(1 - np.exp(-DT / 0.03))
    with pytest.raises(ValueError, match="tau"):
        AdmittanceFilter(K_A, 0.0, DT)


# ------------------------------------------------------------------ APF (eq. 3.2)
START, TARGET = np.array([0.0, 0.0]), np.array([1.0, 0.0])  # l = 1 m


@pytest.mark.parametrize("x, regime, Fx", [
    (0.95, 1, 6.25),    # rho_T = 0.05 <= d_t: -xi (Q - Q_T) = 125 * 0.05
    (0.50, 2, 10.0),    # d_t < rho_T < l - d_s: d_t xi = 10 N
    (0.02, 3, 5.2),     # rho_T = 0.98 >= 0.96: m = 0.02/1 + 0.02/0.04 = 0.52
    (0.00, 3, 0.4),     # at the start: m = d_s / l = 0.04
    (0.04, 3, 10.0),    # rho_S = d_s: m = 1, continuous with regime 2
])
def test_apf_three_regimes(x, regime, Fx):
    Q = np.array([x, 0.0])
    rho_T = float(np.linalg.norm(Q - TARGET))
    assert apf_regime(rho_T, 1.0, 0.08, 0.04) == regime
    F = attractive_force(Q, TARGET, START, 0.08, 0.04, 125.0)
    np.testing.assert_allclose(F, [Fx, 0.0], rtol=1e-12, atol=1e-12)


def test_apf_direction_and_short_path():
    F = attractive_force(np.array([0.5, 0.5]), TARGET, START)
    assert np.linalg.norm(F) == pytest.approx(10.0)
    np.testing.assert_allclose(F / 10.0, [0.5 / np.sqrt(0.5), -0.5 / np.sqrt(0.5)])
    # l = 0.03 <= d_s: regime 2 is empty; behind the start m = -2 + 2.5 = 0.5
    F = attractive_force(np.array([-0.1, 0.0]), np.array([0.03, 0.0]), START)
    assert apf_regime(0.13, 0.03, 0.08, 0.04) == 3
    np.testing.assert_allclose(F, [5.0, 0.0], rtol=1e-12)
    assert attractive_force(np.array([-0.1, 0.0]), np.array([0.03, 0.0]), START,
                            m_max=0.2)[0] == pytest.approx(2.0)


# ------------------------------------------------------------------ target estimation
def test_force_direction_settled_and_wraparound():
    rng = np.random.default_rng(0)
    assert force_direction_settled(0.3 + 0.02 * rng.standard_normal(30), 0.08)
    assert not force_direction_settled(rng.uniform(-np.pi, np.pi, 30), 0.08)
    # around +-pi: naive mean 0 would give |dev| ~ pi; the circular mean gives 0.01
    wrapped = np.array([np.pi - 0.01, -np.pi + 0.01] * 15)
    assert force_direction_settled(wrapped, 0.08)
    assert not force_direction_settled(np.array([0.0, 0.2] * 15), 0.08)  # mean |dev| = 0.1


def test_ray_circle_intersection_by_hand():
    np.testing.assert_allclose(ray_circle_intersection([0.3, 0.0], [1, 0], [0, 0], 0.5),
                               [0.5, 0.0])
    np.testing.assert_allclose(ray_circle_intersection([0.0, 0.0], [2, 2], [0, 0], 1.0),
                               [np.sqrt(0.5), np.sqrt(0.5)])
    np.testing.assert_allclose(ray_circle_intersection([0.3, 0.1], [0, 1], [0, 0], 0.5),
                               [0.3, 0.4])
    assert ray_circle_intersection([2.0, 0.0], [1, 0], [0, 0], 1.0) is None


def test_target_estimator_settled_and_unsettled():
    est = TargetEstimator(30, 0.08, 0.5, (0.0, 0.0), min_force=2.0)
    Q = np.array([0.3, 0.1])
    out = [est.update(np.array([0.0, 10.0]), Q) for _ in range(30)]
    assert all(o is None for o in out[:29])
    np.testing.assert_allclose(out[29], [0.3, 0.4])
    est.reset()
    assert est.update(np.array([0.0, 10.0]), Q) is None  # buffer emptied
    est2 = TargetEstimator(30, 0.08, 0.5)
    alt = [np.array([10.0, 0.0]), np.array([0.0, 10.0])]
    assert all(est2.update(alt[i % 2], Q) is None for i in range(60))
    est3 = TargetEstimator(30, 0.08, 0.5, min_force=2.0)
    assert all(est3.update(np.array([0.0, 1.0]), Q) is None for _ in range(60))  # too weak


# ------------------------------------------------------------------ voting buffer
def test_voting_buffer_hand_stream():
    stream = [1] * 12 + [2] * 18 + [3] * 10
    out = vote(stream, 20, 10)
    assert out[:19] == [None] * 19
    assert out[19:29] == [1] * 10       # window 0-19: twelve 1s, eight 2s
    assert out[29:39] == [2] * 10       # window 10-29: two 1s, eighteen 2s
    assert out[39] == 3                 # window 20-39: ten 2s, ten 3s -> tie -> latest (3)
    assert majority(["WH", "CD", "CD", "WH"]) == "WH"
    vb = VotingBuffer(20, 10)
    for r in stream:
        vb.push(r)
    vb.reset()
    assert vb.output is None and vb.push(2) is None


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


class _Scripted:
    def __init__(self, labels):
        self.labels = list(labels)
        self.k = 0

    def predict_one(self, x):
        self.k += 1
        return self.labels[(self.k - 1) % len(self.labels)]


def test_online_classifier_codes_voting_and_inactive():
    feats = []
    oc = OnlineClassifier(_Scripted(["CD"]), feature_fn=lambda *w: feats.append(w) or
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


# ------------------------------------------------------------------ task metrics
def test_task_metrics_constant_speed():
    t = np.arange(501) * 0.01
    moving = (t > 1 - 1e-9) & (t < 3 + 1e-9)
    V = np.zeros((t.size, 2))
    V[moving, 0] = 0.2
    F_H = np.zeros((t.size, 3))
    F_H[:, 0] = np.where(moving, 10.0, 1.0)
    F_H[:, 2] = np.where(moving, 0.0, 0.0)
    m = task_metrics(t, V, F_H)
    assert m["t_i"] == pytest.approx(1.0) and m["t_f"] == pytest.approx(3.0)
    assert m["TCT"] == pytest.approx(2.0)
    assert m["V_AVE"] == pytest.approx(0.2)
    assert m["F_H_AVE"] == pytest.approx(10.0)
    assert m["P_AVE"] == pytest.approx(2.0)
    # the parking wait cap: trial ends at 5 s, wait 2.5 s -> t_f = 2.5 s
    assert task_metrics(t, V, F_H, park_wait_s=2.5)["TCT"] == pytest.approx(1.5)


def test_task_metrics_ramp_trapezoid_and_still():
    t = np.arange(101) * 0.01  # speed ramps 0 -> 1 m/s linearly: trapezoid is exact
    V = np.column_stack([t, np.zeros_like(t), np.zeros_like(t)])
    m = task_metrics(t, V, np.zeros((t.size, 3)))
    # first sample above 2% of 1 m/s is t = 0.03; mean speed over [0.03, 1] = 0.515
    assert m["t_i"] == pytest.approx(0.03) and m["V_AVE"] == pytest.approx(0.515)
    assert np.isnan(task_metrics(t, np.zeros((t.size, 2)), np.zeros((t.size, 3)))["TCT"])
    with pytest.raises(ValueError, match="V must be"):
        task_metrics(t, np.zeros((t.size, 4)), np.zeros((t.size, 3)))


def test_task_metrics_from_positions():
    t = np.arange(301) * 0.01
    pos = np.column_stack([np.clip(t - 1.0, 0.0, 1.0) * 0.2, np.zeros_like(t)])  # 0.2 m/s
    F_H = np.tile([5.0, 0.0, 0.0], (t.size, 1))
    m = task_metrics(t, None, F_H, pos=pos)
    # central differences give half speed (0.1 m/s) on the two kink samples 1.00 and 2.00
    assert m["t_i"] == pytest.approx(1.0) and m["t_f"] == pytest.approx(2.0)
    # trapezoid: 0.2 m/s * 1 s minus two half-sample triangles 0.5 * 0.01 * 0.1
    assert m["V_AVE"] * m["TCT"] == pytest.approx(0.199, rel=1e-9)
    assert m["P_AVE"] == pytest.approx(5.0 * m["V_AVE"], rel=1e-9)
    with pytest.raises(ValueError, match="give V or pos"):
        task_metrics(t, None, F_H)


def test_online_classifier_from_bundle(forest):
    from hapsal.features.sets import plane_based_names

    rf, X = forest
    names = plane_based_names(("H", "R"))
    feats = names[::-1]  # the model's columns in another order
    oc = OnlineClassifier.from_bundle({"model": rf, "features": feats, "classes": None},
                                      {"twin_hri": {"controller": {"vote_window": 4,
                                                                   "vote_hop": 2}}})
    x = np.arange(30.0)
    oc.feature_fn = lambda *w: x
    np.testing.assert_array_equal(oc.features(*[np.zeros(3)] * 4), x[::-1])
    assert oc.voter.window == 4 and isinstance(oc.model, FastForest)
    with pytest.raises(ValueError, match="plane-based"):
        OnlineClassifier.from_bundle({"model": rf, "features": ["M_EE_F"]})
