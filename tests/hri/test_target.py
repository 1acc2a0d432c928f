"""Target estimation as Section 3.1.3 states it, on hand-made force histories.

The buffer of n angles "settles" when the mean absolute deviation from the circular mean is
below theta_THR; the ray runs from the current object position along that settled (mean)
direction to the virtual circular boundary; no force floor; Q_START of eq. 3.2 is the
object's position at the start of the trial.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hapsal.hri.apf import attractive_force
from hapsal.hri.controller import ControllerParams, RobotController
from hapsal.hri.target import (
    TargetEstimator,
    circular_mean,
    force_direction_settled,
    ray_circle_intersection,
)

Z3 = np.zeros(3)


def _hit(Q, ang, r):
    """Hand-worked forward root of |Q + s u| = r for u = (cos ang, sin ang)."""
    u = np.array([np.cos(ang), np.sin(ang)])
    b = float(u @ Q)
    return Q + (-b + np.sqrt(b * b - (Q @ Q - r * r))) * u


def test_ray_runs_along_the_buffers_mean_direction_not_the_last_sample():
    # 29 samples at +0.02 rad and a last one at -0.10 rad: mean |dev| is small (settled) but
    # the last sample points 0.12 rad away from the others
    angs = [0.02] * 29 + [-0.10]
    Q = np.array([0.1, 0.0])
    est = TargetEstimator(n=30, theta_thr=0.08, boundary_radius=0.5)
    out = [est.update(8.0 * np.array([np.cos(a), np.sin(a)]), Q) for a in angs]
    assert all(o is None for o in out[:-1])
    mean = circular_mean(np.array(angs))
    assert mean == pytest.approx(0.016, abs=1e-4)        # (29*0.02 - 0.10)/30 = 0.016
    np.testing.assert_allclose(out[-1], _hit(Q, mean, 0.5), rtol=1e-12)
    # the earlier reading aims along the last sample: a different point, 0.116 rad away
    last = TargetEstimator(n=30, theta_thr=0.08, boundary_radius=0.5, ray="last_sample")
    for a in angs:
        res = last.update(8.0 * np.array([np.cos(a), np.sin(a)]), Q)
    np.testing.assert_allclose(res, _hit(Q, -0.10, 0.5), rtol=1e-12)
    assert np.linalg.norm(res - out[-1]) > 0.04


def test_mean_direction_wraps_around_pi():
    # angles just either side of +-pi: circular mean pi, not 0
    angs = [np.pi - 0.01, -np.pi + 0.01] * 15
    est = TargetEstimator(n=30, theta_thr=0.08, boundary_radius=0.5)
    Q = np.array([0.1, 0.0])
    for a in angs:
        res = est.update(np.array([np.cos(a), np.sin(a)]), Q)
    np.testing.assert_allclose(res, [-0.5, 0.0], atol=1e-12)


def test_no_force_floor_small_forces_settle_too():
    # 0.3-N forces (below the former 5-N floor) along 45 deg settle after n samples
    est = TargetEstimator(n=5, theta_thr=0.08, boundary_radius=1.0)
    F = 0.3 * np.array([np.cos(np.pi / 4), np.sin(np.pi / 4)])
    out = [est.update(F, np.zeros(2)) for _ in range(5)]
    assert out[:4] == [None] * 4
    np.testing.assert_allclose(out[4], [np.sqrt(0.5), np.sqrt(0.5)], rtol=1e-12)
    # with the (optional, not the paper's) 5-N floor the same history gives nothing
    floor = TargetEstimator(n=5, theta_thr=0.08, boundary_radius=1.0, min_force=5.0)
    assert all(floor.update(F, np.zeros(2)) is None for _ in range(50))
    # the only guard: an exactly-zero force has no direction and is skipped, not counted
    z = TargetEstimator(n=2, theta_thr=0.08, boundary_radius=1.0)
    assert z.update([0.0, 0.0], np.zeros(2)) is None
    assert z.update([1.0, 0.0], np.zeros(2)) is None      # only one sample in the buffer
    np.testing.assert_allclose(z.update([1.0, 0.0], np.zeros(2)), [1.0, 0.0])


def test_bad_ray_option_names_the_config_key():
    with pytest.raises(ValueError, match="estimator_ray"):
        TargetEstimator(ray="mean")
    with pytest.raises(ValueError, match="q_start"):
        RobotController(ControllerParams(q_start="later"), "follower")


def _drive(ctrl, F_xy, Qs):
    F = np.array([F_xy[0], F_xy[1], 0.0])
    for Q in Qs:
        ctrl.step(F, Z3, -F, Z3, np.asarray(Q, float))


def test_q_start_is_the_position_at_the_trial_start():
    P = ControllerParams(boundary_radius_m=0.5, n=30)
    start = np.array([0.1, 0.0])
    # the object has moved 3 cm along x by the time the direction settles
    Qs = [start + [0.001 * k, 0.0] for k in range(31)]
    ctrl = RobotController(P, "oracle")
    ctrl.reset(start)
    _drive(ctrl, (6.0, 0.0), Qs[:30])
    assert ctrl.mode == 1
    np.testing.assert_allclose(ctrl.q_start, start)          # not Qs[29]
    np.testing.assert_allclose(ctrl.target, [0.5, 0.0], atol=1e-12)
    # F_ATT of the next sample uses l = |start - target| = 0.4 (hand-worked regime 3 ramp)
    _drive(ctrl, (6.0, 0.0), Qs[30:31])
    Q = Qs[30]
    rho_S = 0.03
    m = (0.04 - rho_S) / 0.4 + rho_S / 0.04
    np.testing.assert_allclose(ctrl.fatt, [10.0 * m, 0.0], rtol=1e-12)
    np.testing.assert_allclose(ctrl.fatt, attractive_force(Q, [0.5, 0.0], start))
    # the earlier reading takes the position at the estimate
    old = RobotController(ControllerParams(boundary_radius_m=0.5, n=30, q_start="estimate"),
                          "oracle")
    old.reset(start)
    _drive(old, (6.0, 0.0), Qs[:30])
    np.testing.assert_allclose(old.q_start, Qs[29])


def test_defaults_are_the_papers_reading():
    p = ControllerParams()
    assert (p.estimator_min_force_N, p.estimator_ray, p.q_start) == (0.0, "settled_mean",
                                                                     "trial_start")
    from twin_data import hri_config

    from hapsal.config import load_workflow_config

    ctl = ControllerParams.from_config(hri_config(load_workflow_config()["twin_hri"]))
    assert (ctl.estimator_min_force_N, ctl.estimator_ray, ctl.q_start) == (
        0.0, "settled_mean", "trial_start")



# ------------------------------------------------------------------------------------------
# Chapter 3 controller pieces: admittance (3.1), APF (3.2), target estimation, voting,
# online forest, task metrics.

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



# ------------------------------------------------------------------------------------------
# Hand-worked cases for the pHRI helpers: controller constants from the config, task
# metrics (Section 3.2.2.1.1) and the pooled online-quality table.

# ---------------------------------------------------------------- target estimation (3.1.3)
def test_force_direction_settled_hand_worked():
    from hapsal.hri.target import _wrap, force_angle, force_direction_settled

    assert force_direction_settled([]) is False
    # +-0.07 about 0: mean |deviation| = 0.07 < 0.08 (the default threshold)
    assert force_direction_settled([0.07, -0.07]) is True
    assert force_direction_settled([0.09, -0.09]) is False
    assert force_direction_settled([0.09, -0.09], thr=0.1) is True
    assert force_direction_settled([0.05, -0.05], thr=0.05) is False  # strictly below
    # around +-pi: the circular mean is pi, deviations 0.05 -> settled
    assert force_direction_settled([np.pi - 0.05, -np.pi + 0.05]) is True
    assert force_direction_settled([1.0]) is True  # one sample has no spread
    np.testing.assert_allclose(_wrap([1.5 * np.pi, -1.5 * np.pi, 0.5]),
                               [-0.5 * np.pi, 0.5 * np.pi, 0.5])
    np.testing.assert_allclose(force_angle([[0.0, 2.0], [-1.0, 0.0]]), [np.pi / 2, np.pi])


def test_ray_circle_intersection_hand_worked():
    from hapsal.hri.target import ray_circle_intersection

    # from (0.3, 0.4) along +x to the unit circle about the origin:
    # s^2 + 0.6 s + (0.25 - 1) = 0 -> s = -0.3 + sqrt(0.09 + 0.75)
    P = np.array([0.3, 0.4])
    hit = ray_circle_intersection(P, [2.0, 0.0], [0.0, 0.0], 1.0)  # u is normalised
    np.testing.assert_allclose(hit, [0.3 - 0.3 + np.sqrt(0.84), 0.4])
    assert np.hypot(*hit) == pytest.approx(1.0)
    # off-centre circle
    hit = ray_circle_intersection([2.0, 3.0], [0.0, 1.0], [2.0, 2.0], 2.0)
    np.testing.assert_allclose(hit, [2.0, 4.0])
    # outside, pointing at the circle: the near intersection first
    hit = ray_circle_intersection([-3.0, 0.0], [1.0, 0.0], [0.0, 0.0], 1.0)
    np.testing.assert_allclose(hit, [-1.0, 0.0])
    assert ray_circle_intersection([-3.0, 0.0], [-1.0, 0.0], [0.0, 0.0], 1.0) is None
    assert ray_circle_intersection([-3.0, 0.0], [0.0, 1.0], [0.0, 0.0], 1.0) is None  # miss
    assert ray_circle_intersection([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], 1.0) is None


def test_target_estimator_buffer_and_threshold():
    from hapsal.hri.target import TargetEstimator

    est = TargetEstimator(n=3, theta_thr=0.08, boundary_radius=1.0, base_xy=(0.0, 0.0),
                          min_force=2.0)
    Q = np.array([0.0, 0.0])
    assert est.update([1.0, 0.0], Q) is None  # below min_force: skipped
    assert est.update([0.0, 0.0], Q) is None
    assert est.update([5.0, 0.0], Q) is None and est.update([5.0, 0.0], Q) is None
    np.testing.assert_allclose(est.update([5.0, 0.0], Q), [1.0, 0.0])  # 3rd kept sample
    est.reset()
    assert est.update([5.0, 0.0], Q) is None  # the buffer starts again
    scattered = TargetEstimator(n=2, theta_thr=0.08, boundary_radius=1.0)
    scattered.update([1.0, 0.0], Q)
    assert scattered.update([0.0, 1.0], Q) is None  # 90 deg apart: not settled
    with pytest.raises(ValueError, match=r"n >= 1, theta_thr > 0 and boundary_radius > 0"):
        TargetEstimator(n=0)
    with pytest.raises(ValueError, match=r"got 3, 0.0, 1.0"):
        TargetEstimator(n=3, theta_thr=0.0, boundary_radius=1.0)
    with pytest.raises(ValueError, match="boundary_radius"):
        TargetEstimator(boundary_radius=0.0)
    e = TargetEstimator()
    assert (e.n, e.theta_thr, e.boundary_radius, e.min_force) == (30, 0.08, 0.65, 0.0)
    assert e.base_xy.tolist() == [0.0, 0.0]



# ------------------------------------------------------------------------------------------
# pHRI tests written against surviving mutants (issue 14, point 6).
#
# Hand-worked values for the admittance law (eq. 3.1), the APF (eq. 3.2), the target
# estimation and voting (3.1.3, 3.2.2.1.1), the controller's role switch (Figure 3.3), the
# task metrics (3.2.2.1.1) and the online forest.  The forest here has 8 trees so that its ONNX
# conversion takes about a second: ``benchmarks/mutation.py`` runs these instead of the
# 100-tree forest tests (the ``forest`` fixture of tests/hri/test_online.py).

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
    # the ray runs along the buffer's mean angle (cos/sin of it): exact to rounding
    np.testing.assert_allclose(one.update([0.0, 1.0], Q), [0.0, 1.0], atol=1e-12)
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
    np.testing.assert_allclose(one.update([0.0, 2.0, 50.0], [0.0, 0.0, 3.0]), [0.0, 1.0],
                               atol=1e-12)


def test_target_estimator_buffer_slides_and_uses_its_threshold():
    from hapsal.hri.target import TargetEstimator

    Q = np.zeros(2)
    est = TargetEstimator(n=2, theta_thr=0.08, boundary_radius=1.0)
    assert est.update([1.0, 0.0], Q) is None
    assert est.update([0.0, 1.0], Q) is None  # 90 deg apart
    np.testing.assert_allclose(est.update([0.0, 1.0], Q), [0.0, 1.0],
                               atol=1e-12)  # the old angle left
    # the angles are of the force direction: (1, 0.5) and (-1, 0.5) are 2.2 rad apart
    wide = TargetEstimator(n=2, theta_thr=0.5, boundary_radius=1.0)
    wide.update([1.0, 0.5], Q)
    assert wide.update([-1.0, 0.5], Q) is None
    # the estimator's own theta_thr (0.5), not the default 0.08: 0 and 0.3 rad settle, and
    # the ray runs along their mean direction, 0.15 rad (3.1.3: the settled direction)
    wide.reset()
    wide.update([1.0, 0.0], Q)
    hit = wide.update([math.cos(0.3), math.sin(0.3)], Q)
    np.testing.assert_allclose(hit, [math.cos(0.15), math.sin(0.15)])
    assert est.base_xy.dtype == np.float64


def test_target_estimator_rejects_each_bad_argument_alone():
    from hapsal.hri.target import TargetEstimator

    for kw in ({"n": 0}, {"theta_thr": 0.0}, {"theta_thr": -0.1}, {"boundary_radius": 0.0},
               {"boundary_radius": -1.0}):
        with pytest.raises(ValueError, match=r"^TargetEstimator: n >= 1, theta_thr > 0 and "
                                             r"boundary_radius > 0 required \(got "):
            TargetEstimator(**kw)
