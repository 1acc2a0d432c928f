"""The controller's parameters reach its parts, and its state is float xy (issue 14, point 6).

Each case failed to be caught by the other controller tests under mutation: the estimator's
``base_xy`` and ``min_force``, the oracle's voting hop, ``xi`` of the APF, 3-D positions
(only xy is used), defaults of the voting buffer, and integer inputs stored as float state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hapsal.hri.controller import ControllerParams, RobotController
from hapsal.hri.voting import VotingBuffer


def _params(**kw) -> ControllerParams:
    base = dict(n=3, theta_thr=0.08, boundary_radius_m=1.0, base_xy=(0.0, 0.0),
                vote_window=2, vote_hop=1, fatt_ramp_s=1.0, dt=0.25)
    return ControllerParams(**{**base, **kw})


def _push(ctrl, F_xy, Q=(0.0, 0.0), n=1, **kw):
    F = np.array([F_xy[0], F_xy[1], 0.0])
    for _ in range(n):
        v = ctrl.step(F, np.zeros(3), -F, np.zeros(3), np.asarray(Q), **kw)
    return v


def test_voting_buffer_defaults_are_the_papers_20_10():
    vb = VotingBuffer()
    assert (vb.window, vb.hop) == (20, 10)
    out = [vb.push("WH") for _ in range(30)]
    assert out[18] is None and out[19] == "WH"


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
