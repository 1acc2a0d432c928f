"""Digital twin of the pHRI co-manipulation experiments (Chapter 3), 125 Hz.

Setup (3.1.1).  A UR5-like arm rigidly holds one end of a 2.5 kg box through an F/T sensor
(``R``); the human holds the other end through a handle with its own F/T sensor (``H``).
The robot keeps the orientation and height fixed, so the object only translates in the
horizontal xy plane of the robot base frame (x, y horizontal, z up).  The object frame is
parallel to the base frame, origin at the nominal centre of mass (``config: geometry``).

Physics (per 8 ms sample ``k``).  The robot is velocity controlled: the admittance filter
(eq. 3.1) turns the total force ``F_T`` into ``V_REF`` and the motion controller tracks it
with its own first-order lag, giving the object velocity ``V`` and acceleration ``a``.
Newton-Euler for the (non-rotating) box then fixes what the robot must apply::

    F_R = m a + c V - F_H - m g                          (g = (0, 0, -9.81))
    tau_R(O) = delta x m (a - g) - tau_H(O)              (torques about the frame origin O)
    tau_K(O) = r_K x F_K + tau_m_K                       (eq. 2.1; r_K sensor origin)

``delta`` (``object.com_offset_m``) is the true COM minus the declared origin; with
``delta = 0`` the partners' torques cancel exactly.  Each sensor logs ``R_K^T F_K`` and
``R_K^T tau_m_K`` plus white noise, so the torque stage (``tau = r x (R F_s) + R tau_s``)
recovers the same object-frame wrenches the online classifier sees here.

Human (simulated).  An impedance law (stiffness, damping, a feed-forward share of
``v_ref / K_A`` learnt in the familiarisation trial, a small integral term for the final
positioning, force saturation) pulls the object towards a minimum-jerk reference from the
current position to the human's *own* current target, using positions/velocities perceived
with a feedback delay, plus low-pass force/torque noise and a constant vertical support.
The human starts after a visual reaction time, re-plans (after the same reaction time) when
the screen shows a new target (``switch_progress`` of the way to the initial target), never
knows the robot's target, and parks: the trial ends after ``park_wait_s`` continuously within
``target_tolerance_m`` of the final target.

Robot conditions.  Training trials and C2: the robot is proactive from the start with a fixed
APF target (eq. 3.2, ``Q_START`` = the start position), ``F_T = F_H + F_ATT`` -- "a specific
target location for the robot and hence a trajectory to follow, regardless of the human
partner's target" (3.2.1.1).  C1: passive follower, ``F_T = F_H``.  C3 (Fig. 3.2/3.3): starts as
follower; once the human force direction settles, the target is the ray/boundary
intersection, ``Q_START`` is the object position at that moment and the robot turns proactive;
the online classifier (features of the current wrenches, raw prediction per sample, voting
20/10) is active only while proactive.  A processed CD or CP switches the robot to follower
and scales ``F_ATT`` linearly to zero over ``fatt_ramp_s``; after a CD the target is
re-estimated (fresh buffer, once the ramp has ended); after a CP it stays a follower.

Controller log (``ctrl_*``, robot outputs only): ``ctrl_vref_*`` the V_REF command issued at the
sample (admittance of this sample's ``F_T``), ``ctrl_fatt_*`` the (scaled) ``F_ATT`` used,
``ctrl_mode`` 0 follower / 1 proactive, ``ctrl_target_*`` the APF target with
``ctrl_target_valid`` = 1 while ``F_ATT`` uses it (also during the ramp-down; 0 and zeros
otherwise), ``ctrl_raw_pred`` / ``ctrl_proc_pred`` 0 None, 1 WH, 2 CD, 3 CP (the processed code
is logged on the decision sample, then 0 while the classifier is inactive).  The classifier
starts on the sample after the target estimate.

Ground truth (written separately, never into a signal) comes from the agents' intentions
only, per sample: the robot's *active* target (None while a follower with ``F_ATT`` fully
ramped out) versus the human's current target (which changes when the human re-plans):
no robot target or the same target -> WH; a different direction from the robot's APF start
-> CD; same direction, different distance -> CP once the partner with the nearer target is
in its parking phase (human: its minimum-jerk plan is past peak speed; robot: it has entered
the quadratic catchment ``rho_TARGET <= d_t``, latched per target), WH before.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.signal import lfilter

from hapsal.config import config_value
from hapsal.hri.admittance import AdmittanceFilter, FirstOrderLag
from hapsal.hri.apf import attractive_force
from hapsal.hri.target import TargetEstimator

__all__ = ["SimulatedHriTrial", "draw_subject", "training_plan", "validation_plan",
           "simulate_training_trial", "simulate_validation_trial", "behaviour_segments",
           "DATA_COLUMNS"]

G = 9.81
_FT = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")
CTRL_COLUMNS = ("ctrl_vref_x", "ctrl_vref_y", "ctrl_fatt_x", "ctrl_fatt_y", "ctrl_mode",
                "ctrl_target_x", "ctrl_target_y", "ctrl_target_valid", "ctrl_raw_pred",
                "ctrl_proc_pred")
DATA_COLUMNS = (("time",) + tuple(f"H_{a}" for a in _FT) + tuple(f"R_{a}" for a in _FT)
                + ("pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z") + CTRL_COLUMNS)
_UNITS = {"time": "s", **{f"{p}_{a}": ("N" if a[0] == "F" else "N*m") for p in "HR" for a in _FT},
          **{f"pos_{a}": "m" for a in "xyz"}, **{f"rot_{a}": "rad" for a in "xyz"},
          "ctrl_vref_x": "m/s", "ctrl_vref_y": "m/s", "ctrl_fatt_x": "N", "ctrl_fatt_y": "N",
          "ctrl_mode": "1", "ctrl_target_x": "m", "ctrl_target_y": "m",
          "ctrl_target_valid": "1", "ctrl_raw_pred": "1", "ctrl_proc_pred": "1"}
_HUMAN_PARAMS = ("stiffness_N_m", "damping_Ns_m", "feedforward_gain", "integral_gain_N_m_s",
                 "force_max_N", "feedback_delay_s", "visual_reaction_s", "mean_speed_m_s",
                 "force_noise_N", "vertical_force_N", "wrist_torque_noise_Nm")
_CODE = {"WH": 1, "CD": 2, "CP": 3}


@dataclass
class SimulatedHriTrial:
    """One simulated pHRI trial: raw table, sidecar dict, ground-truth segments."""

    data: pd.DataFrame
    meta: dict
    truth: pd.DataFrame = field(default_factory=pd.DataFrame)


# --------------------------------------------------------------------------- configuration
def _section(cfg: dict) -> dict:
    if not isinstance(cfg, dict):
        raise ValueError("twin_hri: config must be a mapping (config/sections/twin_hri.yaml)")
    return cfg["twin_hri"] if "twin_hri" in cfg else cfg


def _get(cfg: dict, path: str):
    return config_value(cfg, path, "twin_hri")


def _target_xy(cfg: dict, name: str) -> np.ndarray:
    targets = _get(cfg, "geometry.targets")
    if name not in targets:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.geometry.targets has no "
                         f"target {name!r}; use one of {sorted(targets)}")
    return np.asarray(targets[name], float)


def draw_subject(cfg: dict, seed: int) -> dict:
    """Per-subject human parameters: normal(mean, sd) clipped to [min, max] (``human.*``)."""
    cfg = _section(cfg)
    rng = np.random.default_rng(seed)
    hum = _get(cfg, "human")
    out = {}
    for name in _HUMAN_PARAMS:
        spec = hum.get(name)
        if not isinstance(spec, dict) or not {"mean", "sd"} <= set(spec):
            raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.human.{name} must be "
                             "{mean, sd, min, max}")
        v = float(rng.normal(spec["mean"], spec["sd"]))
        out[name] = float(np.clip(v, spec.get("min", -np.inf), spec.get("max", np.inf)))
    out["seed"] = int(seed)
    return out


def training_plan(cfg: dict) -> list[tuple[str, str]]:
    """32 training trials (TS1..TS16 x 2, 3.2.1.2): one fixed randomised order for everyone.

    Four sessions of 8; ``training.order`` (explicit list) wins over ``training.order_seed``.
    """
    cfg = _section(cfg)
    tr = _get(cfg, "training")
    names = list(_get(cfg, "training.scenarios"))
    order = tr.get("order")
    if order is None:
        rng = np.random.default_rng(int(tr["order_seed"]))
        order = [names[i] for i in rng.permutation(len(names) * int(tr["repetitions"]))
                 % len(names)]
    bad = [s for s in order if s not in names]
    if bad:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.training.order has unknown "
                         f"scenarios {bad}; use names from training.scenarios")
    return [(f"T{i + 1:02d}", s) for i, s in enumerate(order)]


def validation_plan(cfg: dict) -> list[tuple[str, str, str]]:
    """18 validation trials (ES1-3 x C1-3 x 2, 3.2.2): two sessions, each a fixed shuffle."""
    cfg = _section(cfg)
    va = _get(cfg, "validation")
    combos = [(s, c) for s in _get(cfg, "validation.scenarios") for c in va["conditions"]]
    order = va.get("order")
    if order is None:
        rng = np.random.default_rng(int(va["order_seed"]))
        order = []
        for _ in range(int(va["repetitions"])):
            order += [combos[i] for i in rng.permutation(len(combos))]
    order = [tuple(o) for o in order]
    bad = [o for o in order if o not in combos]
    if bad:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.validation.order has unknown "
                         f"(scenario, condition) pairs {bad}")
    return [(f"V{i + 1:02d}", s, c) for i, (s, c) in enumerate(order)]


# --------------------------------------------------------------------------- human agent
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


class _Human:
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

    def force(self, k, t, Q_hist, V_hist):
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


# --------------------------------------------------------------------------- simulation core
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _truth_label(cfg, robot_target, q0, human_target, human_parking, robot_in_well) -> int:
    if robot_target is None:
        return 1
    tr = cfg["truth"]
    if float(np.linalg.norm(robot_target - human_target)) < float(tr["same_target_tol_m"]):
        return 1
    dR, dH = robot_target - q0, human_target - q0
    nR, nH = float(np.linalg.norm(dR)), float(np.linalg.norm(dH))
    if nR == 0 or nH == 0:
        return 2
    ang = float(np.arccos(np.clip(dR @ dH / (nR * nH), -1.0, 1.0)))
    if ang > float(tr["same_line_tol_rad"]):
        return 2
    nearer_is_human = nH < nR
    parking = human_parking if nearer_is_human else robot_in_well
    return 3 if parking else 1


def behaviour_segments(time: np.ndarray, codes: np.ndarray, dt: float) -> pd.DataFrame:
    """Run-length segments ``t_start, t_end, behaviour`` of per-sample codes (1 WH,2 CD,3 CP).

    ``t_end`` is the start of the next segment (the last one ends at ``time[-1] + dt``).
    """
    names = {1: "WH", 2: "CD", 3: "CP"}
    codes = np.asarray(codes)
    if codes.size == 0:
        return pd.DataFrame({"t_start": [], "t_end": [], "behaviour": []})
    cut = np.flatnonzero(np.diff(codes)) + 1
    starts = np.r_[0, cut]
    t_end = np.r_[time[cut], time[-1] + dt]
    return pd.DataFrame({"t_start": time[starts].astype(float), "t_end": t_end.astype(float),
                         "behaviour": [names[int(c)] for c in codes[starts]]})


def _simulate(cfg, subj, human_names, switch_progress, robot, seed, online_classifier=None):
    """Time-stepping loop shared by training and validation trials.

    ``robot``: ("fixed", target_name) | ("follower", None) | ("adaptive", None).
    """
    fs = float(cfg["sample_rate_hz"])
    dt = 1.0 / fs
    n_max = int(round(float(cfg["max_duration_s"]) * fs))
    ctl = cfg["controller"]
    geo = cfg["geometry"]
    obj = cfg["object"]
    m = float(obj["mass_kg"])
    c_damp = float(obj.get("damping_Ns_m", 0.0))
    delta = np.asarray(obj.get("com_offset_m", [0.0, 0.0, 0.0]), float)
    sens = cfg["sensors"]
    r_H = np.asarray(sens["H"]["position_m"], float)
    r_R = np.asarray(sens["R"]["position_m"], float)
    Rot_H = np.asarray(sens["H"]["rotation_sensor_to_object"], float)
    Rot_R = np.asarray(sens["R"]["rotation_sensor_to_object"], float)
    for nm, Rm in (("H", Rot_H), ("R", Rot_R)):
        if Rm.shape != (3, 3) or not np.allclose(Rm @ Rm.T, np.eye(3), atol=1e-9):
            raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.sensors.{nm}."
                             "rotation_sensor_to_object must be a 3x3 rotation matrix")
    start = np.asarray(geo["start"], float)
    z0 = float(geo["height_m"])
    tol = float(geo["target_tolerance_m"])
    wait = float(cfg["park_wait_s"])
    d_t, d_s, xi = float(ctl["d_t"]), float(ctl["d_s"]), float(ctl["xi"])
    K_A = float(ctl["K_A"])
    rng = np.random.default_rng(seed)

    htargets = [_target_xy(cfg, h) for h in human_names]
    # legacy configs kept switch_timeout_s under training
    timeout = float(cfg.get("switch_timeout_s", cfg["training"].get("switch_timeout_s", 10.0)))
    human = _Human(cfg, subj, start, htargets, switch_progress, timeout, rng, n_max, dt, K_A)
    sn_F = float(sens["noise_force_N"])
    sn_T = float(sens["noise_torque_Nm"])
    sensor_noise = rng.standard_normal((n_max, 4, 3)) * np.array([sn_F, sn_T, sn_F, sn_T])[:, None]

    adm = AdmittanceFilter(K_A, float(ctl["tau_A"]), dt, dim=2)
    lag = FirstOrderLag(1.0, float(ctl["motion_tau_s"]), dt, dim=2)
    kind, rname = robot
    mode = 0
    target = None
    q_apf = start.copy()
    if kind == "fixed":
        mode, target = 1, _target_xy(cfg, rname)
    estimator = None
    if kind == "adaptive":
        if online_classifier is None:
            raise ValueError("simulate_validation_trial: condition C3 needs online_classifier "
                             "(hapsal.hri.online.OnlineClassifier of the trained forest)")
        estimator = TargetEstimator(int(ctl["n"]), float(ctl["theta_thr"]),
                                    float(geo["boundary_radius_m"]), tuple(geo["base_xy"]),
                                    float(ctl.get("estimator_min_force_N", 0.0)))
        online_classifier.reset()
    scale, ramping, allow_est = (1.0 if target is not None else 0.0), False, True
    ramp_step = dt / float(ctl["fatt_ramp_s"])

    Q_hist = np.zeros((n_max + 1, 2))
    V_hist = np.zeros((n_max + 1, 2))
    Q_hist[0] = start
    out = np.zeros((n_max, len(DATA_COLUMNS)))
    truth = np.zeros(n_max, np.int8)
    gvec = np.array([0.0, 0.0, -G])
    Q, V, vref = start.copy(), np.zeros(2), np.zeros(2)
    park_timer, parked, k_end = 0.0, False, n_max
    final = 0 if switch_progress is None else 1
    in_well = False
    for k in range(n_max):
        t = k * dt
        V_next = lag.step(vref).copy()
        a = (V_next - V) / dt
        a3 = np.array([a[0], a[1], 0.0])
        human.update_screen(t, Q)
        F_H, tau_mH = human.force(k, t, Q_hist, V_hist)
        # Newton-Euler of the non-rotating box (module docstring)
        F_R = m * a3 + c_damp * np.array([V[0], V[1], 0.0]) - F_H - m * gvec
        tau_H = _cross(r_H, F_H) + tau_mH
        tau_R = _cross(delta, m * (a3 - gvec)) - tau_H
        tau_mR = tau_R - _cross(r_R, F_R)
        nz = sensor_noise[k]
        F_Hm, tau_mHm = F_H + nz[0], tau_mH + nz[1]
        F_Rm, tau_mRm = F_R + nz[2], tau_mR + nz[3]

        raw = proc = 0
        if estimator is not None:
            if mode == 0 and target is None and allow_est:
                est = estimator.update(F_Hm[:2], Q)
                if est is not None:
                    target, q_apf, mode, scale = est, Q.copy(), 1, 1.0
                    in_well = False
                    online_classifier.reset()
            elif mode == 1:
                raw, proc = online_classifier.step(F_Hm, _cross(r_H, F_Hm) + tau_mHm, F_Rm,
                                                   _cross(r_R, F_Rm) + tau_mRm, active=True)
                if proc in (2, 3):
                    mode, ramping = 0, True
                    allow_est = proc == 2
                    estimator.reset()
                    online_classifier.reset()
        if ramping:
            scale -= ramp_step
            if scale <= 0.0:
                scale, ramping, target = 0.0, False, None
        if target is not None and scale > 0.0:
            F_att = scale * attractive_force(Q, target, q_apf, d_t, d_s, xi)
        else:
            F_att = np.zeros(2)
        vref = adm.step(F_Hm[:2] + F_att).copy()

        # ground truth from intentions only (robot target vs human target)
        h_tgt = htargets[human.intent]
        # robot parking phase latches once the catchment area d_t is entered (per target)
        if target is None:
            in_well = False
        elif not in_well:
            in_well = float(np.linalg.norm(Q - target)) <= d_t
        truth[k] = _truth_label(cfg, target if scale > 0.0 else None, q_apf, h_tgt,
                                human.parking_phase(t), in_well)

        row = out[k]
        row[0] = t
        row[1:4] = Rot_H.T @ F_Hm
        row[4:7] = Rot_H.T @ tau_mHm
        row[7:10] = Rot_R.T @ F_Rm
        row[10:13] = Rot_R.T @ tau_mRm
        row[13], row[14], row[15] = Q[0], Q[1], z0
        row[19:21] = vref
        row[21:23] = F_att
        row[23] = mode
        if target is not None:
            row[24:26] = target
            row[26] = 1.0
        row[27], row[28] = raw, proc

        Q = Q + 0.5 * dt * (V + V_next)
        V = V_next
        Q_hist[k + 1], V_hist[k + 1] = Q, V
        # parking counts only at the final target, once the human pursues it
        if human.intent == final:
            dq = Q - htargets[final]
            park_timer = park_timer + dt if dq @ dq < tol * tol else 0.0
        if park_timer >= wait - 1e-12:
            parked, k_end = True, k + 1
            break
    data = pd.DataFrame(out[:k_end], columns=list(DATA_COLUMNS))
    for col in ("ctrl_mode", "ctrl_target_valid", "ctrl_raw_pred", "ctrl_proc_pred"):
        data[col] = data[col].astype(np.int8)
    seg = behaviour_segments(data["time"].to_numpy(), truth[:k_end], dt)
    info = {"parked": parked, "target_switch_s": human.t_screen,
            "duration_s": k_end * dt}
    return data, seg, info


def _meta(cfg, subject, trial_id, scenario, condition, seed, info, extra) -> dict:
    sens = cfg["sensors"]
    return {
        "study": "hri", "subject": subject, "trial": trial_id, "scenario": scenario,
        "condition": condition, "sample_rate_hz": float(cfg["sample_rate_hz"]),
        "units": dict(_UNITS),
        "frames": {
            "world": "robot base frame: x, y horizontal, z up (origin at the robot base)",
            "object": "origin at the nominal centre of mass, axes parallel to the base frame "
                      "(translation only)",
            "sensor_sign": "force/torque the handle applies to the object, torque about the "
                           "sensor origin, sensor frame",
        },
        "sensors": {p: {"position_m": list(map(float, sens[p]["position_m"])),
                        "rotation_sensor_to_object": [list(map(float, r)) for r in
                                                      sens[p]["rotation_sensor_to_object"]]}
                    for p in ("H", "R")},
        "ctrl_codes": {"ctrl_mode": {"0": "follower", "1": "proactive"},
                       "ctrl_pred": {"0": "None", "1": "WH", "2": "CD", "3": "CP"}},
        "geometry": {"start": list(map(float, cfg["geometry"]["start"])),
                     "targets": {k: list(map(float, v))
                                 for k, v in cfg["geometry"]["targets"].items()},
                     "boundary_radius_m": float(cfg["geometry"]["boundary_radius_m"])},
        "events": {"start_s": 0.0, "target_switch_s": info["target_switch_s"]},
        "parked": bool(info["parked"]), "duration_s": float(info["duration_s"]),
        "source": "simulated", "seed": int(seed), **extra,
    }


def simulate_training_trial(cfg: dict, subj: dict, scenario: str, trial_id: str,
                            subject: str, seed: int) -> SimulatedHriTrial:
    """One training trial (3.2.1.1, Table 3.1): robot proactive from t = 0 toward its fixed
    target with the APF (``F_T = F_H + F_ATT``), human toward its own (switching) targets."""
    cfg = _section(cfg)
    scen = _get(cfg, "training.scenarios")
    if scenario not in scen:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.training.scenarios has no "
                         f"{scenario!r}; use one of {sorted(scen)}")
    sc = scen[scenario]
    data, truth, info = _simulate(cfg, subj, list(sc["human"]), sc.get("switch_progress"),
                                  ("fixed", sc["robot"]), seed)
    meta = _meta(cfg, subject, trial_id, scenario, "training", seed, info,
                 {"robot_target": sc["robot"], "human_targets": list(sc["human"])})
    return SimulatedHriTrial(data, meta, truth)


def simulate_validation_trial(cfg: dict, subj: dict, scenario: str, condition: str,
                              trial_id: str, subject: str, seed: int,
                              online_classifier=None) -> SimulatedHriTrial:
    """One validation trial (3.2.2): ``condition`` C1 follower, C2 fixed APF target
    (``validation.c2_robot_target``), C3 estimation + APF + online classifier (required)."""
    cfg = _section(cfg)
    scen = _get(cfg, "validation.scenarios")
    if scenario not in scen:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.validation.scenarios has no "
                         f"{scenario!r}; use one of {sorted(scen)}")
    robots = {"C1": ("follower", None), "C2": ("fixed", _get(cfg, "validation.c2_robot_target")),
              "C3": ("adaptive", None)}
    if condition not in robots:
        raise ValueError(f"simulate_validation_trial: unknown condition {condition!r}; "
                         "use C1, C2 or C3")
    sc = scen[scenario]
    data, truth, info = _simulate(cfg, subj, list(sc["human"]), sc.get("switch_progress"),
                                  robots[condition], seed, online_classifier)
    extra = {"human_targets": list(sc["human"])}
    if condition == "C2":
        extra["robot_target"] = robots["C2"][1]
    meta = _meta(cfg, subject, trial_id, scenario, condition, seed, info, extra)
    return SimulatedHriTrial(data, meta, truth)
