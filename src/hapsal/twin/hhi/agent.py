"""One partner of the pHHI twin as arrays the compiled loop can read (Section 2.1.3).

A partner (experimenter E at +z, subject S at -z) is its constants ``P`` (impedance, timing
and thresholds of config/sections/twin_hhi.yaml, its dyad draws), its script as two token
tables and its state ``S`` (intention state machine, reference pose, felt partner effort).
The indices below name the slots; :mod:`hapsal.twin.hhi.plan` advances ``S``,
:mod:`hapsal.twin.hhi.impedance` turns it into the hand wrench.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hapsal.twin.hhi.draws import CONFLICT_MODES

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi

# Token / motion kinds: idle, hold '-', translation, rotation, up, down, follow.
KI, KH, KT, KR, KU, KD, KF = range(7)
_KIND = {"H": KH, "T": KT, "R": KR, "U": KU, "D": KD}
# Intention states.
PRE, GRASP, REACT, RUN, SETTLE, HOLD, FOLLOW, RELEASE, DONE = range(9)
# Conflict-resolution modes (draws.CONFLICT_MODES order).
M_YIELD, M_COMPROMISE, M_WEAKEN = range(3)

# Constants P.
(P_K, P_D, P_KR, P_DR, P_SHARE, P_FFG, P_GX, P_GY, P_GZ, P_BX, P_BY, P_BZ, P_M, P_IXX, P_G0,
 P_FMAX, P_TMAX, P_HLIFT, P_ROT, P_COMP, P_DECAY, P_SETTLE, P_VQ, P_WQ, P_TGRASP, P_TGO,
 P_FOLK, P_FOLTAU, P_FOLTAU_ROT, P_FOLTAU_V, P_YIELD_T, P_EY_M, P_EY_RAD, P_POST_DWELL,
 P_MIN_HOLD, P_PQ_F, P_PQ_T, P_PQ_DWELL, P_PA_F, P_PA_T, P_PA_TIME, P_GFREE_T, P_GFREE_R,
 P_GSTALL_T, P_GSTALL_R, P_GMAX, P_SKIP, P_SUBJECT, P_MODE, P_PARTNER_GRIP, P_PUT_DOWN,
 P_RELEASE, P_WRAMP, P_GRAMP, P_DRED, P_COS30, P_TB, P_TS, P_RB, P_RS, P_VB, P_VS) = range(62)
N_P = 62
# State S (vectors: first slot of 3 or 4).
(S_STATE, S_KIND, S_IDX, S_NSTART, S_KF, S_WF, S_TMARK, S_TIMER, S_RESIST, S_PLAN) = range(10)
S_INTENT = 10  # 5 slots: code, target y, target z, rotation sign, engaged (truth.py)
S_DONE, S_DONE_T, S_YIELDS = 15, 16, 17
S_REF, S_VREF, S_AREF, S_P0, S_DP = 18, 22, 26, 30, 34  # 4 slots each: x, y, z, yaw
S_U = 38  # 3 slots
(S_L, S_T, S_S, S_GATED, S_INT_F, S_INT_T, S_PACT, S_ACT_T, S_KFR, S_GRIP, S_RETR, S_HM,
 S_HM_T0, S_HM_T) = range(41, 55)
S_HM_R0, S_HM_D = 55, 59  # 4 slots each
S_TW, S_TWEAK = 63, 64
N_S = 65


def agent_constants(role: str, par: dict, cfg: TwinHhi, geo: dict, rts: list, shared: dict,
                    mode: str) -> np.ndarray:
    """Constants P of partner ``role`` ('E' or 'S'), computed with the same Python float
    operations as the reference agent's ``__init__`` (so the compiled loop starts from the
    same bits)."""
    P = np.zeros(N_P)
    ag, pr, task, sub, ex = (cfg.agents, cfg.primitives, cfg.task, cfg.agents.subject,
                             cfg.agents.hold)
    P[[P_K, P_D, P_KR, P_DR, P_SHARE, P_FFG]] = [par[k] for k in (
        "stiffness_n_per_m", "damping_ns_per_m", "rot_stiffness_nm_per_rad",
        "rot_damping_nms_per_rad", "weight_share", "ff_acc_gain")]
    P[[P_GX, P_GY, P_GZ]] = geo["grip"][role]
    P[[P_BX, P_BY, P_BZ]] = par["grip_torque_nm"]
    P[[P_M, P_IXX, P_G0]] = geo["mass"], geo["Ixx"], geo["g"]
    P[P_FMAX], P[P_TMAX] = float(ag.max_force_n), float(ag.max_wrist_torque_nm)
    amp = float(shared["amplitude_factor"])
    P[P_HLIFT] = float(task.lift_height_m) * amp
    P[P_ROT] = math.radians(float(task.rotation_deg)) * amp
    P[P_COMP] = float(cfg.conflict.compromise_fraction)
    P[P_DECAY] = float(cfg.conflict.hold_decay_time_s)
    P[P_SETTLE], P[P_VQ], P[P_WQ] = (float(getattr(ag, k)) for k in (
        "settle_dwell_s", "quiet_speed_m_s", "quiet_rate_rad_s"))
    P[P_TGRASP] = geo["beeps"][0] + rts[-1]
    P[P_TGO] = geo["beeps"][1] + rts[-2]
    P[[P_FOLK, P_FOLTAU, P_FOLTAU_ROT, P_FOLTAU_V]] = [float(getattr(sub, k)) for k in (
        "follow_stiffness_factor", "follow_time_constant_s", "follow_rot_time_constant_s",
        "follow_velocity_time_constant_s")]
    if role == "S":
        P[P_YIELD_T], P[P_POST_DWELL] = par["yield_time_s"], par["post_yield_dwell_s"]
        P[P_EY_M], P[P_EY_RAD] = float(sub.yield_error_m), float(sub.yield_error_rad)
    else:  # a holder that gave in resumes its script once the object rests
        P[P_POST_DWELL] = P[P_SETTLE]
    P[[P_MIN_HOLD, P_PQ_F, P_PQ_T, P_PQ_DWELL, P_PA_F, P_PA_T, P_PA_TIME]] = [
        float(getattr(ex, k)) for k in (
            "min_hold_s", "partner_quiet_force_n", "partner_quiet_torque_nm",
            "partner_quiet_dwell_s", "partner_active_force_n", "partner_active_torque_nm",
            "partner_active_time_s")]
    P[[P_GFREE_T, P_GFREE_R, P_GSTALL_T, P_GSTALL_R, P_GMAX, P_SKIP]] = [
        float(getattr(pr, k)) for k in ("gate_free_m", "gate_free_rad", "gate_stall_m",
                                        "gate_stall_rad", "gate_max", "skip_distance_m")]
    P[P_SUBJECT] = role == "S"
    P[P_MODE] = CONFLICT_MODES.index(mode)
    P[P_PARTNER_GRIP] = 12 if role == "E" else 11  # obs slot of the partner's grasp factor
    P[P_PUT_DOWN], P[P_RELEASE] = float(task.put_down_depth_m), float(task.release_s)
    P[P_WRAMP], P[P_GRAMP] = float(pr.weight_ramp_s), float(pr.grip_ramp_s)
    P[P_DRED] = float(task.d_red_m)
    P[P_COS30] = math.cos(math.radians(30.0))  # a marked target within 30 deg of a push
    P[[P_TB, P_TS, P_RB, P_RS, P_VB, P_VS]] = [float(getattr(pr, k)) for k in (
        "translation_base_s", "translation_speed_m_s", "rotation_base_s",
        "rotation_speed_rad_s", "vertical_base_s", "vertical_speed_m_s")]
    return P


def token_tables(cfg: TwinHhi, tokens: list, targets: dict) -> tuple[np.ndarray, np.ndarray]:
    """A parsed script (:func:`hapsal.twin.hhi.script.parse_token`) as an int table
    (kind, axis, sign, world target?) and a float table (relative distance, target y, z)."""
    ti = np.zeros((len(tokens), 4), dtype=np.int64)
    tf = np.zeros((len(tokens), 3))
    for k, (kind, axis, sign, mode, key) in enumerate(tokens):
        ti[k] = _KIND[kind], -1 if axis is None else axis, sign, mode == "world"
        if mode == "world":
            tf[k, 1:] = targets[key]
        elif mode == "rel":
            tf[k, 0] = float(getattr(cfg.task, key))
    return ti, tf


def initial_state() -> np.ndarray:
    """State S before the grasp beep: 'pre', no intention, everything at rest."""
    S = np.zeros(N_S)
    S[S_STATE] = PRE
    S[S_KIND] = KI
    S[S_IDX] = -1
    S[S_T] = 1.0
    return S
