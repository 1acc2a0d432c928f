"""Ground truth of the pHHI twin from the agents' intention states (Section 2.1.2).

The loop logs, every ``truth.decimation_s``, each agent's intention as five numbers
(code, target y, target z, rotation sign, engaged); :func:`truth_segments` turns them into
HT/CT/HR/CR segments. No sensor signal is read; with ``truth.conflict_requires_static`` the
object's noise-free pose (the simulation's state) bounds a conflict to where the object
does not move considerably (Section 2.1.5). Nothing here is written into any signal.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.protocol import HHI_BEHAVIOURS

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi

# Intention codes used for the ground truth (Section 2.1.2 definitions).
_K_IDLE, _K_T, _K_R, _K_HOLD, _K_FOLLOW, _K_UD = 0, 1, 2, 3, 4, 5


def true_motion(pose: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """World horizontal speed ``|(dY, dZ)/dt|`` of the centre of mass and ``|d yaw / dt|`` from
    rows of the loop's noise-free log (columns 0-8 the rotation matrix R row-major, 9-11 the
    world COM position, :data:`hapsal.twin.hhi.loop.N_LOG`) sampled at ``fs``.

    Yaw as the agents perceive it (``atan2(-R_12, R_22)``, unwrapped); central differences
    (``np.gradient``): the log is the simulation's state, no sensor noise to smooth.
    """
    pose = np.asarray(pose, dtype=float)
    if pose.shape[0] < 2:
        return np.zeros(pose.shape[0]), np.zeros(pose.shape[0])
    dt = 1.0 / float(fs)
    v_y = np.gradient(pose[:, 10], dt)
    v_z = np.gradient(pose[:, 11], dt)
    yaw = np.unwrap(np.arctan2(-pose[:, 5], pose[:, 8]))
    return np.hypot(v_y, v_z), np.abs(np.gradient(yaw, dt))


def _static_conflicts(code: np.ndarray, pose: np.ndarray, fs: float, lim_m: float,
                      lim_rad: float, v_move: float, w_move: float,
                      rearm: bool = False) -> np.ndarray:
    """Paper-faithful conflicts (``truth.conflict_requires_static``, Section 2.1.5): a conflict
    is where the intentions differ and "no considerable movement occurs along that axis".

    Within each run of CT (CR) samples the conflict starts at the run's first sample. At the
    first sample whose world horizontal COM position (yaw) lies more than ``lim_m``
    (``lim_rad``) from the pose where the conflict started, the object has moved
    considerably: from there the samples are the harmonious motion of the kind (HT / HR)
    while the object moves faster than ``v_move`` (``w_move``). The quiet samples after it
    (``truth.after_movement``): ``rearm`` false, a pause to the end of the run; ``rearm``
    true, a conflict starts again at the first quiet sample, from that pose.
    ``code`` as in :func:`truth_segments` (0 none, 1 HT, 2 CT, 3 HR, 4 CR), ``pose`` the
    loop's noise-free log rows at the same samples. Vectorised over the samples of each
    conflict episode; the loop runs over episodes (a few per trial)."""
    speed, rate = true_motion(pose, fs)
    yz = pose[:, 10:12]
    yaw = np.unwrap(np.arctan2(-pose[:, 5], pose[:, 8]))[:, None]
    out = code.copy()
    for c, harm, moving, x, lim in ((2, 1, speed > v_move, yz, lim_m),
                                    (4, 3, rate > w_move, yaw, lim_rad)):
        inside = np.concatenate([[False], code == c, [False]])
        starts = np.flatnonzero(inside[1:-1] & ~inside[:-2])
        ends = np.flatnonzero(inside[1:-1] & ~inside[2:]) + 1
        for a, b in zip(starts, ends, strict=True):
            i = a
            while i < b:  # a conflict started at sample i
                far = np.flatnonzero(np.linalg.norm(x[i:b] - x[i], axis=1) > lim)
                if far.size == 0:
                    break
                j = i + far[0]  # > i: the distance at i is 0
                if not rearm:  # the rest of the run: harmony while moving, else a pause
                    out[j:b] = np.where(moving[j:b], harm, 0)
                    break
                quiet = np.flatnonzero(~moving[j:b])
                k = b if quiet.size == 0 else j + quiet[0]
                out[j:k] = harm  # the considerable movement: harmony of its kind
                i = k  # quiet again, intentions still differ: a conflict from this pose
    return out


def truth_segments(cfg: TwinHhi, I: np.ndarray, t_total: float,
                   pose: np.ndarray | None = None) -> pd.DataFrame:
    """Ground-truth segments from the agents' intention states (Section 2.1.2 definitions).

    Per sample: an agent *engaged* in a T/R primitive moves (or tries to move) the object.
    It is harmonious if the partner intends the same motion (same world target within a
    tolerance / same rotation direction, executing or about to) or follows after yielding,
    otherwise conflicting. Rotation takes precedence; U, D, holds and pauses give no label.

    With ``truth.conflict_requires_static`` (Section 2.1.5: conflicts are where "no
    considerable movement occurs along that axis", docs/segmentation_truth.md) a conflict
    ends once the object has moved more than ``truth.static_excursion_m`` /
    ``truth.static_excursion_rad`` from its pose at the conflict's onset; the movement is
    harmony of its kind, the quiet samples after it a pause or a new conflict
    (``truth.after_movement``, :func:`_static_conflicts`); ``pose`` are then the loop's
    noise-free log rows (rotation matrix, world position; :data:`hapsal.twin.hhi.loop.N_LOG`
    columns) at the intention samples.
    """
    tr = cfg.truth
    tol = float(tr.same_target_tolerance_m)
    min_seg = float(tr.min_segment_s)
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
    if tr.conflict_requires_static:  # required by the schema (twin_hhi.truth)
        if pose is None or len(pose) != t.size:
            raise ValueError(
                "truth_segments: twin_hhi.truth.conflict_requires_static is true but the "
                f"object pose has {0 if pose is None else len(pose)} rows for {t.size} "
                "intention samples. Fix: pass the loop log at the intention samples "
                "(res.log[::setup.dec]), or set conflict_requires_static: false.")
        ag = cfg.agents
        code = _static_conflicts(code, np.asarray(pose, dtype=float), 1.0 / dt,
                                 float(tr.static_excursion_m),
                                 float(tr.static_excursion_rad),
                                 float(ag.quiet_speed_m_s), float(ag.quiet_rate_rad_s),
                                 rearm=tr.after_movement == "conflict")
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

