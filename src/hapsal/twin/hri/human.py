"""Simulated human partner of the pHRI twin (Chapter 3).  (phase A: previous model)"""

from __future__ import annotations

import numpy as np
from scipy.signal import lfilter

from hapsal.twin.hri.plans import get, section

__all__ = ["draw_subject", "SimulatedHuman", "HUMAN_PARAMS"]

HUMAN_PARAMS = ("stiffness_N_m", "damping_Ns_m", "feedforward_gain", "integral_gain_N_m_s",
                "force_max_N", "feedback_delay_s", "visual_reaction_s", "mean_speed_m_s",
                "force_noise_N", "vertical_force_N", "wrist_torque_noise_Nm")


def draw_subject(cfg: dict, seed: int) -> dict:
    """Per-subject human parameters: normal(mean, sd) clipped to [min, max] (``human.*``)."""
    cfg = section(cfg)
    rng = np.random.default_rng(seed)
    hum = get(cfg, "human")
    out = {}
    for name in HUMAN_PARAMS:
        spec = hum.get(name)
        if not isinstance(spec, dict) or not {"mean", "sd"} <= set(spec):
            raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.human.{name} must be "
                             "{mean, sd, min, max}")
        v = float(rng.normal(spec["mean"], spec["sd"]))
        out[name] = float(np.clip(v, spec.get("min", -np.inf), spec.get("max", np.inf)))
    out["seed"] = int(seed)
    return out



class _MinJerk:
    """Quintic from (p0, v0, a0 = 0) to (pf, 0, 0) over T (minimum jerk when v0 = 0)."""

    def __init__(self, t0: float, p0: np.ndarray, v0: np.ndarray, pf: np.ndarray, T: float):
        self.t0, self.T, self.pf = t0, T, pf
        A = np.array([[1.0, 1.0, 1.0], [3.0, 4.0, 5.0], [6.0, 12.0, 20.0]])
        rhs = np.stack([pf - p0 - v0 * T, -v0 * T, np.zeros_like(p0)])
        c345 = np.linalg.solve(A, rhs)                      # (3, 2)
        self.c = np.vstack([p0, v0 * T, np.zeros_like(p0), c345])  # (6, 2) in s = (t-t0)/T
        s = np.linspace(0.0, 1.0, 101)
        speed = np.linalg.norm(self._vel(s), axis=1)
        self.t_peak = t0 + T * s[int(np.argmax(speed))]   # parking phase starts after it

    def _vel(self, s):
        s = np.asarray(s)[:, None]
        c = self.c
        return (c[1] + 2 * c[2] * s + 3 * c[3] * s**2 + 4 * c[4] * s**3 + 5 * c[5] * s**4) / self.T

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        s = (t - self.t0) / self.T
        if s >= 1.0:
            return self.pf, np.zeros(2)
        c = self.c
        p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
        v = (c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])))) / self.T
        return p, v


def _ou_noise(rng: np.random.Generator, n: int, dim: int, sd: float, tau: float, dt: float
              ) -> np.ndarray:
    """Stationary first-order low-pass Gaussian noise with standard deviation ``sd``."""
    a = np.exp(-dt / tau)
    w = rng.standard_normal((n, dim)) * sd * np.sqrt(1 - a * a)
    zi = rng.standard_normal((1, dim)) * sd  # stationary start
    return lfilter([1.0], [1.0, -a], w, axis=0, zi=zi * a)[0]


class SimulatedHuman:
    def __init__(self, cfg, subj, start, targets, switch_progress, switch_timeout, rng, n_max,
                 dt, K_A):
        hum = cfg["human"]
        self.K = subj["stiffness_N_m"]
        self.B = subj["damping_Ns_m"]
        self.ff = subj["feedforward_gain"] / K_A
        self.Ki = subj["integral_gain_N_m_s"]
        self.Fmax = subj["force_max_N"]
        self.delay = max(1, int(round(subj["feedback_delay_s"] / dt)))
        self.react = subj["visual_reaction_s"]
        self.vmean = subj["mean_speed_m_s"]
        self.izone = float(hum["integral_zone_m"])
        self.Tmin = float(hum["min_move_time_s"])
        self.start = start
        self.targets = targets                      # [initial, final] xy
        self.switch_progress = switch_progress
        self.switch_timeout = switch_timeout
        self.screen_target = 0                      # index shown on the screen
        self.intent = 0                             # index the human pursues (after reaction)
        self.t_screen: float | None = None          # screen showed the final target
        self.plan: _MinJerk | None = None
        self.I = np.zeros(2)
        tau_n = float(hum["noise_tau_s"])
        self.noise_F = _ou_noise(rng, n_max, 3, subj["force_noise_N"], tau_n, dt)
        self.noise_T = _ou_noise(rng, n_max, 3, subj["wrist_torque_noise_Nm"], tau_n, dt)
        self.Fz = subj["vertical_force_N"]
        self.dt = dt

    def _replan(self, t, p, v, target):
        dist = float(np.linalg.norm(target - p))
        T = max(self.Tmin, dist / self.vmean)
        self.plan = _MinJerk(t, p.copy(), v.copy(), target, T)
        self.I[:] = 0.0

    def update_screen(self, t, Q):
        """Screen logic: show the final target at ``switch_progress`` of the initial path."""
        if self.switch_progress is None or self.screen_target == 1:
            return
        d = self.targets[0] - self.start
        prog = float((Q - self.start) @ d / (d @ d))
        if prog >= self.switch_progress or t >= self.switch_timeout:
            self.screen_target = 1
            self.t_screen = t

    def force(self, k, t, Q_hist, V_hist, a=None):
        j = k - self.delay if k >= self.delay else 0
        p, v = Q_hist[j], V_hist[j]
        if self.plan is None and t >= self.react:
            self._replan(t, p, v, self.targets[0])
        if self.intent != self.screen_target and t >= self.t_screen + self.react:
            self.intent = self.screen_target
            self._replan(t, p, v, self.targets[1])
        if self.plan is None:
            p_ref, v_ref = self.start, np.zeros(2)
        else:
            p_ref, v_ref = self.plan(t)
        e = p_ref - p
        if e @ e < self.izone * self.izone:
            self.I += e * self.dt
            lim = 0.5 * self.Fmax / self.Ki
            nI = float(np.sqrt(self.I @ self.I))
            if nI > lim:
                self.I *= lim / nI
        F = self.K * e + self.B * (v_ref - v) + self.ff * v_ref + self.Ki * self.I
        nF = float(np.sqrt(F @ F))
        if nF > self.Fmax:
            F = F * (self.Fmax / nF)
        nz = self.noise_F[k]
        return np.array([F[0] + nz[0], F[1] + nz[1], self.Fz + nz[2]]), self.noise_T[k]

    def parking_phase(self, t) -> bool:
        return self.plan is not None and t >= self.plan.t_peak
