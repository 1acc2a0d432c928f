"""Forced hand-over of the controller (ours: the hand-over sensitivity analysis)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from forest_data import ScriptedModel
from twin_data import hri_config

from hapsal.hri.controller import ControllerParams, RobotController
from hapsal.hri.online import OnlineClassifier

Z3 = np.zeros(3)


def _step(ctrl, F_xy, Q, n):
    F = np.array([F_xy[0], F_xy[1], 0.0])
    for _ in range(n):
        ctrl.step(F, Z3, -F, Z3, np.asarray(Q, float), oracle_code=1)


def test_forced_hand_over_at_a_fixed_time_toward_the_given_target():
    P = ControllerParams(boundary_radius_m=0.5, n=30)
    ctrl = RobotController(P, "oracle", forced_handover_s=0.3, forced_target=(0.4, 0.1))
    ctrl.reset(np.zeros(2))
    # a settled force from the first sample would have triggered the estimator at sample 29
    _step(ctrl, (6.0, 0.0), (0.1, 0.0), 38)
    assert ctrl.mode == 0 and ctrl.proactive_s == []
    _step(ctrl, (6.0, 0.0), (0.1, 0.0), 1)        # sample 38: 38 * 8 ms = 0.304 s >= 0.3 s
    assert ctrl.mode == 1 and ctrl.proactive_s == [pytest.approx(0.304)]
    np.testing.assert_allclose(ctrl.target, [0.4, 0.1])
    ctrl.reset(np.zeros(2))                         # every trial gets its forced hand-over
    _step(ctrl, (6.0, 0.0), (0.1, 0.0), 39)
    assert ctrl.proactive_s == [pytest.approx(0.304)]


def test_forced_hand_over_fires_once_at_a_time_on_the_sample_grid():
    # 0.04 s is sample 5 exactly (5 * 8 ms): the hand-over is at that sample, not the next
    ctrl = RobotController(ControllerParams(), "oracle", forced_handover_s=0.04,
                           forced_target=(0.3, 0.1, 0.9))  # a z given with it is cut off
    ctrl.reset(np.zeros(2))
    _step(ctrl, (0.0, 0.0), (0.0, 0.0), 5)
    assert ctrl.mode == 0 and ctrl.proactive_s == []
    _step(ctrl, (0.0, 0.0), (0.0, 0.0), 1)
    assert ctrl.proactive_s == [0.04]
    np.testing.assert_array_equal(ctrl.target, [0.3, 0.1])
    # later samples (still WH) do not hand over again
    _step(ctrl, (0.0, 0.0), (0.0, 0.0), 20)
    assert ctrl.proactive_s == [0.04] and ctrl.mode == 1


def test_the_forest_controller_takes_a_forced_hand_over_too():
    # C3 (adaptive) and C3_oracle both run the hand-over sensitivity's forced times
    ctrl = RobotController(ControllerParams(), "adaptive", forced_handover_s=0.04,
                           forced_target=(0.3, 0.1),
                           classifier=OnlineClassifier(ScriptedModel(["WH"])))
    ctrl.reset(np.zeros(2))
    _step(ctrl, (0.0, 0.0), (0.0, 0.0), 6)
    assert ctrl.proactive_s == [0.04] and ctrl.classifying
    np.testing.assert_array_equal(ctrl.target, [0.3, 0.1])


def _cp_decided(after_cp):
    """An oracle controller handed over at 0 s, then fed CP codes until the vote says CP."""
    ctrl = RobotController(ControllerParams(after_cp=after_cp), "oracle",
                           forced_handover_s=0.0, forced_target=(0.3, 0.0))
    ctrl.reset(np.zeros(2))
    F = np.zeros(3)
    for _ in range(60):
        ctrl.step(F, Z3, F, Z3, np.zeros(2), oracle_code=3)
        if ctrl.follower_s:
            break
    return ctrl


def test_after_a_cp_the_robot_stays_a_follower_unless_told_to_reestimate():
    follower, again = _cp_decided("follower"), _cp_decided("reestimate")
    # the vote (window 20, hop 10) decides CP at the 20th code: sample 21, 20 * 8 ms
    assert follower.follower_s == again.follower_s == [pytest.approx(0.16)]
    assert follower.mode == again.mode == 0
    assert follower.allow_estimate is False and again.allow_estimate is True


def test_controller_errors_name_the_config_key_and_the_choices():
    with pytest.raises(ValueError) as err:
        RobotController(ControllerParams(after_cp="stay"), "oracle")
    assert str(err.value) == ("RobotController: after_cp 'stay' unknown; use follower or "
                              "reestimate (twin_hri.controller.after_cp)")
    with pytest.raises(ValueError) as err:
        RobotController(ControllerParams(), "assigned", target=(0.3, 0.0),
                        forced_handover_s=0.5, forced_target=(0.4, 0.0))
    assert str(err.value) == ("RobotController: forced_handover_s needs policy 'adaptive' or "
                              "'oracle' and a forced_target (xy)")
    with pytest.raises(ValueError) as err:
        RobotController(ControllerParams(estimator_ray="mean"), "oracle")
    assert str(err.value) == ("TargetEstimator: ray 'mean' unknown; use one of "
                              "('settled_mean', 'last_sample') "
                              "(twin_hri.controller.estimator_ray)")


def test_the_configured_estimator_ray_reaches_the_target_estimator():
    # a force that turns by 0.3 rad at its last sample: the settled mean and the last
    # sample's direction give different rays (theta_thr large, so the buffer counts settled)
    rays = {}
    for ray in ("settled_mean", "last_sample"):
        ctrl = RobotController(ControllerParams(n=4, theta_thr=1.0, estimator_ray=ray),
                               "oracle")
        ctrl.reset(np.zeros(2))
        for ang in (0.0, 0.0, 0.0, 0.3):
            F = np.array([5.0 * math.cos(ang), 5.0 * math.sin(ang), 0.0])
            ctrl.step(F, Z3, -F, Z3, np.zeros(2), oracle_code=1)
        rays[ray] = ctrl.target
    # from the base at the origin to the 0.65-m boundary: mean angle 0.075 rad vs 0.3 rad
    np.testing.assert_allclose(rays["settled_mean"], 0.65 * np.array(
        [math.cos(0.075), math.sin(0.075)]), atol=1e-3)
    np.testing.assert_allclose(rays["last_sample"], 0.65 * np.array(
        [math.cos(0.3), math.sin(0.3)]), atol=1e-12)


def test_forced_hand_over_needs_a_switching_policy_and_a_target():
    with pytest.raises(ValueError, match="forced_target"):
        RobotController(ControllerParams(), "oracle", forced_handover_s=0.5)
    with pytest.raises(ValueError, match="forced_handover_s"):
        RobotController(ControllerParams(), "follower", forced_handover_s=0.5,
                        forced_target=(0.4, 0.0))



# ------------------------------------------------------------------------------------------
# The robot controller object in isolation (Figures 3.2/3.3, eqs. 3.1-3.2, 3.1.3, voting).

P = ControllerParams(boundary_radius_m=0.5, base_xy=(0.0, 0.0), estimator_min_force_N=0.0)


class _Script:
    """Model stand-in: returns the scripted labels in turn and counts its calls."""

    def __init__(self, labels):
        self.labels, self.calls = list(labels), 0

    def predict_one(self, x):
        self.calls += 1
        return self.labels[min(self.calls - 1, len(self.labels) - 1)]


def _run(ctrl, F_xy, Q=(0.0, 0.0), n=1, oracle=0):
    F = np.array([F_xy[0], F_xy[1], 0.0])
    Q = np.asarray(Q, float)
    return [ctrl.step(F, Z3, -F, Z3, Q, oracle_code=oracle).copy() for _ in range(n)]


def test_admittance_step_response_matches_closed_form_of_eq_3_1():
    ctrl = RobotController(P, "follower")
    ctrl.reset(np.zeros(2))
    v = np.array(_run(ctrl, (6.0, -3.0), n=40))
    t = np.arange(1, 41) * P.dt
    closed = P.K_A * (1.0 - np.exp(-t / P.tau_A))[:, None] * np.array([6.0, -3.0])
    np.testing.assert_allclose(v, closed, rtol=1e-12, atol=1e-15)
    assert v[-1, 0] == pytest.approx(P.K_A * 6.0, rel=0.01)        # DC gain K_A
    assert ctrl.mode == 0 and ctrl.proactive_s == [] and not ctrl.fatt.any()


@pytest.mark.parametrize("Qx, F_expected", [
    (0.25, 6.25),                      # rho_T = 0.05 <= d_t: quadratic, xi * 0.05
    (0.10, 10.0),                      # l - d_s = 0.26 > rho_T = 0.2 > d_t: conic, d_t * xi
    (0.02, 10.0 * (0.02 / 0.3 + 0.5)),  # rho_T = 0.28 >= 0.26: m = (d_s - 0.02)/l + 0.02/d_s
    (0.00, 10.0 * 0.04 / 0.3),          # at Q_START: m = d_s / l
])
def test_apf_field_of_eq_3_2_in_each_regime(Qx, F_expected):
    ctrl = RobotController(P, "fixed", target=(0.3, 0.0))
    ctrl.reset(np.zeros(2))                                   # Q_START = (0, 0), l = 0.3
    assert ctrl.mode == 1 and ctrl.proactive_s == [0.0]
    (v,) = _run(ctrl, (0.0, 0.0), Q=(Qx, 0.0))
    np.testing.assert_allclose(ctrl.fatt, [F_expected, 0.0], rtol=1e-12)
    a = np.exp(-P.dt / P.tau_A)                               # V_REF = K_A (1 - a) F_T
    np.testing.assert_allclose(v, P.K_A * (1 - a) * ctrl.fatt, rtol=1e-12)


def test_apf_points_at_the_target_off_axis():
    ctrl = RobotController(P, "fixed", target=(0.3, 0.0))
    ctrl.reset(np.zeros(2))
    _run(ctrl, (0.0, 0.0), Q=(0.2, 0.1))                      # rho_T = sqrt(0.02) > d_t
    np.testing.assert_allclose(ctrl.fatt, 10.0 * np.array([0.1, -0.1]) / np.sqrt(0.02),
                               rtol=1e-12)


def test_target_estimation_on_hand_made_force_histories():
    # settled direction: 30 samples along 30 deg -> target on the r = 0.5 circle from Q
    clf = OnlineClassifier(_Script(["WH"]))
    ctrl = RobotController(P, "adaptive", classifier=clf)
    Q = np.array([0.1, 0.0])
    ctrl.reset(Q)
    u = np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    _run(ctrl, 8.0 * u, Q=Q, n=29)
    assert ctrl.mode == 0 and ctrl.target is None              # buffer of n = 30 not full
    _run(ctrl, 8.0 * u, Q=Q, n=1)
    assert ctrl.mode == 1 and ctrl.proactive_s == [pytest.approx(29 * P.dt)]
    # |Q + s u| = 0.5: s^2 + 2 (u.Q) s + |Q|^2 - 0.25 = 0
    b = float(u @ Q)
    s = -b + np.sqrt(b * b - (Q @ Q - 0.25))
    np.testing.assert_allclose(ctrl.target, Q + s * u, rtol=1e-12)
    np.testing.assert_allclose(ctrl.q_start, Q)
    assert clf.model.calls == 0                 # the classifier starts on the next sample
    _run(ctrl, 8.0 * u, Q=Q, n=1)
    assert clf.model.calls == 1
    # scattered directions: +-0.1 rad alternating -> mean |theta - theta_ave| = 0.1 > 0.08
    ctrl = RobotController(P, "adaptive", classifier=OnlineClassifier(_Script(["WH"])))
    ctrl.reset(Q)
    for i in range(60):
        ang = 0.1 if i % 2 else -0.1
        _run(ctrl, (8.0 * np.cos(ang), 8.0 * np.sin(ang)), Q=Q)
    assert ctrl.mode == 0 and ctrl.target is None
    # "assigned" (training): the settle only times the hand-over; the target is the assigned one
    ctrl = RobotController(P, "assigned", target=(0.4, -0.2))
    ctrl.reset(Q)
    _run(ctrl, 8.0 * u, Q=Q, n=30)
    assert ctrl.mode == 1 and tuple(ctrl.target) == (0.4, -0.2)


def test_voting_buffer_role_switch_and_ramp():
    ramp = int(np.ceil(P.fatt_ramp_s / P.dt))
    Q = np.array([0.1, 0.0])
    F = (8.0, 0.0)
    # oracle: the given codes go through the 20/10 voting buffer
    ctrl = RobotController(P, "oracle")
    ctrl.reset(Q)
    _run(ctrl, F, Q=Q, n=30)                                  # settles on sample 30
    assert ctrl.mode == 1
    procs = []
    for i in range(40):                                       # 15 WH then CD
        _run(ctrl, F, Q=Q, oracle=1 if i < 15 else 2)
        procs.append(ctrl.proc)
        if ctrl.mode == 0:
            break
    # first vote after 20 raw predictions (15 WH + 5 CD -> WH), the next 10 later (the last
    # 20 are 5 WH + 15 CD -> CD), held in between
    assert procs[:19] == [0] * 19 and procs[19] == 1 and procs[20:29] == [1] * 9
    assert procs[29] == 2 and len(procs) == 30
    assert ctrl.follower_s == [pytest.approx((30 + 29) * P.dt)]
    fatt = [np.hypot(*ctrl.fatt)]
    for _ in range(ramp + 2):
        _run(ctrl, (0.0, 0.0), Q=Q)                           # zero force: no re-estimate
        fatt.append(np.hypot(*ctrl.fatt))
    # linear ramp from the decision sample on: scale 1 - (i + 1) dt / fatt_ramp_s until <= 0
    step = P.dt / P.fatt_ramp_s                               # 0.016: zero after 63 steps
    n_pos = int(np.ceil(1.0 / step)) - 1
    full = fatt[0] / (1.0 - step)
    np.testing.assert_allclose(fatt[:n_pos], full * (1.0 - step * (np.arange(n_pos) + 1)),
                               rtol=1e-9)
    assert fatt[n_pos - 1] > 0.0 and fatt[n_pos] == 0.0 and fatt[-1] == 0.0
    assert ctrl.target is None and ctrl.mode == 0
    _run(ctrl, F, Q=Q, n=30)                                  # CD: a fresh estimate
    assert ctrl.mode == 1 and len(ctrl.proactive_s) == 2
    # forest policy: a processed CP makes it a follower for good
    ctrl = RobotController(P, "adaptive", classifier=OnlineClassifier(_Script(["CP"])))
    ctrl.reset(Q)
    _run(ctrl, F, Q=Q, n=30 + 20)
    assert ctrl.mode == 0 and ctrl.proc == 3 and len(ctrl.follower_s) == 1
    _run(ctrl, F, Q=Q, n=200)
    assert ctrl.mode == 0 and len(ctrl.proactive_s) == 1


def test_controller_errors():
    with pytest.raises(ValueError, match="policy"):
        RobotController(P, "leader")
    with pytest.raises(ValueError, match="target"):
        RobotController(P, "fixed")
    with pytest.raises(ValueError, match="classifier"):
        RobotController(P, "adaptive")



# ------------------------------------------------------------------------------------------
# The controller's parameters reach its parts, and its state is float xy (issue 14, point 6).
#
# Each case failed to be caught by the other controller tests under mutation: the estimator's
# ``base_xy`` and ``min_force``, the oracle's voting hop, ``xi`` of the APF, 3-D positions
# (only xy is used), defaults of the voting buffer, and integer inputs stored as float state.

def _params(**kw) -> ControllerParams:
    base = dict(n=3, theta_thr=0.08, boundary_radius_m=1.0, base_xy=(0.0, 0.0),
                vote_window=2, vote_hop=1, fatt_ramp_s=1.0, dt=0.25)
    return ControllerParams(**{**base, **kw})


def _push(ctrl, F_xy, Q=(0.0, 0.0), n=1, **kw):
    F = np.array([F_xy[0], F_xy[1], 0.0])
    for _ in range(n):
        v = ctrl.step(F, np.zeros(3), -F, np.zeros(3), np.asarray(Q), **kw)
    return v


def test_estimator_uses_the_base_and_the_minimum_force_of_the_params():
    # boundary circle of radius 1 about the base (0.5, 0): from Q = (0.5, 0) along +y the
    # target is (0.5, 1)
    c = RobotController(_params(base_xy=(0.5, 0.0), estimator_min_force_N=3.0), "oracle")
    c.reset([0.5, 0.0])
    _push(c, (0.0, 2.0), Q=(0.5, 0.0), n=5, oracle_code=1)  # |F| = 2 < 3 N: ignored
    assert c.mode == 0
    _push(c, (0.0, 4.0), Q=(0.5, 0.0), n=3, oracle_code=1)
    assert c.mode == 1
    np.testing.assert_allclose(c.target, [0.5, 1.0])


def test_oracle_votes_with_the_params_hop_and_codes_default_to_none():
    c = RobotController(_params(), "oracle")
    c.reset([0.0, 0.0])
    _push(c, (4.0, 0.0), n=3)
    assert c.mode == 1
    _push(c, (4.0, 0.0))  # no oracle_code given: raw 0 (None)
    assert (c.raw, c.proc) == (0, 0)
    _push(c, (4.0, 0.0), oracle_code=1)  # window [0, 1]: tie -> the newer WH
    assert (c.raw, c.proc) == (1, 1) and c.mode == 1
    _push(c, (4.0, 0.0), oracle_code=2)  # hop 1: the next vote [1, 2] -> CD
    assert (c.raw, c.proc) == (2, 2) and c.mode == 0


def test_apf_uses_the_params_xi_and_only_xy_of_3d_positions():
    # xi = 50 N/m: conic plateau d_t xi = 4 N; at Q_START the ramp gives m = d_s / l
    c = RobotController(_params(xi=50.0), "oracle")
    Q = np.array([0.0, 0.0, 0.7])  # z is the carrying height: ignored
    c.reset(Q)
    _push(c, (4.0, 0.0), Q=Q, n=3)
    assert c.mode == 1 and c.q_start.tolist() == [0.0, 0.0]
    np.testing.assert_allclose(c.target, [1.0, 0.0])
    np.testing.assert_allclose(c.fatt, [4.0 * 0.04 / 1.0, 0.0], rtol=1e-12)
    # half-way: rho_T = 0.5, conic regime, |F| = d_t xi = 4 N
    _push(c, (4.0, 0.0), Q=(0.5, 0.0, 0.7), oracle_code=1)
    np.testing.assert_allclose(c.fatt, [4.0, 0.0], rtol=1e-12)
    f = RobotController(_params(xi=50.0), "fixed", target=(0.05, 0.0))
    f.reset([0.0, 0.0])
    _push(f, (0.0, 0.0), Q=(0.02, 0.0, 1.0))  # quadratic well: -xi (Q - Q_T)
    np.testing.assert_allclose(f.fatt, [1.5, 0.0], rtol=1e-12)


def test_integer_positions_and_targets_are_stored_as_float_xy():
    c = RobotController(_params(), "assigned", target=[1, 0])
    assert c.assigned.dtype == np.float64
    c.reset(np.array([0, 0]))
    assert c.q_start.dtype == np.float64
    _push(c, (4.0, 0.0), Q=np.array([0, 0]), n=3)
    assert c.mode == 1 and c.q_start.dtype == np.float64 and c.q_start.tolist() == [0.0, 0.0]
    from hapsal.hri.target import TargetEstimator

    assert TargetEstimator(base_xy=(0, 1)).base_xy.dtype == np.float64
    v = _push(c, (4.0, 0.0), Q=np.array([0, 0]))
    assert v.dtype == np.float64 and math.isfinite(float(v[0]))
    assert v[0] > 0 == pytest.approx(v[1])



# ------------------------------------------------------------------------------------------
# Hand-worked cases for the pHRI helpers: controller constants from the config, task
# metrics (Section 3.2.2.1.1) and the pooled online-quality table.

ROOT = Path(__file__).resolve().parents[2]


def test_controller_params_from_the_config_section():
    from hapsal.config import ConfigError

    sec = {
        "sample_rate_hz": 250,
        "geometry": {"boundary_radius_m": 0.7, "base_xy": [0.1, -0.2]},
        "controller": {"K_A": 0.02, "tau_A": 0.06, "n": 25, "theta_thr": 0.1,
                       "estimator_min_force_N": 4.0, "estimator_ray": "last_sample",
                       "q_start": "estimate", "after_cp": "reestimate", "d_t": 0.09,
                       "d_s": 0.05, "xi": 100.0, "fatt_ramp_s": 0.4, "vote_window": 7,
                       "vote_hop": 3}}
    p = ControllerParams.from_config(hri_config(sec))
    assert p == ControllerParams(K_A=0.02, tau_A=0.06, n=25, theta_thr=0.1,
                                 estimator_min_force_N=4.0, estimator_ray="last_sample",
                                 q_start="estimate", after_cp="reestimate", d_t=0.09,
                                 d_s=0.05, xi=100.0, fatt_ramp_s=0.4, vote_window=7,
                                 vote_hop=3, boundary_radius_m=0.7, base_xy=(0.1, -0.2),
                                 dt=1 / 250)
    assert isinstance(p.n, int) and isinstance(p.vote_hop, int) and isinstance(p.xi, float)
    # a key the schema defaults is read strictly: left out, it is an error, not the code's
    # default (the validated config always holds it; issue 24)
    sec = dict(sec)
    sec["controller"] = {k: v for k, v in sec["controller"].items()
                         if k != "estimator_min_force_N"}
    with pytest.raises(ConfigError, match=r"twin_hri\.controller\.estimator_min_force_N: not "
                       "passed"):
        ControllerParams.from_config(hri_config(sec))
    # the shipped config gives the Section 3.2 values
    shipped = yaml.safe_load((ROOT / "config/sections/twin_hri.yaml").read_text())
    q = ControllerParams.from_config(hri_config(shipped["twin_hri"]))
    assert (q.K_A, q.tau_A, q.n, q.vote_window, q.vote_hop) == (0.0167, 0.054, 30, 20, 10)
    assert q.dt == pytest.approx(1 / 125)



# ------------------------------------------------------------------------------------------
# pHRI tests written against surviving mutants (issue 14, point 6).
#
# Hand-worked values for the admittance law (eq. 3.1), the APF (eq. 3.2), the target
# estimation and voting (3.1.3, 3.2.2.1.1), the controller's role switch (Figure 3.3), the
# task metrics (3.2.2.1.1) and the online forest.  The forest here has 8 trees so that its ONNX
# conversion takes about a second: ``benchmarks/mutation.py`` runs these instead of the
# 100-tree forest tests (the ``forest`` fixture of tests/hri/test_online.py).

# ------------------------------------------------------------------ controller (Fig. 3.3)
def _ctrl_params(**kw):
    from hapsal.hri.controller import ControllerParams

    base = dict(n=3, theta_thr=0.08, boundary_radius_m=1.0, base_xy=(0.0, 0.0),
                vote_window=2, vote_hop=1, fatt_ramp_s=1.0, dt=0.25)  # ramp step 0.25 exact
    return ControllerParams(**{**base, **kw})


def _push_2(ctrl, F_xy, Q=(0.0, 0.0), n=1, oracle=0):
    F = np.array([F_xy[0], F_xy[1], 0.0])
    for _ in range(n):
        v = ctrl.step(F, np.zeros(3), -F, np.zeros(3), np.asarray(Q, float), oracle_code=oracle)
    return v


def test_controller_constructor_messages_and_defaults():
    from hapsal.hri.controller import POLICIES, ControllerParams, RobotController

    assert POLICIES == ("follower", "fixed", "assigned", "adaptive", "oracle")
    p = ControllerParams()
    assert (p.K_A, p.tau_A, p.n, p.theta_thr, p.d_t, p.d_s, p.xi) == (
        0.0167, 0.054, 30, 0.08, 0.08, 0.04, 125.0)
    assert (p.vote_window, p.vote_hop, p.fatt_ramp_s, p.boundary_radius_m) == (20, 10, 0.5, 0.65)
    assert p.dt == 1 / 125 and p.base_xy == (0.0, 0.0) and p.estimator_min_force_N == 0.0
    with pytest.raises(ValueError, match=r"^RobotController: unknown policy 'leader'; use one "
                                         r"of \('follower', 'fixed', 'assigned', 'adaptive', "
                                         r"'oracle'\)$"):
        RobotController(p, "leader")
    for pol in ("fixed", "assigned"):
        with pytest.raises(ValueError, match=rf"^RobotController: policy '{pol}' needs a "
                                             r"target \(xy\)$"):
            RobotController(p, pol)
    with pytest.raises(ValueError, match=r"^RobotController: policy 'adaptive' \(C3\) needs "
                                         r"classifier \(hapsal\.hri\.online\.OnlineClassifier"):
        RobotController(p, "adaptive")
    RobotController(p, "oracle")  # the oracle needs no classifier
    tgt = np.array([0.3, -0.2, 0.9])
    c = RobotController(p, "assigned", target=tgt)
    tgt[0] = 5.0  # the controller keeps its own xy copy
    assert c.assigned.tolist() == [0.3, -0.2]


def test_controller_reset_clears_a_used_controller():
    from hapsal.hri.controller import RobotController

    p = _ctrl_params()
    c = RobotController(p, "oracle")
    c.reset([0.1, 0.0, 0.5])
    assert c.q_start.tolist() == [0.1, 0.0]
    _push_2(c, (4.0, 0.0), Q=(0.1, 0.0), n=3)  # settles on the 3rd sample
    assert c.mode == 1 and c.proactive_s == [0.5] and c.classifying
    _push_2(c, (4.0, 0.0), Q=(0.1, 0.0), n=2, oracle=2)  # 2 CD codes -> processed CD
    assert c.mode == 0 and c.ramping and c.follower_s == [1.0] and not c.classifying
    c.reset(np.array([0.2, 0.0]))
    assert (c.k, c.mode, c.target, c.scale, c.ramping, c.allow_estimate) == (
        0, 0, None, 0.0, False, True)
    assert (c.raw, c.proc, c.proactive_s, c.follower_s) == (0, 0, [], [])
    assert c.q_start.tolist() == [0.2, 0.0] and not c.fatt.any() and c.fatt.shape == (2,)
    assert c._voter.output is None and not c._estimator._buf
    v = _push_2(c, (0.0, 0.0), Q=(0.2, 0.0))
    assert not v.any()  # the admittance state was cleared too
    fixed = RobotController(p, "fixed", target=(0.5, 0.0))
    fixed.reset([0.0, 0.0])
    assert fixed.mode == 1 and fixed.scale == 1.0 and fixed.proactive_s == [0.0]
    assert not fixed.ramping and not fixed.classifying and fixed.target.tolist() == [0.5, 0.0]


def test_controller_oracle_logs_codes_and_re_estimates_from_a_fresh_buffer():
    from hapsal.hri.controller import RobotController

    p = _ctrl_params()
    c = RobotController(p, "oracle")
    c.reset([0.0, 0.0])
    _push_2(c, (4.0, 0.0), n=3)
    assert c.mode == 1 and c.raw == 0 and c.proc == 0  # switch sample: classifier off
    np.testing.assert_allclose(c.target, [1.0, 0.0])
    _push_2(c, (4.0, 0.0), oracle=1)
    assert (c.raw, c.proc) == (1, 0)  # window of 2 not full yet
    _push_2(c, (4.0, 0.0), oracle=3)
    assert (c.raw, c.proc) == (3, 3)  # tie 1/3 -> the newer CP: follower for good
    assert c.mode == 0 and not c.allow_estimate and c.follower_s == [1.0]  # k = 4
    _push_2(c, (4.0, 0.0), n=20)
    assert c.mode == 0 and c.proactive_s == [0.5]
    # CD: re-estimate once the ramp has ended, from a fresh buffer of n = 3 samples (the
    # same force direction as before, so stale angles would settle at once)
    c.reset([0.0, 0.0])
    _push_2(c, (4.0, 0.0), n=3)
    _push_2(c, (4.0, 0.0), n=2, oracle=2)
    assert c.mode == 0 and c.allow_estimate and c.ramping
    scales = []
    for _ in range(3):
        _push_2(c, (4.0, 0.0))
        scales.append((c.scale, c.target is None, c.ramping))
    # scale 1 -> 0.75 (decision sample), then 0.5, 0.25, 0.0 exactly: target dropped at 0
    assert scales == [(0.5, False, True), (0.25, False, True), (0.0, True, False)]
    _push_2(c, (4.0, 0.0), n=2)  # 1st and 2nd angle of the fresh buffer
    assert c.mode == 0
    _push_2(c, (4.0, 0.0))
    assert c.mode == 1 and len(c.proactive_s) == 2
    np.testing.assert_allclose(c.target, [1.0, 0.0])


def test_controller_ramp_scales_the_attractive_force():
    from hapsal.hri.controller import RobotController

    p = _ctrl_params(boundary_radius_m=0.5)
    c = RobotController(p, "oracle")
    c.reset([0.0, 0.0])
    _push_2(c, (4.0, 0.0), n=3)
    np.testing.assert_allclose(c.target, [0.5, 0.0])
    np.testing.assert_allclose(c.fatt, [10.0 * 0.04 / 0.5, 0.0])  # at Q_START: m = d_s / l
    _push_2(c, (4.0, 0.0), oracle=2)
    _push_2(c, (4.0, 0.0), oracle=2)  # processed CD: scale 0.75 on the decision sample
    np.testing.assert_allclose(c.fatt, [0.75 * 0.8, 0.0])
    _push_2(c, (4.0, 0.0))
    np.testing.assert_allclose(c.fatt, [0.5 * 0.8, 0.0])
    # V_REF integrates F_H + F_ATT through the admittance (eq. 3.1)
    a = math.exp(-p.dt / p.tau_A)
    v0 = c._adm.y.copy()
    v = _push_2(c, (4.0, 0.0))
    np.testing.assert_allclose(v, a * v0 + p.K_A * (1 - a) * (np.array([4.0, 0.0]) + c.fatt))


def test_controller_assigned_policy_never_classifies():
    from hapsal.hri.controller import RobotController

    clf = OnlineClassifier(ScriptedModel(["CD"]), feature_fn=lambda *w: np.zeros(30), window=2,
                           hop=1)
    c = RobotController(_ctrl_params(), "assigned", target=(0.4, 0.3), classifier=clf)
    c.reset([0.0, 0.0])
    _push_2(c, (4.0, 0.0), n=20)
    assert c.mode == 1 and not c.classifying and clf.model.seen == []
    assert c.target.tolist() == [0.4, 0.3] and c.q_start.tolist() == [0.0, 0.0]
    ad = RobotController(_ctrl_params(), "adaptive", classifier=clf)
    ad.reset([0.0, 0.0])
    _push_2(ad, (4.0, 0.0), n=3)
    assert ad.classifying
    _push_2(ad, (4.0, 0.0), n=2)  # CD, CD -> processed CD
    assert len(clf.model.seen) == 2 and ad.mode == 0 and (ad.raw, ad.proc) == (2, 2)


@pytest.mark.parametrize("key", ["q_start", "after_cp", "estimator_ray", "vote_window"])
def test_controller_params_without_a_key_the_rule_passes_stop_naming_it(key):
    """The twin's controller keys are read strictly (issue 24): a twin_hri section as a rule
    passes it, one controller key left out, is one ConfigError line naming that key; the
    schema-defaulted four no longer fall back to the dataclass's defaults."""
    from hapsal.config import ConfigError, load_config
    from hapsal.config_models import params_section

    sec = load_config()["twin_hri"]
    sec["controller"] = {k: v for k, v in sec["controller"].items() if k != key}
    passed = params_section("twin_hri", sec)
    with pytest.raises(ConfigError) as err:
        ControllerParams.from_config(passed)
    assert str(err.value) == (
        f"--params-json: twin_hri.controller.{key}: not passed by the rule. Fix: add "
        f"'controller.{key}' to the rule's stage_params('twin_hri', ...) in workflow/rules/, "
        "or run the stage by hand with --config FILE (the whole config).")
