"""One 1 kHz step of a partner's intention state machine (Sections 2.1.3-2.1.4), compiled.

:func:`update` dispatches on the state: run a primitive (gated by the tracking error, the
subject yields or retracts when resisted), settle, react, hold (moving part-way for a
compromise, weakening, or giving in), follow, release, grasp. It transcribes the reference
agent's ``update`` (``_Agent`` of tests/twin_hhi_reference.py) with the arrays of
:mod:`hapsal.twin.hhi.agent`; ``obs`` as in :mod:`hapsal.twin.hhi.plan`.
"""

from __future__ import annotations

import math

from numba import njit

from hapsal.twin.hhi.agent import (
    FOLLOW,
    GRASP,
    HOLD,
    KD,
    KT,
    KU,
    M_COMPROMISE,
    P_DECAY,
    P_EY_M,
    P_EY_RAD,
    P_FOLK,
    P_FOLTAU,
    P_FOLTAU_ROT,
    P_FOLTAU_V,
    P_GFREE_R,
    P_GFREE_T,
    P_GMAX,
    P_GRAMP,
    P_GSTALL_R,
    P_GSTALL_T,
    P_MIN_HOLD,
    P_MODE,
    P_PA_F,
    P_PA_T,
    P_PA_TIME,
    P_PARTNER_GRIP,
    P_POST_DWELL,
    P_PQ_DWELL,
    P_PQ_F,
    P_PQ_T,
    P_PUT_DOWN,
    P_RELEASE,
    P_SETTLE,
    P_SUBJECT,
    P_TGO,
    P_TGRASP,
    P_VQ,
    P_WQ,
    P_WRAMP,
    P_YIELD_T,
    PRE,
    REACT,
    RELEASE,
    RUN,
    S_ACT_T,
    S_AREF,
    S_DP,
    S_GATED,
    S_GRIP,
    S_HM,
    S_HM_D,
    S_HM_R0,
    S_HM_T,
    S_HM_T0,
    S_IDX,
    S_INT_F,
    S_INT_T,
    S_INTENT,
    S_KF,
    S_KFR,
    S_KIND,
    S_L,
    S_P0,
    S_PACT,
    S_REF,
    S_RESIST,
    S_RETR,
    S_S,
    S_STATE,
    S_T,
    S_TIMER,
    S_TMARK,
    S_TW,
    S_TWEAK,
    S_U,
    S_VREF,
    S_WF,
    SETTLE,
)
from hapsal.twin.hhi.plan import (
    _pmax,
    _pmin,
    _set4,
    felt_push,
    finish,
    mj,
    plan_next,
    retract,
    start,
    yield_,
)


@njit(cache=True)
def _tracking_error(S, kind: int, obs) -> float:
    """How far the object lags the own plan along it (m, or rad for a rotation)."""
    p = mj(S[S_S])[0]
    if kind == KT:
        return S[S_L] * p - ((obs[0] - S[S_P0]) * S[S_U] + (obs[1] - S[S_P0 + 1]) * S[S_U + 1]
                             + (obs[2] - S[S_P0 + 2]) * S[S_U + 2])
    d = S[S_DP + 3]
    return (d * p - (obs[3] - S[S_P0 + 3])) * (1.0 if d >= 0 else -1.0)


@njit(cache=True)
def _resisted(P, S, kind: int, e: float, dt: float, obs) -> bool:
    """Subject: resisted = lagging the own plan while the object makes no progress toward
    the goal (a partner that gives way is felt as progress); True once sustained for the
    yield time."""
    if kind == KT:
        lim = P[P_EY_M]
        moving = (obs[7] * S[S_U] + obs[8] * S[S_U + 1] + obs[9] * S[S_U + 2]) > P[P_VQ]
    else:
        lim = P[P_EY_RAD]
        moving = obs[10] * (1.0 if S[S_DP + 3] >= 0 else -1.0) > P[P_WQ]
    if e > lim and not moving:
        S[S_RESIST] = S[S_RESIST] + dt
    else:
        S[S_RESIST] = _pmax(0.0, S[S_RESIST] - dt)
    return S[S_RESIST] >= P[P_YIELD_T]


@njit(cache=True)
def _run(P, S, ti, tf, rts, speeds, t: float, dt: float, obs) -> None:
    """Advance the running primitive's phase (gated by the tracking error) and reference."""
    kind = int(S[S_KIND])
    g = 1.0
    if S[S_GATED] != 0.0:
        e = _tracking_error(S, kind, obs)
        free = P[P_GFREE_T] if kind == KT else P[P_GFREE_R]
        stall = P[P_GSTALL_T] if kind == KT else P[P_GSTALL_R]
        g = _pmin(P[P_GMAX], _pmax(0.0, (stall - e) / (stall - free)))
        if P[P_SUBJECT] != 0.0 and _resisted(P, S, kind, e, dt, obs):
            if int(P[P_MODE]) == M_COMPROMISE and S[S_RETR] == 0.0:
                retract(P, S, ti, speeds, t, obs)
            else:
                yield_(P, S, t, obs)
            return
    sd = g / S[S_T]
    S[S_S] += sd * dt
    p, dps, ddps = mj(S[S_S])
    v = dps * sd
    a = ddps * sd * sd
    for k in range(4):
        S[S_REF + k] = S[S_P0 + k] + S[S_DP + k] * p
        S[S_VREF + k] = S[S_DP + k] * v
        S[S_AREF + k] = S[S_DP + k] * a
    if kind == KU:
        S[S_WF] = mj((t - S[S_TMARK]) / P[P_WRAMP])[0]
    if S[S_S] >= 1.0:
        _set4(S, S_VREF, 0.0, 0.0, 0.0, 0.0)
        _set4(S, S_AREF, 0.0, 0.0, 0.0, 0.0)
        if kind == KD:
            S[S_STATE] = RELEASE
            S[S_TMARK] = t
        else:
            S[S_STATE] = SETTLE
            S[S_TIMER] = 0.0
            S[S_INTENT + 4] = 0


@njit(cache=True)
def _dragged_away(P, S, obs) -> bool:
    """A weakened holder feels its partner still push: the object's offset from the hold
    reference grows (the time derivative of the squared offset, horizontal and yaw, each in
    units of the partners' stillness thresholds, is positive). An object that moves back
    toward the hold (the holder's own spring, once the partner has yielded) or only sinks
    is no push; giving in to it left both partners following, nobody holding the pose, and
    the object sank to the table (CHANGELOG, Fixed)."""
    dy, dz = obs[1] - S[S_REF + 1], obs[2] - S[S_REF + 2]
    dpsi = obs[3] - S[S_REF + 3]
    vq, wq = P[P_VQ], P[P_WQ]
    return (dy * obs[8] + dz * obs[9]) / (vq * vq) + dpsi * obs[10] / (wq * wq) > 0.0


@njit(cache=True)
def _hold(P, S, ti, tf, rts, speeds, targets, t: float, dt: float, obs) -> None:
    """Hold until the partner's attempt has faded (quiet for a dwell); if the partner never
    pushed, at least for min_hold so that it gets the chance to."""
    if S[S_HM] != 0.0:  # compromise: hold reference moves part-way
        t0, T = S[S_HM_T0], S[S_HM_T]
        p, dps, _ = mj((t - t0) / T)
        for k in range(4):
            S[S_REF + k] = S[S_HM_R0 + k] + S[S_HM_D + k] * p
            S[S_VREF + k] = S[S_HM_D + k] * dps / T
    if S[S_TW] != 0.0:  # hold_weakens: impedance gain decays ...
        S[S_KF] = S[S_KFR] = math.exp(-(t - S[S_TWEAK]) / P[P_DECAY])
        if S[S_KF] <= P[P_FOLK]:  # ... until as compliant as a follower:
            if obs[4] == 0.0 and _dragged_away(P, S, obs):  # the partner still pushes:
                yield_(P, S, t, obs)  # give in, follow
                return
            # the partner has stopped pushing: hold firmly where the object is
            _set4(S, S_REF, obs[0], obs[1], obs[2], obs[3])
            S[S_KF] = S[S_KFR] = 1.0
            S[S_TW] = 0.0
    quiet = S[S_INT_F] < P[P_PQ_F] and S[S_INT_T] < P[P_PQ_T]
    S[S_TIMER] = S[S_TIMER] + dt if quiet else 0.0
    if S[S_INT_F] > P[P_PA_F] or S[S_INT_T] > P[P_PA_T]:
        S[S_ACT_T] += dt  # the partner is pushing against the hold
        if S[S_ACT_T] >= P[P_PA_TIME] and S[S_PACT] == 0.0:
            S[S_PACT] = 1.0
            felt_push(P, S, speeds, targets, t, obs)
    released = obs[int(P[P_PARTNER_GRIP])] == 0.0 and t > P[P_TGRASP]
    if released or (S[S_TIMER] >= P[P_PQ_DWELL] and (S[S_PACT] != 0.0
                                                      or t - S[S_TMARK] >= P[P_MIN_HOLD])):
        plan_next(P, S, ti, tf, rts, t, obs)  # (a partner that let go ends the hold at once)


@njit(cache=True)
def _follow(P, S, ti, tf, rts, t: float, dt: float, obs) -> None:
    """The reference rides along with the object's *low-passed* velocity and slowly catches
    up with its pose: slow leads are followed with little drag, while fast wobbles (faster
    than the follower's perception) are damped; the wrist keeps it level."""
    a = dt / P[P_FOLTAU]
    b = dt / P[P_FOLTAU_ROT]
    c = dt / P[P_FOLTAU_V]
    for k in range(4):
        S[S_VREF + k] = S[S_VREF + k] + c * (obs[7 + k] - S[S_VREF + k])
    for k in range(4):
        r = S[S_REF + k]
        S[S_REF + k] = r + S[S_VREF + k] * dt + (b if k == 3 else a) * (obs[k] - r)
    if obs[6] != 0.0:  # the partner put the object down: let the table take the weight
        S[S_WF] = _pmax(0.0, S[S_WF] - dt / P[P_RELEASE])
    S[S_TIMER] = S[S_TIMER] + dt if obs[4] != 0.0 else 0.0
    if S[S_TIMER] >= P[P_POST_DWELL]:
        S[S_KF] = 1.0
        S[S_WF] = 1.0 if obs[6] == 0.0 else S[S_WF]
        plan_next(P, S, ti, tf, rts, t, obs)


@njit(cache=True)
def update(P, S, ti, tf, rts, speeds, targets, t: float, dt: float, obs) -> None:
    """Advance the intention state machine and the reference by one step."""
    st = int(S[S_STATE])
    if st == RUN:
        _run(P, S, ti, tf, rts, speeds, t, dt, obs)
    elif st == SETTLE:
        S[S_TIMER] = S[S_TIMER] + dt if obs[4] != 0.0 else 0.0
        if S[S_TIMER] >= P[P_SETTLE]:
            plan_next(P, S, ti, tf, rts, t, obs)
    elif st == REACT:
        if t >= S[S_TMARK]:
            start(P, S, ti, tf, speeds, t, obs)
    elif st == HOLD:
        _hold(P, S, ti, tf, rts, speeds, targets, t, dt, obs)
    elif st == FOLLOW:
        _follow(P, S, ti, tf, rts, t, dt, obs)
    elif st == RELEASE:
        x = (t - S[S_TMARK]) / P[P_RELEASE]
        r = mj(x)[0]
        S[S_WF] = 1.0 - r
        S[S_GRIP] = 1.0 - r
        # stop pressing on the table while letting go: reference back to resting height
        S[S_REF] = -P[P_PUT_DOWN] * (1.0 - r)
        if x >= 1.0:
            finish(S, t)
    elif st == PRE:
        if t >= P[P_TGRASP]:
            S[S_STATE] = GRASP
            S[S_TMARK] = t
            _set4(S, S_REF, obs[0], obs[1], obs[2], obs[3])
    elif st == GRASP:
        S[S_KF] = mj((t - S[S_TMARK]) / P[P_GRAMP])[0]
        S[S_KFR] = S[S_KF]
        S[S_GRIP] = S[S_KF]
        if t >= P[P_TGO]:
            S[S_IDX] = -1
            plan_next(P, S, ti, tf, rts, t, obs)
            S[S_TMARK] = t  # reaction already included in t_go
    # DONE: keep the gentle hold at the last reference
