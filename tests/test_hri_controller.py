"""The robot controller object in isolation (Figures 3.2/3.3, eqs. 3.1-3.2, 3.1.3, voting)."""

from __future__ import annotations

import numpy as np
import pytest

from hapsal.hri.controller import ControllerParams, RobotController
from hapsal.hri.online import OnlineClassifier

P = ControllerParams(boundary_radius_m=0.5, base_xy=(0.0, 0.0), estimator_min_force_N=0.0)
Z3 = np.zeros(3)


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
