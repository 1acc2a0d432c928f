"""pHHI digital twin: the Chapter 2 experiment as a physical model (Sections 2.1.1-2.1.5).

A 6-DoF rigid box (Section 2.1.1: 3.1 kg, 30 x 25 x 10 cm) rests on a table and is carried
by two simulated partners. Each partner (experimenter E at +z, subject S at -z) is an agent
with its *own* intended object-pose trajectory (minimum-jerk primitives of Table 2.1 toward
its own targets, own reaction time and speed) and acts on the object only through an
impedance law at its hand plus wrist torques. Harmony and conflict (HT, CT, HR, CR) are never
written into any signal: they arise from the different intentions through the dynamics.

Measured quantities follow docs/data_formats.md: each F/T sensor reports the wrench the
handle applies to the object body (hand wrench corrected for the handle's own weight and
inertia) about the sensor origin in its own frame, so ``tau^m`` (eq. 2.1) arises physically
from the wrist torques and the grip offset. The camera samples the pose at 25 Hz.

The ground truth is derived from the agents' internal intention states only.

Protocol (Section 2.1.4): grasp beep at 0 s (grip ramps in after each reaction time), start
beep at 5 s (lift U). The subject runs {U, R_x+, T_z-, T_y+, R_x-, D} with translations to the
world-fixed red/black targets and relative +-90 deg yaws; the experimenter runs its Table 2.1
script with object-frame relative primitives and '-' holds. A conflict (the subject pushes
against a hold) is resolved in one of three ways, drawn per trial (or per dyad) from
``conflict.resolution_probabilities``; the conflict itself always arises from the different
intentions through the dynamics:

* ``subject_yields``: after sustained resistance (tracking error above a threshold for its
  yield time) the subject stops and follows until the object has been quiet for a dwell;
* ``compromise``: the holder, feeling a sustained push, moves its hold reference a fraction
  of the way toward the goal it infers from the push (the marked target in that direction,
  or the task's rotation); the subject, feeling sustained resistance, retracts its own goal
  by the same fraction toward the pose where the partner held the object; both end at an
  intermediate pose (a second sustained resistance makes the subject yield);
* ``hold_weakens``: the holder's impedance gain decays after it feels a sustained push;
  once it is as compliant as a follower it gives in and follows, ending displaced.

Against the experimenter's own scripted motions the subject always yields (E is the task
supervisor, Section 2.1.3). Each dyad also carries an internal (squeeze > 0 / stretch < 0)
force: equal and opposite partner forces along the grip-to-grip axis, a dyad-level mean plus
a slow Ornstein-Uhlenbeck fluctuation, so it moves nothing. Between dyads, self-chosen
amplitudes (lift height, rotation angle) and movement speed scale by dyad factors.
The trial ends ``settle_after_end_s`` after the experimenter's D (cap ``max_duration_s``).
All parameters and their sources: config/sections/twin_hhi.yaml (schema
workflow/schemas/sections/).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.signal import lfilter

from hapsal.config import safe_load_yaml, validate_section
from hapsal.io.schema import CANONICAL_UNITS, FT_AXES, required_columns
from hapsal.protocol import EXPECTED_HHI, HHI_BEHAVIOURS, expected_sequence
from hapsal.twin.minjerk import mj_scalar
from hapsal.twin.rigid_body import box_inertia, euler_xyz_from_matrix, point_inertia
from hapsal.twin.seeding import trial_seed  # one scheme for both twins

#: Raw-table columns and their units: the canonical pHHI layout of :mod:`hapsal.io.schema`.
_COLUMNS = tuple(required_columns("hhi"))
_UNITS = {c: CANONICAL_UNITS[c] for c in _COLUMNS}
DEFAULT_CONFIG_PATH = Path(__file__).resolve().parents[3] / "config" / "sections" / "twin_hhi.yaml"

# Intention codes used for the ground truth (Section 2.1.2 definitions).
_K_IDLE, _K_T, _K_R, _K_HOLD, _K_FOLLOW, _K_UD = 0, 1, 2, 3, 4, 5
_DYAD_KEYS_COMMON = ("stiffness_n_per_m", "damping_ns_per_m", "rot_stiffness_nm_per_rad",
                     "rot_damping_nms_per_rad", "reaction_time_s", "speed_factor",
                     "force_noise_n", "weight_share", "ff_acc_gain")
_DYAD_KEYS_SUBJECT = ("yield_time_s", "post_yield_dwell_s")
CONFLICT_MODES = ("subject_yields", "compromise", "hold_weakens")


@dataclass
class SimulatedTrial:
    """One simulated pHHI trial: raw table (docs/data_formats.md), sidecar and ground truth."""

    data: pd.DataFrame
    meta: dict
    truth: pd.DataFrame


# ----------------------------------------------------------------------------- config
# Every function below takes the ``twin_hhi`` section as validated by
# :func:`hapsal.config.validate_section` (the one validator: types, bounds, required keys,
# token grammar) and reads it directly; the few checks left in code are cross-field rules
# the schema cannot state, each marked so.
def load_default_config(path: str | Path | None = None) -> dict:
    """The ``twin_hhi`` section of config/sections/twin_hhi.yaml (or of ``path``), validated
    against its schema (:func:`hapsal.config.validate_section`)."""
    path = Path(path) if path is not None else DEFAULT_CONFIG_PATH
    if not path.is_file():
        raise ValueError(f"{path}: twin_hhi config file not found; pass cfg explicitly or "
                         "restore config/sections/twin_hhi.yaml")
    with open(path, encoding="utf-8") as fh:
        doc = safe_load_yaml(fh)
    if not isinstance(doc, dict) or "twin_hhi" not in doc:
        raise ValueError(f"{path}: missing top-level key 'twin_hhi'")
    return validate_section("twin_hhi", doc["twin_hhi"], what=str(path))


def _parse_token(tok: str) -> tuple:
    """Primitive token -> (kind, axis, sign, mode, key); grammar: config/sections/twin_hhi.yaml
    (the schema's ``token`` pattern admits exactly these forms)."""
    if tok == "-":
        return ("H", None, 0, None, None)
    if tok in ("U", "D"):
        return (tok, None, 0, None, None)
    if tok[0] == "R":  # R_x+ / R_x-
        return ("R", 0, 1 if tok[-1] == "+" else -1, None, None)
    # T_<y|z><+|-><:|@><key>
    return ("T", "xyz".index(tok[2]), 1 if tok[3] == "+" else -1,
            "rel" if tok[4] == ":" else "world", tok[5:])


def _check_targets(cfg: dict, tokens: list, where: str) -> None:
    """Cross-field rule the schema cannot state: a token's key names an existing target
    (world: red/black) or a number of ``task`` (relative distance)."""
    for tok in tokens:
        if tok[0] != "T":
            continue
        if tok[3] == "world" and tok[4] not in ("red", "black"):
            raise ValueError(f"twin_hhi config: {where}: unknown world target {tok[4]!r}. "
                             "Fix: use red or black.")
        dist = cfg["task"].get(tok[4]) if tok[3] == "rel" else 0.0
        if isinstance(dist, bool) or not isinstance(dist, int | float) or dist < 0:
            raise ValueError(f"twin_hhi config: {where}: 'task.{tok[4]}' is {dist!r}, not a "
                             "distance >= 0. Fix: name a task distance key such as d_red_m.")


def _scenario(cfg: dict, scenario: str) -> dict:
    """The script of ``scenario`` (a trial's argument, e.g. ``--trials T01:Sc4``)."""
    scen = cfg["scenarios"]
    if scenario not in scen:
        raise ValueError(f"twin_hhi config: scenario {scenario!r} not in scenarios "
                         f"{sorted(scen)}. Fix: use one of them.")
    return scen[scenario]


def expected_behaviours(scenario: str) -> list[str]:
    """Anticipated behaviours of Table 2.1 for ``scenario`` in order, e.g. Sc4 -> CR, HT, CT
    (:data:`hapsal.protocol.EXPECTED_HHI`; an unknown scenario is an error)."""
    return expected_sequence("hhi", scenario)


# ----------------------------------------------------------------------------- dyad
def _draw_spec(rng: np.random.Generator, spec: dict, key: str) -> float:
    """One draw of a truncated normal ``{mean, sd, min, max}`` (a schema ``dist``)."""
    mean, sd, lo, hi = (float(spec[k]) for k in ("mean", "sd", "min", "max"))
    if lo > hi:  # cross-field rule the schema cannot state
        raise ValueError(f"twin_hhi config: '{key}': min {lo:g} > max {hi:g}. Fix: give "
                         "min <= max.")
    return float(np.clip(mean + sd * rng.standard_normal(), lo, hi))


def draw_dyad(cfg: dict, seed: int) -> dict:
    """Per-dyad partner parameters drawn from ``cfg['dyad']`` with default_rng(seed) (pure).

    Returns ``{"experimenter": {...}, "subject": {...}}``; ``grip_torque_nm`` is a 3-vector
    (object frame) of the constant wrist torque that comes with each partner's grasp.
    """
    rng = np.random.default_rng(seed)
    out: dict = {}
    for role in ("experimenter", "subject"):
        specs = cfg["dyad"][role]
        keys = _DYAD_KEYS_COMMON + (_DYAD_KEYS_SUBJECT if role == "subject" else ())
        par = {k: _draw_spec(rng, specs[k], f"dyad.{role}.{k}") for k in keys}
        gspec = specs["grip_torque_nm"]
        par["grip_torque_nm"] = [_draw_spec(rng, gspec, f"dyad.{role}.grip_torque_nm")
                                 for _ in range(3)]
        out[role] = par
    out["shared"] = _draw_shared(cfg, seed)
    return out


def _stream(seed: int, tag: int) -> np.random.Generator:
    """Independent random stream for the issue-13 mechanisms: their draws leave every
    earlier stream (dyad partners, reaction times, tremor, sensors) unchanged."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(tag)]))


def dyad_factor(rng: np.random.Generator, cv: float) -> float:
    """Between-dyad scale factor 1 + cv z (z standard normal), clipped to 1 +- 2.5 cv."""
    return float(np.clip(1.0 + cv * rng.standard_normal(), 1.0 - 2.5 * cv, 1.0 + 2.5 * cv))


def draw_conflict_mode(rng: np.random.Generator, probabilities: dict) -> str:
    """One conflict-resolution mode (CONFLICT_MODES) drawn with the configured probabilities
    (the schema gives each mode a probability in [0, 1])."""
    p = np.array([float(probabilities[k]) for k in CONFLICT_MODES])
    if not math.isclose(p.sum(), 1.0, abs_tol=1e-6):  # cross-field: the schema cannot sum
        raise ValueError("twin_hhi config: 'conflict.resolution_probabilities' sum to "
                         f"{p.sum():g}. Fix: make the three probabilities sum to 1.")
    return CONFLICT_MODES[int(np.searchsorted(np.cumsum(p) / p.sum(), rng.uniform(),
                                              side="right"))]


def _draw_shared(cfg: dict, seed: int) -> dict:
    """Dyad-level traits shared by both partners: amplitude and speed factors, mean internal
    force (N, squeeze > 0) and, with ``conflict.draw_per: dyad``, the resolution mode."""
    rng = _stream(seed, 13)
    shared = {"amplitude_factor": dyad_factor(rng, float(cfg["dyad"]["amplitude_cv"])),
              "speed_factor": dyad_factor(rng, float(cfg["dyad"]["speed_cv"])),
              "internal_force_N": _draw_spec(rng, cfg["internal_force"]["dyad_mean_N"],
                                             "internal_force.dyad_mean_N")}
    per = cfg["conflict"]["draw_per"]  # dyad or trial (schema enum)
    mode = draw_conflict_mode(rng, cfg["conflict"]["resolution_probabilities"])
    shared["conflict_mode"] = mode if per == "dyad" else None
    return shared


def internal_force_series(rng: np.random.Generator, n: int, mean: float, sd: float,
                          tau: float, fs: float) -> np.ndarray:
    """Internal force f(t) = mean + x(t), x a stationary Ornstein-Uhlenbeck process of standard
    deviation ``sd`` and time constant ``tau`` (exact AR(1) discretisation at ``fs``)."""
    a = math.exp(-1.0 / (tau * fs))
    w = rng.standard_normal(n) * sd * math.sqrt(1.0 - a * a)
    w[0] = sd * rng.standard_normal()  # start in the stationary distribution
    return mean + lfilter([1.0], [1.0, -a], w)


# ----------------------------------------------------------------------------- agent
class _Agent:
    """One partner: intention state machine + hand impedance + wrist rotational impedance.

    The reference is the agent's desired object pose (position p_d, yaw psi_d, level); its
    desired hand point is p_d + Rx(psi_d) r_grip. Hand force (world):
        F = kf [K (x_hd - x_g) + D (v_hd - v_g)]_sat + wf share m g_up + ff share m a_d + noise,
    wrist torque: tau_w = kf [Kr e_R + Dr (w_d - w)]_sat + grip bias + ff share I_xx psi_dd.
    """

    def __init__(self, role: str, par: dict, cfg: dict, tokens: list, geo: dict,
                 rng: np.random.Generator, noise: list, shared: dict, mode: str):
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
        self.Fmax = float(cfg["agents"]["max_force_n"])
        self.Tmax = float(cfg["agents"]["max_wrist_torque_nm"])
        self.noise = noise
        pr = cfg["primitives"]
        self.pr = pr
        self.task = cfg["task"]
        # self-chosen amplitudes (no marked end point) scale with the dyad; the red/black
        # targets are marked on the table and stay where they are
        amp = float(shared["amplitude_factor"])
        self.h_lift = float(self.task["lift_height_m"]) * amp
        self.rot = math.radians(float(self.task["rotation_deg"])) * amp
        self.targets = geo["targets"]
        self.mode = mode
        self.comp_frac = float(cfg["conflict"]["compromise_fraction"])
        self.decay_tau = float(cfg["conflict"]["hold_decay_time_s"])
        ag = cfg["agents"]
        self.settle_dwell = float(ag["settle_dwell_s"])
        self.vq = float(ag["quiet_speed_m_s"])
        self.wq = float(ag["quiet_rate_rad_s"])
        self.vq2 = self.vq ** 2
        self.wq2 = self.wq ** 2
        n_draw = len(tokens) + 4
        rt0 = par["reaction_time_s"]
        jit = float(ag["reaction_jitter_s"])
        self.rts = [max(0.1, rt0 + jit * v) for v in rng.standard_normal(n_draw)]
        sj = float(ag["speed_jitter"])
        self.speeds = [par["speed_factor"] * float(shared["speed_factor"]) * max(0.5, 1.0 + sj * v)
                       for v in rng.standard_normal(n_draw)]
        self.n_started = 0
        self.tokens = tokens
        self.idx = -1
        beeps = geo["beeps"]
        self.t_grasp = beeps[0] + self.rts[-1]
        self.t_go = beeps[1] + self.rts[-2]
        sub = ag["subject"]  # follower dynamics: also used by a holder that gives in
        self.follow_k = float(sub["follow_stiffness_factor"])
        self.follow_tau = float(sub["follow_time_constant_s"])
        self.follow_tau_rot = float(sub["follow_rot_time_constant_s"])
        self.follow_tau_v = float(sub["follow_velocity_time_constant_s"])
        if self.subject:
            self.yield_time = par["yield_time_s"]
            self.post_dwell = par["post_yield_dwell_s"]
            self.e_yield_m = float(sub["yield_error_m"])
            self.e_yield_rad = float(sub["yield_error_rad"])
        ex = ag["hold"]  # hold rule ('-'), used by whoever holds (in Table 2.1: E)
        self.min_hold = float(ex["min_hold_s"])
        self.pq_F = float(ex["partner_quiet_force_n"])
        self.pq_T = float(ex["partner_quiet_torque_nm"])
        self.pq_dwell = float(ex["partner_quiet_dwell_s"])
        self.pa_F = float(ex["partner_active_force_n"])
        self.pa_T = float(ex["partner_active_torque_nm"])
        self.pa_time = float(ex["partner_active_time_s"])
        if not self.subject:  # a holder that gave in resumes its script once the object
            self.post_dwell = self.settle_dwell  # rests, as after one of its own primitives
        self.gfree = {"T": float(pr["gate_free_m"]), "R": float(pr["gate_free_rad"])}
        self.gstall = {"T": float(pr["gate_stall_m"]), "R": float(pr["gate_stall_rad"])}
        self.gmax = float(pr["gate_max"])
        self.skip = float(pr["skip_distance_m"])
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
            base = pr["translation_base_s"] + amp / pr["translation_speed_m_s"]
        elif kind == "R":
            base = pr["rotation_base_s"] + amp / pr["rotation_speed_rad_s"]
        else:
            base = pr["vertical_base_s"] + amp / pr["vertical_speed_m_s"]
        return float(base) / sp

    def _goal(self, spec: tuple, obs: tuple) -> tuple[float, float, float, float]:
        """Goal object pose (X, Y, Z, yaw) of a primitive planned from the observed pose."""
        kind, axis, sign, mode, key = spec
        py, pz, psi = obs[1], obs[2], obs[3]
        if kind == "U":
            return self.h_lift, py, pz, psi
        if kind == "D":
            return -float(self.task["put_down_depth_m"]), py, pz, psi
        if kind == "R":
            return self.h_lift, py, pz, psi + sign * self.rot
        if mode == "world":
            ty, tz = self.targets[key]
            return self.h_lift, ty, tz, psi
        d = float(self.task[key]) * sign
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
            gy = r[1] + uy * float(self.task["d_red_m"])
            gz = r[2] + uz * float(self.task["d_red_m"])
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
                x = (t - self.t_mark) / float(self.pr["weight_ramp_s"])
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
                    if not obs[4]:  # the partner still drags the object: give in, follow
                        self._yield(t, obs)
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
                self.wf = max(0.0, self.wf - dt / float(self.task["release_s"]))
            self.timer = self.timer + dt if obs[4] else 0.0
            if self.timer >= self.post_dwell:
                self.kf = 1.0
                self.wf = 1.0 if not obs[6] else self.wf
                self._plan_next(t, obs)
        elif st == "release":
            x = (t - self.t_mark) / float(self.task["release_s"])
            r = mj_scalar(x)[0]
            self.wf = 1.0 - r
            self.grip = 1.0 - r
            # stop pressing on the table while letting go: reference back to resting height
            self.ref[0] = -float(self.task["put_down_depth_m"]) * (1.0 - r)
            if x >= 1.0:
                self._finish(t)
        elif st == "pre":
            if t >= self.t_grasp:
                self.state = "grasp"
                self.t_mark = t
                self.ref = [obs[0], obs[1], obs[2], obs[3]]
        elif st == "grasp":
            self.kf = mj_scalar((t - self.t_mark) / float(self.pr["grip_ramp_s"]))[0]
            self.kfr = self.kf
            self.grip = self.kf
            if t >= self.t_go:
                self.idx = -1
                self._plan_next(t, obs)
                self.t_mark = t  # reaction already included in t_go
        # "done": keep the gentle hold at the last reference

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


# ----------------------------------------------------------------------------- geometry
def _geometry(cfg: dict) -> dict:
    """Masses, inertia and attachment points of the Section 2.1.1 object."""
    m_body = float(cfg["object"]["body_mass_kg"])
    m_handle = float(cfg["object"]["handle_mass_kg"])
    m_sensor = float(cfg["object"]["sensor_mass_kg"])
    frac = float(cfg["object"]["sensor_outboard_fraction"])
    size = tuple(float(v) for v in cfg["object"]["size_m"])
    m_tool = m_handle + frac * m_sensor  # carried by the hand side of each gauge
    m_in = (1.0 - frac) * m_sensor
    mass = m_body + 2.0 * (m_handle + m_sensor)
    geo: dict = {"mass": mass, "m_tool": m_tool, "size": size, "g": float(cfg["gravity_m_s2"])}
    inertia = box_inertia(m_body, *size)
    geo["grip"], geo["handle"], geo["sensor_pos"], geo["sensor_rot"] = {}, {}, {}, {}
    for k in "ES":
        geo["grip"][k] = tuple(float(v) for v in cfg["object"]["grip_m"][k])
        geo["handle"][k] = tuple(float(v) for v in cfg["object"]["handle_com_m"][k])
        geo["sensor_pos"][k] = tuple(float(v) for v in cfg["sensors"][k]["position_m"])
        rot = np.asarray(cfg["sensors"][k]["rotation_sensor_to_object"], dtype=float)
        # the schema gives a 3x3 matrix; that it is a proper rotation it cannot state
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) \
                or not np.isclose(np.linalg.det(rot), 1.0, atol=1e-6):
            raise ValueError(f"twin_hhi config: 'sensors.{k}.rotation_sensor_to_object' is not "
                             "a proper rotation. Fix: give an orthonormal 3x3 matrix with "
                             "determinant +1.")
        geo["sensor_rot"][k] = rot
        inertia = inertia + point_inertia(m_tool, geo["handle"][k])
        inertia = inertia + point_inertia(m_in, geo["sensor_pos"][k])
    geo["I"] = (float(inertia[0, 0]), float(inertia[1, 1]), float(inertia[2, 2]))
    geo["Ixx"] = geo["I"][0]
    d_red, d_black = float(cfg["task"]["d_red_m"]), float(cfg["task"]["d_black_m"])
    u_red = np.asarray(cfg["task"]["red_direction_world"], dtype=float)
    u_black = np.asarray(cfg["task"]["black_direction_world"], dtype=float)
    red = d_red * u_red / np.linalg.norm(u_red)
    black = red + d_black * u_black / np.linalg.norm(u_black)
    geo["targets"] = {"red": (float(red[1]), float(red[2])),
                      "black": (float(black[1]), float(black[2]))}
    geo["beeps"] = tuple(float(b) for b in cfg["beeps_s"])
    if geo["beeps"][1] <= geo["beeps"][0]:  # cross-field; the schema gives two times >= 0
        raise ValueError(f"twin_hhi config: 'beeps_s' = {list(geo['beeps'])}: the start beep "
                         "is not after the grasp beep. Fix: give [grasp, start] with start > "
                         "grasp.")
    return geo


def _tremor(rng: np.random.Generator, n: int, sd_force: float, fc: float, fs: float) -> list:
    """Low-pass filtered physiological force noise (N) and wrist torque noise (N m)."""
    a = math.exp(-2.0 * math.pi * fc / fs)
    white = rng.standard_normal((n, 6))
    gain = math.sqrt(1.0 - a * a) / (1.0 - a)  # restores unit variance after the AR(1) filter
    col = lfilter([1.0 - a], [1.0, -a], white, axis=0) * gain
    col[:, :3] *= sd_force
    col[:, 3:] *= sd_force * 0.01  # ~1 cm equivalent lever of the wrist
    return col.tolist()


# ----------------------------------------------------------------------------- simulation
def simulate_trial(cfg: dict, dyad: dict, scenario: str, trial_id: str, subject: str,
                   seed: int) -> SimulatedTrial:
    """Simulate one pHHI trial of ``scenario`` (Table 2.1) for a dyad from :func:`draw_dyad`.

    6-DoF rigid body (semi-implicit Euler, unit quaternion), gravity g = (-9.81, 0, 0),
    unilateral table contact, two impedance agents, F/T + camera sensor models.
    """
    geo = _geometry(cfg)
    fs = float(cfg["sample_rate_hz"])
    sub = int(cfg["physics_substeps"])
    dt = 1.0 / (fs * sub)
    t_cap = float(cfg["max_duration_s"])
    settle_end = float(cfg["settle_after_end_s"])
    scen = _scenario(cfg, scenario)
    e_tokens = [_parse_token(t) for t in scen["experimenter"]]
    # E's script ends with its D (the schema requires one; a trailing '-' is unused)
    e_tokens = e_tokens[: [t[0] for t in e_tokens].index("D") + 1]
    s_tokens = [_parse_token(t) for t in cfg["task"]["subject_script"]]
    _check_targets(cfg, e_tokens, f"scenarios.{scenario}.experimenter")
    _check_targets(cfg, s_tokens, "task.subject_script")
    for role in ("experimenter", "subject", "shared"):
        if role not in dyad:
            raise ValueError(f"simulate_trial: dyad lacks '{role}'; build it with draw_dyad()")
    shared = dyad["shared"]

    rng = np.random.default_rng(seed)
    rng_new = _stream(seed, 13)  # internal force and per-trial conflict mode
    mode = shared["conflict_mode"]
    if mode is None:
        mode = draw_conflict_mode(rng_new, cfg["conflict"]["resolution_probabilities"])
    n_cap = int(round(t_cap * fs)) + 1
    fc = float(cfg["agents"]["tremor_cutoff_hz"])
    ag_E = _Agent("E", dyad["experimenter"], cfg, e_tokens, geo, rng,
                  _tremor(rng, n_cap, dyad["experimenter"]["force_noise_n"], fc, fs),
                  shared, mode)
    ag_S = _Agent("S", dyad["subject"], cfg, s_tokens, geo, rng,
                  _tremor(rng, n_cap, dyad["subject"]["force_noise_n"], fc, fs),
                  shared, mode)
    # internal force (squeeze > 0) along the unit grip-to-grip axis n_g (object frame): the
    # two partner forces are equal and opposite on one line, so they move nothing
    f_int = internal_force_series(
        rng_new, n_cap, float(shared["internal_force_N"]),
        float(cfg["internal_force"]["within_trial_sd_N"]),
        float(cfg["internal_force"]["time_constant_s"]), fs).tolist()
    n_g = np.subtract(geo["grip"]["E"], geo["grip"]["S"])
    if not np.linalg.norm(n_g) > 0:  # cross-field rule the schema cannot state
        raise ValueError("twin_hhi config: 'object.grip_m': E and S grip at the same point. "
                         "Fix: give the two grips different positions.")
    ngx, ngy, ngz = (float(v) for v in n_g / np.linalg.norm(n_g))

    # table contact at the 4 bottom corners
    m = geo["mass"]
    g0 = geo["g"]
    Ixx, Iyy, Izz = geo["I"]
    hx, hy, hz = (0.5 * v for v in geo["size"])
    k_c = float(cfg["table"]["stiffness_n_per_m"])
    c_c = float(cfg["table"]["damping_ns_per_m"])
    c_t = float(cfg["table"]["tangential_damping_ns_per_m"])
    mu = float(cfg["table"]["friction_coefficient"])
    x_table = -hx + m * g0 / (4.0 * k_c)  # resting COM exactly at the world origin
    corners = [(-hx, sy * hy, sz * hz) for sy in (-1, 1) for sz in (-1, 1)]
    lifted_h = 0.5 * float(cfg["task"]["lift_height_m"])
    vq2 = ag_E.vq2
    wq2 = ag_E.wq2
    a_q = dt / float(cfg["agents"]["quiet_filter_s"])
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
    dec = max(1, int(round(float(cfg["truth"]["decimation_s"]) * fs)))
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
    data = _sensor_table(cfg, geo, L, fs, rng)
    truth = _truth(cfg, np.asarray(intents, dtype=float), n_out / fs)
    meta = {
        "study": "hhi", "subject": subject, "trial": trial_id, "scenario": scenario,
        "sample_rate_hz": int(fs), "camera_rate_hz": float(cfg["camera"]["rate_hz"]),
        "beeps_s": list(geo["beeps"]), "units": dict(_UNITS),
        "frames": {
            "world": "origin at the object's resting position on the table, X up, "
                     "gravity (-9.81, 0, 0) m/s^2",
            "object": "origin at the centre of mass; x vertical when level, E handle at +z, "
                      "S handle at -z; rot_x = yaw",
            "sensor": "force/torque the handle applies to the object body, torque about the "
                      "sensor origin, expressed in the sensor frame",
            "pose": "pos_* world COM position; rot_* intrinsic x-y-z Euler angles",
        },
        "sensors": {k: {"position_m": list(geo["sensor_pos"][k]),
                        "rotation_sensor_to_object": geo["sensor_rot"][k].tolist()}
                    for k in "ES"},
        "source": "simulated", "seed": int(seed),
        "twin": {"duration_s": n_out / fs, "ended": ended,
                 "subject_yields": ag_S.yields,
                 "experimenter_gives_in": ag_E.yields,
                 "conflict_mode": mode,
                 "amplitude_factor": float(shared["amplitude_factor"]),
                 "speed_factor": float(shared["speed_factor"]),
                 "internal_force_mean_N": float(shared["internal_force_N"]),
                 # Table 2.1 (hapsal.protocol); a scenario of one's own anticipates none
                 "expected_behaviours": list(EXPECTED_HHI.get(scenario, ())),
                 "targets_world_yz_m": {k: list(v) for k, v in geo["targets"].items()}},
    }
    return SimulatedTrial(data=data, meta=meta, truth=truth)


def _sensor_table(cfg: dict, geo: dict, L: np.ndarray, fs: float,
                  rng: np.random.Generator) -> pd.DataFrame:
    """F/T sensor model (handle wrench on the body, noise, bias, quantisation, saturation)
    and the 25 Hz camera (noise, zero-order hold)."""
    n = L.shape[0]
    Rm = L[:, 0:9].reshape(n, 3, 3)
    pos = L[:, 9:12]
    acc = L[:, 12:15]
    wb, alb = L[:, 15:18], L[:, 18:21]

    def to_obj(v: np.ndarray) -> np.ndarray:
        return np.einsum("nji,nj->ni", Rm, v)

    g_w = np.zeros((n, 3))
    g_w[:, 0] = -geo["g"]
    spec_o = to_obj(g_w - acc)  # gravity minus COM acceleration, object frame
    sens = cfg["sensors"]
    res_f = float(sens["resolution_force_n"])
    res_t = float(sens["resolution_torque_nm"])
    rng_f = np.asarray(sens["range_force_n"], dtype=float)
    rng_t = np.asarray(sens["range_torque_nm"], dtype=float)
    cols: dict = {"time": np.arange(n, dtype=float) / fs}
    m_tool = geo["m_tool"]
    for k, off in (("E", 21), ("S", 27)):
        F_o = to_obj(L[:, off:off + 3])
        Tw_o = to_obj(L[:, off + 3:off + 6])
        r_h = np.asarray(geo["handle"][k])
        r_s = np.asarray(geo["sensor_pos"][k])
        r_g = np.asarray(geo["grip"][k])
        # handle acceleration relative to the COM: alpha x r + w x (w x r), object frame
        a_rel = np.cross(alb, r_h) + np.cross(wb, np.cross(wb, r_h))
        f_in = m_tool * (spec_o - a_rel)  # handle's weight minus its inertial force
        F_s = F_o + f_in
        T_s = Tw_o + np.cross(r_g - r_s, F_o) + np.cross(r_h - r_s, f_in)
        Rso = geo["sensor_rot"][k]
        F_sens = F_s @ Rso  # R_so^T F for row vectors
        T_sens = T_s @ Rso
        F_sens += float(sens["bias_force_n"]) * rng.standard_normal(3)
        T_sens += float(sens["bias_torque_nm"]) * rng.standard_normal(3)
        F_sens += float(sens["noise_force_n"]) * rng.standard_normal((n, 3))
        T_sens += float(sens["noise_torque_nm"]) * rng.standard_normal((n, 3))
        F_sens = np.clip(np.round(F_sens / res_f) * res_f, -rng_f, rng_f)
        T_sens = np.clip(np.round(T_sens / res_t) * res_t, -rng_t, rng_t)
        for c in range(3):
            cols[f"{k}_{FT_AXES[c]}"] = F_sens[:, c]
            cols[f"{k}_{FT_AXES[c + 3]}"] = T_sens[:, c]
    # camera: frames at offset + k / rate, zero-order held to the F/T clock
    cam = cfg["camera"]
    rate = float(cam["rate_hz"])
    offset = rng.uniform(0.0, 1.0 / rate)
    t = cols["time"]
    n_frames = int(np.floor((t[-1] - offset) * rate)) + 1 if n else 0
    n_frames = max(n_frames, 1)
    frame_idx = np.clip(np.round((offset + np.arange(n_frames) / rate) * fs).astype(int), 0, n - 1)
    p_cam = pos[frame_idx] + float(cam["noise_position_m"]) * rng.standard_normal((n_frames, 3))
    e_cam = euler_xyz_from_matrix(Rm[frame_idx]) + \
        float(cam["noise_angle_rad"]) * rng.standard_normal((n_frames, 3))
    k_of_t = np.clip(np.floor((t - offset) * rate).astype(int), 0, n_frames - 1)
    for c, name in enumerate(("pos_x", "pos_y", "pos_z")):
        cols[name] = p_cam[k_of_t, c]
    for c, name in enumerate(("rot_x", "rot_y", "rot_z")):
        cols[name] = e_cam[k_of_t, c]
    df = pd.DataFrame({c: np.asarray(cols[c], dtype=np.float64) for c in _COLUMNS})
    return df


def _truth(cfg: dict, I: np.ndarray, t_total: float) -> pd.DataFrame:
    """Ground-truth segments from the agents' intention states (Section 2.1.2 definitions).

    Per sample: an agent *engaged* in a T/R primitive moves (or tries to move) the object.
    It is harmonious if the partner intends the same motion (same world target within a
    tolerance / same rotation direction, executing or about to) or follows after yielding,
    otherwise conflicting. Rotation takes precedence; U, D, holds and pauses give no label.
    """
    tol = float(cfg["truth"]["same_target_tolerance_m"])
    min_seg = float(cfg["truth"]["min_segment_s"])
    empty = pd.DataFrame({"t_start": pd.Series(dtype=float), "t_end": pd.Series(dtype=float),
                          "behaviour": pd.Series(dtype=object)})
    if I.size == 0:
        return empty
    t = I[:, 0]
    kE, yE, zE, sE, eE = (I[:, k] for k in range(1, 6))
    kS, yS, zS, sS, eS = (I[:, k] for k in range(6, 11))
    same_T = (kE == _K_T) & (kS == _K_T) & (np.hypot(yE - yS, zE - zS) < tol)
    same_R = (kE == _K_R) & (kS == _K_R) & (sE == sS)
    engR_E = (kE == _K_R) & (eE > 0)
    engR_S = (kS == _K_R) & (eS > 0)
    engT_E = (kE == _K_T) & (eE > 0)
    engT_S = (kS == _K_T) & (eS > 0)
    okR = (~engR_E | same_R | (kS == _K_FOLLOW)) & (~engR_S | same_R | (kE == _K_FOLLOW))
    okT = (~engT_E | same_T | (kS == _K_FOLLOW)) & (~engT_S | same_T | (kE == _K_FOLLOW))
    rot = engR_E | engR_S
    tra = (engT_E | engT_S) & ~rot
    code = np.zeros(t.size, dtype=int)  # 0 none, 1 HT, 2 CT, 3 HR, 4 CR
    code[tra & okT] = 1
    code[tra & ~okT] = 2
    code[rot & okR] = 3
    code[rot & ~okR] = 4
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.01
    change = np.flatnonzero(np.diff(code)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [t.size]])
    rows = []
    for a, b in zip(starts, ends, strict=True):
        c = code[a]
        if c == 0:
            continue
        # a segment ends where the next sample starts (exactly, so that touching segments,
        # e.g. CR then HR after a given-in hold, never overlap by a rounding error)
        t0 = float(t[a])
        t1 = float(t[b]) if b < t.size else min(float(t[b - 1]) + dt, t_total)
        if t1 - t0 >= min_seg:
            rows.append((t0, t1, HHI_BEHAVIOURS[c - 1]))
    if not rows:
        return empty
    return pd.DataFrame(rows, columns=["t_start", "t_end", "behaviour"])


def simulate_subject(cfg: dict, subject: str, seed: int,
                     trials: list[tuple[str, str]]) -> list[SimulatedTrial]:
    """Simulate all ``trials`` [(trial_id, scenario), ...] of one subject (one dyad).

    The dyad is drawn once from the subject seed; trial k uses :func:`trial_seed`(seed, k).
    ``cfg`` is the ``twin_hhi`` section; it is validated here (:func:`hapsal.config.
    validate_section`, a no-op on a section that already passed, as from the CLI).
    """
    cfg = validate_section("twin_hhi", cfg, what="simulate_subject")
    dyad = draw_dyad(cfg, seed)
    return [simulate_trial(cfg, dyad, scen, tid, subject, trial_seed(seed, k))
            for k, (tid, scen) in enumerate(trials)]
