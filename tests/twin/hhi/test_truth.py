"""Tests of ``hapsal.twin.hhi.truth`` (src/hapsal/twin/hhi/truth.py), by behaviour."""

from __future__ import annotations

import numpy as np
import pytest
from twin_data import edited

from hapsal.twin import hhi

# ------------------------------------------------------------------------------------------
# Tests of the pHHI digital twin (Chapter 2, Sections 2.1.1-2.1.5, Table 2.1).


def _pose(n: int, y=None, yaw=None) -> np.ndarray:
    """Loop-log rows (R row-major, world position) of a level object at world Y = ``y``
    turned by ``yaw`` about x (R = [[1, 0, 0], [0, c, -s], [0, s, c]])."""
    y = np.zeros(n) if y is None else np.asarray(y, dtype=float)
    yaw = np.zeros(n) if yaw is None else np.asarray(yaw, dtype=float)
    c, s = np.cos(yaw), np.sin(yaw)
    pose = np.zeros((n, 12))
    pose[:, 0] = 1.0
    pose[:, 4], pose[:, 5], pose[:, 7], pose[:, 8] = c, -s, s, c
    pose[:, 10] = y
    return pose


def _conflict_intents(n: int, kind: int) -> tuple[np.ndarray, np.ndarray]:
    """S engaged in a translation (to world (0.4, 0)) or a (+) rotation while E holds."""
    t = np.arange(n) * 0.01
    intents = np.zeros((n, 11))
    intents[:, 0] = t
    intents[:, 1] = hhi._K_HOLD
    intents[:, 6], intents[:, 10] = kind, 1
    if kind == hhi._K_T:
        intents[:, 7] = 0.4
    else:
        intents[:, 9] = 1
    return t, intents


def _static(cfg, on: bool, after: str = "pause"):
    return edited(cfg, lambda c: c["truth"].update(conflict_requires_static=on,
                                                   after_movement=after))


@pytest.mark.parametrize("after", ["pause", "conflict"])
def test_conflict_ends_where_the_object_moves_considerably(cfg, after):
    """Section 2.1.5 ("no considerable movement occurs"): the object rests 1 s, then moves
    1 mm per 10-ms sample (0.1 m/s) for 2 s and rests at 0.2 m while the intentions still
    differ. Excursion from the onset pose first exceeds 0.08 m at sample 181 (0.081 m):
    CT [0, 1.81); then HT while the speed exceeds 0.025 m/s (central differences: sample
    300 still 0.05 m/s, 301 zero): [1.81, 3.01); quiet again: a pause (after_movement
    pause) or CT from 3.01 to the end (conflict). The earlier reading keeps CT for 4 s."""
    t, intents = _conflict_intents(400, hhi._K_T)
    y = np.clip(np.arange(400) - 100, 0, 200) / 1000
    assert cfg.truth.static_excursion_m == 0.08
    assert cfg.agents.quiet_speed_m_s == 0.025
    truth = hhi._truth(_static(cfg, True, after), intents, 4.0, _pose(400, y=y))
    rows = [[0.0, t[181], "CT"], [t[181], t[301], "HT"]]
    if after == "conflict":
        rows.append([t[301], 4.0, "CT"])
    assert truth[["t_start", "t_end", "behaviour"]].values.tolist() == rows
    old = hhi._truth(_static(cfg, False), intents, 4.0, _pose(400, y=y))
    assert old[["t_start", "t_end", "behaviour"]].values.tolist() == [[0.0, 4.0, "CT"]]


def test_holders_compliant_deflection_stays_a_conflict(cfg):
    """A push that deflects the held object by 5 cm and lets it spring back (below the
    0.08-m bound: a full-strength hold's compliance) stays one CT from start to end."""
    t, intents = _conflict_intents(300, hhi._K_T)
    y = 0.05 * np.sin(np.pi * np.arange(300) / 299)
    truth = hhi._truth(_static(cfg, True), intents, 3.0, _pose(300, y=y))
    assert truth[["t_start", "t_end", "behaviour"]].values.tolist() == [[0.0, 3.0, "CT"]]


@pytest.mark.parametrize("after", ["pause", "conflict"])
def test_conflicting_rotation_ends_beyond_the_yaw_bound(cfg, after):
    """CR while the object turns at 0.5 rad/s from 0.5 s on (5 mrad per sample): the yaw
    first exceeds 0.31 rad at sample 113 (0.315 rad): CR [0, 1.13), then HR (0.5 rad/s >
    quiet_rate_rad_s 0.12) to the end of the turn, 1.5 rad at sample 350 (351: at rest),
    then a pause, or CR again while S still pushes against the hold."""
    assert cfg.truth.static_excursion_rad == 0.31
    t, intents = _conflict_intents(450, hhi._K_R)
    yaw = np.clip(np.arange(450) - 50, 0, 300) * 0.005
    truth = hhi._truth(_static(cfg, True, after), intents, 4.5, _pose(450, yaw=yaw))
    rows = [[0.0, t[113], "CR"], [t[113], t[351], "HR"]]
    if after == "conflict":
        rows.append([t[351], 4.5, "CR"])
    assert truth[["t_start", "t_end", "behaviour"]].values.tolist() == rows


def test_a_second_considerable_movement_after_a_new_conflict_is_harmony_again(cfg):
    """after_movement conflict: rest 1 s, move 0.2 m (as above), rest 2 s (a new conflict
    from 0.2 m, sample 301 on), move 3 mm per sample from sample 500 to 566: the new
    conflict ends where the object is more than 0.08 m past its new start pose (sample 527:
    0.081 m; 526: 0.078 m), HT while moving (sample 566 still 0.15 m/s, 567 zero), then CT
    again. Measured from the first onset the second conflict would have ended at once."""
    t, intents = _conflict_intents(800, hhi._K_T)
    k = np.arange(800)
    y = np.clip(k - 100, 0, 200) / 1000 + 0.003 * np.clip(k - 500, 0, 66)
    truth = hhi._truth(_static(cfg, True, "conflict"), intents, 8.0, _pose(800, y=y))
    assert truth[["t_start", "t_end", "behaviour"]].values.tolist() == [
        [0.0, t[181], "CT"], [t[181], t[301], "HT"], [t[301], t[527], "CT"],
        [t[527], t[567], "HT"], [t[567], 8.0, "CT"]]


def test_each_conflict_is_measured_from_its_own_onset(cfg):
    """Two CT runs split by a pause of S (intent idle): the object moved 0.06 m in the first
    and 0.06 m more in the second; neither run exceeds 0.08 m from its own onset pose, so
    both stay CT (0.12 m from the first onset would have ended the second)."""
    t, intents = _conflict_intents(300, hhi._K_T)
    intents[100:150, 6] = hhi._K_IDLE
    intents[100:150, 10] = 0
    y = np.concatenate([np.linspace(0, 0.06, 100), np.full(50, 0.06),
                        np.linspace(0.06, 0.12, 150)])
    truth = hhi._truth(_static(cfg, True), intents, 3.0, _pose(300, y=y))
    assert truth[["t_start", "t_end", "behaviour"]].values.tolist() == [
        [0.0, t[100], "CT"], [t[150], 3.0, "CT"]]


def test_paper_faithful_truth_without_a_pose_names_the_fix(cfg):
    t, intents = _conflict_intents(50, hhi._K_T)
    with pytest.raises(ValueError, match=(
            r"twin_hhi\.truth\.conflict_requires_static is true but the object pose has 0 "
            r"rows for 50 intention samples\. Fix: pass the loop log at the intention samples")):
        hhi._truth(_static(cfg, True), intents, 0.5)


def test_truth_segments_touch_without_overlap(cfg):
    """CR while E holds, then HR once E follows (a given-in hold): the two ground-truth
    segments touch exactly at the first HR sample (label_samples rejects any overlap)."""
    t = np.arange(200) * 0.01 + 7.0  # intent samples, 10 ms apart
    intents = np.zeros((t.size, 11))
    intents[:, 0] = t
    intents[:, 6], intents[:, 9], intents[:, 10] = hhi._K_R, 1, 1  # S rotates (+), engaged
    intents[:100, 1] = hhi._K_HOLD  # E holds ...
    intents[100:, 1] = hhi._K_FOLLOW  # ... then gives in and follows
    truth = hhi._truth(cfg, intents, 9.5, _pose(t.size))  # the object rests (level, at 0)
    assert list(truth["behaviour"]) == ["CR", "HR"]
    assert truth["t_end"].iloc[0] == truth["t_start"].iloc[1] == t[100]
    assert truth["t_end"].iloc[1] == pytest.approx(t[-1] + 0.01)
