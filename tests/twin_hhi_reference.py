"""Reference implementation of the pHHI twin's trial loop: the pure-Python loop of the
twin before it was compiled (main d5ee7eb, ``twin/hhi.py``), kept verbatim apart from
taking its random draws from :class:`~hapsal.twin.hhi.loop.TrialSetup`.

Used only by tests/twin/hhi/test_loop.py, which checks that the compiled loop
(:mod:`hapsal.twin.hhi.loop`) reproduces it; it is not called by the pipeline, so it lives
with the tests, not in the package (it was ``src/hapsal/twin/hhi/reference.py``). It is
kept as one piece on purpose (class ``_Agent`` of about 500 lines): splitting it would make
it no longer the loop the compiled one was checked against.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hapsal.twin.hhi.truth import _K_FOLLOW, _K_HOLD, _K_IDLE, _K_R, _K_T, _K_UD
from hapsal.twin.minjerk import mj_scalar

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi


class _Agent:
    """One partner: intention state machine + hand impedance + wrist rotational impedance.

    The reference is the agent's desired object pose (position p_d, yaw psi_d, level); its
    desired hand point is p_d + Rx(psi_d) r_grip. Hand force (world):
        F = kf [K (x_hd - x_g) + D (v_hd - v_g)]_sat + wf share m g_up + ff share m a_d + noise,
    wrist torque: tau_w = kf [Kr e_R + Dr (w_d - w)]_sat + grip bias + ff share I_xx psi_dd.
    """

    def __init__(self, role: str, par: dict, cfg: TwinHhi, tokens: list, geo: dict,
                 jitter: tuple, noise: list, shared: dict, mode: str):
        self.role = role
        self.subject = role == "S"
        self.K = par["stiffness_n_per_m"]
        self.D = par["damping_ns_per_m"]
        self.Kr = par["rot_stiffness_nm_per_rad"]
        self.Dr = par["rot_damping_nms_per_rad"]
        self.share = par["weight_share"]
        self.ffg = par["ff_acc_gain"]
        self.gx, self.gy, self.gz = geo["grip"][role]
        self.bias = tuple(par["grip_torque_nm"])
        self.m = geo["mass"]
        self.Ixx = geo["Ixx"]
        self.g0 = geo["g"]
        self.Fmax = float(cfg.agents.max_force_n)
        self.Tmax = float(cfg.agents.max_wrist_torque_nm)
        self.noise = noise
        pr = cfg.primitives
        self.pr = pr
        self.task = cfg.task
        # self-chosen amplitudes (no marked end point) scale with the dyad; the red/black
        # targets are marked on the table and stay where they are
        amp = float(shared["amplitude_factor"])
        self.h_lift = float(self.task.lift_height_m) * amp
        self.rot = math.radians(float(self.task.rotation_deg)) * amp
        self.targets = geo["targets"]
        self.mode = mode
        self.comp_frac = float(cfg.conflict.compromise_fraction)
        self.decay_tau = float(cfg.conflict.hold_decay_time_s)
        ag = cfg.agents
        self.settle_dwell = float(ag.settle_dwell_s)
        self.vq = float(ag.quiet_speed_m_s)
        self.wq = float(ag.quiet_rate_rad_s)
        self.vq2 = self.vq ** 2
        self.wq2 = self.wq ** 2
        self.rts, self.speeds = jitter  # draws.agent_jitter (same draws, same order)
        self.n_started = 0
        self.tokens = tokens
        self.idx = -1
        beeps = geo["beeps"]
        self.t_grasp = beeps[0] + self.rts[-1]
        self.t_go = beeps[1] + self.rts[-2]
        sub = ag.subject  # follower dynamics: also used by a holder that gives in
        self.follow_k = float(sub.follow_stiffness_factor)
        self.follow_tau = float(sub.follow_time_constant_s)
        self.follow_tau_rot = float(sub.follow_rot_time_constant_s)
        self.follow_tau_v = float(sub.follow_velocity_time_constant_s)
        if self.subject:
            self.yield_time = par["yield_time_s"]
            self.post_dwell = par["post_yield_dwell_s"]
            self.e_yield_m = float(sub.yield_error_m)
            self.e_yield_rad = float(sub.yield_error_rad)
        ex = ag.hold  # hold rule ('-'), used by whoever holds (in Table 2.1: E)
        self.min_hold = float(ex.min_hold_s)
        self.pq_F = float(ex.partner_quiet_force_n)
        self.pq_T = float(ex.partner_quiet_torque_nm)
        self.pq_dwell = float(ex.partner_quiet_dwell_s)
        self.pa_F = float(ex.partner_active_force_n)
        self.pa_T = float(ex.partner_active_torque_nm)
        self.pa_time = float(ex.partner_active_time_s)
        if not self.subject:  # a holder that gave in resumes its script once the object
            self.post_dwell = self.settle_dwell  # rests, as after one of its own primitives
        self.gfree = {"T": float(pr.gate_free_m), "R": float(pr.gate_free_rad)}
        self.gstall = {"T": float(pr.gate_stall_m), "R": float(pr.gate_stall_rad)}
        self.gmax = float(pr.gate_max)
        self.skip = float(pr.skip_distance_m)
        # state
        self.state = "pre"
        self.kf = 0.0  # impedance gain factor (grasp ramp, compliance while following)
        self.wf = 0.0  # weight feed-forward factor
        self.t_mark = 0.0
        self.timer = 0.0
        self.resist = 0.0
        self.kind = "I"
        self.plan: tuple | None = None
        self.intent = (_K_IDLE, 0.0, 0.0, 0, 0)
        self.done_t: float | None = None
        self.yields = 0
        # reference pose, velocity, acceleration (world position, yaw)
        self.ref = [0.0, 0.0, 0.0, 0.0]
        self.vref = [0.0, 0.0, 0.0, 0.0]
        self.aref = [0.0, 0.0, 0.0, 0.0]
        self.p0 = [0.0, 0.0, 0.0, 0.0]
        self.dp = [0.0, 0.0, 0.0, 0.0]
        self.u = (0.0, 0.0, 0.0)
        self.L = 0.0
        self.T = 1.0
        self.s = 0.0
        self.gated = False
        self.int_F = 0.0  # what the agent feels of the partner (impedance part, horizontal)
        self.int_T = 0.0
        self.partner_active = False
        self.kfr = 0.0  # rotational (wrist) gain factor
        self.grip = 0.0  # grasp factor (0 released .. 1 grasped): scales the internal force
        self.retracted = False  # compromise: own goal already retracted in this primitive
        self.hold_move: tuple | None = None  # compromise: (t0, T, ref0, delta) of the hold ref
        self.t_weak: float | None = None  # hold_weakens: when the hold started to give way
        self.gave_in = 0

    # -- planning -------------------------------------------------------------------
    def _duration(self, kind: str, amp: float) -> float:
        pr = self.pr
        sp = self.speeds[min(self.n_started, len(self.speeds) - 3)]
        if kind == "T":
            base = pr.translation_base_s + amp / pr.translation_speed_m_s
        elif kind == "R":
            base = pr.rotation_base_s + amp / pr.rotation_speed_rad_s
        else:
            base = pr.vertical_base_s + amp / pr.vertical_speed_m_s
        return float(base) / sp

    def _goal(self, spec: tuple, obs: tuple) -> tuple[float, float, float, float]:
        """Goal object pose (X, Y, Z, yaw) of a primitive planned from the observed pose."""
        kind, axis, sign, mode, key = spec
        py, pz, psi = obs[1], obs[2], obs[3]
        if kind == "U":
            return self.h_lift, py, pz, psi
        if kind == "D":
            return -float(self.task.put_down_depth_m), py, pz, psi
        if kind == "R":
            return self.h_lift, py, pz, psi + sign * self.rot
        if mode == "world":
            ty, tz = self.targets[key]
            return self.h_lift, ty, tz, psi
        d = float(getattr(self.task, key)) * sign
        c, s = math.cos(psi), math.sin(psi)
        # object y axis in world = (0, c, s), z axis = (0, -s, c) for the (near-)level object
        if axis == 1:
            return self.h_lift, py + d * c, pz + d * s, psi
        return self.h_lift, py - d * s, pz + d * c, psi

    def _set_intent(self, spec: tuple | None, goal: tuple | None, engaged: int) -> None:
        if spec is None:
            self.intent = (_K_IDLE, 0.0, 0.0, 0, 0)
            return
        kind = spec[0]
        if kind == "T":
            self.intent = (_K_T, goal[1], goal[2], 0, engaged)
        elif kind == "R":
            self.intent = (_K_R, 0.0, 0.0, spec[2], engaged)
        elif kind == "H":
            self.intent = (_K_HOLD, 0.0, 0.0, 0, 0)
        else:
            self.intent = (_K_UD, 0.0, 0.0, 0, 0)

    def _plan_next(self, t: float, obs: tuple) -> None:
        """Choose the next primitive of the own script; '-' starts a hold at once."""
        while True:
            self.idx += 1
            if self.idx >= len(self.tokens):
                self._finish(t)
                return
            spec = self.tokens[self.idx]
            if self.subject and obs[6] and spec[0] != "D":
                continue  # object already put down by the partner: only D is left
            if spec[0] == "H":
                self._hold(t, obs)
                return
            if self.subject and spec[0] == "T" and spec[3] == "world":
                reached = self._last_reached_target(obs)
                if reached >= self.idx:
                    self.idx = reached
                    continue  # the object is already at (or past) this world target
            goal = self._goal(spec, obs)
            self.plan = spec
            self._set_intent(spec, goal, 0)
            self.state = "react"
            self.t_mark = t + self.rts[min(self.n_started, len(self.rts) - 3)]
            return

    def _last_reached_target(self, obs: tuple) -> int:
        """Index of the last world-target translation whose target the object is at."""
        last = -1
        for k, spec in enumerate(self.tokens):
            if spec[0] == "T" and spec[3] == "world":
                ty, tz = self.targets[spec[4]]
                if math.hypot(ty - obs[1], tz - obs[2]) < self.skip:
                    last = k
        return last

    def _hold(self, t: float, obs: tuple) -> None:
        self.state = "hold"
        self.kind = "H"
        self.t_mark = t
        self.timer = 0.0
        self.partner_active = False
        self.active_t = 0.0
        self.ref = [obs[0], obs[1], obs[2], obs[3]]
        self.vref = [0.0, 0.0, 0.0, 0.0]
        self.aref = [0.0, 0.0, 0.0, 0.0]
        self.hold_move = None
        self.t_weak = None
        self._set_intent(("H",), None, 0)

    def _felt_push(self, t: float, obs: tuple) -> None:
        """The holder has felt a sustained push: start its part of the conflict resolution.

        compromise: infer the partner's goal from the push (rotation if the felt torque
        dominates, else the marked target in the push direction, else the task's red
        distance along it) and move the hold reference ``comp_frac`` of the way toward it
        (minimum jerk). hold_weakens: start the decay of the impedance gain.
        """
        if self.mode == "hold_weakens":
            self.t_weak = t
            return
        if self.mode != "compromise":
            return
        r = self.ref
        delta = [0.0, 0.0, 0.0, 0.0]
        if self.int_T / self.pa_T > self.int_F / self.pa_F:
            kind = "R"
            dpsi = obs[3] - r[3]
            delta[3] = self.comp_frac * math.copysign(self.rot, dpsi)
            amp = abs(delta[3])
        else:
            kind = "T"
            dy, dz = obs[1] - r[1], obs[2] - r[2]
            n = math.hypot(dy, dz)
            if n == 0.0:
                return
            uy, uz = dy / n, dz / n
            gy = r[1] + uy * float(self.task.d_red_m)
            gz = r[2] + uz * float(self.task.d_red_m)
            best = math.cos(math.radians(30.0))  # a marked target within 30 deg of the push
            for ty, tz in self.targets.values():
                d = math.hypot(ty - r[1], tz - r[2])
                if d > self.skip and ((ty - r[1]) * uy + (tz - r[2]) * uz) / d > best:
                    best = ((ty - r[1]) * uy + (tz - r[2]) * uz) / d
                    gy, gz = ty, tz
            delta[1] = self.comp_frac * (gy - r[1])
            delta[2] = self.comp_frac * (gz - r[2])
            amp = math.hypot(delta[1], delta[2])
        self.hold_move = (t, self._duration(kind, amp), list(r), delta)

    def _retract(self, t: float, obs: tuple) -> None:
        """Compromise (subject): retract the own goal ``comp_frac`` of the way back toward the
        pose where the partner held the object (the primitive's start) and re-plan to it."""
        p0, dp = self.p0, self.dp
        goal = [p0[0] + dp[0]] + [p0[k] + (1.0 - self.comp_frac) * dp[k] for k in (1, 2, 3)]
        start = (obs[0], obs[1], obs[2], obs[3])
        self.p0 = list(start)
        self.dp = [goal[k] - start[k] for k in range(4)]
        kind = self.kind
        if kind == "T":
            L = math.sqrt(self.dp[0] ** 2 + self.dp[1] ** 2 + self.dp[2] ** 2)
            self.L = L
            self.u = (self.dp[0] / L, self.dp[1] / L, self.dp[2] / L) if L > 0 else (0, 0, 0)
            amp = L
        else:
            amp = abs(self.dp[3])
        self.T = self._duration(kind, amp)
        self.s = 0.0
        self.resist = 0.0
        self.retracted = True
        self.t_mark = t
        self._set_intent(self.plan, goal, 1)

    def _finish(self, t: float) -> None:
        self.state = "done"
        self.kind = "I"
        self.wf = 0.0
        self.grip = 0.0
        self.done_t = t
        self._set_intent(None, None, 0)

    def _start(self, t: float, obs: tuple) -> None:
        spec = self.plan
        kind = spec[0]
        goal = self._goal(spec, obs)
        start = (obs[0], obs[1], obs[2], obs[3])
        self.p0 = list(start)
        self.dp = [goal[k] - start[k] for k in range(4)]
        if kind == "T":
            L = math.sqrt(self.dp[0] ** 2 + self.dp[1] ** 2 + self.dp[2] ** 2)
            self.L = L
            self.u = (self.dp[0] / L, self.dp[1] / L, self.dp[2] / L) if L > 0 else (0, 0, 0)
            amp = L
        elif kind == "R":
            amp = abs(self.dp[3])
        else:
            amp = abs(self.dp[0])
        self.T = self._duration(kind, amp)
        self.n_started += 1
        self.s = 0.0
        self.gated = kind in ("T", "R")
        self.kind = kind
        self.state = "run"
        self.t_mark = t
        self.resist = 0.0
        self.retracted = False
        self.kf = 1.0
        self.kfr = 1.0
        self._set_intent(spec, goal, 1)

    # -- per-step update ------------------------------------------------------------
    def update(self, t: float, dt: float, obs: tuple) -> None:
        """Advance the intention state machine and the reference by one step."""
        st = self.state
        if st == "run":
            kind = self.kind
            p, dps, ddps = mj_scalar(self.s)
            g = 1.0
            if self.gated:
                if kind == "T":
                    u = self.u
                    e = self.L * p - ((obs[0] - self.p0[0]) * u[0] + (obs[1] - self.p0[1]) * u[1]
                                      + (obs[2] - self.p0[2]) * u[2])
                else:
                    d = self.dp[3]
                    e = (d * p - (obs[3] - self.p0[3])) * (1.0 if d >= 0 else -1.0)
                free, stall = self.gfree[kind], self.gstall[kind]
                g = min(self.gmax, max(0.0, (stall - e) / (stall - free)))
                if self.subject:
                    # resisted: lagging the own plan while the object makes no progress
                    # toward the goal (a partner that gives way is felt as progress)
                    if kind == "T":
                        lim = self.e_yield_m
                        moving = (obs[7] * u[0] + obs[8] * u[1] + obs[9] * u[2]) > self.vq
                    else:
                        lim = self.e_yield_rad
                        moving = obs[10] * (1.0 if d >= 0 else -1.0) > self.wq
                    resisted = e > lim and not moving
                    self.resist = self.resist + dt if resisted else max(0.0, self.resist - dt)
                    if self.resist >= self.yield_time:
                        if self.mode == "compromise" and not self.retracted:
                            self._retract(t, obs)
                        else:
                            self._yield(t, obs)
                        return
            sd = g / self.T
            self.s += sd * dt
            p, dps, ddps = mj_scalar(self.s)
            v = dps * sd
            a = ddps * sd * sd
            p0, dpv = self.p0, self.dp
            self.ref = [p0[0] + dpv[0] * p, p0[1] + dpv[1] * p, p0[2] + dpv[2] * p,
                        p0[3] + dpv[3] * p]
            self.vref = [dpv[0] * v, dpv[1] * v, dpv[2] * v, dpv[3] * v]
            self.aref = [dpv[0] * a, dpv[1] * a, dpv[2] * a, dpv[3] * a]
            if kind == "U":
                x = (t - self.t_mark) / float(self.pr.weight_ramp_s)
                self.wf = mj_scalar(x)[0]
            if self.s >= 1.0:
                self.vref = [0.0, 0.0, 0.0, 0.0]
                self.aref = [0.0, 0.0, 0.0, 0.0]
                if kind == "D":
                    self.state = "release"
                    self.t_mark = t
                else:
                    self.state = "settle"
                    self.timer = 0.0
                    ik = self.intent
                    self.intent = (ik[0], ik[1], ik[2], ik[3], 0)
        elif st == "settle":
            self.timer = self.timer + dt if obs[4] else 0.0
            if self.timer >= self.settle_dwell:
                self._plan_next(t, obs)
        elif st == "react":
            if t >= self.t_mark:
                self._start(t, obs)
        elif st == "hold":
            # E holds until the partner's attempt has faded (quiet for a dwell); if the
            # partner never pushed, at least for min_hold so that it gets the chance to
            if self.hold_move is not None:  # compromise: hold reference moves part-way
                t0, T, r0, d = self.hold_move
                p, dps, _ = mj_scalar((t - t0) / T)
                self.ref = [r0[k] + d[k] * p for k in range(4)]
                self.vref = [d[k] * dps / T for k in range(4)]
            if self.t_weak is not None:  # hold_weakens: impedance gain decays ...
                self.kf = self.kfr = math.exp(-(t - self.t_weak) / self.decay_tau)
                if self.kf <= self.follow_k:  # ... until as compliant as a follower:
                    if not obs[4] and self._dragged_away(obs):  # the partner still
                        self._yield(t, obs)  # pushes: give in, follow
                        return
                    # the partner has stopped pushing: hold firmly where the object is
                    self.ref = [obs[0], obs[1], obs[2], obs[3]]
                    self.kf = self.kfr = 1.0
                    self.t_weak = None
            quiet = self.int_F < self.pq_F and self.int_T < self.pq_T
            self.timer = self.timer + dt if quiet else 0.0
            if self.int_F > self.pa_F or self.int_T > self.pa_T:
                self.active_t += dt  # the partner is pushing against the hold
                if self.active_t >= self.pa_time and not self.partner_active:
                    self.partner_active = True
                    self._felt_push(t, obs)
            released = obs[12 if self.role == "E" else 11] == 0.0 and t > self.t_grasp
            if released or (self.timer >= self.pq_dwell and (self.partner_active
                                                             or t - self.t_mark >= self.min_hold)):
                self._plan_next(t, obs)  # (a partner that let go ends the hold at once)
        elif st == "follow":
            # the reference rides along with the object's *low-passed* velocity and slowly
            # catches up with its pose: slow leads are followed with little drag, while fast
            # wobbles (faster than the follower's perception) are damped; wrist keeps it level
            a = dt / self.follow_tau
            b = dt / self.follow_tau_rot
            c = dt / self.follow_tau_v
            w = self.vref
            w = [w[0] + c * (obs[7] - w[0]), w[1] + c * (obs[8] - w[1]),
                 w[2] + c * (obs[9] - w[2]), w[3] + c * (obs[10] - w[3])]
            self.vref = w
            r = self.ref
            self.ref = [r[0] + w[0] * dt + a * (obs[0] - r[0]),
                        r[1] + w[1] * dt + a * (obs[1] - r[1]),
                        r[2] + w[2] * dt + a * (obs[2] - r[2]),
                        r[3] + w[3] * dt + b * (obs[3] - r[3])]
            if obs[6]:  # the partner put the object down: let the table take the weight
                self.wf = max(0.0, self.wf - dt / float(self.task.release_s))
            self.timer = self.timer + dt if obs[4] else 0.0
            if self.timer >= self.post_dwell:
                self.kf = 1.0
                self.wf = 1.0 if not obs[6] else self.wf
                self._plan_next(t, obs)
        elif st == "release":
            x = (t - self.t_mark) / float(self.task.release_s)
            r = mj_scalar(x)[0]
            self.wf = 1.0 - r
            self.grip = 1.0 - r
            # stop pressing on the table while letting go: reference back to resting height
            self.ref[0] = -float(self.task.put_down_depth_m) * (1.0 - r)
            if x >= 1.0:
                self._finish(t)
        elif st == "pre":
            if t >= self.t_grasp:
                self.state = "grasp"
                self.t_mark = t
                self.ref = [obs[0], obs[1], obs[2], obs[3]]
        elif st == "grasp":
            self.kf = mj_scalar((t - self.t_mark) / float(self.pr.grip_ramp_s))[0]
            self.kfr = self.kf
            self.grip = self.kf
            if t >= self.t_go:
                self.idx = -1
                self._plan_next(t, obs)
                self.t_mark = t  # reaction already included in t_go
        # "done": keep the gentle hold at the last reference

    def _dragged_away(self, obs: tuple) -> bool:
        # the object's offset from the hold (horizontal and yaw, in units of the stillness
        # thresholds) grows: the partner still pushes against the weakened hold
        dy, dz = obs[1] - self.ref[1], obs[2] - self.ref[2]
        dpsi = obs[3] - self.ref[3]
        return ((dy * obs[8] + dz * obs[9]) / (self.vq * self.vq)
                + dpsi * obs[10] / (self.wq * self.wq)) > 0.0

    def _yield(self, t: float, obs: tuple) -> None:
        """Section 2.1.4: stop the resisted motion (reference := current pose) and follow."""
        self.state = "follow"
        self.kind = "F"
        self.yields += 1
        self.timer = 0.0
        self.kf = self.follow_k
        # a subject's wrist keeps the object level at full gain; a holder that gave in keeps
        # its decayed wrist gain (no jump at the hand-over)
        self.kfr = 1.0 if self.subject else min(1.0, self.kfr)
        self.ref = [obs[0], obs[1], obs[2], obs[3]]
        self.vref = [0.0, 0.0, 0.0, 0.0]
        self.aref = [0.0, 0.0, 0.0, 0.0]
        self.intent = (_K_FOLLOW, 0.0, 0.0, 0, 0)

    def wrench(self, R: tuple, px: float, py: float, pz: float, vx: float, vy: float,
               vz: float, wx: float, wy: float, wz: float, i: int) -> tuple:
        """Hand force, wrist torque (world) and grip lever arm R r_grip for this step."""
        n = self.noise[i]
        if self.state == "pre":
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        R00, R01, R02, R10, R11, R12, R20, R21, R22 = R
        gx, gy, gz = self.gx, self.gy, self.gz
        rx, ry, rz, rpsi = self.ref
        vrx, vry, vrz, vpsi = self.vref
        c, s = math.cos(rpsi), math.sin(rpsi)
        # desired grip point p_d + Rx(psi_d) r_g and its velocity
        hdy = -s * gz + c * gy
        hdz = c * gz + s * gy
        hx, hy, hz = rx + gx, ry + hdy, rz + hdz
        hvx, hvy, hvz = vrx, vry - vpsi * hdz, vrz + vpsi * hdy
        # actual grip point p + R r_g and velocity v + w x (R r_g)
        ax_ = R00 * gx + R01 * gy + R02 * gz
        ay_ = R10 * gx + R11 * gy + R12 * gz
        az_ = R20 * gx + R21 * gy + R22 * gz
        gvx = vx + wy * az_ - wz * ay_
        gvy = vy + wz * ax_ - wx * az_
        gvz = vz + wx * ay_ - wy * ax_
        K, D = self.K, self.D
        fx = K * (hx - px - ax_) + D * (hvx - gvx)
        fy = K * (hy - py - ay_) + D * (hvy - gvy)
        fz = K * (hz - pz - az_) + D * (hvz - gvz)
        fn = math.sqrt(fx * fx + fy * fy + fz * fz)
        if fn > self.Fmax:
            sc = self.Fmax / fn
            fx, fy, fz = fx * sc, fy * sc, fz * sc
        kf = self.kf
        fx, fy, fz = kf * fx, kf * fy, kf * fz
        # orientation error vee(skew(R_d R^T)), R_d = Rx(psi_d) (level, desired yaw)
        ex = 0.5 * ((s * R11 + c * R12) - (c * R21 - s * R22))
        ey = 0.5 * (R20 - (s * R01 + c * R02))
        ez = 0.5 * ((c * R01 - s * R02) - R10)
        tx = self.Kr * ex + self.Dr * (vpsi - wx)
        ty = self.Kr * ey - self.Dr * wy
        tz = self.Kr * ez - self.Dr * wz
        tn = math.sqrt(tx * tx + ty * ty + tz * tz)
        if tn > self.Tmax:
            sc = self.Tmax / tn
            tx, ty, tz = tx * sc, ty * sc, tz * sc
        kfr = self.kfr
        tx, ty, tz = kfr * tx, kfr * ty, kfr * tz
        # what this partner feels of the other: its horizontal impedance effort
        self.int_F = math.sqrt(fy * fy + fz * fz)
        self.int_T = abs(ay_ * fz - az_ * fy + tx)
        # feed-forward: weight share, desired acceleration share, grip bias torque, tremor
        ff = self.ffg * self.share * (1.0 if self.state == "run" else 0.0)
        ar = self.aref
        w = self.wf * self.share * self.m * self.g0
        Fx = fx + w + ff * self.m * ar[0] + n[0]
        Fy = fy + ff * self.m * ar[1] + n[1]
        Fz = fz + ff * self.m * ar[2] + n[2]
        bx, by, bz = self.bias
        bx, by, bz = kfr * bx, kfr * by, kfr * bz
        Tx = tx + R00 * bx + R01 * by + R02 * bz + ff * self.Ixx * ar[3] + n[3]
        Ty = ty + R10 * bx + R11 * by + R12 * bz + n[4]
        Tz = tz + R20 * bx + R21 * by + R22 * bz + n[5]
        return Fx, Fy, Fz, Tx, Ty, Tz, ax_, ay_, az_




def run_reference(setup) -> tuple:
    """Run the trial loop of ``setup`` (a :class:`~hapsal.twin.hhi.loop.TrialSetup`) in pure
    Python; returns :class:`~hapsal.twin.hhi.loop.LoopResult` fields
    (log, intents, n_out, ended, subject yields, experimenter gives in)."""
    cfg, geo, dyad, mode = setup.cfg, setup.geo, setup.dyad, setup.mode
    shared = dyad["shared"]
    fs, sub, dt, n_cap, settle_end = setup.fs, setup.sub, setup.dt, setup.n_cap, setup.settle_end
    ag_E = _Agent("E", dyad["experimenter"], cfg, setup.tokens["E"], geo, setup.jitter["E"],
                  setup.noise["E"].tolist(), shared, mode)
    ag_S = _Agent("S", dyad["subject"], cfg, setup.tokens["S"], geo, setup.jitter["S"],
                  setup.noise["S"].tolist(), shared, mode)
    f_int = setup.f_int.tolist()
    ngx, ngy, ngz = setup.n_g
    # table contact at the 4 bottom corners
    m = geo["mass"]
    g0 = geo["g"]
    Ixx, Iyy, Izz = geo["I"]
    hx, hy, hz = (0.5 * v for v in geo["size"])
    k_c = float(cfg.table.stiffness_n_per_m)
    c_c = float(cfg.table.damping_ns_per_m)
    c_t = float(cfg.table.tangential_damping_ns_per_m)
    mu = float(cfg.table.friction_coefficient)
    x_table = -hx + m * g0 / (4.0 * k_c)  # resting COM exactly at the world origin
    corners = [(-hx, sy * hy, sz * hz) for sy in (-1, 1) for sz in (-1, 1)]
    lifted_h = 0.5 * float(cfg.task.lift_height_m)
    vq2 = ag_E.vq2
    wq2 = ag_E.wq2
    a_q = dt / float(cfg.agents.quiet_filter_s)
    v2_lp = w2_lp = 0.0

    px = py = pz = 0.0
    vx = vy = vz = 0.0
    qw, qx, qy, qz = 1.0, 0.0, 0.0, 0.0
    wbx = wby = wbz = 0.0
    turns = psi_prev = 0.0
    lifted = False
    down = False
    log: list = []
    intents: list = []
    dec = max(1, int(round(float(cfg.truth.decimation_s) * fs)))
    t_end = None
    n_out = n_cap
    i = 0
    for i in range(n_cap):
        if t_end is not None and i * sub * dt >= t_end - 1e-9:
            n_out = i
            break
        for j in range(sub):
            t = (i * sub + j) * dt
            R00 = 1 - 2 * (qy * qy + qz * qz)
            R01 = 2 * (qx * qy - qw * qz)
            R02 = 2 * (qx * qz + qw * qy)
            R10 = 2 * (qx * qy + qw * qz)
            R11 = 1 - 2 * (qx * qx + qz * qz)
            R12 = 2 * (qy * qz - qw * qx)
            R20 = 2 * (qx * qz - qw * qy)
            R21 = 2 * (qy * qz + qw * qx)
            R22 = 1 - 2 * (qx * qx + qy * qy)
            Rt = (R00, R01, R02, R10, R11, R12, R20, R21, R22)
            wx = R00 * wbx + R01 * wby + R02 * wbz
            wy = R10 * wbx + R11 * wby + R12 * wbz
            wz = R20 * wbx + R21 * wby + R22 * wbz
            # yaw as the agents perceive it: continuous, not wrapped at +-180 deg (a second
            # quarter turn after a given-in hold goes past 180); turns = 0 leaves it exact
            psi = math.atan2(-R12, R22) + turns
            if psi - psi_prev > math.pi:
                turns -= 2.0 * math.pi
                psi -= 2.0 * math.pi
            elif psi - psi_prev < -math.pi:
                turns += 2.0 * math.pi
                psi += 2.0 * math.pi
            psi_prev = psi
            # perceived stillness: speeds low-passed like a human observer would (no tremor)
            v2_lp += (vx * vx + vy * vy + vz * vz - v2_lp) * a_q
            w2_lp += (wx * wx + wy * wy + wz * wz - w2_lp) * a_q
            quiet = v2_lp < vq2 and w2_lp < wq2
            if px > lifted_h:
                lifted = True
            down = lifted and px < 0.02
            # last two: the partners' grasp factors (a partner that let go is felt as the
            # whole weight on the own hand)
            obs = (px, py, pz, psi, quiet, lifted, down, vx, vy, vz, wx, ag_E.grip, ag_S.grip)
            ag_E.update(t, dt, obs)
            ag_S.update(t, dt, obs)
            if t_end is None and ag_E.done_t is not None:
                t_end = ag_E.done_t + settle_end
            FEx, FEy, FEz, TEx, TEy, TEz, rEx, rEy, rEz = ag_E.wrench(
                Rt, px, py, pz, vx, vy, vz, wx, wy, wz, i)
            FSx, FSy, FSz, TSx, TSy, TSz, rSx, rSy, rSz = ag_S.wrench(
                Rt, px, py, pz, vx, vy, vz, wx, wy, wz, i)
            fi = min(ag_E.grip, ag_S.grip) * f_int[i]
            if fi != 0.0:  # squeeze: E pushes along -n_g, S along +n_g (world frame)
                nx = R00 * ngx + R01 * ngy + R02 * ngz
                ny = R10 * ngx + R11 * ngy + R12 * ngz
                nz = R20 * ngx + R21 * ngy + R22 * ngz
                FEx -= fi * nx
                FEy -= fi * ny
                FEz -= fi * nz
                FSx += fi * nx
                FSy += fi * ny
                FSz += fi * nz
            Fx = FEx + FSx - m * g0
            Fy = FEy + FSy
            Fz = FEz + FSz
            Tx = TEx + TSx + rEy * FEz - rEz * FEy + rSy * FSz - rSz * FSy
            Ty = TEy + TSy + rEz * FEx - rEx * FEz + rSz * FSx - rSx * FSz
            Tz = TEz + TSz + rEx * FEy - rEy * FEx + rSx * FSy - rSy * FSx
            # lowest corner height decides whether the table can touch at all
            if px - hx * R00 - hy * abs(R01) - hz * abs(R02) < x_table:
                for cx0, cy0, cz0 in corners:
                    cx = R00 * cx0 + R01 * cy0 + R02 * cz0
                    cy = R10 * cx0 + R11 * cy0 + R12 * cz0
                    cz = R20 * cx0 + R21 * cy0 + R22 * cz0
                    pen = x_table - (px + cx)
                    if pen <= 0.0:
                        continue
                    cvx = vx + wy * cz - wz * cy
                    cvy = vy + wz * cx - wx * cz
                    cvz = vz + wx * cy - wy * cx
                    fn = k_c * pen - c_c * cvx
                    if fn <= 0.0:
                        continue
                    fty, ftz = -c_t * cvy, -c_t * cvz
                    ftn = math.hypot(fty, ftz)
                    if ftn > mu * fn:
                        fty, ftz = fty * mu * fn / ftn, ftz * mu * fn / ftn
                    Fx += fn
                    Fy += fty
                    Fz += ftz
                    Tx += cy * ftz - cz * fty
                    Ty += cz * fn - cx * ftz
                    Tz += cx * fty - cy * fn
            ax = Fx / m
            ay = Fy / m
            az = Fz / m
            # Euler's equations in the body frame
            tbx = R00 * Tx + R10 * Ty + R20 * Tz
            tby = R01 * Tx + R11 * Ty + R21 * Tz
            tbz = R02 * Tx + R12 * Ty + R22 * Tz
            alx = (tbx - (Izz - Iyy) * wby * wbz) / Ixx
            aly = (tby - (Ixx - Izz) * wbz * wbx) / Iyy
            alz = (tbz - (Iyy - Ixx) * wbx * wby) / Izz
            if j == 0:
                log.append((R00, R01, R02, R10, R11, R12, R20, R21, R22, px, py, pz,
                            ax, ay, az, wbx, wby, wbz, alx, aly, alz,
                            FEx, FEy, FEz, TEx, TEy, TEz, FSx, FSy, FSz, TSx, TSy, TSz))
                if i % dec == 0:
                    intents.append((t,) + ag_E.intent + ag_S.intent)
            # semi-implicit Euler + quaternion re-normalisation
            vx += ax * dt
            vy += ay * dt
            vz += az * dt
            px += vx * dt
            py += vy * dt
            pz += vz * dt
            wbx += alx * dt
            wby += aly * dt
            wbz += alz * dt
            h = 0.5 * dt
            dqw = -(qx * wbx + qy * wby + qz * wbz) * h
            dqx = (qw * wbx + qy * wbz - qz * wby) * h
            dqy = (qw * wby + qz * wbx - qx * wbz) * h
            dqz = (qw * wbz + qx * wby - qy * wbx) * h
            qw += dqw
            qx += dqx
            qy += dqy
            qz += dqz
            qn = 1.0 / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
            qw, qx, qy, qz = qw * qn, qx * qn, qy * qn, qz * qn
    else:
        n_out = n_cap
    ended = "cap" if t_end is None or n_out == n_cap else "script"

    L = np.asarray(log[:n_out], dtype=float)
    return L, np.asarray(intents, dtype=float), n_out, ended, ag_S.yields, ag_E.yields
