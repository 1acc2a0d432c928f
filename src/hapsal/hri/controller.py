"""The pHRI robot controller as one object (Figures 3.2 and 3.3, Sections 3.1.2-3.1.3).

:class:`RobotController` holds everything the robot computes between its force sensors and
its motion controller: the admittance filter (eq. 3.1), the attractive potential field
(eq. 3.2), the target estimation from the human force direction (3.1.3), the online
classifier with its 20/10 voting buffer (3.2.2.1.1), the role switch S of Figure 3.3 and the
ramp that scales ``F_ATT`` down to zero after a CD/CP decision.  ``step(readings)`` maps
one sample of sensor readings to the reference velocity ``V_REF`` sent to the robot's motion
controller, so the same object can run in the digital twin or next to a real robot.

Roles (``policy``):

* ``"follower"`` (C1): ``F_T = F_H``, never proactive.
* ``"fixed"`` (C2): proactive from the first sample toward a fixed ``target``
  (``Q_START`` = the first position), ``F_T = F_H + F_ATT``, no classifier.
* ``"assigned"`` (training trials, 3.2.1.1): starts as a follower; once the human force
  direction settles (the estimator of 3.1.3) it turns proactive toward its *assigned*
  ``target`` and keeps it "regardless of the human partner's target" (no classifier, no
  switch back).
* ``"adaptive"`` (C3): starts as a follower; when the direction settles the target is the
  intersection of the settled-direction ray with the virtual boundary and the robot turns
  proactive; the online classifier runs only while proactive.
  A processed CD or CP switches it to follower and ramps ``F_ATT`` linearly to zero over
  ``fatt_ramp_s``; after a CD the target is estimated again (fresh buffer, once the ramp
  has ended); after a CP it stays a follower.
* ``"oracle"`` (ours, not in the paper): as ``"adaptive"``, but the raw prediction fed to the
  voting buffer is the externally given behaviour code (the twin's ground truth) instead of
  the forest's.  It measures what the controller gives when classification is perfect.

``Q_START`` of eq. 3.2 (``l = |Q_START - Q_TARGET|``): with ``q_start="trial_start"`` (default)
the object's position at the start of the trial (:meth:`reset`), as Section 3.1.3 defines it
("the object's starting position"), for every policy and every estimate of the trial;
``q_start="estimate"`` (the earlier reading, kept for the measurement in
docs/chapter3_reading.md) takes the position at the moment the estimate is accepted.

Logged state after each ``step`` (robot outputs only, never labels): ``mode`` 0 follower /
1 proactive, ``target`` (the APF target while ``F_ATT`` uses it, also during the ramp-down,
else None), ``fatt`` (the scaled ``F_ATT``), ``raw`` / ``proc`` (0 None, 1 WH, 2 CD, 3 CP;
``proc`` is logged on the decision sample and is 0 while the classifier is inactive), and the
event times ``proactive_s`` / ``follower_s`` (seconds since the first sample).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hapsal.hri.admittance import AdmittanceFilter
from hapsal.hri.apf import attractive_force
from hapsal.hri.target import TargetEstimator
from hapsal.hri.voting import VotingBuffer

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["ControllerParams", "RobotController", "POLICIES"]

POLICIES = ("follower", "fixed", "assigned", "adaptive", "oracle")
Q_STARTS = ("trial_start", "estimate")


@dataclass(frozen=True)
class ControllerParams:
    """Controller constants (Section 3.2 values as defaults; ``twin_hri.controller``)."""

    K_A: float = 0.0167             # admittance gain, m/(N s) (eq. 3.1)
    tau_A: float = 0.054            # admittance time constant, s
    n: int = 30                     # target-estimation buffer (3.1.3)
    theta_thr: float = 0.08         # rad
    estimator_min_force_N: float = 0.0  # 3.1.3 has no floor
    estimator_ray: str = "settled_mean"  # 3.1.3: the settled direction theta_AVE
    q_start: str = "trial_start"         # 3.1.3: "the object's starting position"
    after_cp: str = "follower"           # 3.1: after a CP the robot "acts as a follower"
    d_t: float = 0.08               # m (eq. 3.2)
    d_s: float = 0.04               # m
    xi: float = 125.0               # N/m
    fatt_ramp_s: float = 0.5        # F_ATT ramp-down after a CD/CP decision
    vote_window: int = 20           # voting buffer (3.2.2.1.1)
    vote_hop: int = 10
    boundary_radius_m: float = 0.65  # virtual circular task boundary around the base
    base_xy: tuple[float, float] = (0.0, 0.0)
    dt: float = 1.0 / 125.0         # control period, s

    @classmethod
    def from_config(cls, cfg: TwinHri) -> ControllerParams:
        """From the ``twin_hri`` model (``controller``, ``geometry``, ``sample_rate_hz``)."""
        ctl, geo = cfg.controller, cfg.geometry
        return cls(K_A=float(ctl.K_A), tau_A=float(ctl.tau_A), n=int(ctl.n),
                   theta_thr=float(ctl.theta_thr),
                   # strict: the schema gives these four defaults, so the merged config
                   # (and what the rule passes) always holds them (issue 24)
                   estimator_min_force_N=float(ctl.estimator_min_force_N),
                   estimator_ray=str(ctl.estimator_ray),
                   q_start=str(ctl.q_start),
                   after_cp=str(ctl.after_cp),
                   d_t=float(ctl.d_t), d_s=float(ctl.d_s), xi=float(ctl.xi),
                   fatt_ramp_s=float(ctl.fatt_ramp_s), vote_window=int(ctl.vote_window),
                   vote_hop=int(ctl.vote_hop),
                   boundary_radius_m=float(geo.boundary_radius_m),
                   base_xy=tuple(float(v) for v in geo.base_xy),
                   dt=1.0 / float(cfg.sample_rate_hz))


class RobotController:
    """Admittance + APF + target estimation + online classifier + voting + role switch.

    ``classifier``: an :class:`hapsal.hri.online.OnlineClassifier` (required by the
    ``"adaptive"`` policy); ``target``: xy of the fixed (``"fixed"``) or assigned
    (``"assigned"``) APF target.  Call :meth:`reset` with the start position before a trial.
    """

    def __init__(self, params: ControllerParams, policy: str, *, target=None,
                 classifier=None, forced_handover_s: float | None = None,
                 forced_target=None) -> None:
        if policy not in POLICIES:
            raise ValueError(f"RobotController: unknown policy {policy!r}; use one of {POLICIES}")
        if policy in ("fixed", "assigned") and target is None:
            raise ValueError(f"RobotController: policy {policy!r} needs a target (xy)")
        if policy == "adaptive" and classifier is None:
            raise ValueError("RobotController: policy 'adaptive' (C3) needs classifier "
                             "(hapsal.hri.online.OnlineClassifier of the trained forest)")
        if params.after_cp not in ("follower", "reestimate"):
            raise ValueError(f"RobotController: after_cp {params.after_cp!r} unknown; use "
                             "follower or reestimate (twin_hri.controller.after_cp)")
        if params.q_start not in Q_STARTS:
            raise ValueError(f"RobotController: q_start {params.q_start!r} unknown; use one of "
                             f"{Q_STARTS} (twin_hri.controller.q_start)")
        if forced_handover_s is not None and (policy not in ("adaptive", "oracle")
                                              or forced_target is None):
            raise ValueError("RobotController: forced_handover_s needs policy 'adaptive' or "
                             "'oracle' and a forced_target (xy)")
        self.p = params
        self.policy = policy
        # ours (hand-over sensitivity, not in the paper): the first hand-over at a fixed time
        # toward a given target instead of the estimator's; later ones by the estimator
        self.forced_s = forced_handover_s
        self.forced_target = (None if forced_target is None
                              else np.asarray(forced_target, float)[:2].copy())
        self.assigned = None if target is None else np.asarray(target, float)[:2].copy()
        self.classifier = classifier
        self._adm = AdmittanceFilter(params.K_A, params.tau_A, params.dt, dim=2)
        self._estimator = (None if policy in ("follower", "fixed") else
                           TargetEstimator(params.n, params.theta_thr, params.boundary_radius_m,
                                           params.base_xy, params.estimator_min_force_N,
                                           params.estimator_ray))
        self._voter = VotingBuffer(params.vote_window, params.vote_hop) \
            if policy == "oracle" else None
        self._ramp_step = params.dt / params.fatt_ramp_s
        self.reset(np.zeros(2))

    # ------------------------------------------------------------------ state
    def reset(self, Q0) -> None:
        """Start a trial at object position ``Q0`` (xy)."""
        self._adm.reset()
        self.k = 0
        self.mode = 0
        self.target = None
        self.q_start = np.asarray(Q0, float)[:2].copy()
        self.scale = 0.0
        self.ramping = False
        self.allow_estimate = True
        self._forced_pending = self.forced_s is not None
        self.fatt = np.zeros(2)
        self.raw = self.proc = 0
        self.proactive_s: list[float] = []
        self.follower_s: list[float] = []
        if self._estimator is not None:
            self._estimator.reset()
        if self.classifier is not None:
            self.classifier.reset()
        if self._voter is not None:
            self._voter.reset()
        if self.policy == "fixed":
            self._turn_proactive(self.assigned)

    @property
    def classifying(self) -> bool:
        """True while the behaviour classifier is active (proactive with a decision policy)."""
        return self.mode == 1 and self.policy in ("adaptive", "oracle")

    def _turn_proactive(self, target: np.ndarray) -> None:
        self.target, self.mode, self.scale, self.ramping = target, 1, 1.0, False
        self.proactive_s.append(self.k * self.p.dt)
        if self.classifier is not None:
            self.classifier.reset()
        if self._voter is not None:
            self._voter.reset()

    def _turn_follower(self, decision: int) -> None:
        self.mode, self.ramping = 0, True
        # CD: re-estimate; CP: stay a follower (after_cp="reestimate": treat CP like a CD,
        # the alternative reading measured in docs/chapter3_reading.md)
        self.allow_estimate = decision == 2 or self.p.after_cp == "reestimate"
        self.follower_s.append(self.k * self.p.dt)
        self._estimator.reset()
        if self.classifier is not None:
            self.classifier.reset()
        if self._voter is not None:
            self._voter.reset()

    # ------------------------------------------------------------------ one sample
    def step(self, F_H, tau_H, F_R, tau_R, Q, oracle_code: int = 0) -> np.ndarray:
        """One control period: object-frame wrenches (3-vectors; ``tau`` about the object
        origin) and object position ``Q`` (xy, base frame) -> ``V_REF`` (xy, m/s).

        ``oracle_code`` (policy ``"oracle"`` only): the externally known behaviour code
        (1 WH, 2 CD, 3 CP) used in place of the forest's raw prediction.
        """
        self.raw = self.proc = 0
        if self._estimator is not None:
            if self._forced_pending:
                if self.k * self.p.dt >= self.forced_s - 1e-12:
                    self._forced_pending = False
                    self._turn_proactive(self.forced_target.copy())
            elif self.mode == 0 and self.target is None and self.allow_estimate:
                est = self._estimator.update(F_H[:2], Q)
                if est is not None:
                    if self.p.q_start == "estimate":
                        self.q_start = np.array(Q[:2], float)
                    self._turn_proactive(self.assigned if self.policy == "assigned" else est)
            elif self.classifying:
                if self.policy == "oracle":
                    self.raw = int(oracle_code)
                    out = self._voter.push(self.raw)
                    self.proc = 0 if out is None else int(out)
                else:
                    self.raw, self.proc = self.classifier.step(F_H, tau_H, F_R, tau_R)
                if self.proc in (2, 3):
                    self._turn_follower(self.proc)
        if self.ramping:
            self.scale -= self._ramp_step
            if self.scale <= 0.0:
                self.scale, self.ramping, self.target = 0.0, False, None
        if self.target is not None and self.scale > 0.0:
            self.fatt = self.scale * attractive_force(Q[:2], self.target, self.q_start,
                                                      self.p.d_t, self.p.d_s, self.p.xi)
        else:
            self.fatt = np.zeros(2)
        self.k += 1
        return self._adm.step(np.asarray(F_H[:2], float) + self.fatt)
