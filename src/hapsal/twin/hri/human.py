"""Simulated human partner of the pHRI twin (Chapter 3).

The hand holds the handle rigidly, so hand and object share position ``x`` and velocity
``v`` (xy, robot base frame).  The force the hand applies to the object (what the handle
sensor measures) is::

    F_H = sat_Fmax( F_int + F_vol ) - m_arm a                    (+ noise, + vertical support)
    F_int = K (x_d - x) + B (v_d - v)                            intrinsic, undelayed
    F_vol = c_hat |v_nom| u + K_I I                              voluntary, delayed

* **Plan** (Flash & Hogan 1985): a straight minimum-jerk movement from the perceived position
  to the human's *own* current target, duration ``max(min_move_time_s, L / mean_speed)``,
  ``x_d = p0 + u L sigma(s)`` with phase ``s`` and direction ``u``.  The plan starts
  ``start_reaction_s`` after the start message (a simple reaction: the target is already on
  the screen, 3.2.1.2) and is re-planned, from the perceived position, ``visual_reaction_s``
  after the screen shows a new target.  The human never knows the robot's target.  Sources
  of the onset and the planned speed: docs/twin_phri.md ("Human force onset and planned
  speed: sources").
* **Progress gating**: the phase advances at the nominal rate ``1/T`` while the object's lag
  behind the plan along ``u`` is below ``gate_free_m``, slows linearly to a stop at
  ``gate_stall_m`` (the human waits for a held-back object) and jumps forward to the object's
  progress when the partner moves it ahead (the human accepts progress toward its target; the
  plan's velocity ``v_d`` is then at least the object's).
* **Intrinsic impedance** (``K``, ``B``, arm mass ``m_arm``): muscle and short-latency reflex
  stiffness and damping around the planned (equilibrium) trajectory, acting on the *current*
  state, and the inertia of the hand/forearm that the object has to accelerate.
* **Voluntary part**, on state perceived with ``feedback_delay_s`` and extrapolated over the
  delay by a forward model (``x_hat = x(t-d) + d v(t-d)``; Miall et al. 1993, Wolpert et al.
  1995): a feed-forward ``c_hat`` times the plan's nominal speed along ``u`` (the force that
  moves the follower robot at the planned speed), and a slow integral ``K_I I`` of the
  perceived error inside ``integral_zone_m`` for the final positioning.
* **Effort adaptation** (error/effort trade-off; Emken et al. 2007, Franklin et al. 2008):
  ``dc_hat/dt = gamma * eps * |v_nom| / v_peak`` with the normalised lag
  ``eps = clip((e - gate_free_m) / (gate_stall_m - gate_free_m), -1, 1)``: the feed-forward grows
  while the object lags and decays while the partner carries the object along the plan, so
  the human's effort drops when the robot helps and rises when it resists; ``c_hat >= 0`` (the
  feed-forward never pushes away from the own target).  ``adaptation_lag`` chooses the plan
  the lag ``e`` is measured against: ``nominal_plan`` (default) = an own-pace phase that
  advances at the plan's (gated) rate and never accepts the object's progress, so an object
  carried ahead gives a growing negative lag and ``eps`` reaches -1 (the feed-forward
  decays as freely as it grows); ``accepted_plan`` (earlier) = the plan after that jump,
  whose lag is never negative, so ``eps >= -gate_free/(gate_stall - gate_free)`` = -1/3.
* **Integral zone** (``integral_zone_reference``): ``target`` (default) integrates the
  perceived error only while the perceived object is within ``integral_zone_m`` of the
  human's target (the final positioning the parameter describes); ``plan`` (earlier)
  integrated while the object was within that distance of the *plan*, i.e. over the whole
  movement.  ``c_hat`` starts every trial at the
  value learnt in the familiarisation trial (:func:`hapsal.twin.hri.subject.draw_subject`).

Sources and reasons of every parameter: ``config/sections/twin_hri.yaml`` (``human``).
"""

from __future__ import annotations

from bisect import bisect_left
from typing import TYPE_CHECKING

import numpy as np

from hapsal.config import or_default
from hapsal.twin.minjerk import mj_scalar, mj_shape

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["draw_parameters", "SimulatedHuman", "HUMAN_PARAMS"]

#: per-subject draws ``human.<name>: {mean, sd, min, max}``
HUMAN_PARAMS = ("stiffness_N_m", "damping_Ns_m", "arm_mass_kg", "integral_gain_N_m_s",
                "force_max_N", "feedback_delay_s", "visual_reaction_s", "mean_speed_m_s",
                "force_noise_N", "vertical_force_N", "wrist_torque_noise_Nm",
                # appended last: the draws before it keep their values (one rng per subject)
                "start_reaction_s")

_S_GRID = np.linspace(0.0, 1.0, 401)
_SIG_GRID = mj_shape(_S_GRID).tolist()
_S_LIST = _S_GRID.tolist()
_V_PEAK = 1.875          # max of d sigma / d s for the minimum-jerk shape (at s = 0.5)


def draw_parameters(cfg: TwinHri, seed: int) -> dict:
    """Per-subject human parameters: normal(mean, sd) clipped to [min, max] (``human.*``)."""
    rng = np.random.default_rng(seed)
    hum = cfg.human
    out = {}
    for name in HUMAN_PARAMS:
        spec = getattr(hum, name)  # {mean, sd[, min, max]}: the schema's `dist`
        v = float(rng.normal(spec.mean, spec.sd))
        # min/max are optional bounds without a schema default (MISSING): absent = unbounded
        out[name] = float(np.clip(v, or_default(spec.min, -np.inf), or_default(spec.max, np.inf)))
    out["seed"] = int(seed)
    return out


def _sigma_inverse(p: float) -> float:
    """Phase ``s`` with ``sigma(s) = p`` (minimum-jerk shape, linear interpolation)."""
    if p <= 0.0:
        return 0.0
    if p >= 1.0:
        return 1.0
    i = bisect_left(_SIG_GRID, p)
    p0, p1 = _SIG_GRID[i - 1], _SIG_GRID[i]
    return _S_LIST[i - 1] + (p - p0) / (p1 - p0) * (_S_LIST[i] - _S_LIST[i - 1])


def ou_noise(rng: np.random.Generator, n: int, dim: int, sd: float, tau: float, dt: float
             ) -> np.ndarray:
    """Stationary first-order low-pass Gaussian noise with standard deviation ``sd``."""
    a = np.exp(-dt / tau)
    w = rng.standard_normal((n, dim)) * sd * np.sqrt(1 - a * a)
    zi = rng.standard_normal((1, dim)) * sd  # stationary start
    # scipy.signal is imported here: common.smk imports this package at every parse.
    from scipy.signal import lfilter

    return lfilter([1.0], [1.0, -a], w, axis=0, zi=zi * a)[0]


class SimulatedHuman:
    """The human partner of one trial (module docstring).

    ``targets``: [initial, final] xy; the screen shows the final one once the object has
    covered ``switch_progress`` of the way to the initial one (or at ``switch_timeout``).
    ``feedforward``: ``c_hat`` at the start of the trial [N s/m] (learnt in familiarisation).
    """

    def __init__(self, cfg: TwinHri, subj, start, targets, switch_progress, switch_timeout,
                 rng, n_max, dt, feedforward: float) -> None:
        hum = cfg.human
        self.K = subj["stiffness_N_m"]
        self.B = subj["damping_Ns_m"]
        self.m_arm = subj["arm_mass_kg"]
        self.Ki = subj["integral_gain_N_m_s"]
        self.Fmax = subj["force_max_N"]
        self.delay = max(1, int(round(subj["feedback_delay_s"] / dt)))
        self.delay_s = self.delay * dt
        self.react_start = subj["start_reaction_s"]   # simple reaction to the start message
        self.react = subj["visual_reaction_s"]         # reaction to a new target on the screen
        self.vmean = subj["mean_speed_m_s"]
        self.c_hat = float(feedforward)
        self.gamma = float(hum.adaptation_rate_Ns_m_s)
        self.g_free = float(hum.gate_free_m)
        self.g_stall = float(hum.gate_stall_m)
        self.izone = float(hum.integral_zone_m)
        # strict: the schema's defaults fill both in the merged config (issue 24)
        self.lag_ref = str(hum.adaptation_lag)
        self.izone_ref = str(hum.integral_zone_reference)
        if self.lag_ref not in ("nominal_plan", "accepted_plan") or self.izone_ref not in (
                "target", "plan"):
            raise ValueError("config/sections/twin_hri.yaml: twin_hri.human.adaptation_lag "
                             f"({self.lag_ref!r}) must be nominal_plan|accepted_plan and "
                             f"integral_zone_reference ({self.izone_ref!r}) target|plan. Fix: "
                             "use one of those values.")
        self.Tmin = float(hum.min_move_time_s)
        self.I_lim = 0.5 * self.Fmax / self.Ki
        self.start = start
        self.targets = targets
        self.switch_progress = switch_progress
        self.switch_timeout = switch_timeout
        self.screen_target = 0                      # index shown on the screen
        self.intent = 0                             # index the human pursues (after reaction)
        self.t_screen: float | None = None          # screen showed the final target
        self.planned = False
        self.s = self.s_own = 0.0
        self.Ix = self.Iy = 0.0
        tau_n = float(hum.noise_tau_s)
        self.noise_F = ou_noise(rng, n_max, 3, subj["force_noise_N"], tau_n, dt)
        self.noise_T = ou_noise(rng, n_max, 3, subj["wrist_torque_noise_Nm"], tau_n, dt)
        self.Fz = subj["vertical_force_N"]
        self.dt = dt
        self.sx, self.sy = float(start[0]), float(start[1])   # plan start and geometry
        self.ux = self.uy = 0.0
        self.L, self.T = 0.0, 1.0
        self.c_log = np.zeros(n_max)                # c_hat per sample (for the twin's checks)
        self.w_log = np.zeros(n_max)                # weight |v_nom| / v_peak per sample

    # ------------------------------------------------------------------ planning
    def _replan(self, px: float, py: float, target) -> None:
        dx, dy = float(target[0]) - px, float(target[1]) - py
        L = float(np.hypot(dx, dy))
        self.sx, self.sy, self.L = px, py, L
        self.ux, self.uy = (dx / L, dy / L) if L > 0 else (0.0, 0.0)
        self.T = max(self.Tmin, L / self.vmean)
        self.s = self.s_own = 0.0
        self.Ix = self.Iy = 0.0
        self.planned = True

    def update_screen(self, t: float, Q) -> None:
        """Screen logic: show the final target at ``switch_progress`` of the initial path."""
        if self.switch_progress is None or self.screen_target == 1:
            return
        d = self.targets[0] - self.start
        prog = float((Q - self.start) @ d / (d @ d))
        if prog >= self.switch_progress or t >= self.switch_timeout:
            self.screen_target = 1
            self.t_screen = t

    def learnt_feedforward(self, n: int) -> float:
        """What a trial of ``n`` samples teaches: the mean ``c_hat`` over the movement,
        weighted by the plan's speed (trial-to-trial learning updates from the whole
        movement, Thoroughman & Shadmehr 2000; not the value at its last instant)."""
        w = self.w_log[:n]
        return float(self.c_log[:n] @ w / w.sum()) if w.sum() > 0 else self.c_hat

    def parking_phase(self, t: float = 0.0) -> bool:
        """Past the plan's peak speed (phase 0.5 of the minimum-jerk movement)."""
        return self.planned and self.s >= 0.5

    # ------------------------------------------------------------------ one sample
    def force(self, k: int, t: float, Q_hist: np.ndarray, V_hist: np.ndarray, a) -> tuple:
        """Hand force (3,) and wrist torque (3,) on the object at sample ``k``.

        ``Q_hist[k]``, ``V_hist[k]``: current object position/velocity; earlier rows are the
        history the delayed perception reads; ``a``: the object's xy acceleration now.
        """
        j = k - self.delay if k >= self.delay else 0
        d = self.delay_s
        vjx, vjy = float(V_hist[j, 0]), float(V_hist[j, 1])
        xh = float(Q_hist[j, 0]) + d * vjx            # forward-model estimate of x(t)
        yh = float(Q_hist[j, 1]) + d * vjy
        if not self.planned and t >= self.react_start:
            self._replan(xh, yh, self.targets[0])
        if self.intent != self.screen_target and t >= self.t_screen + self.react:
            self.intent = self.screen_target
            self._replan(xh, yh, self.targets[1])
        x, y = float(Q_hist[k, 0]), float(Q_hist[k, 1])
        vx, vy = float(V_hist[k, 0]), float(V_hist[k, 1])
        if self.planned:
            ux, uy, L, T = self.ux, self.uy, self.L, self.T
            sig, dsig, _ = mj_scalar(self.s)
            lag = L * sig - ((xh - self.sx) * ux + (yh - self.sy) * uy)   # along the path
            gf, gs = self.g_free, self.g_stall
            g = min(1.0, max(0.0, (gs - lag) / (gs - gf)))
            s_rate = min(1.0, self.s + g * self.dt / T)
            prog = (xh - self.sx) * ux + (yh - self.sy) * uy
            s_obj = _sigma_inverse(prog / L) if L > 0 else 1.0
            # own-pace phase: the plan advanced at its (gated) rate only, never jumping
            self.s_own = min(1.0, self.s_own + g * self.dt / T)
            if self.lag_ref == "nominal_plan":
                # lag against the own-pace plan: negative, down to -1 in eps, when the
                # partner carries the object ahead of where the human's own effort would be
                lag = L * mj_scalar(self.s_own)[0] - prog
            self.s = max(s_rate, s_obj)
            sig, dsig, _ = mj_scalar(self.s)
            v_nom = L * dsig / T                       # plan speed at the nominal rate
            v_along = v_nom * g
            if s_obj > s_rate:                         # carried ahead: accept its speed
                v_along = max(v_nom, vjx * ux + vjy * uy)
            # effort adaptation: grow while lagging, decay while carried along the plan
            eps = min(1.0, max(-1.0, (lag - gf) / (gs - gf)))
            self.c_hat = max(0.0, self.c_hat + self.dt * self.gamma * eps * dsig / _V_PEAK)
            xd, yd = self.sx + ux * L * sig, self.sy + uy * L * sig
            vdx, vdy = ux * v_along, uy * v_along
            ff = self.c_hat * v_nom
            self.w_log[k] = dsig / _V_PEAK
        else:
            xd, yd, vdx, vdy, ff, ux, uy = self.sx, self.sy, 0.0, 0.0, 0.0, 0.0, 0.0
        self.c_log[k] = self.c_hat
        # slow voluntary integral for the final positioning (perceived error, inside the zone)
        ex, ey = xd - xh, yd - yh
        if self.izone_ref == "target" and self.planned:
            tgt = self.targets[self.intent]
            zx, zy = float(tgt[0]) - xh, float(tgt[1]) - yh
        else:
            zx, zy = ex, ey
        if zx * zx + zy * zy < self.izone * self.izone:
            self.Ix += ex * self.dt
            self.Iy += ey * self.dt
            nI = float(np.hypot(self.Ix, self.Iy))
            if nI > self.I_lim:
                self.Ix *= self.I_lim / nI
                self.Iy *= self.I_lim / nI
        Fx = self.K * (xd - x) + self.B * (vdx - vx) + ff * ux + self.Ki * self.Ix
        Fy = self.K * (yd - y) + self.B * (vdy - vy) + ff * uy + self.Ki * self.Iy
        nF = float(np.hypot(Fx, Fy))
        if nF > self.Fmax:
            Fx, Fy = Fx * self.Fmax / nF, Fy * self.Fmax / nF
        nz = self.noise_F[k]
        return (np.array([Fx - self.m_arm * a[0] + nz[0], Fy - self.m_arm * a[1] + nz[1],
                          self.Fz + nz[2]]), self.noise_T[k])
