"""Closed loop of the pHRI twin: simulated human + plant + robot controller, 125 Hz.

Per 8 ms sample ``k``: the robot's motion controller responds to the last ``V_REF`` (plant),
the human applies its force (:mod:`hapsal.twin.hri.human`), Newton-Euler gives the robot's
wrench, the sensors measure both, and the robot controller
(:class:`hapsal.hri.controller.RobotController`) turns the readings into the next ``V_REF``.

Conditions.  C1 ``follower``; C2 ``fixed`` (proactive from the start toward
``validation.c2_robot_target``); C3 ``adaptive`` (estimation + APF + online forest);
``C3_oracle`` (ours) as C3 with the ground truth of the previous sample in place of the
forest's raw prediction; training trials ``assigned`` (follower until the human force
direction settles, then proactive toward the Table 3.1 robot target for good, 3.2.1.1).

Ground truth (written separately, never into a signal) comes from the agents' intentions
only, per sample: the robot's *active* target (None while a follower with ``F_ATT`` fully
ramped out, so the follower phase is WH) versus the human's current target (which changes
when the human re-plans): no robot target or the same target -> WH; a different direction
from the robot's APF start -> CD; same direction, different distance -> CP once the partner
with the nearer target is in its parking phase (human: its plan is past peak speed; robot:
it has entered the quadratic catchment ``rho_TARGET <= d_t``, latched per target), WH before.

Events (sidecar ``events``; times since the start message): ``start_s`` 0.0,
``robot_proactive_s`` / ``robot_follower_s`` (lists of the controller's role switches),
``target_switch_s`` (screen showed the new target, None without one), ``target_reached_s``
(first sample of the final in-tolerance stay that completed the parking wait, None if never
parked) and ``parked_s`` (end-of-trial message = ``target_reached_s + park_wait_s``, None if
the time cap ``max_duration_s`` ended the trial).  The trial ends at ``parked_s``.

Controller log (``ctrl_*``, robot outputs only): ``ctrl_vref_*`` the V_REF issued at the
sample, ``ctrl_fatt_*`` the (scaled) ``F_ATT`` used, ``ctrl_mode`` 0 follower / 1 proactive,
``ctrl_target_*`` the APF target with ``ctrl_target_valid`` = 1 while ``F_ATT`` uses it,
``ctrl_raw_pred`` / ``ctrl_proc_pred`` 0 None, 1 WH, 2 CD, 3 CP.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.config import or_default
from hapsal.hri.controller import ControllerParams, RobotController
from hapsal.io.schema import CANONICAL_UNITS, required_columns
from hapsal.twin.hri.human import SimulatedHuman
from hapsal.twin.hri.plans import target_xy
from hapsal.twin.hri.plant import Plant

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["SimulatedHriTrial", "simulate_training_trial", "simulate_validation_trial",
           "behaviour_segments", "DATA_COLUMNS", "CONDITIONS"]

CTRL_COLUMNS = ("ctrl_vref_x", "ctrl_vref_y", "ctrl_fatt_x", "ctrl_fatt_y", "ctrl_mode",
                "ctrl_target_x", "ctrl_target_y", "ctrl_target_valid", "ctrl_raw_pred",
                "ctrl_proc_pred")
# The canonical raw pHRI columns (hapsal.io.schema) followed by the controller log.
DATA_COLUMNS = tuple(required_columns("hri")) + CTRL_COLUMNS
_UNITS = {**{c: CANONICAL_UNITS[c] for c in required_columns("hri")},
          "ctrl_vref_x": "m/s", "ctrl_vref_y": "m/s", "ctrl_fatt_x": "N", "ctrl_fatt_y": "N",
          "ctrl_mode": "1", "ctrl_target_x": "m", "ctrl_target_y": "m",
          "ctrl_target_valid": "1", "ctrl_raw_pred": "1", "ctrl_proc_pred": "1"}
#: validation condition -> controller policy
CONDITIONS = {"C1": "follower", "C2": "fixed", "C3": "adaptive", "C3_oracle": "oracle"}


@dataclass
class SimulatedHriTrial:
    """One simulated pHRI trial: raw table, sidecar dict, ground-truth segments."""

    data: pd.DataFrame
    meta: dict
    truth: pd.DataFrame = field(default_factory=pd.DataFrame)


class _Truth:
    """Per-sample ground truth from the partners' intentions (module docstring)."""

    def __init__(self, cfg: TwinHri) -> None:
        tr = cfg.truth
        self.same_tol = float(tr.same_target_tol_m)
        self.line_tol = float(tr.same_line_tol_rad)
        self.d_t = float(cfg.controller.d_t)
        self.in_well = False
        self._tgt = None

    def label(self, robot_target, scale, q0, Q, human_target, human_parking) -> int:
        if robot_target is not self._tgt:       # the well latch is per target
            self._tgt, self.in_well = robot_target, False
        if robot_target is None or scale <= 0.0:
            return 1
        rx, ry = float(robot_target[0]), float(robot_target[1])
        if not self.in_well:
            self.in_well = np.hypot(Q[0] - rx, Q[1] - ry) <= self.d_t
        hx, hy = float(human_target[0]), float(human_target[1])
        if np.hypot(rx - hx, ry - hy) < self.same_tol:
            return 1
        dRx, dRy, dHx, dHy = rx - q0[0], ry - q0[1], hx - q0[0], hy - q0[1]
        nR, nH = np.hypot(dRx, dRy), np.hypot(dHx, dHy)
        if nR == 0 or nH == 0:
            return 2
        ang = np.arccos(min(1.0, max(-1.0, (dRx * dHx + dRy * dHy) / (nR * nH))))
        if ang > self.line_tol:
            return 2
        parking = human_parking if nH < nR else self.in_well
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


def _simulate(cfg: TwinHri, subj, human_names, switch_progress, policy, robot_target, seed,
              online_classifier=None, forced_handover_s=None):
    """Time-stepping loop shared by training and validation trials (module docstring)."""
    fs = float(cfg.sample_rate_hz)
    dt = 1.0 / fs
    n_max = int(round(float(cfg.max_duration_s) * fs))
    geo = cfg.geometry
    start = np.asarray(geo.start, float)
    z0 = float(geo.height_m)
    tol = float(geo.target_tolerance_m)
    n_wait = int(round(float(cfg.park_wait_s) * fs))
    rng = np.random.default_rng(seed)

    htargets = [target_xy(cfg, h) for h in human_names]
    timeout = float(cfg.switch_timeout_s)  # required by the schema (twin_hri)
    # a subject record, not config: the familiarisation trial learns feedforward_Ns_m, and
    # before it (the familiarisation trial itself) the config's prior is the estimate
    c0 = subj.get("feedforward_Ns_m", float(cfg.human.feedforward_prior_Ns_m))
    human = SimulatedHuman(cfg, subj, start, htargets, switch_progress, timeout, rng, n_max, dt,
                           c0)
    plant = Plant(cfg, rng, n_max)
    ctrl = RobotController(ControllerParams.from_config(cfg), policy,
                           target=None if robot_target is None else target_xy(cfg, robot_target),
                           classifier=online_classifier, forced_handover_s=forced_handover_s,
                           forced_target=None if forced_handover_s is None else htargets[0])
    ctrl.reset(start)
    truth_of = _Truth(cfg)

    Q_hist = np.zeros((n_max + 1, 2))
    V_hist = np.zeros((n_max + 1, 2))
    Q_hist[0] = start
    A = np.zeros((n_max, 2))
    FH = np.zeros((n_max, 3))
    TH = np.zeros((n_max, 3))
    ctrl_log = np.zeros((n_max, len(CTRL_COLUMNS)))
    truth = np.zeros(n_max, np.int8)
    Q, V, vref = start.copy(), np.zeros(2), np.zeros(2)
    final = 0 if switch_progress is None else 1
    ftx, fty = float(htargets[final][0]), float(htargets[final][1])
    n_in, k_end, last_truth = 0, n_max, 1
    for k in range(n_max):
        t = k * dt
        V_next = plant.velocity_step(vref)
        a = (V_next - V) / dt
        human.update_screen(t, Q)
        F_H, tau_mH = human.force(k, t, Q_hist, V_hist, a)
        FH[k], TH[k], A[k] = F_H, tau_mH, a
        # parking counts only at the final target, once the human pursues it
        if human.intent == final and (Q[0] - ftx) ** 2 + (Q[1] - fty) ** 2 < tol * tol:
            n_in += 1
        else:
            n_in = 0
        if ctrl.classifying and policy == "adaptive":
            readings = plant.measured(k, *plant.wrenches(F_H, tau_mH, a, V))
        else:  # only the human force matters to follower/estimator/APF/oracle
            readings = (F_H + plant.noise[k, 0], None, None, None)
        vref = ctrl.step(*readings, Q, oracle_code=last_truth).copy()
        last_truth = truth[k] = truth_of.label(ctrl.target, ctrl.scale, ctrl.q_start, Q,
                                               htargets[human.intent], human.parking_phase(t))
        row = ctrl_log[k]
        row[0:2] = vref
        row[2:4] = ctrl.fatt
        row[4] = ctrl.mode
        if ctrl.target is not None:
            row[5:7] = ctrl.target
            row[7] = 1.0
        row[8], row[9] = ctrl.raw, ctrl.proc
        Q = Q + 0.5 * dt * (V + V_next)
        V = V_next
        Q_hist[k + 1], V_hist[k + 1] = Q, V
        if n_in >= n_wait:
            k_end = k + 1
            break
    n = k_end
    data = _recording(plant, FH[:n], TH[:n], A[:n], V_hist[:n], Q_hist[:n], ctrl_log[:n],
                      dt, z0)
    seg = behaviour_segments(data["time"].to_numpy(), truth[:n], dt)
    parked = n_in >= n_wait
    events = _logged_events(ctrl, human, n, n_wait, dt, parked)
    return data, seg, {"parked": parked, "duration_s": n * dt, "events": events,
                       "feedforward_learnt": human.learnt_feedforward(n), "human": human}


def _recording(plant, FH, TH, A, V, Q, ctrl_log, dt: float, z0: float) -> pd.DataFrame:
    """The trial as the DAQ records it (``DATA_COLUMNS``): sensor wrenches, object pose at
    the robot-held height ``z0``, and the controller's log columns."""
    F_H, tau_H, F_R, tau_R = plant.wrenches(FH, TH, A, V)
    n = len(FH)
    sensors = plant.sensor_frame(*plant.measured(slice(0, n), F_H, tau_H, F_R, tau_R))
    out = np.zeros((n, len(DATA_COLUMNS)))
    out[:, 0] = np.arange(n) * dt
    out[:, 1:13] = sensors
    out[:, 13:15] = Q
    out[:, 15] = z0
    out[:, 19:] = ctrl_log
    data = pd.DataFrame(out, columns=list(DATA_COLUMNS))
    for col in ("ctrl_mode", "ctrl_target_valid", "ctrl_raw_pred", "ctrl_proc_pred"):
        data[col] = data[col].astype(np.int8)
    return data


def _logged_events(ctrl, human, n: int, n_wait: int, dt: float, parked: bool) -> dict:
    """The sidecar's ``events`` as the experiment's software logs them (s since start);
    a trial that hit the time cap has no target-reached or parked time."""
    return {
        "start_s": 0.0,
        "robot_proactive_s": [float(x) for x in ctrl.proactive_s],
        "robot_follower_s": [float(x) for x in ctrl.follower_s],
        "target_switch_s": None if human.t_screen is None else float(human.t_screen),
        "target_reached_s": float((n - n_wait) * dt) if parked else None,
        "parked_s": float(n * dt) if parked else None,
    }


def _meta(cfg: TwinHri, subject, trial_id, scenario, condition, seed, info, extra) -> dict:
    sens, geo = cfg.sensors, cfg.geometry
    return {
        "study": "hri", "subject": subject, "trial": trial_id, "scenario": scenario,
        "condition": condition, "sample_rate_hz": float(cfg.sample_rate_hz),
        "units": dict(_UNITS),
        "frames": {
            "world": "robot base frame: x, y horizontal, z up (origin at the robot base)",
            "object": "origin at the nominal centre of mass, axes parallel to the base frame "
                      "(translation only)",
            "sensor_sign": "force/torque the handle applies to the object, torque about the "
                           "sensor origin, sensor frame",
        },
        "sensors": {p: {"position_m": list(map(float, getattr(sens, p).position_m)),
                        "rotation_sensor_to_object": [
                            list(map(float, r))
                            for r in getattr(sens, p).rotation_sensor_to_object]}
                    for p in ("H", "R")},
        "ctrl_codes": {"ctrl_mode": {"0": "follower", "1": "proactive"},
                       "ctrl_pred": {"0": "None", "1": "WH", "2": "CD", "3": "CP"}},
        # the targets as configured, in the config's order (written out)
        "geometry": {"start": list(map(float, geo.start)),
                     "targets": {k: list(map(float, v))
                                 for k, v in geo.targets.as_dict().items()},
                     "boundary_radius_m": float(geo.boundary_radius_m),
                     "target_tolerance_m": float(geo.target_tolerance_m)},
        "park_wait_s": float(cfg.park_wait_s),
        "events": info["events"],
        "parked": bool(info["parked"]), "duration_s": float(info["duration_s"]),
        "source": "simulated", "seed": int(seed), **extra,
    }


def familiarisation_feedforward(cfg: TwinHri, subj: dict, seed: int) -> float:
    """Feed-forward ``c_hat`` [N s/m] a subject takes from the familiarisation trial (3.2.1.2:
    "one manipulation trial involving harmonious collaboration (WH) with the robot").

    The trial (``training.familiarisation``: robot and human targets) runs the training flow
    from ``human.feedforward_prior_Ns_m``; what it teaches
    (:meth:`~hapsal.twin.hri.human.SimulatedHuman.learnt_feedforward`) starts every later trial.
    """
    fam = cfg.training.familiarisation
    subj = {k: v for k, v in subj.items() if k != "feedforward_Ns_m"}
    _, _, info = _simulate(cfg, subj, list(fam.human), None, "assigned", fam.robot, seed)
    return float(info["feedforward_learnt"])


def simulate_training_trial(cfg: TwinHri, subj: dict, scenario: str, trial_id: str,
                            subject: str, seed: int) -> SimulatedHriTrial:
    """One training trial (3.2.1.1, Table 3.1) in the online flow of Fig. 3.2: the robot starts
    as a follower, turns proactive toward its assigned target once the human force direction
    settles (``Q_START`` = position then) and keeps it; the human pursues its own targets."""
    scen = cfg.training.scenarios
    if scenario not in scen:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.training.scenarios has no "
                         f"{scenario!r}; use one of {sorted(scen)}")
    sc = scen[scenario]
    data, truth, info = _simulate(cfg, subj, list(sc.human), or_default(sc.switch_progress),
                                  "assigned", sc.robot, seed)
    meta = _meta(cfg, subject, trial_id, scenario, "training", seed, info,
                 {"robot_target": sc.robot, "human_targets": list(sc.human)})
    return SimulatedHriTrial(data, meta, truth)


def simulate_validation_trial(cfg: TwinHri, subj: dict, scenario: str, condition: str,
                              trial_id: str, subject: str, seed: int,
                              online_classifier=None,
                              forced_handover_s: float | None = None) -> SimulatedHriTrial:
    """One validation trial (3.2.2): ``condition`` C1 follower, C2 fixed APF target
    (``validation.c2_robot_target``), C3 estimation + APF + online classifier (required),
    C3_oracle (ours) C3 with the ground truth in place of the classifier.

    ``forced_handover_s`` (ours, C3/C3_oracle only; the hand-over sensitivity analysis): the
    first hand-over happens at that time toward the human's initial target instead of by
    the estimator (later re-estimates after a CD use the estimator)."""
    scen = cfg.validation.scenarios
    if scenario not in scen:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.validation.scenarios has no "
                         f"{scenario!r}; use one of {sorted(scen)}")
    if condition not in CONDITIONS:
        raise ValueError(f"simulate_validation_trial: unknown condition {condition!r}; "
                         f"use one of {sorted(CONDITIONS)}")
    if condition == "C3" and online_classifier is None:
        raise ValueError("simulate_validation_trial: condition C3 needs online_classifier "
                         "(hapsal.hri.online.OnlineClassifier of the trained forest)")
    sc = scen[scenario]
    c2 = cfg.validation.c2_robot_target if condition == "C2" else None
    if forced_handover_s is not None and condition not in ("C3", "C3_oracle"):
        raise ValueError(f"simulate_validation_trial: forced_handover_s is for C3/C3_oracle, "
                         f"not {condition}")
    data, truth, info = _simulate(cfg, subj, list(sc.human), or_default(sc.switch_progress),
                                  CONDITIONS[condition], c2, seed,
                                  online_classifier if condition == "C3" else None,
                                  forced_handover_s)
    extra = {"human_targets": list(sc.human)}
    if c2 is not None:
        extra["robot_target"] = c2
    meta = _meta(cfg, subject, trial_id, scenario, condition, seed, info, extra)
    return SimulatedHriTrial(data, meta, truth)
