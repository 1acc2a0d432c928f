"""Automatic segmentation of interaction behaviours (Section 2.1.5; Section 3.2.1.3).

The dissertation's experimenter annotated the data by hand "based on the expected patterns
listed in Table 2.1": harmonious segments (HT, HR) from the object pose moving along the
expected axis, conflicting segments (CT, CR) from the changes in force/torque along the
conflict axis while the pose stays static; everything else is a pause. This module replicates
that procedure automatically in three vectorised steps:

1. **Candidate masks** per behaviour, per sample (``hhi_candidate_masks``, ``hri_candidate_masks``).
   Motion is measured on the *world-frame* pose (pHHI world ``X`` vertical, ``rot_x`` yaw about
   vertical; pHRI robot base frame, ``z`` up) because the object frame rotates with the object.
   Conflicts are measured on the *object-frame* forces/torques because that is the frame in which
   the partners' handles sit on fixed axes (E at ``+z``, S at ``-z``).
2. **Episodes**: run-length encoding of the masks, closing gaps shorter than ``gap_close_s`` and
   dropping runs shorter than ``min_duration_s`` (``mask_to_episodes``).
3. **Matching** to the expected behaviour sequence (Table 2.1 / Table 3.1) with an
   order-preserving assignment (``match_sequence``): each expected behaviour, in table order,
   is given at most one candidate episode of its kind; the chosen episodes must follow each other
   in time (overlap up to ``overlap_tolerance_s`` is clipped). Among all such assignments the one
   matching the most expected behaviours is chosen, ties broken by the largest total matched
   duration. When the detector finds, for each kind, exactly as many episodes as expected and in
   the expected order, this is the plain rule "the k-th detected episode of a kind is the k-th
   expected behaviour of that kind"; extra episodes (spurious blips, episodes out of the table's
   order, kinds not expected in the scenario) are dropped and reported.

Time intervals are half-open, ``t_start <= t < t_end``; ``t_end`` is the time of the first
sample after the episode (or the last sample plus one sample period).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.io.schema import input_error

# Behaviours and Tables 2.1 / 3.1 live in hapsal.protocol; the tables and
# expected_sequence stay importable from here for existing callers.
from hapsal.protocol import (  # noqa: F401
    BEHAVIOURS,
    EXPECTED_HHI,
    EXPECTED_HRI,
    HHI_BEHAVIOURS,
    HRI_BEHAVIOURS,
    KNOWN_BEHAVIOURS,
    expected_sequence,
)

if TYPE_CHECKING:
    from hapsal.config_models import Segmentation, SegmentationHhi, SegmentationHri

SEGMENT_COLUMNS = ["t_start", "t_end", "behaviour", "method"]

log = logging.getLogger(__name__)


# --------------------------------------------------------------------------- helpers
def _study_cfg(cfg: Segmentation | SegmentationHhi | SegmentationHri,
               study: str) -> SegmentationHhi | SegmentationHri:
    """The study's part of the ``segmentation`` section (:class:`Segmentation`), or that
    part itself when given (:class:`SegmentationHhi` / :class:`SegmentationHri`). A key the
    rule did not pass is a :class:`hapsal.config.ConfigError` naming it when it is read."""
    from hapsal.config_models import Segmentation, SegmentationHhi, SegmentationHri

    if isinstance(cfg, Segmentation):
        return getattr(cfg, study)
    want = SegmentationHhi if study == "hhi" else SegmentationHri
    if not isinstance(cfg, want):
        raise TypeError(f"segmentation config for study {study!r}: got "
                        f"{type(cfg).__name__}; pass the typed segmentation section "
                        f"(hapsal.config_models.typed) or its {want.__name__} part")
    return cfg


def _require_columns(table: pd.DataFrame, cols: list[str], what: str) -> None:
    missing = [c for c in cols if c not in table.columns]
    if missing:
        raise ValueError(
            f"torque table ({what}): missing column(s) {missing}; the torque stage must write "
            f"them (docs/data_formats.md, 'Torque table'); available: {list(table.columns)}"
        )


def _sample_period(time: np.ndarray) -> float:
    if time.size < 2 or not np.all(np.diff(time) > 0):
        raise ValueError(
            "torque table column 'time': needs >= 2 strictly increasing samples; "
            "sort the table by time and drop duplicate time stamps"
        )
    return float(np.median(np.diff(time)))


def _n(seconds: float, dt: float) -> int:
    """Window length in samples (at least 1)."""
    return max(1, int(round(float(seconds) / dt)))


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average (pandas rolling; edges use the available samples)."""
    return pd.Series(x).rolling(n, center=True, min_periods=1).mean().to_numpy()


def _rate(x: np.ndarray, time: np.ndarray, n: int) -> np.ndarray:
    """Smoothed time derivative: smooth (removes the camera's zero-order hold), differentiate,
    smooth again."""
    return _smooth(np.gradient(_smooth(x, n), time), n)


def _opposition(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Opposing part of two partners' components: min(|a|, |b|) where signs differ, else 0."""
    return np.where(a * b < 0, np.minimum(np.abs(a), np.abs(b)), 0.0)


def _above_baseline(c: np.ndarray, n_base: int, q: float) -> np.ndarray:
    """Rise of ``c`` above its pre-segment baseline: a trailing rolling low quantile, so the
    baseline stays at the pre-conflict level unless the conflict fills (1-q) of the window."""
    base = pd.Series(c).rolling(n_base, min_periods=1).quantile(q).to_numpy()
    return c - base


def _run_ids(mask: np.ndarray) -> np.ndarray:
    """Integer id of each True-run (0 outside runs)."""
    starts = mask & ~np.concatenate([[False], mask[:-1]])
    return np.where(mask, np.cumsum(starts), 0)


def _split_at_dips(mask: np.ndarray, speed: np.ndarray, ratio: float) -> np.ndarray:
    """Remove speed dips inside a motion run so that two consecutive movements without a full
    stop (e.g. T_y then T_z) become two episodes. A sample is a dip when its speed is below
    ``ratio`` x min(peak before it, peak after it) within the same run (vectorised with
    groupby cummax)."""
    if ratio <= 0 or not mask.any():
        return mask
    ids = _run_ids(mask)
    s = pd.Series(np.where(mask, speed, 0.0))
    g = pd.Series(ids)
    left = s.groupby(g).cummax().to_numpy()
    right = s[::-1].groupby(g[::-1]).cummax()[::-1].to_numpy()
    dip = speed < ratio * np.minimum(left, right)
    return mask & ~dip


def _run_range(x: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Per sample, max - min of ``x`` over the sample's True-run of ``mask`` (0 outside)."""
    out = np.zeros(x.size)
    if not mask.any():
        return out
    edge = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    length = np.flatnonzero(edge == -1) - np.flatnonzero(edge == 1)
    xs = x[mask]
    start = np.concatenate([[0], np.cumsum(length)[:-1]])
    rng = np.maximum.reduceat(xs, start) - np.minimum.reduceat(xs, start)
    out[mask] = np.repeat(rng, length)
    return out


def _grow_to_onset(core: np.ndarray, support: np.ndarray, moving: np.ndarray, pose: dict,
                   max_rot_rad: float, max_trans_m: float) -> np.ndarray:
    """Extent of the conflicts around their ``core`` samples (hysteresis, Section 2.1.5).

    A run of ``support`` (opposition above the quiet-hold level) that contains a core sample
    becomes a conflict from its start (the opposition leaves the noise: the partners begin to
    push against each other while the object deflects into the holder's compliance) to the
    earlier of its end (the opposition collapses) and the first ``moving`` sample after its
    last core sample (the conflict resolves into motion). A run whose pose range exceeds
    ``max_rot_rad`` (yaw) or ``max_trans_m`` (horizontal) is a considerable movement, not a
    conflict: it keeps only its core samples.
    """
    ids = _run_ids(support | core)
    has_core = np.bincount(ids, weights=core.astype(float)) > 0
    idx = np.arange(core.size)
    last_core = np.full(ids.max() + 1, -1)
    np.maximum.at(last_core, ids[core], idx[core])
    moved = np.cumsum(moving)
    after = idx > last_core[ids]
    settled = ~after | (moved == moved[np.clip(last_core[ids], 0, None)])
    grown = (ids > 0) & has_core[ids] & settled
    static = ((_run_range(pose["yaw"], grown) <= max_rot_rad)
              & (np.hypot(_run_range(pose["y"], grown), _run_range(pose["z"], grown))
                 <= max_trans_m))
    return core | (grown & static)


def _internal_wrench(sm) -> tuple[np.ndarray, np.ndarray]:
    """Differential (internal) part of the two partners' wrenches in the object frame.

    Per horizontal axis ``a`` in (y, z): ``(F_S_a - F_E_a) / 2``; about the vertical axis:
    ``(tau_S_x - tau_E_x) / 2``. The common part ``F_E + F_S`` moves the object; the
    differential part moves nothing, so it carries both the dyad's squeeze (> 0 along z,
    E at +z pushes -z, S at -z pushes +z) or stretch and, on a static object, the partners'
    opposing pushes of a conflict ("high forces values in opposite directions to each
    other", Section 2.1.5). Returns ((n, 2) force, (n,) torque).
    """
    f = np.stack([0.5 * (sm("F_S_y") - sm("F_E_y")), 0.5 * (sm("F_S_z") - sm("F_E_z"))], 1)
    return f, 0.5 * (sm("tau_S_x") - sm("tau_E_x"))


def _holds(time: np.ndarray, moving: np.ndarray, ground: np.ndarray, pose: dict,
           max_rot_rad: float, max_trans_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Holds of the trial: the stretches between the ends of *considerable* movements.

    A considerable movement is a run of ``moving`` whose pose range exceeds ``max_rot_rad``
    or ``max_trans_m`` ("no considerable movement occurs" during a conflict, Section 2.1.5,
    so a conflict's own deflection never ends a hold), or that contains ``ground`` samples
    (the lift, Table 2.1's U, precedes every primitive). Returns (hold id per sample, the
    time each hold begins); samples before the first movement end belong to hold 0, which
    begins at the trial start when there is no movement at all.
    """
    n = time.size
    big = ((_run_range(pose["yaw"], moving) > max_rot_rad)
           | (np.hypot(_run_range(pose["y"], moving), _run_range(pose["z"], moving))
              > max_trans_m))
    ids = _run_ids(moving)
    grounded = np.bincount(ids, weights=(moving & ground).astype(float)) > 0
    big = moving & (big | grounded[ids])
    edge = np.diff(np.concatenate([[0], big.astype(np.int8), [0]]))
    ends = np.flatnonzero(edge == -1)  # first sample after each considerable movement
    ends = ends[ends < n]
    if ends.size == 0:
        ends = np.array([0])
    t_begin = time[ends]
    k = np.clip(np.searchsorted(t_begin, time, side="right") - 1, 0, None)
    return k, t_begin


def _hold_reference(x: np.ndarray, k: np.ndarray, use: np.ndarray, n_holds: int) -> np.ndarray:
    """Per-sample median of ``x`` over the ``use`` samples of the sample's hold ``k``.

    A hold without ``use`` samples takes the previous hold's reference (the next one's for
    leading holds); with no ``use`` sample at all, the trial's median."""
    x2 = x.reshape(x.shape[0], -1)
    ref = np.full((n_holds, x2.shape[1]), np.nan)
    if use.any():
        med = pd.DataFrame(x2[use]).groupby(k[use]).median()
        ref[med.index.to_numpy()] = med.to_numpy()
    ref = pd.DataFrame(ref).ffill().bfill().to_numpy()
    if np.isnan(ref).all():
        ref = np.broadcast_to(np.median(x2, axis=0), ref.shape).copy()
    out = ref[k]
    return out.reshape(x.shape)


def _held_state(x: np.ndarray, time: np.ndarray, k: np.ndarray, t_begin: np.ndarray,
                quiet: np.ndarray, reference_s: float, core_level: float) -> np.ndarray:
    """Held-state reference of ``x`` (the dyad's internal wrench where no conflict can be).

    Two passes over the holds of :func:`_holds`. Pass 1: the median of ``x`` over the
    ``quiet`` samples of the first ``reference_s`` of each hold (the partners' settle dwell
    and reaction before a primitive: no primitive can have begun). A departure from it
    above ``core_level`` marks where a conflict may be. Pass 2: the median over all quiet
    samples of the hold up to ``reference_s`` before its first such departure (the whole
    hold when there is none), so a post-movement transient in the first window does not
    bias the reference; pass 1 remains where pass 2 has no sample. A squeeze that drifts is
    re-read at every hold (Section 2.1.5 segments "changes in forces"). A hold whose
    first window departs by more than ``core_level`` from the previous hold's held state
    (its final, pass-2 reference) keeps that state: the movement was made while the
    partners still opposed each other (the hold gave way, the conflict goes on). The holds
    are therefore read one after another.
    """
    n_h = t_begin.size
    first = quiet & (time < t_begin[k] + reference_s)
    x2 = x.reshape(x.shape[0], -1)
    ref1 = _hold_reference(x, k, first, n_h).reshape(x2.shape)
    bounds = np.searchsorted(k, np.arange(n_h + 1))  # holds are contiguous in time
    held = np.full((n_h, x2.shape[1]), np.nan)
    # One hold after another (tens per trial, not samples): whether a hold inherits
    # depends on the previous hold's final reference.
    for j in range(n_h):
        lo, hi = bounds[j], bounds[j + 1]  # never empty: a hold holds its first sample
        level = ref1[lo]
        if j and np.linalg.norm(level - held[j - 1]) > core_level:
            level = held[j - 1]  # the hold gave way under a conflict: it goes on
        seg, q, t = x2[lo:hi], quiet[lo:hi], time[lo:hi]
        dep = np.linalg.norm(seg - level, axis=1)
        # a departure inside pass 1's own window is no conflict (pass 1's premise: no
        # primitive begins there) but the settling of the hold itself, e.g. a squeeze
        # still building up as the lift ends; counting it would leave the whole hold on
        # pass 1's biased median
        hit = np.flatnonzero(q & ~first[lo:hi] & (dep > core_level))
        t_hit = t[hit[0]] if hit.size else np.inf
        use = q & (t < t_hit - reference_s)
        held[j] = np.median(seg[use], axis=0) if use.any() else level
    return held[k].reshape(x.shape)


def _conflict_extent(core: np.ndarray, support: np.ndarray, dep: np.ndarray,
                     going: np.ndarray, pose: dict, max_rot_rad: float,
                     max_trans_m: float) -> np.ndarray:
    """Extent of the held-state conflicts (Section 2.1.5: "no considerable movement occurs").

    A run of ``support`` that contains a ``core`` sample is a conflict from its start (the
    departure leaves the quiet-hold level) until the earliest of: its end (the opposition
    collapses, :func:`_released`), the first sample where the object has moved more than
    ``max_trans_m`` horizontally or ``max_rot_rad`` in yaw from its pose at the run's start
    (a considerable movement: the conflict has resolved into motion), and the first
    ``going`` sample after the run's peak departure (the object moves at harmonious speed
    once the opposition has begun to fall: a compromise or a hold that gives way). Before
    the peak the object may deflect at any speed into the holder's compliance.
    """
    ids = _run_ids(support | core)
    if ids.max() == 0:
        return core & False
    has_core = np.bincount(ids, weights=core.astype(float)) > 0
    idx = np.arange(core.size)
    first = np.full(ids.max() + 1, core.size)
    np.minimum.at(first, ids[ids > 0], idx[ids > 0])
    first[0] = 0
    s0 = first[ids]
    moved = ((np.hypot(pose["y"] - pose["y"][s0], pose["z"] - pose["z"][s0]) > max_trans_m)
             | (np.abs(pose["yaw"] - pose["yaw"][s0]) > max_rot_rad))
    g = pd.Series(ids)
    peak = pd.Series(np.where(ids > 0, dep, -np.inf)).groupby(g).idxmax().to_numpy()
    stop = (moved | (going & (idx > peak[ids]))) & (ids > 0)
    stopped = pd.Series(stop).groupby(g).cummax().to_numpy()
    return (ids > 0) & has_core[ids] & ~stopped


def _released(dep: np.ndarray, onset: float, fraction: float, n_window: int) -> np.ndarray:
    """Support of a conflict: departure above ``onset`` and not below ``fraction`` of its
    maximum over the trailing ``n_window`` samples. The yield (the opposition collapses
    within a few tenths of a second) ends the support even where a drifting squeeze or the
    follower's residual force keeps the departure above the onset level; a new rise after
    the window has passed is supported again (a second conflict in the same hold)."""
    peak = pd.Series(dep).rolling(n_window, min_periods=1).max().to_numpy()
    return (dep > onset) & (dep >= fraction * peak)


# --------------------------------------------------------------------------- step 2
def mask_to_episodes(
    time: np.ndarray, mask: np.ndarray, min_duration_s: float, gap_close_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Run-length encode a boolean mask into half-open episodes ``[t_start, t_end)``.

    Gaps shorter than ``gap_close_s`` are closed first, then episodes shorter than
    ``min_duration_s`` are dropped. Returns (t_start, t_end) arrays.
    """
    time = np.asarray(time, dtype=float)
    mask = np.asarray(mask, dtype=bool)
    dt = _sample_period(time)
    edge = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    i0 = np.flatnonzero(edge == 1)
    i1 = np.flatnonzero(edge == -1)  # exclusive
    t_ext = np.concatenate([time, [time[-1] + dt]])
    t0, t1 = t_ext[i0], t_ext[i1]
    if t0.size > 1:
        keep_gap = (t0[1:] - t1[:-1]) >= gap_close_s - 1e-12
        t0 = t0[np.concatenate([[True], keep_gap])]
        t1 = t1[np.concatenate([keep_gap, [True]])]
    long = (t1 - t0) >= min_duration_s - 1e-12
    return t0[long], t1[long]


# --------------------------------------------------------------------------- step 1
def hhi_candidate_masks(table: pd.DataFrame, cfg: SegmentationHhi,
                        expected: list[str]) -> dict:
    """Per-sample candidate masks for HT, HR, CT, CR (pHHI, Section 2.1.5).

    * HT: world horizontal (Y, Z) speed of the centre of mass > ``ht_speed_threshold_m_s``.
    * HR: |yaw rate| (d rot_x / dt, unwrapped) > ``hr_yaw_rate_threshold_rad_s``.
    * CT: opposing horizontal object-frame forces of E and S, per axis (y, z)
      min(|F_E|, |F_S|) where signs differ, combined as a vector norm, risen more than
      ``ct_force_threshold_N`` above its trailing baseline, while the horizontal speed is
      below ``ct_max_speed_m_s``.
    * CR: opposing torques about the object x axis (tau_E_x, tau_S_x of opposite sign),
      min magnitude risen more than ``cr_torque_threshold_Nm`` above its baseline, while the
      |yaw rate| is below ``cr_max_yaw_rate_rad_s``.

    All masks are restricted to the airborne period (``pos_x`` above its resting level by
    ``lift_height_m``; the rest level is the median over the first ``rest_window_s``) when
    ``restrict_to_airborne`` is true, so grasping, lift-off and put-down are never candidates.
    """
    cols = ["time", "pos_x", "pos_y", "pos_z", "rot_x",
            "F_E_y", "F_E_z", "F_S_y", "F_S_z", "tau_E_x", "tau_S_x"]
    if cfg.conflict_axes == "horizontal":  # the couple of the handle forces
        cols += ["tau_c_E_x", "tau_c_S_x"]
    _require_columns(table, cols, "pHHI segmentation")
    time = table["time"].to_numpy(float)
    dt = _sample_period(time)
    n_s = _n(cfg.smoothing_s, dt)
    v_y = _rate(table["pos_y"].to_numpy(float), time, n_s)
    v_z = _rate(table["pos_z"].to_numpy(float), time, n_s)
    speed = np.hypot(v_y, v_z)
    yaw_rate = np.abs(_rate(np.unwrap(table["rot_x"].to_numpy(float)), time, n_s))

    def sm(c: str) -> np.ndarray:
        return _smooth(table[c].to_numpy(float), n_s)

    air = _airborne(table, time, n_s, cfg)
    ht = air & (speed > cfg.ht_speed_threshold_m_s)
    hr = air & (yaw_rate > cfg.hr_yaw_rate_threshold_rad_s)
    pose = {
        "yaw": _smooth(np.unwrap(table["rot_x"].to_numpy(float)), n_s),
        "y": _smooth(table["pos_y"].to_numpy(float), n_s),
        "z": _smooth(table["pos_z"].to_numpy(float), n_s),
    }
    static_t = speed < cfg.ct_max_speed_m_s
    static_r = yaw_rate < cfg.cr_max_yaw_rate_rad_s
    conflicts = (_hhi_conflicts_held_state if cfg.conflict_reference == "held_state"
                 else _hhi_conflicts_trailing_quantile)
    ct, cr = conflicts(sm, time, dt, air, ht, hr, static_t, static_r, pose, cfg)

    # Consecutive same-kind behaviours in the table (e.g. HT, HT) need the dip split.
    repeats = {a for a, b in zip(expected, expected[1:], strict=False) if a == b}
    ratio = float(cfg.split_dip_ratio)
    if "HT" in repeats:
        ht = _split_at_dips(ht, speed, ratio)
    if "HR" in repeats:
        hr = _split_at_dips(hr, yaw_rate, ratio)
    return {"HT": ht, "HR": hr, "CT": ct, "CR": cr}


def _airborne(table: pd.DataFrame, time: np.ndarray, n_s: int,
              cfg: SegmentationHhi) -> np.ndarray:
    """Samples with the object lifted (``pos_x`` above its rest level, the median over the
    first ``rest_window_s``, by ``lift_height_m``); all samples if ``restrict_to_airborne``
    is false. Grasping, lift-off and put-down are thus never candidates."""
    if not cfg.restrict_to_airborne:
        return np.ones(time.size, bool)
    pos_x = table["pos_x"].to_numpy(float)
    rest = np.median(pos_x[time <= time[0] + float(cfg.rest_window_s)])
    return _smooth(pos_x, n_s) - rest > float(cfg.lift_height_m)


def _hhi_conflicts_held_state(sm, time, dt, air, ht, hr, static_t, static_r, pose,
                              cfg: SegmentationHhi) -> tuple[np.ndarray, np.ndarray]:
    """CT, CR masks as departures of the partners' differential wrench from the dyad's held
    state (docs/segmentation_pHHI.md): a constant or drifting squeeze is the held state."""
    lim = (float(cfg.cr_max_excursion_rad), float(cfg.ct_max_excursion_m))
    f_int, tau_int = _internal_wrench(sm)
    k, t_begin = _holds(time, ~air | ht | hr, ~air, pose, *lim)
    quiet = air & static_t & static_r
    ref_s = float(cfg.reference_s)
    ref_f = _held_state(f_int, time, k, t_begin, quiet, ref_s,
                        float(cfg.ct_force_threshold_N))
    ref_r = _held_state(tau_int, time, k, t_begin, quiet, ref_s,
                        float(cfg.cr_torque_threshold_Nm))
    rise_t, rise_r = _departures(sm, f_int - ref_f, tau_int - ref_r, time, k, t_begin, quiet,
                                 ref_s, cfg)
    frac = float(cfg.release_fraction)
    n_rel = _n(cfg.release_window_s, dt)
    sup_t = air & _released(rise_t, float(cfg.ct_onset_force_N), frac, n_rel)
    sup_r = air & _released(rise_r, float(cfg.cr_onset_torque_Nm), frac, n_rel)
    # Core: a departure above the threshold; the pose bound replaces a speed limit,
    # because a compliant holder lets the object deflect quickly under the push.
    ct = sup_t & (rise_t > cfg.ct_force_threshold_N)
    cr = sup_r & (rise_r > cfg.cr_torque_threshold_Nm)
    return (_conflict_extent(ct, sup_t, rise_t, ht, pose, *lim),
            _conflict_extent(cr, sup_r, rise_r, hr, pose, *lim))


def _departures(sm, d_force, d_torque, time, k, t_begin, quiet, ref_s, cfg: SegmentationHhi):
    """(translation, rotation) departures from the held state, per ``conflict_axes``.

    ``grasp``: the translation departure along the grasp axis z only (opposing lateral (y)
    forces at handles 0.4 m apart form a couple about x, which the torques carry and which
    every rotation produces), the rotation departure that of the differential torque.
    ``horizontal``: the translation departure in the horizontal plane (y and z: "the
    direction of conflict", Section 2.1.5, may be lateral), and the rotation departure
    less what a static object needs to balance the couple of the handle forces: the couple
    C = tau_c_E_x + tau_c_S_x (r x F of both handles about the centre) must be cancelled by
    the wrists, and when one partner's wrist takes it all the differential torque is C/2,
    so |C|/2 of it is no evidence of opposing twists.
    """
    if cfg.conflict_axes == "grasp":
        return np.abs(d_force[:, 1]), np.abs(d_torque)
    couple = sm("tau_c_E_x") + sm("tau_c_S_x")
    d_couple = couple - _held_state(couple, time, k, t_begin, quiet, ref_s,
                                    float(cfg.cr_torque_threshold_Nm))
    return (np.hypot(d_force[:, 0], d_force[:, 1]),
            np.maximum(np.abs(d_torque) - 0.5 * np.abs(d_couple), 0.0))


def _hhi_conflicts_trailing_quantile(sm, time, dt, air, ht, hr, static_t, static_r, pose,
                                     cfg: SegmentationHhi) -> tuple[np.ndarray, np.ndarray]:
    """CT, CR masks by the earlier reading: opposition above a trailing low quantile."""
    lim = (float(cfg.cr_max_excursion_rad), float(cfg.ct_max_excursion_m))
    n_b = _n(cfg.baseline_window_s, dt)
    q = float(cfg.baseline_quantile)
    c_t = np.hypot(_opposition(sm("F_E_y"), sm("F_S_y")),
                   _opposition(sm("F_E_z"), sm("F_S_z")))
    c_r = _opposition(sm("tau_E_x"), sm("tau_S_x"))
    rise_t = _above_baseline(c_t, n_b, q)
    rise_r = _above_baseline(c_r, n_b, q)
    sup_t = air & (rise_t > cfg.ct_onset_force_N)
    sup_r = air & (rise_r > cfg.cr_onset_torque_Nm)
    # Core of a held conflict: strong opposition while the object is (nearly) static.
    ct = air & static_t & (rise_t > cfg.ct_force_threshold_N) & sup_t
    cr = air & static_r & (rise_r > cfg.cr_torque_threshold_Nm) & sup_r
    # Extent: from where the opposition leaves the quiet-hold fluctuation to where it
    # returns, as long as the object makes no considerable movement meanwhile.
    return (_grow_to_onset(ct, sup_t, ~static_t, pose, *lim),
            _grow_to_onset(cr, sup_r, ~static_r, pose, *lim))


def hri_candidate_masks(table: pd.DataFrame, cfg: SegmentationHri,
                        expected: list[str]) -> dict:
    """Per-sample candidate masks for WH, CD, CP (pHRI, Sections 3.2.1.1 and 3.2.1.3).

    Reference direction ``u``: the planar (x, y, robot base frame) velocity direction where the
    smoothed speed exceeds ``direction_min_speed_m_s``, carried forward (then backward) through
    slow or static periods, so a stand-off keeps the direction of the motion that led to it;
    ``n`` is ``u`` rotated by +90 deg. Forces are object frame (= base frame for the
    translation-only pHRI motion). Per sample, the partners' opposition along the motion is
    ``o_par = min(|F_H.u|, |F_R.u|)`` where the two have opposite signs (else 0), and laterally
    ``o_lat`` likewise with ``n``.

    * CD (direction conflict): ``o_lat > cd_force_threshold_N`` and ``o_lat >= o_par`` -- each
      partner pulls the object sideways towards its own target. When the scenario does not
      expect CP, any opposition counts: ``hypot(o_par, o_lat) > cd_force_threshold_N`` (a
      stalled stand-off has anti-parallel forces whose split into o_par/o_lat is arbitrary).
    * CP (parking conflict): ``o_par > cp_force_threshold_N`` (and ``o_par > o_lat`` when CD is
      expected too) -- one partner brakes (or holds at its parking spot) while the other drives
      on -- and only after
      the object first reached ``cp_after_peak_fraction`` of its peak speed ("near the end";
      null disables) and, if ``cp_window_before_stop_s`` is set, only within that time before the
      final stop (last time the speed exceeds ``stop_speed_m_s``). The weaker along-motion
      opposition of a lagging partner during harmonious motion (Section 3.2.2.1.1) stays below
      the threshold.
    * WH: speed > ``wh_speed_threshold_m_s`` and not CD / CP (only the conflict kinds that
      occur in ``expected`` are excluded).
    """
    cols = ["time", "pos_x", "pos_y", "F_H_x", "F_H_y", "F_R_x", "F_R_y"]
    _require_columns(table, cols, "pHRI segmentation")
    time = table["time"].to_numpy(float)
    dt = _sample_period(time)
    n_s = _n(cfg.smoothing_s, dt)
    v = np.stack([_rate(table["pos_x"].to_numpy(float), time, n_s),
                  _rate(table["pos_y"].to_numpy(float), time, n_s)], axis=1)
    speed = np.linalg.norm(v, axis=1)
    moving_dir = speed > cfg.direction_min_speed_m_s
    u = np.where(moving_dir[:, None], v / np.maximum(speed, 1e-12)[:, None], np.nan)
    u = pd.DataFrame(u).ffill().bfill().fillna(0.0).to_numpy()
    nrm = np.stack([-u[:, 1], u[:, 0]], axis=1)

    def force(k: str) -> np.ndarray:
        return np.stack([_smooth(table[f"F_{k}_x"].to_numpy(float), n_s),
                         _smooth(table[f"F_{k}_y"].to_numpy(float), n_s)], axis=1)

    f_h, f_r = force("H"), force("R")
    o_par = _opposition((f_h * u).sum(1), (f_r * u).sum(1))
    o_lat = _opposition((f_h * nrm).sum(1), (f_r * nrm).sum(1))

    both = "CD" in expected and "CP" in expected
    if both:  # the dominant opposition axis decides between the two conflicts
        cd = (o_lat > cfg.cd_force_threshold_N) & (o_lat >= o_par)
        cp = (o_par > cfg.cp_force_threshold_N) & (o_par > o_lat)
    else:  # a stand-off with anti-parallel forces is the one conflict the scenario can produce
        cd = np.hypot(o_par, o_lat) > cfg.cd_force_threshold_N
        cp = o_par > cfg.cp_force_threshold_N
    frac = cfg.cp_after_peak_fraction
    if frac is not None and speed.max() > 0:
        t_peak = time[int(np.argmax(speed >= float(frac) * speed.max()))]
        cp &= time >= t_peak
    window = cfg.cp_window_before_stop_s
    if window is not None:
        going = np.flatnonzero(speed > cfg.stop_speed_m_s)
        t_stop = time[going[-1]] if going.size else time[-1]
        cp &= time >= t_stop - float(window)
    # Only conflicts the scenario can produce interrupt harmony (the annotator knows the
    # scenario, Table 3.1): a lagging partner's opposition in TS1 is not a parking conflict.
    wh = speed > cfg.wh_speed_threshold_m_s
    if "CD" in expected:
        wh &= ~cd
    if "CP" in expected:
        wh &= ~cp
    return {"WH": wh, "CD": cd, "CP": cp}


# --------------------------------------------------------------------------- step 3
def match_sequence(
    candidates: pd.DataFrame, expected: list[str], overlap_tolerance_s: float,
    min_duration_s: float = 0.0, eligible: list[np.ndarray | None] | None = None,
    optional: list[bool] | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame, list[int]]:
    """Order-preserving assignment of candidate episodes to the expected sequence.

    Dynamic programme over (expected position, last used candidate): expected behaviour ``i``
    may take a candidate of its kind that starts after the previously chosen one and not earlier
    than its end minus ``overlap_tolerance_s`` (the overlap is clipped, and the clipped episode
    must still last ``min_duration_s``). Maximises the number of matched Table 2.1
    behaviours, then the sum over matched slots of ``gain * (1 + duration / span)``: a
    Table 2.1 slot has gain 1, an optional slot ``1 / (2 (m + 1))``, so a longer table
    episode can outweigh one more optional slot (measured: counting optional slots before
    durations fills them with more spurious episodes and lowers kappa on the twins;
    docs/segmentation_pHHI.md). Loops run over episodes (tens), not samples.
    ``eligible[i]``, if given and not ``None``, is a boolean per candidate (in the order of
    ``candidates`` sorted by start) restricting which candidates slot ``i`` may take.
    ``optional[i]`` True marks a slot of a documented alternative: all optional slots
    together count less than one Table 2.1 slot, so an alternative never displaces a
    behaviour of the table.

    Returns (matched segments in time order, dropped candidates with a ``reason`` column,
    positions in ``expected`` left unmatched).
    """
    cand = candidates.sort_values(["t_start", "t_end"], kind="stable").reset_index(drop=True)
    n, m = len(cand), len(expected)
    t0 = cand["t_start"].to_numpy(float)
    t1 = cand["t_end"].to_numpy(float)
    kind = cand["behaviour"].to_numpy(object)
    order = candidates.sort_values(["t_start", "t_end"], kind="stable").index.to_numpy()
    total = float(t1.max() - t0.min()) + 1.0 if n else 1.0
    opt = optional if optional is not None else [False] * m
    gain = np.where(np.asarray(opt, bool), 1.0 / (2.0 * (m + 1)), 1.0) if m else np.ones(0)
    # state j = index of the last used candidate, j = n means "none yet"
    neg = -np.inf
    score = np.full(n + 1, neg)
    score[n] = 0.0
    back: list[np.ndarray] = []  # back[i][k] = previous state when item i took candidate k
    take: list[np.ndarray] = []  # take[i][state] = True if item i ended in that state by taking
    prev_t0 = np.concatenate([t0, [-np.inf]])
    prev_t1 = np.concatenate([t1, [-np.inf]])
    for i in range(m):
        new = score.copy()  # skipping item i keeps the state
        bk = np.full(n + 1, -1)
        tk = np.zeros(n + 1, bool)
        ok_kind = kind == expected[i]
        if eligible is not None and eligible[i] is not None:
            ok_kind &= np.asarray(eligible[i], bool)[order]
        for k in np.flatnonzero(ok_kind):
            ok = (prev_t0 < t0[k]) & (t0[k] >= prev_t1 - overlap_tolerance_s) & (score > neg)
            ok &= (t1[k] - np.maximum(t0[k], prev_t1)) >= min_duration_s - 1e-12
            if not ok.any():
                continue
            cand_scores = np.where(ok, score, neg)
            j = int(np.argmax(cand_scores))
            dur = t1[k] - max(t0[k], prev_t1[j])
            val = cand_scores[j] + gain[i] + gain[i] * dur / total
            if val > new[k]:
                new[k], bk[k], tk[k] = val, j, True
        score = new
        back.append(bk)
        take.append(tk)
    # backtrack
    state = int(np.argmax(score))
    chosen: dict[int, int] = {}  # expected position -> candidate index
    for i in range(m - 1, -1, -1):
        if state < n and take[i][state]:
            chosen[i] = state
            state = int(back[i][state])
    rows = []
    last_end = -np.inf
    for i in sorted(chosen):
        k = chosen[i]
        start = max(t0[k], last_end)
        rows.append((start, t1[k], expected[i], "auto"))
        last_end = t1[k]
    matched = pd.DataFrame(rows, columns=SEGMENT_COLUMNS)
    matched = matched.astype({"t_start": float, "t_end": float})
    used = set(chosen.values())
    drop = cand.loc[[k for k in range(n) if k not in used], ["t_start", "t_end", "behaviour"]]
    drop = drop.assign(reason=np.where(drop["behaviour"].isin(expected), "surplus_or_order",
                                       "kind_not_expected")).reset_index(drop=True)
    missing = [i for i in range(m) if i not in chosen]
    return matched, drop, missing


#: Documented departures from Table 2.1 (docs/segmentation_pHHI.md, "Sequences that depart
#: from Table 2.1"). ``gave_way``: a conflict the holder does not win outright (both
#: compromise, or the hold weakens and gives in) is followed by the harmonious motion of its
#: kind to the pose where it ends (CT -> HT, CR -> HR) and, when the subject then pushes on
#: toward its own goal, by a renewed conflict of the same kind; the harmonious motion must be
#: a considerable movement (pose range above the conflict excursion limits: the hold gave
#: way), not the spring-back of a conflict's deflection. Each slot is optional on its own, so
#: a renewed X may directly follow X: one conflict that collapsed and rose again before the
#: object moved (two candidate episodes). ``displaced``: after a hold gave way
#: the object is where neither partner planned it, so a translation of the table that comes
#: after a table conflict may begin as a conflicting translation (the partners'
#: translations point differently) before the harmonious one.
SEQUENCE_ALTERNATIVES: dict[str, str] = {
    "gave_way": "conflict X of the table -> X, then optional H(X), then optional X",
    "displaced": "HT of the table after a table conflict -> optional CT before it",
}
_HARMONIOUS_OF = {"CT": "HT", "CR": "HR"}


def sequence_slots(expected: list[str], alternatives: list[str]) -> list[tuple[str, str | None]]:
    """Slots of the expected sequence: (behaviour, ``None`` for a Table 2.1 slot or the name
    of the alternative in :data:`SEQUENCE_ALTERNATIVES` that makes the slot optional)."""
    unknown = [a for a in alternatives if a not in SEQUENCE_ALTERNATIVES]
    if unknown:
        raise ValueError(
            f"config segmentation.hhi.sequence_alternatives: unknown name(s) {unknown}; use "
            f"names from {list(SEQUENCE_ALTERNATIVES)} (or [] for Table 2.1 only)")
    slots: list[tuple[str, str | None]] = []
    for i, b in enumerate(expected):
        after_conflict = any(x in _HARMONIOUS_OF for x in expected[:i])
        if b == "HT" and "displaced" in alternatives and after_conflict:
            slots.append(("CT", "displaced"))
        slots.append((b, None))
        if b in _HARMONIOUS_OF and "gave_way" in alternatives:
            slots += [(_HARMONIOUS_OF[b], "gave_way"), (b, "gave_way")]
    return slots


def matched_sequence_name(slots: list[tuple[str, str | None]], used: list[int]) -> str:
    """``table`` when only Table 2.1 slots were used, else the alternatives' names (``+``)."""
    names = sorted({slots[i][1] for i in used if slots[i][1] is not None})
    return "+".join(names) if names else "table"


def _considerable(table: pd.DataFrame, episodes: pd.DataFrame,
                  cfg: SegmentationHhi) -> np.ndarray:
    """Per episode: does the object's pose range over it exceed the conflict excursion
    limits (``cr_max_excursion_rad`` yaw, ``ct_max_excursion_m`` horizontal)? A
    "considerable movement" (Section 2.1.5), as opposed to a conflict's deflection."""
    time = table["time"].to_numpy(float)
    yaw = np.unwrap(table["rot_x"].to_numpy(float))
    y, z = table["pos_y"].to_numpy(float), table["pos_z"].to_numpy(float)
    i0 = np.searchsorted(time, episodes["t_start"].to_numpy(float))
    i1 = np.maximum(np.searchsorted(time, episodes["t_end"].to_numpy(float)), i0 + 1)
    out = np.zeros(len(episodes), bool)
    for j, (a, b) in enumerate(zip(i0, i1, strict=True)):  # episodes (tens), not samples
        a, b = min(a, time.size - 1), min(b, time.size)
        rng_t = np.hypot(np.ptp(y[a:b]), np.ptp(z[a:b]))
        out[j] = (np.ptp(yaw[a:b]) > float(cfg.cr_max_excursion_rad)
                  or rng_t > float(cfg.ct_max_excursion_m))
    return out


def detect_candidates(
    table: pd.DataFrame, expected: list[str],
    cfg: Segmentation | SegmentationHhi | SegmentationHri, study: str = "hhi"
) -> pd.DataFrame:
    """Candidate episodes of every behaviour of the study (columns t_start, t_end, behaviour);
    ``cfg`` as for :func:`segment_trial`."""
    if study not in ("hhi", "hri"):
        raise ValueError(f"study={study!r}: unknown study; use 'hhi' or 'hri'")
    sub = _study_cfg(cfg, study)
    if study == "hhi":
        masks = hhi_candidate_masks(table, sub, expected)
    else:
        masks = hri_candidate_masks(table, sub, expected)
    time = table["time"].to_numpy(float)
    parts = []
    for b, mask in masks.items():
        s, e = mask_to_episodes(time, mask, sub.min_duration_s, sub.gap_close_s)
        parts.append(pd.DataFrame({"t_start": s, "t_end": e, "behaviour": b}))
    out = pd.concat(parts, ignore_index=True)
    return out.sort_values(["t_start", "t_end"], kind="stable").reset_index(drop=True)


def segment_trial(
    table: pd.DataFrame, expected: list[str],
    cfg: Segmentation | SegmentationHhi | SegmentationHri, study: str = "hhi"
) -> pd.DataFrame:
    """Automatic segmentation of one trial (Section 2.1.5 / 3.2.1.3).

    ``table`` is a torque table (docs/data_formats.md), ``expected`` the scenario's expected
    behaviour sequence (``expected_sequence``), ``cfg`` the typed ``segmentation`` section
    (:class:`~hapsal.config_models.Segmentation`, or its ``hhi``/``hri`` part). Returns
    columns t_start, t_end, behaviour, method (``"auto"``), sorted and non-overlapping.
    ``result.attrs["dropped"]`` lists the dropped candidate episodes (records with a
    ``reason``) and ``result.attrs["missing"]`` the expected behaviours (position,
    name) for which no episode was found.
    """
    allowed = HHI_BEHAVIOURS if study == "hhi" else HRI_BEHAVIOURS
    bad = [b for b in expected if b not in allowed]
    if bad:
        raise ValueError(
            f"expected sequence {expected}: behaviour(s) {bad} do not belong to study "
            f"{study!r}; use names from {list(allowed)} (Table 2.1 / Table 3.1)"
        )
    sub = _study_cfg(cfg, study)
    cand = detect_candidates(table, expected, cfg, study)
    # strict: segmentation.hhi.sequence_alternatives is required by the schema
    alts = list(sub.sequence_alternatives) if study == "hhi" else []
    slots = sequence_slots(list(expected), alts) if alts else [(b, None) for b in expected]
    seq = [b for b, _ in slots]
    eligible = None
    if alts:
        big = _considerable(table, cand, sub)
        eligible = [big if alt == "gave_way" and b in ("HT", "HR") else None
                    for b, alt in slots]
    matched, dropped, missing = match_sequence(
        cand, seq, float(sub.overlap_tolerance_s), float(sub.min_duration_s),
        eligible, [alt is not None for _, alt in slots])
    missing_set = set(missing)
    used = [i for i in range(len(slots)) if i not in missing_set]
    # only Table 2.1 slots can be missing; an optional slot left empty is the table's way
    table_pos = [i for i, (_, alt) in enumerate(slots) if alt is None]
    matched.attrs["dropped"] = dropped.to_dict("records")
    matched.attrs["missing"] = [(table_pos.index(i), seq[i]) for i in missing
                                if slots[i][1] is None]
    matched.attrs["sequence"] = matched_sequence_name(slots, used)
    matched.attrs["matched_behaviours"] = " ".join(matched["behaviour"])
    return matched


# --------------------------------------------------------------------------- annotations
_STUDY_NAME = {"hhi": "pHHI", "hri": "pHRI"}


def load_annotation(path: str | Path, classes: tuple[str, ...] = KNOWN_BEHAVIOURS,
                    study: str | None = None) -> pd.DataFrame:
    """Read and validate a manual annotation (or ground-truth) CSV: t_start, t_end, behaviour.

    Rows must have t_end > t_start, be sorted by t_start and not overlap, and use known
    behaviour names: ``study``'s behaviour classes (``hapsal.protocol.BEHAVIOURS``) if
    given, else ``classes``. Returns the segments with ``method = "annotation"``. Errors
    are ``HapsalInputError`` (a ``ValueError``) "<file>: <row/column>: <problem>. Fix:
    <fix>." with 1-based data-row numbers (the header is not counted).
    """
    path = Path(path)
    if study is not None:
        classes = BEHAVIOURS[study]
    try:
        df = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise input_error(path, "file", f"cannot read annotation CSV ({exc})",
                          "fix the CSV or remove the file to use automatic segmentation") from exc
    need = ["t_start", "t_end", "behaviour"]
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise input_error(path, "header", f"missing column(s) {missing} (found {list(df.columns)})",
                          "the header must be 't_start,t_end,behaviour'")
    for c in ("t_start", "t_end"):
        num = pd.to_numeric(df[c], errors="coerce")
        bad = np.flatnonzero(num.isna().to_numpy())
        if bad.size:
            r = int(bad[0])
            raise input_error(path, f"row {r + 1}, column {c!r}",
                              f"{df[c].iloc[r]!r} is not a number", "write times in seconds")
        df[c] = num.astype(float)
    df["behaviour"] = df["behaviour"].astype(str).str.strip()
    unknown = np.flatnonzero(~df["behaviour"].isin(classes).to_numpy())
    if unknown.size:
        r = int(unknown[0])
        label = df["behaviour"].iloc[r]
        other = [_STUDY_NAME[k] for k, v in BEHAVIOURS.items() if k != study and label in v]
        problem = (f"{label!r} is not a {_STUDY_NAME[study]} behaviour"
                   + (f" (it is a {other[0]} one)" if other else "")
                   if study is not None else f"{label!r} is unknown")
        raise input_error(path, f"row {r + 1}, column 'behaviour'", problem,
                          f"use one of {list(classes)}")
    t0, t1 = df["t_start"].to_numpy(), df["t_end"].to_numpy()
    bad = np.flatnonzero(t1 <= t0)
    if bad.size:
        r = int(bad[0])
        raise input_error(path, f"row {r + 1}", f"t_end={t1[r]} is not after t_start={t0[r]}",
                          "swap or correct the times")
    bad = np.flatnonzero(np.diff(t0) < 0)
    if bad.size:
        r = int(bad[0]) + 1
        raise input_error(path, f"row {r + 1}",
                          f"t_start={t0[r]} is before the previous row's t_start={t0[r - 1]}",
                          "sort the rows by t_start")
    bad = np.flatnonzero(t0[1:] < t1[:-1])
    if bad.size:
        r = int(bad[0]) + 1
        raise input_error(path, f"row {r + 1}",
                          f"t_start={t0[r]} overlaps the previous segment ending at {t1[r - 1]}",
                          "make the segments non-overlapping")
    out = df[need].copy()
    out["method"] = "annotation"
    return out.reset_index(drop=True)


def _t(x: float) -> str:
    """A time for a message: epoch-based clocks (~1.7e9 s) keep their milliseconds."""
    return f"{x:.4f}".rstrip("0").rstrip(".")


def fit_annotation(segments: pd.DataFrame, time: np.ndarray, path: str | Path) -> pd.DataFrame:
    """An annotation's segments checked against and clipped to its recording's time range.

    ``time``: the trial's timestamps. The recording spans [first sample, last sample];
    labels are half-open (``t_start <= t < t_end``), so a segment may end one sample period
    after the last sample. A segment that does not overlap that range at all (e.g. an
    annotation counted from 0 for a recording on an epoch clock) is an error naming the
    row; one that only partly overlaps is clipped to the range, with a log warning per
    clipped row (the samples it covers keep their label, nothing outside is labelled).
    """
    time = np.asarray(time, dtype=float)
    first, last = float(time[0]), float(time[-1])
    end = last + (float(np.median(np.diff(time))) if len(time) > 1 else 0.0)
    t0 = segments["t_start"].to_numpy(float)
    t1 = segments["t_end"].to_numpy(float)
    outside = np.flatnonzero((t1 <= first) | (t0 > last))
    if outside.size:
        r = int(outside[0])
        raise input_error(
            path, f"row {r + 1}",
            f"segment [{_t(t0[r])}, {_t(t1[r])}) s ({segments['behaviour'].iloc[r]}) does not "
            f"overlap the recording's time range [{_t(first)}, {_t(last)}] s (first to last "
            f"sample; {outside.size} of {len(t0)} row(s) outside)",
            "annotate in the recording's own time base: t_start and t_end in the seconds of "
            f"the trial's time column (e.g. add {_t(first)} s to times counted from the "
            "recording's first sample)")
    new0, new1 = np.maximum(t0, first), np.minimum(t1, end)
    for r in np.flatnonzero((new0 != t0) | (new1 != t1)):
        log.warning("%s: row %d: segment [%s, %s) s (%s) reaches outside the recording "
                    "[%s, %s] s; clipped to [%s, %s) s", path, r + 1, _t(t0[r]), _t(t1[r]),
                    segments["behaviour"].iloc[r], _t(first), _t(last), _t(new0[r]),
                    _t(new1[r]))
    out = segments.copy()
    out["t_start"], out["t_end"] = new0, new1
    return out


def label_samples(time: np.ndarray, segments: pd.DataFrame) -> np.ndarray:
    """Behaviour label of each sample (``""`` for pause), half-open ``t_start <= t < t_end``.

    ``segments`` must be sorted and non-overlapping (as returned by ``segment_trial`` or
    ``load_annotation``). Vectorised with ``np.searchsorted``.
    """
    time = np.asarray(time, dtype=float)
    out = np.full(time.shape, "", dtype=object)
    if len(segments) == 0:
        return out
    t0 = segments["t_start"].to_numpy(float)
    t1 = segments["t_end"].to_numpy(float)
    if np.any(np.diff(t0) < 0) or np.any(t0[1:] < t1[:-1]):
        raise ValueError(
            "segments: must be sorted by t_start and non-overlapping; sort them and resolve "
            "overlaps (see load_annotation)"
        )
    idx = np.searchsorted(t0, time, side="right") - 1
    inside = (idx >= 0) & (time < t1[np.clip(idx, 0, None)])
    out[inside] = segments["behaviour"].to_numpy(object)[idx[inside]]
    return out
