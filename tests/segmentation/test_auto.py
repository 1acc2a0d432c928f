"""Episode clean-up order of the automatic segmentation (Section 2.1.5, step 2 of
:mod:`hapsal.segmentation.auto`): gaps shorter than ``gap_close_s`` are closed *first*, then
episodes shorter than ``min_duration_s`` are dropped, so short runs that merge across short
gaps into a long episode survive. Dropping first would lose them.

Hand-worked mask (1 s samples, ``gap_close_s = 2``, ``min_duration_s = 5``)::

    t     0 1 2 3 4 5 6 7 8 9 ...  14 15 16 17 18 19 20 21 22 ...
    mask  1 1 1 0 1 1 1 0 0 0 ...   1  1  0  1  1  0  1  1  0

* ``[0, 3)`` and ``[4, 7)`` (3 s each) across a 1 s gap -> ``[0, 7)`` (7 s): kept;
* ``[10, 12)`` (2 s) alone, 3 s after the previous run: dropped;
* ``[14, 16)``, ``[17, 19)``, ``[20, 22)`` (2 s each) across two 1 s gaps -> ``[14, 22)``.
"""

from __future__ import annotations

import copy
import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from segmentation_data import SEG as TCFG
from segmentation_data import SEGMENTATION_CFG as CFG
from segmentation_data import constant_squeeze as _constant
from segmentation_data import drifting_squeeze as _drifting
from segmentation_data import seg_cfg, seg_hhi, seg_hri, write_annotation
from segmentation_data import squeeze_trial as _trial
from segmentation_data import with_couple as _with_couple
from sklearn.metrics import cohen_kappa_score

from hapsal.config import ConfigError
from hapsal.segmentation import auto as A
from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.segmentation.auto import (
    SEQUENCE_ALTERNATIVES,
    _released,
    expected_sequence,
    hhi_candidate_masks,
    hri_candidate_masks,
    label_samples,
    load_annotation,
    mask_to_episodes,
    match_sequence,
    segment_trial,
    sequence_slots,
)

ROOT = Path(__file__).resolve().parents[2]
SEG = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]

TIME = np.arange(30.0)
MASK = np.zeros(30, bool)
for a, b in ((0, 3), (4, 7), (10, 12), (14, 16), (17, 19), (20, 22)):
    MASK[a:b] = True
EPISODES = [[0.0, 7.0], [14.0, 22.0]]


def _episodes(mask, min_duration_s=5.0, gap_close_s=2.0):
    s, e = A.mask_to_episodes(TIME, np.asarray(mask, bool), min_duration_s, gap_close_s)
    return np.column_stack([s, e]).tolist()


def test_short_runs_merged_across_short_gaps_survive_the_minimum_duration():
    assert _episodes(MASK) == EPISODES
    # each run alone is shorter than min_duration_s: without gap closing nothing is left
    assert _episodes(MASK, gap_close_s=0.0) == []
    # without a minimum duration the isolated short run is an episode of its own
    assert _episodes(MASK, min_duration_s=0.0) == [[0.0, 7.0], [10.0, 12.0], [14.0, 22.0]]


def test_a_merged_episode_shorter_than_the_minimum_is_still_dropped():
    # [0, 3) + [4, 7) = 7 s < 8 s; [14, 22) = 8 s is exactly the minimum: kept
    assert _episodes(MASK, min_duration_s=8.0) == [[14.0, 22.0]]


def _cfg(study: str):
    sub = {**SEG[study], "min_duration_s": 5.0, "gap_close_s": 2.0}
    return seg_cfg({**SEG, study: sub})


@pytest.mark.parametrize("study, kinds", [("hhi", ("HT", "HR", "CT", "CR")),
                                          ("hri", ("WH", "CD", "CP"))])
def test_detect_candidates_closes_gaps_before_dropping_short_runs(monkeypatch, study, kinds):
    # The candidate masks are given by hand; only the episode step runs on them.
    masks = {k: np.zeros(30, bool) for k in kinds}
    masks[kinds[0]] = MASK.copy()
    masks[kinds[-1]] = np.roll(MASK, 2)  # [2, 9) and [16, 24) after the clean-up
    monkeypatch.setattr(A, f"{study}_candidate_masks", lambda table, cfg, expected: masks)
    out = A.detect_candidates(pd.DataFrame({"time": TIME}), [], _cfg(study), study)
    assert out.values.tolist() == [[0.0, 7.0, kinds[0]], [2.0, 9.0, kinds[-1]],
                                   [14.0, 22.0, kinds[0]], [16.0, 24.0, kinds[-1]]]


# Held-state conflict segmentation of pHHI trials (Section 2.1.5; issue 22 points 1-2).
#
# Hand-made trials: a dyad that squeezes the object along the grasp axis z (constant or
# slowly drifting, as the twin's internal force) and, on top, a translation conflict: the
# subject pulls along -z against the experimenter's hold. The conflict must be found as a
# departure from the held state, with its onset within 0.2 s; a squeeze alone is no conflict;
# a conflict that ends by a compromise is matched to the documented alternative ``gave_way``.
#
@pytest.mark.parametrize("squeeze", [_constant, _drifting], ids=["constant", "drifting"])
def test_conflict_on_top_of_a_squeeze_is_detected_with_its_onset(squeeze):
    seg = segment_trial(_trial(squeeze, conflict_N=12.0), ["CT"], TCFG, "hhi")
    assert list(seg["behaviour"]) == ["CT"]
    # onset 8.0 s (the push leaves zero); the yield at 9.5 s collapses it within ~0.1 s
    assert abs(seg["t_start"].iloc[0] - 8.0) <= 0.2
    assert 9.4 <= seg["t_end"].iloc[0] <= 9.75
    assert seg.attrs["sequence"] == "table"


@pytest.mark.parametrize("squeeze", [_constant, _drifting], ids=["constant", "drifting"])
def test_a_squeeze_without_conflict_is_no_conflict(squeeze):
    seg = segment_trial(_trial(squeeze), ["CT"], TCFG, "hhi")
    assert len(seg) == 0
    assert seg.attrs["missing"] == [(0, "CT")]


def test_the_earlier_trailing_quantile_reading_takes_the_squeeze_for_a_conflict():
    # opposing z forces of 8 N from the lift on rise above the trailing low quantile of the
    # grounded object (0 N): the old reading marks the whole airborne hold as one CT
    cfg = seg_hhi(conflict_reference="trailing_quantile")
    seg = segment_trial(_trial(_constant, conflict_N=12.0), ["CT"], cfg, "hhi")
    assert list(seg["behaviour"]) == ["CT"]
    assert seg["t_start"].iloc[0] < 5.5 and seg["t_end"].iloc[0] > 14.0


def test_a_compromise_ending_is_matched_to_the_gave_way_alternative():
    seg = segment_trial(_trial(_constant, conflict_N=12.0, move_m=0.2), ["CT"], TCFG, "hhi")
    assert list(seg["behaviour"]) == ["CT", "HT"]
    assert seg.attrs["sequence"] == "gave_way"
    assert abs(seg["t_start"].iloc[0] - 8.0) <= 0.2
    # the conflict ends where the object starts moving at harmonious speed
    assert 9.5 <= seg["t_end"].iloc[0] <= 9.9
    assert 9.5 <= seg["t_start"].iloc[1] <= 9.8
    # with Table 2.1's order only, the compromise motion is dropped
    table_only = segment_trial(_trial(_constant, conflict_N=12.0, move_m=0.2), ["CT"],
                               seg_hhi(sequence_alternatives=[]), "hhi")
    assert list(table_only["behaviour"]) == ["CT"]
    assert table_only.attrs["sequence"] == "table"


# The held state across holds (hapsal.segmentation.auto._held_state), hand-worked at 100 Hz:
# hold 0 from 0 s (its first 0.4 s still settling at -3.8 N, then -2.7 N), a movement
# 4-5 s, hold 1 from 5 s, a conflict push to -15 N at 8-9 s in hold 1.
def _two_holds(hold1_level):
    time = np.arange(0.0, 10.0, 0.01)
    x = np.where(time < 0.4, -3.8, -2.7)
    x = np.where(time >= 5.0, hold1_level, x)
    x = np.where((time >= 8.0) & (time < 9.0), -15.0, x)
    quiet = ~((time >= 4.0) & (time < 5.0))
    k = (time >= 5.0).astype(np.intp)
    return x, time, k, np.array([0.0, 5.0]), quiet


def test_a_hold_after_a_movement_compares_with_the_previous_holds_settled_state():
    from hapsal.segmentation.auto import _held_state

    # hold 1's level -0.3 N is 2.4 N from hold 0's settled -2.7 N (below the 3-N core):
    # a squeeze that changed during the movement is hold 1's own held state. (Compared
    # with hold 0's settling window, -3.8 N, it would differ by 3.5 N and inherit it.)
    x, time, k, t_begin, quiet = _two_holds(-0.3)
    ref = _held_state(x, time, k, t_begin, quiet, 0.4, 3.0)
    assert np.allclose(ref[time < 5.0], -2.7)  # pass 2: the settled median of hold 0
    assert np.allclose(ref[time >= 5.0], -0.3)
    dep = np.abs(x - ref)
    assert time[np.argmax(dep > 3.0)] == pytest.approx(8.0)  # the push, not the hold's start


def test_a_hold_that_gave_way_under_a_conflict_keeps_the_previous_held_state():
    from hapsal.segmentation.auto import _held_state

    # hold 1 opens 5.3 N from hold 0's held state (above the 3-N core): the partners still
    # oppose each other after the movement, so the conflict's reference stays hold 0's
    x, time, k, t_begin, quiet = _two_holds(-8.0)
    ref = _held_state(x, time, k, t_begin, quiet, 0.4, 3.0)
    assert np.allclose(ref, -2.7)


# The two readings of a translation conflict's direction (segmentation.hhi.conflict_axes).
# A lateral push against a hold: E pushes +y at its handle (z = +0.2 m), S holds with -y at
# z = -0.2 m, so the handle forces form a couple C = tau_c_E_x + tau_c_S_x = -0.4 f about x
# and S's wrist alone keeps the object from turning (tau_m_S_x = +0.4 f): the differential
# torque (tau_S_x - tau_E_x) / 2 = 0.2 f although nobody twists against anybody.
# The same pattern is the paper's own CR (Section 2.2, Sc4: forces along y "in opposite
# directions, creating torques in the same direction", the rotation prevented by the
# handles' measured torques tau^m): grasp labels it as the paper does.
HORIZONTAL = seg_hhi(conflict_axes="horizontal")


def test_a_lateral_push_against_a_hold_is_a_ct_in_the_horizontal_reading_only():
    lateral = _with_couple(_trial(_constant), lateral_N=12.0)
    grasp = segment_trial(lateral, ["CR"], TCFG, "hhi")
    assert list(grasp["behaviour"]) == ["CR"]  # the holder's wrist torque, read as a twist
    seg = segment_trial(lateral, ["CT"], HORIZONTAL, "hhi")
    assert list(seg["behaviour"]) == ["CT"]
    assert abs(seg["t_start"].iloc[0] - 8.0) <= 0.2 and 9.4 <= seg["t_end"].iloc[0] <= 9.75
    # and it is no CR there: 0.2 f of differential torque is half the couple, all explained
    assert len(segment_trial(lateral, ["CR"], HORIZONTAL, "hhi")) == 0


def test_the_horizontal_reading_keeps_grasp_conflicts_twists_and_quiet_squeezes():
    for squeeze in (_constant, _drifting):
        seg = segment_trial(_with_couple(_trial(squeeze, conflict_N=12.0)), ["CT"], HORIZONTAL,
                            "hhi")
        assert list(seg["behaviour"]) == ["CT"] and abs(seg["t_start"].iloc[0] - 8.0) <= 0.2
        assert len(segment_trial(_with_couple(_trial(squeeze)), ["CT"], HORIZONTAL,
                                 "hhi")) == 0
    # opposing wrist twists without lateral force: no couple to explain them, still a CR
    twists = segment_trial(_with_couple(_trial(_constant), twist_Nm=2.0), ["CR"], HORIZONTAL,
                           "hhi")
    assert list(twists["behaviour"]) == ["CR"]
    assert abs(twists["t_start"].iloc[0] - 8.0) <= 0.2


def test_the_horizontal_reading_needs_the_couple_columns():
    with pytest.raises(ValueError, match="tau_c_E_x"):
        segment_trial(_trial(_constant), ["CT"], HORIZONTAL, "hhi")


def test_sequence_slots_name_the_optional_departures_from_table_2_1():
    slots = sequence_slots(["CR", "HT", "CT"], ["gave_way", "displaced"])
    assert slots == [("CR", None), ("HR", "gave_way"), ("CR", "gave_way"),
                     ("CT", "displaced"), ("HT", None),
                     ("CT", None), ("HT", "gave_way"), ("CT", "gave_way")]
    # no conflict before the translations: nothing can be displaced (Sc5)
    assert sequence_slots(["HR", "HT", "HT", "HR"], ["gave_way", "displaced"]) == [
        ("HR", None), ("HT", None), ("HT", None), ("HR", None)]
    assert set(SEQUENCE_ALTERNATIVES) == {"gave_way", "displaced"}
    with pytest.raises(ValueError, match="sequence_alternatives"):
        sequence_slots(["CT"], ["compromise"])


def test_support_ends_at_half_the_recent_peak_and_rearms_after_the_window():
    dep = np.array([0, 2, 10, 10, 6, 4, 4, 4, 4, 4, 4], float)
    sup = _released(dep, onset=1.0, fraction=0.5, n_window=3)
    # sample 5: 4 < 0.5 * max(10, 6, 4); sample 6: 4 >= 0.5 * max(6, 4, 4) (re-armed)
    assert sup.tolist() == [False, True, True, True, True, False, True, True, True, True,
                            True]


def test_optional_slots_never_displace_a_table_behaviour():
    from hapsal.segmentation.auto import match_sequence

    cand = pd.DataFrame({"t_start": [8.0, 10.0, 12.3, 12.9], "t_end": [9.0, 12.5, 12.9, 13.8],
                         "behaviour": ["CR", "HT", "HR", "CR"]})
    seq = ["CR", "HR", "CR", "HT"]  # Sc4-like: CR, then gave_way's HR?, CR?, then the HT
    matched, _, missing = match_sequence(cand, seq, 0.2, 0.3, None,
                                         [False, True, True, False])
    # two optional slots (HR, CR after 12.3 s) would exclude the table's HT (10-12.5 s)
    assert list(matched["behaviour"]) == ["CR", "HT"] and missing == [1, 2]
    # counted alike (the earlier rule), the two optional slots win over the one HT
    matched, _, missing = match_sequence(cand, seq, 0.2, 0.3)
    assert list(matched["behaviour"]) == ["CR", "HR", "CR"] and missing == [3]



# ------------------------------------------------------------------------------------------
# Tests for hapsal.segmentation (auto segmentation, annotations, labels, agreement).

# --------------------------------------------------------------------------- synthetic tables
def _ramp(t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """Minimum-jerk 0 -> 1 transition between t0 and t1."""
    s = np.clip((t - t0) / (t1 - t0), 0, 1)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def _pulse(t: np.ndarray, t0: float, t1: float, edge: float = 0.2) -> np.ndarray:
    """1 inside [t0, t1] with smooth edges of length ``edge`` inside the interval."""
    return _ramp(t, t0, t0 + edge) - _ramp(t, t1 - edge, t1)


def _hhi_table(events: list[tuple[str, float, float]], seed: int = 0, fs: float = 1000.0,
               duration: float = 22.0, camera_hz: float = 100.0) -> pd.DataFrame:
    """Hand-built pHHI torque table: lift 5-6 s, put down 20-21 s, and the given events.

    HT: 0.3 m minimum-jerk translation along world Y; HR: 0.8 rad yaw ramp;
    CT: E/S push against each other along object z (+-5 N on top of a 1 N grasp squeeze);
    CR: opposing tau_x of +-2 N m. Pose is zero-order held at the camera rate.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, 1.0 / fs)
    n = t.size
    pos_x = 0.10 * (_ramp(t, 5.0, 6.0) - _ramp(t, 20.0, 21.0))
    pos_y = np.zeros(n)
    pos_z = np.zeros(n)
    yaw = np.zeros(n)
    air = (pos_x > 0.005).astype(float)
    F_E_z = -1.0 * air  # grasp squeeze: partners always oppose a little
    F_S_z = 1.0 * air
    F_E_y = np.zeros(n)
    F_S_y = np.zeros(n)
    tau_E_x = np.zeros(n)
    tau_S_x = np.zeros(n)
    y_off = 0.0
    yaw_off = 0.0
    for kind, a, b in events:
        if kind == "HT":
            pos_y += 0.3 * _ramp(t, a, b)
            y_off += 0.3
            acc = np.gradient(np.gradient(0.3 * _ramp(t, a, b), t), t)
            F_E_y += 0.5 * 3.0 * acc
            F_S_y += 0.5 * 3.0 * acc
        elif kind == "HR":
            yaw += 0.8 * _ramp(t, a, b)
            yaw_off += 0.8
        elif kind == "CT":
            F_E_z -= 5.0 * _pulse(t, a, b)
            F_S_z += 5.0 * _pulse(t, a, b)
        elif kind == "CR":
            tau_E_x += 2.0 * _pulse(t, a, b)
            tau_S_x -= 2.0 * _pulse(t, a, b)
    # camera zero-order hold of the pose
    cam = np.floor(t * camera_hz) / camera_hz
    hold = np.searchsorted(t, cam - 1e-12)

    def noisy(x: np.ndarray, s: float) -> np.ndarray:
        return x + rng.normal(0.0, s, n)

    df = pd.DataFrame({
        "time": t,
        "pos_x": noisy(pos_x, 2e-4)[hold], "pos_y": noisy(pos_y, 2e-4)[hold],
        "pos_z": noisy(pos_z, 2e-4)[hold], "rot_x": noisy(yaw, 1e-3)[hold],
        "rot_y": np.zeros(n), "rot_z": np.zeros(n),
        "F_E_x": noisy(14.7 * air, 0.3), "F_E_y": noisy(F_E_y, 0.3), "F_E_z": noisy(F_E_z, 0.3),
        "F_S_x": noisy(14.7 * air, 0.3), "F_S_y": noisy(F_S_y, 0.3), "F_S_z": noisy(F_S_z, 0.3),
        "tau_E_x": noisy(tau_E_x, 0.05), "tau_S_x": noisy(tau_S_x, 0.05),
    })
    return df


def _close(seg: pd.DataFrame, truth: list[tuple[str, float, float]], tol: float) -> None:
    assert list(seg["behaviour"]) == [k for k, _, _ in truth]
    for (_, a, b), (_, row) in zip(truth, seg.iterrows(), strict=True):
        assert abs(row["t_start"] - a) < tol, (row["t_start"], a)
        assert abs(row["t_end"] - b) < tol, (row["t_end"], b)


# --------------------------------------------------------------------------- auto, pHRI
def _hri_table(fs: float = 125.0) -> pd.DataFrame:
    """Motion along +x; WH 1-4 s (human leads, robot lags: robot force opposes motion, 2 N),
    CD 4.5-6.5 s (opposing lateral forces), CP 7-9 s (human brakes, robot drives, 7 N), stop."""
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 11.0, 1.0 / fs)
    n = t.size
    speed = 0.1 * (_ramp(t, 0.5, 1.0) - _ramp(t, 9.0, 9.8))
    x = np.cumsum(speed) / fs
    fhx = 6.0 * _pulse(t, 1.0, 4.0) - 7.0 * _pulse(t, 7.0, 9.0)
    frx = -2.0 * _pulse(t, 1.0, 4.0) + 7.0 * _pulse(t, 7.0, 9.0)
    fhy = 5.0 * _pulse(t, 4.5, 6.5)
    fry = -5.0 * _pulse(t, 4.5, 6.5)
    z = np.zeros(n)
    return pd.DataFrame({
        "time": t, "pos_x": x, "pos_y": z + rng.normal(0, 1e-5, n),
        "F_H_x": fhx + rng.normal(0, 0.2, n), "F_H_y": fhy + rng.normal(0, 0.2, n),
        "F_R_x": frx + rng.normal(0, 0.2, n), "F_R_y": fry + rng.normal(0, 0.2, n),
    })


# --------------------------------------------------------------------------- matching rule
def _cands(rows):
    return pd.DataFrame(rows, columns=["t_start", "t_end", "behaviour"])


# --------------------------------------------------------------------------- annotations
def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "S01_T03.annotation.csv"
    p.write_text(text)
    return p


# --------------------------------------------------------------------------- auto, pHHI
def test_sc4_cr_ht_ct_found_with_boundaries():
    events = [("CR", 7.0, 9.0), ("HT", 10.0, 12.0), ("CT", 13.5, 16.0)]
    table = _hhi_table(events)
    seg = segment_trial(table, expected_sequence("hhi", "Sc4"), TCFG, "hhi")
    assert list(seg.columns) == ["t_start", "t_end", "behaviour", "method"]
    assert (seg["method"] == "auto").all()
    # HT boundaries: min-jerk speed crosses 0.05 m/s at ~12 % of the movement (0.24 s)
    _close(seg, [("CR", 7.0, 9.0), ("HT", 10.24, 11.76), ("CT", 13.5, 16.0)], tol=0.25)
    assert seg.attrs["missing"] == []


def test_sc1_hr_yaw_ramp_then_ct():
    events = [("HR", 7.0, 9.0), ("CT", 11.0, 13.0)]
    table = _hhi_table(events, seed=1)
    seg = segment_trial(table, ["HR", "CT"], TCFG, "hhi")
    # yaw-rate threshold 0.15 rad/s vs peak 1.875 * 0.8 / 2 = 0.75 rad/s -> tau ~ 0.095
    _close(seg, [("HR", 7.19, 8.81), ("CT", 11.0, 13.0)], tol=0.25)


def test_two_consecutive_ht_split_at_speed_dip():
    # Two translations that blend (second starts before the first has stopped)
    events = [("HR", 7.0, 8.5), ("HT", 9.5, 11.5), ("HT", 11.3, 13.3), ("HR", 14.5, 16.0)]
    table = _hhi_table(events, seed=2)
    seg = segment_trial(table, expected_sequence("hhi", "Sc5"), TCFG, "hhi")
    assert list(seg["behaviour"]) == ["HR", "HT", "HT", "HR"]
    ht = seg[seg["behaviour"] == "HT"]
    assert ht["t_end"].iloc[0] <= ht["t_start"].iloc[1]
    assert 11.0 < ht["t_end"].iloc[0] < 11.8 and 11.0 < ht["t_start"].iloc[1] < 11.8


def test_pause_and_nonexpected_kind_dropped():
    # A CR episode in a scenario that expects only HR, CT is dropped and reported.
    events = [("HR", 7.0, 9.0), ("CR", 10.0, 11.0), ("CT", 13.0, 15.0)]
    table = _hhi_table(events, seed=3)
    seg = segment_trial(table, ["HR", "CT"], TCFG, "hhi")
    assert list(seg["behaviour"]) == ["HR", "CT"]
    dropped = pd.DataFrame(seg.attrs["dropped"])
    cr = dropped[dropped["behaviour"] == "CR"]
    assert len(cr) == 1 and cr["reason"].iloc[0] == "kind_not_expected"
    assert abs(cr["t_start"].iloc[0] - 10.0) < 0.25
    # pause between segments: nothing labelled between HR end and CT start
    lab = label_samples(table["time"].to_numpy(), seg)
    t = table["time"].to_numpy()
    assert set(lab[(t > 9.5) & (t < 12.5)]) == {""}


def test_static_grasp_before_lift_is_never_a_candidate():
    # Strong conflict while the object rests on the table (t < 5 s) is ignored.
    table = _hhi_table([("HR", 7.0, 9.0)], seed=4)
    t = table["time"].to_numpy()
    before = t < 4.5
    table.loc[before, "F_E_z"] = -10.0
    table.loc[before, "F_S_z"] = 10.0
    seg = segment_trial(table, ["HR", "CT"], TCFG, "hhi")
    assert list(seg["behaviour"]) == ["HR"]
    assert seg.attrs["missing"] == [(1, "CT")]


def test_missing_config_key_and_column_errors():
    table = _hhi_table([("HR", 7.0, 9.0)])
    bad = {k: v for k, v in CFG["hhi"].items() if k != "ct_force_threshold_N"}
    with pytest.raises(ConfigError, match="^" + re.escape(
            "test: segmentation.hhi.ct_force_threshold_N: not passed by the rule. Fix: add "
            "'hhi.ct_force_threshold_N' to the rule's stage_params('segmentation', ...)")):
        segment_trial(table, ["HR"], seg_cfg({"hhi": bad}), "hhi")
    with pytest.raises(ValueError, match="tau_S_x"):
        segment_trial(table.drop(columns="tau_S_x"), ["HR"], TCFG, "hhi")
    with pytest.raises(ValueError, match="WH"):
        segment_trial(table, ["WH"], TCFG, "hhi")


def test_hri_wh_cd_cp():
    seg = segment_trial(_hri_table(), ["WH", "CD", "WH", "CP"], TCFG, "hri")
    assert list(seg["behaviour"]) == ["WH", "CD", "WH", "CP"]
    cd = seg.iloc[1]
    cp = seg.iloc[3]
    assert abs(cd["t_start"] - 4.5) < 0.3 and abs(cd["t_end"] - 6.5) < 0.3
    assert abs(cp["t_start"] - 7.0) < 0.3 and abs(cp["t_end"] - 9.0) < 0.3
    # robot lagging behind a leading human (1-4 s) is harmony, not parking conflict
    assert seg.iloc[0]["t_start"] < 1.0 and seg.iloc[0]["t_end"] > 4.3


def test_match_kth_in_order():
    c = _cands([(1, 2, "CR"), (3, 4, "HT"), (5, 6, "HT"), (7, 8, "HR")])
    m, d, miss = match_sequence(c, ["CR", "HT", "HT", "HR"], 0.2)
    assert list(m["behaviour"]) == ["CR", "HT", "HT", "HR"]
    assert list(m["t_start"]) == [1, 3, 5, 7] and d.empty and miss == []


def test_match_drops_out_of_order_and_surplus():
    # CT before the HR cannot be Sc1's CT (Table 2.1 order HR -> CT); the short extra HT
    # in Sc4 loses to the longer one; a spurious CT before CR is dropped.
    c = _cands([(1, 2, "CT"), (3, 4, "HR"), (5, 6, "CT")])
    m, d, miss = match_sequence(c, ["HR", "CT"], 0.2)
    assert m[["t_start", "behaviour"]].values.tolist() == [[3, "HR"], [5, "CT"]]
    assert d[["t_start", "behaviour", "reason"]].values.tolist() == [[1, "CT", "surplus_or_order"]]
    c = _cands([(0.5, 0.9, "CT"), (1, 2, "CR"), (3, 3.4, "HT"), (3.6, 5, "HT"), (6, 7, "CT")])
    m, d, miss = match_sequence(c, ["CR", "HT", "CT"], 0.2)
    assert m[["t_start", "behaviour"]].values.tolist() == [[1, "CR"], [3.6, "HT"], [6, "CT"]]
    assert sorted(d["t_start"]) == [0.5, 3.0]


def test_match_missing_and_overlap_clipping():
    c = _cands([(3, 4.1, "HT"), (4.0, 6, "CT")])
    m, d, miss = match_sequence(c, ["CR", "HT", "CT"], 0.2)
    assert miss == [0]
    assert m[["t_start", "t_end"]].values.tolist() == [[3, 4.1], [4.1, 6]]
    # overlap larger than the tolerance is not allowed: the later one is dropped
    m, d, miss = match_sequence(_cands([(3, 5, "HT"), (4, 6, "CT")]), ["HT", "CT"], 0.2)
    assert list(m["behaviour"]) == ["HT"] and miss == [1]


def test_match_prefers_more_matches_over_early_candidate():
    # The early CR (after HT) would block HT and CT under a greedy rule.
    c = _cands([(1, 2, "CR"), (3, 4, "HT"), (5, 6, "CT"), (5.5, 9, "CR")])
    m, d, miss = match_sequence(c, ["CR", "HT", "CT"], 0.2)
    assert list(m["t_start"]) == [1, 3, 5]
    assert list(d["t_start"]) == [5.5]


def test_mask_to_episodes_gap_close_and_min_duration():
    t = np.arange(0, 1.0, 0.01)
    mask = np.zeros(100, bool)
    mask[10:30] = True   # 0.10-0.30
    mask[32:40] = True   # gap 0.02 s -> merged: 0.10-0.40
    mask[60:62] = True   # 0.02 s -> dropped
    mask[90:] = True     # until the end: t_end = 0.99 + 0.01
    s, e = mask_to_episodes(t, mask, min_duration_s=0.05, gap_close_s=0.05)
    np.testing.assert_allclose(s, [0.10, 0.90])
    np.testing.assert_allclose(e, [0.40, 1.00])


# --------------------------------------------------------------------------- labels
def test_label_samples_half_open():
    seg = pd.DataFrame({"t_start": [1.0, 3.0], "t_end": [2.0, 3.5], "behaviour": ["HT", "CR"]})
    t = np.array([0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 3.49, 3.5, 4.0])
    lab = label_samples(t, seg)
    assert lab.tolist() == ["", "HT", "HT", "", "", "CR", "CR", "", ""]
    assert label_samples(t, seg.iloc[:0]).tolist() == [""] * 9
    with pytest.raises(ValueError, match="non-overlapping"):
        label_samples(t, pd.DataFrame({"t_start": [1.0, 1.5], "t_end": [2.0, 3.0],
                                       "behaviour": ["HT", "CT"]}))


def test_load_annotation_ok(tmp_path):
    p = _write(tmp_path, "t_start,t_end,behaviour\n1.0,2.0,HT\n2.5,3.0, CT\n")
    a = load_annotation(p)
    assert a.values.tolist() == [[1.0, 2.0, "HT", "annotation"], [2.5, 3.0, "CT", "annotation"]]


@pytest.mark.parametrize("text, pattern", [
    ("start,t_end,behaviour\n1,2,HT\n", r"header: missing column\(s\) \['t_start'\].*Fix"),
    ("t_start,t_end,behaviour\n1,2,HT\n3,4,XX\n", r"row 2\b.*'XX' is unknown"),
    ("t_start,t_end,behaviour\n1,2,HT\n3,2.5,CT\n", r"row 2\b.*not after"),
    ("t_start,t_end,behaviour\n3,4,HT\n1,2,CT\n", r"row 2\b.*sort the rows"),
    ("t_start,t_end,behaviour\n1,3,HT\n2,4,CT\n", r"row 2\b.*overlaps"),
    ("t_start,t_end,behaviour\n1,abc,HT\n", r"row 1, column 't_end': 'abc' is not a number"),
])
def test_load_annotation_errors(tmp_path, text, pattern):
    p = _write(tmp_path, text)
    with pytest.raises(ValueError, match=pattern) as exc:
        load_annotation(p)
    assert "S01_T03.annotation.csv" in str(exc.value)


def test_agreement_table_pooled_equals_concatenated_kappa():
    t = np.arange(20) * 0.1
    truth1 = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["HR"]})
    auto1 = pd.DataFrame({"t_start": [0.3], "t_end": [1.5], "behaviour": ["HR"]})
    truth2 = pd.DataFrame({"t_start": [0.5], "t_end": [1.5], "behaviour": ["CR"]})
    auto2 = pd.DataFrame({"t_start": [0.5], "t_end": [1.2], "behaviour": ["HR"]})
    cl = ["HT", "CT", "HR", "CR"]
    r1, r2 = agreement(t, auto1, truth1, cl), agreement(t, auto2, truth2, cl)
    tr = np.concatenate([label_samples(t, truth1), label_samples(t, truth2)])
    au = np.concatenate([label_samples(t, auto1), label_samples(t, auto2)])
    tr, au = np.where(tr == "", "pause", tr), np.where(au == "", "pause", au)
    tbl = agreement_table([r1, r2])
    assert tbl["kappa"].iloc[0] == pytest.approx(cohen_kappa_score(tr, au))
    assert tbl.set_index("class").loc["CR", "recall"] == 0.0



# ------------------------------------------------------------------------------------------
# Every branch of the force-based pHRI candidate masks (hapsal.segmentation.auto,
# ``hri_candidate_masks``) on one hand-made table, each mask checked at hand-chosen instants.
#
# Motion along +x at 0.1 m/s from 1 s to 9 s (at rest before and after), 100 Hz. Forces
# (object frame, N), constant within each interval, 0 elsewhere:
#
#     interval   F_H           F_R           o_par  o_lat   meaning
#     0.3-0.7 s  (-7, 0)       (+7, 0)       7      0       along-motion opposition at rest
#     2-3 s      (+5, 0)       (+3, 0)       0      0       harmony: both push forwards
#     3.3-3.7 s  (-2, 0)       (+6, 0)       2      0       weak braking (below CP's 5 N)
#     4-5 s      (0, +4)       (0, -4)       0      4       lateral opposition (CD)
#     5.5-6 s    (+6, +4)      (-6, -4)      6      4       both, along-motion dominant
#     6.5-8.8 s  (-7, 0)       (+12, 0)      7      0       human brakes, robot drives (CP)

CFG_2 = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())[
    "segmentation"]["hri"]


FS = 100.0


T = np.arange(0.0, 10.0, 1.0 / FS)


FORCES = [((0.3, 0.7), (-7, 0), (7, 0)), ((2.0, 3.0), (5, 0), (3, 0)),
          ((3.3, 3.7), (-2, 0), (6, 0)), ((4.0, 5.0), (0, 4), (0, -4)),
          ((5.5, 6.0), (6, 4), (-6, -4)), ((6.5, 8.8), (-7, 0), (12, 0))]


def _table() -> pd.DataFrame:
    pos_x = 0.1 * np.clip(T - 1.0, 0.0, 8.0)
    cols = {"time": T, "pos_x": pos_x, "pos_y": np.zeros_like(T)}
    for c in ("F_H_x", "F_H_y", "F_R_x", "F_R_y"):
        cols[c] = np.zeros_like(T)
    for (a, b), fh, fr in FORCES:
        m = (T >= a) & (T < b)
        cols["F_H_x"][m], cols["F_H_y"][m] = fh
        cols["F_R_x"][m], cols["F_R_y"][m] = fr
    return pd.DataFrame(cols)


def _at(mask: np.ndarray, *times: float) -> list[bool]:
    return [bool(mask[int(round(t * FS))]) for t in times]


def _cfg_2(**over):
    return seg_hri(copy.deepcopy(CFG_2), **over)


def test_cp_only_branch():
    """Scenario with CP but not CD (e.g. TS5 ``WH, CP``): CP = along-motion opposition above
    cp_force_threshold_N (after the speed reached 90 % of its peak)."""
    m = hri_candidate_masks(_table(), _cfg_2(), ["WH", "CP"])
    assert _at(m["CP"], 7.0, 8.0, 5.75) == [True, True, True]  # 7 N, 7 N, 6 N > 5 N
    assert _at(m["CP"], 2.5, 3.5, 4.5, 9.5) == [False, False, False, False]  # 0, 2, 0, 0 N
    assert _at(m["CP"], 0.5) == [False]  # 7 N but before the peak-speed fraction
    # WH: moving and not CP; CD is not expected here, so lateral opposition stays WH
    assert _at(m["WH"], 2.5, 3.5, 4.5) == [True, True, True]
    assert _at(m["WH"], 7.0, 0.5, 9.5) == [False, False, False]


def test_cd_only_branch():
    """Scenario with CD but not CP (e.g. TS9 ``WH, CD``): any opposition counts,
    hypot(o_par, o_lat) > cd_force_threshold_N (a stand-off's split is arbitrary)."""
    m = hri_candidate_masks(_table(), _cfg_2(), ["WH", "CD"])
    assert _at(m["CD"], 4.5, 5.75, 7.0, 0.5) == [True, True, True, True]  # 4, 7.2, 7, 7 N
    assert _at(m["CD"], 2.5, 9.5) == [False, False]
    assert _at(m["CD"], 3.5) == [False]  # 2 N < 3 N
    # WH excludes CD (expected) but not CP (not expected)
    assert _at(m["WH"], 2.5, 3.5) == [True, True]
    assert _at(m["WH"], 4.5, 7.0) == [False, False]


def test_both_branch_dominant_axis_decides():
    """CD and CP both expected (e.g. TS11): the dominant opposition axis decides."""
    m = hri_candidate_masks(_table(), _cfg_2(), ["CD", "WH", "CP"])
    assert _at(m["CD"], 4.5, 5.75, 7.0) == [True, False, False]  # o_lat >= o_par only at 4.5
    assert _at(m["CP"], 4.5, 5.75, 7.0) == [False, True, True]
    assert _at(m["WH"], 2.5, 4.5, 5.75, 7.0) == [True, False, False, False]
    # thresholds: lateral 4 N against a 5 N CD threshold is no conflict
    m5 = hri_candidate_masks(_table(), _cfg_2(cd_force_threshold_N=5.0), ["CD", "WH", "CP"])
    assert _at(m5["CD"], 4.5) == [False]
    m8 = hri_candidate_masks(_table(), _cfg_2(cp_force_threshold_N=8.0), ["CD", "WH", "CP"])
    assert _at(m8["CP"], 7.0) == [False]


def test_harmony_only_scenario_ignores_every_conflict():
    m = hri_candidate_masks(_table(), _cfg_2(), ["WH"])
    assert _at(m["WH"], 2.5, 4.5, 7.0) == [True, True, True]
    assert _at(m["WH"], 0.5, 9.5) == [False, False]  # at rest


def test_cp_time_gates():
    base = hri_candidate_masks(_table(), _cfg_2(), ["WH", "CP"])
    anywhere = hri_candidate_masks(_table(), _cfg_2(cp_after_peak_fraction=None), ["WH", "CP"])
    assert _at(base["CP"], 0.5) == [False] and _at(anywhere["CP"], 0.5) == [True]
    # only within 1 s before the final stop (speed last above 0.01 m/s near 9 s)
    late = hri_candidate_masks(_table(), _cfg_2(cp_window_before_stop_s=1.0), ["WH", "CP"])
    assert _at(late["CP"], 7.0, 7.5) == [False, False]
    assert _at(late["CP"], 8.5) == [True]
    assert _at(late["WH"], 7.0) == [True]  # no longer CP, so harmony


def test_direction_is_carried_through_rest_and_speed_threshold():
    # at 0.5 s the object is at rest: the direction of the later motion (+x) is carried
    # backwards, so the 7 N anti-parallel pair counts along the motion (CD-only: hypot)
    m = hri_candidate_masks(_table(), _cfg_2(), ["WH", "CD"])
    assert _at(m["CD"], 0.5) == [True]
    slow = hri_candidate_masks(_table(), _cfg_2(wh_speed_threshold_m_s=0.2), ["WH"])
    assert not slow["WH"].any()  # 0.1 m/s never exceeds 0.2 m/s


def test_missing_force_column_is_an_error():
    with pytest.raises(ValueError, match=r"pHRI segmentation.*\['F_R_y'\]"):
        hri_candidate_masks(_table().drop(columns="F_R_y"), _cfg_2(), ["WH"])



# ------------------------------------------------------------------------------------------
# Conflict segmentation (CT, CR) of pHHI trials (Section 2.1.5; issue 10 item 4).
#
# A conflict's core is strong opposition while the object is static; its extent runs from
# where the opposition rises out of the quiet-hold level (the object deflects into the
# holder's compliance meanwhile) to the yield (the opposition collapses, or the object moves
# again). Checked on hand-built trials and on twin trials whose ground truth is known.

def _ramp_2(t, t0, t1):
    s = np.clip((t - t0) / (t1 - t0), 0, 1)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def _held_cr_table(deflection_rad: float, yield_back: bool, seed: int = 0) -> pd.DataFrame:
    """CR 7-9 s: S's torque ramps to 1.5 N m in 0.8 s against E; the object yaws by
    ``deflection_rad`` during the ramp (E's compliance) and stays; S yields at 9 s, after
    which E turns the object back within 0.6 s while S's torque decays."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 16.0, 0.001)
    n = t.size
    air = _ramp_2(t, 5.0, 5.5) - _ramp_2(t, 14.0, 14.5)
    build = _ramp_2(t, 7.0, 7.8)
    after = t >= 9.0
    tau_s = 1.5 * build * ~after + 1.5 * np.exp(-(t - 9.0) / 0.15) * after
    yaw = deflection_rad * build
    if yield_back:
        yaw = yaw - deflection_rad * _ramp_2(t, 9.0, 9.6)
    else:
        yaw = yaw * ~after + deflection_rad * after
    cam = np.searchsorted(t, np.floor(t * 25.0) / 25.0 - 1e-12)  # 25 Hz camera hold

    def noisy(x, s):
        return x + rng.normal(0.0, s, n)

    return pd.DataFrame({
        "time": t, "pos_x": noisy(0.15 * air, 1e-3)[cam], "pos_y": noisy(0 * t, 1e-3)[cam],
        "pos_z": noisy(0 * t, 1e-3)[cam], "rot_x": noisy(yaw, 5e-3)[cam],
        "F_E_y": noisy(0 * t, 0.3), "F_E_z": noisy(-air, 0.3),
        "F_S_y": noisy(0 * t, 0.3), "F_S_z": noisy(air, 0.3),
        "tau_E_x": noisy(-tau_s, 0.05), "tau_S_x": noisy(tau_s, 0.05),
    })


def test_cr_starts_at_the_torque_rise_although_the_object_deflects():
    seg = segment_trial(_held_cr_table(0.15, yield_back=True), ["CR"], TCFG, "hhi")
    assert list(seg["behaviour"]) == ["CR"]
    t0, t1 = seg["t_start"].iloc[0], seg["t_end"].iloc[0]
    # the opposition passes 0.15 N m at 10 % of the ramp (min jerk: s ~ 0.26 -> 7.2 s); the
    # yaw rate during the ramp (up to 0.35 rad/s) is far above the static limit
    assert 7.0 < t0 < 7.45
    # yield at 9 s: the object turns back at once, which ends the conflict
    assert 8.9 < t1 < 9.2


def test_cr_lasts_while_the_opposition_decays_on_a_static_object():
    seg = segment_trial(_held_cr_table(0.15, yield_back=False), ["CR"], TCFG, "hhi")
    # the object stays deflected: the conflict ends when the opposition has collapsed to
    # half its peak (release_fraction 0.5): 0.15 * ln 2 = 0.10 s after the yield (+ smoothing)
    assert 9.05 < seg["t_end"].iloc[0] < 9.25


def test_opposing_torques_during_a_large_rotation_are_not_a_conflict():
    # Same torques, but the object turns by 1.2 rad: a considerable movement (HR-like),
    # whose static tail alone may remain as a short core, never the whole episode.
    seg = segment_trial(_held_cr_table(1.2, yield_back=False), ["CR"], TCFG, "hhi")
    # the turn is an HR; a CR may last only until the object has turned by
    # cr_max_excursion_rad (0.3 rad: s ~ 0.25 of the min-jerk ramp, ~7.3 s), and nothing
    # after the turn is a conflict
    cr = seg[seg["behaviour"] == "CR"]
    assert (cr["t_end"] <= 7.45).all()
    assert "HR" in set(seg["behaviour"]) or len(cr) == 1



# ------------------------------------------------------------------------------------------
# Tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# The stage on one trial's files (annotation / logged events / force patterns, Section 2.1.5,
# 3.2.1.2), what it logs and records as provenance, the event inputs of a raw pHRI trial, and
# the complete text of the input errors (they must name the file, the field and the fix).

def _exact(msg: str) -> str:
    return "^" + re.escape(msg) + "$"


# ------------------------------------------------------------------ annotation errors
@pytest.mark.parametrize("text,field,problem,fix", [
    ("t_start,behaviour\n0,HT\n", "header",
     "missing column(s) ['t_end'] (found ['t_start', 'behaviour'])",
     "the header must be 't_start,t_end,behaviour'"),
    ("t_start,t_end,behaviour\n0,1,HT\n1,x,CT\n", "row 2, column 't_end'",
     "'x' is not a number", "write times in seconds"),
    ("t_start,t_end,behaviour\ny,1,HT\n", "row 1, column 't_start'",
     "'y' is not a number", "write times in seconds"),
    ("t_start,t_end,behaviour\n0,1,HT\n1,2, XX \n", "row 2, column 'behaviour'",
     "'XX' is unknown", "use one of ['HT', 'CT', 'HR', 'CR', 'WH', 'CD', 'CP']"),
    ("t_start,t_end,behaviour\n0,1,HT\n2,2,CT\n", "row 2",
     "t_end=2.0 is not after t_start=2.0", "swap or correct the times"),
    ("t_start,t_end,behaviour\n2,3,HT\n0,1,CT\n", "row 2",
     "t_start=0.0 is before the previous row's t_start=2.0", "sort the rows by t_start"),
    ("t_start,t_end,behaviour\n0,1.5,HT\n1,2,CT\n", "row 2",
     "t_start=1.0 overlaps the previous segment ending at 1.5",
     "make the segments non-overlapping"),
])
def test_load_annotation_errors_full_text(tmp_path, text, field, problem, fix):
    p = write_annotation(tmp_path, text)
    with pytest.raises(ValueError, match=_exact(f"{p}: {field}: {problem}. Fix: {fix}.")):
        load_annotation(p)


def test_load_annotation_unreadable_file(tmp_path):
    p = write_annotation(tmp_path, "")
    with pytest.raises(ValueError, match="^" + re.escape(f"{p}: file: cannot read annotation "
                                                         "CSV (")):
        load_annotation(p)
    with pytest.raises(ValueError, match=re.escape(
            "Fix: fix the CSV or remove the file to use automatic segmentation.") + "$"):
        load_annotation(p)


def test_load_annotation_values_and_classes(tmp_path):
    p = write_annotation(tmp_path, "t_start,t_end,behaviour\n0,1, HT\n1,2.5,CT\n")
    seg = load_annotation(p)
    assert seg.columns.tolist() == ["t_start", "t_end", "behaviour", "method"]
    assert seg["behaviour"].tolist() == ["HT", "CT"]  # stripped
    assert seg["t_end"].dtype == float and seg["t_end"].tolist() == [1.0, 2.5]
    assert seg["method"].tolist() == ["annotation"] * 2
    with pytest.raises(ValueError, match=re.escape("use one of ['HT', 'CT']")):
        load_annotation(write_annotation(tmp_path, "t_start,t_end,behaviour\n0,1,HR\n"),
                        classes=("HT", "CT"))



# ------------------------------------------------------------------------------------------
# More tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# Hand-worked cases for the pooled agreement's degenerate tables (no frames, one frame, one
# class: NaN where a share is undefined, and no division warnings), the error texts, the
# annotation order checks, the stage's event inputs and provenance, the helpers of the
# automatic segmentation (run ids, run ranges, dip split, baseline, conflict growth) and the
# exact thresholds of the candidate masks (Section 2.1.5, 3.2.1.3): every boundary is strict
# (``>``), as documented.

def _grow(core, support, moving, yaw=None, y=None, z=None, rot=1.0, trans=1.0):
    n = len(core)
    pose = {k: np.zeros(n) if v is None else np.asarray(v, float)
            for k, v in (("yaw", yaw), ("y", y), ("z", z))}
    b = lambda v: np.asarray(v, bool)  # noqa: E731
    return A._grow_to_onset(b(core), b(support), b(moving), pose, rot, trans).tolist()


# ------------------------------------------------------------------ pHRI masks
def _hri_table_2(pos_x, pos_y=None, F_H=(0.0, 0.0), F_R=(0.0, 0.0)):
    n = len(pos_x)
    f_h = np.broadcast_to(np.asarray(F_H, float), (n, 2))
    f_r = np.broadcast_to(np.asarray(F_R, float), (n, 2))
    return pd.DataFrame({"time": np.arange(n, dtype=float), "pos_x": np.asarray(pos_x, float),
                         "pos_y": np.zeros(n) if pos_y is None else np.asarray(pos_y, float),
                         "F_H_x": f_h[:, 0], "F_H_y": f_h[:, 1],
                         "F_R_x": f_r[:, 0], "F_R_y": f_r[:, 1]})


def _hri_cfg(**kw):
    cfg = dict(CFG["hri"], smoothing_s=0.1, direction_min_speed_m_s=0.5,
               wh_speed_threshold_m_s=0.5, cd_force_threshold_N=5.0, cp_force_threshold_N=5.0,
               cp_after_peak_fraction=None, cp_window_before_stop_s=None, stop_speed_m_s=0.01)
    cfg.update(kw)
    return seg_hri(cfg)


def _masks(table, cfg, expected=("CD", "WH", "CP")):
    m = A.hri_candidate_masks(table, cfg, list(expected))
    return {k: np.flatnonzero(v).tolist() for k, v in m.items()}


@pytest.mark.parametrize("text, row, t_start, prev_end", [
    # equal starts are an overlap
    ("t_start,t_end,behaviour\n0,1,HT\n0,2,CT\n", 2, "0.0", "1.0"),
    # only the row before is compared: row 3 overlaps row 2 (ends 3.0), not row 1
    ("t_start,t_end,behaviour\n0,1,HT\n1,3,CT\n2,4,HR\n", 3, "2.0", "3.0"),
], ids=["equal_starts", "row_before_only"])
def test_load_annotation_rejects_an_overlap_with_the_previous_segment(
        tmp_path, text, row, t_start, prev_end):
    p = write_annotation(tmp_path, text)
    with pytest.raises(ValueError, match=_exact(
            f"{p}: row {row}: t_start={t_start} overlaps the previous segment ending at "
            f"{prev_end}. Fix: make the segments non-overlapping.")):
        load_annotation(p)


def test_load_annotation_close_starts(tmp_path):
    p = write_annotation(tmp_path, "t_start,t_end,behaviour\n0,0.5,HT\n0.5,0.75,CT\n")
    seg = load_annotation(p)
    assert seg[["t_start", "t_end"]].to_numpy().tolist() == [[0.0, 0.5], [0.5, 0.75]]


# ------------------------------------------------------------------ auto helpers
def test_run_ids_number_the_runs_from_the_first_sample():
    ids = A._run_ids(np.array([True, True, False, True]))
    assert ids.tolist() == [1, 1, 0, 2]


def test_run_range_per_run():
    x = np.array([0.0, 5.0, 6.0, 1.0, 3.0])
    out = A._run_range(x, np.array([True, True, True, False, True]))
    assert out.tolist() == [6.0, 6.0, 6.0, 0.0, 0.0]


def test_above_baseline_from_the_first_sample():
    # trailing 2-sample minimum (q = 0): 5, min(5, 1), min(1, 3)
    out = A._above_baseline(np.array([5.0, 1.0, 3.0]), 2, 0.0)
    assert out.tolist() == [0.0, 0.0, 2.0]


def test_split_at_dips_hand_worked():
    mask = np.ones(5, bool)
    speed = np.array([4.0, 0.5, 1.5, 3.0, 1.0])
    # peak before: 4 4 4 4 4; peak after: 4 3 3 3 1; 0.5 x min: 2 1.5 1.5 1.5 0.5
    # below (strictly): only sample 1 (sample 2 equals its limit)
    assert A._split_at_dips(mask, speed, 0.5).tolist() == [True, False, True, True, True]
    assert A._split_at_dips(mask, speed, 0.0).tolist() == [True] * 5


def test_grow_to_onset_from_a_single_core_sample():
    assert _grow([0, 1, 0, 0], [1, 1, 1, 0], [0, 0, 0, 0]) == [True, True, True, False]


def test_grow_to_onset_ends_at_the_first_motion_after_a_core_at_sample_0():
    assert _grow([1, 0, 0, 0], [1, 1, 1, 1], [0, 1, 0, 0]) == [True, False, False, False]


def test_grow_to_onset_excursion_limits_are_inclusive():
    core, sup, mov = [0, 1, 0], [1, 1, 1], [0, 0, 0]
    assert _grow(core, sup, mov, yaw=[0, 0.25, 0.5], rot=0.5) == [True] * 3
    assert _grow(core, sup, mov, yaw=[0, 0.25, 0.75], rot=0.5) == [False, True, False]
    # hypot(0.75, 1.0) = 1.25 exactly
    assert _grow(core, sup, mov, y=[0, 0, 0.75], z=[0, 1.0, 0], trans=1.25) == [True] * 3
    assert _grow(core, sup, mov, y=[0, 0, 0.75], z=[0, 1.0, 0], trans=1.2) == [
        False, True, False]


# ------------------------------------------------------------------ pHHI masks
def test_hhi_masks_missing_column_full_text():
    table = pd.DataFrame({"time": [0.0, 1.0]})
    with pytest.raises(ValueError, match=_exact(
            "torque table (pHHI segmentation): missing column(s) ['pos_x', 'pos_y', 'pos_z', "
            "'rot_x', 'F_E_y', 'F_E_z', 'F_S_y', 'F_S_z', 'tau_E_x', 'tau_S_x']; the torque "
            "stage must write them (docs/data_formats.md, 'Torque table'); available: "
            "['time']")):
        A.hhi_candidate_masks(table, TCFG.hhi, [])


def test_hhi_airborne_rest_level_over_the_closed_rest_window():
    t = np.arange(6) * 0.5
    z = np.zeros(6)
    table = pd.DataFrame({"time": t, "pos_x": [0.0, 0.1, 0.2, 0.28, 0.32, 0.5],
                          "pos_y": z, "pos_z": z, "rot_x": z, "F_E_y": z, "F_E_z": z,
                          "F_S_y": z, "F_S_z": z, "tau_E_x": z, "tau_S_x": z})
    cfg = seg_hhi(smoothing_s=0.1, rest_window_s=1.0, lift_height_m=0.2,
                  ht_speed_threshold_m_s=-1.0, restrict_to_airborne=True)
    # rest = median of the samples at t <= 1.0 s: (0, 0.1, 0.2) -> 0.1; airborne when
    # pos_x - 0.1 > 0.2; the HT threshold -1 makes HT the airborne mask itself
    ht = A.hhi_candidate_masks(table, cfg, [])["HT"]
    assert ht.tolist() == [False, False, False, False, True, True]


def test_hri_masks_missing_column_full_text():
    with pytest.raises(ValueError, match=_exact(
            "torque table (pHRI segmentation): missing column(s) ['F_R_y']; the torque stage "
            "must write them (docs/data_formats.md, 'Torque table'); available: ['time', "
            "'pos_x', 'pos_y', 'F_H_x', 'F_H_y', 'F_R_x']")):
        A.hri_candidate_masks(_hri_table_2(np.arange(3.0)).drop(columns="F_R_y"), _hri_cfg(), [])


def test_hri_masks_without_a_motion_direction_find_nothing():
    # 1 m/s everywhere (np.gradient of t), exactly the direction and WH thresholds: no
    # direction is ever defined (u = 0), so no opposition; not faster than WH either
    table = _hri_table_2(np.arange(9.0), F_H=(2.0, 2.0), F_R=(-3.0, -3.0))
    cfg = _hri_cfg(direction_min_speed_m_s=1.0, wh_speed_threshold_m_s=1.0,
                   cd_force_threshold_N=1.0, cp_force_threshold_N=1.0)
    assert _masks(table, cfg) == {"WH": [], "CD": [], "CP": []}


def test_hri_masks_lateral_opposition_with_changing_signs_is_cd():
    f_h = np.array([[0.0, 10.0]] * 4 + [[0.0, -10.0]] * 4)
    table = _hri_table_2(np.arange(8.0), F_H=f_h, F_R=-f_h)
    # along x: o_lat = min(10, 10) = 10 > 5, o_par = 0
    assert _masks(table, _hri_cfg()) == {"WH": [], "CD": list(range(8)), "CP": []}


def test_hri_masks_lateral_axis_is_u_rotated_by_plus_90_degrees():
    t = np.arange(6.0)
    table = _hri_table_2(0.6 * t, 0.8 * t, F_H=(10.0, 0.0), F_R=(0.0, -20.0))
    # u = (0.6, 0.8), n = (-0.8, 0.6): F_H.u = 6, F_R.u = -16 -> o_par = 6;
    # F_H.n = -8, F_R.n = -12 (same sign) -> o_lat = 0: a parking-type opposition
    assert _masks(table, _hri_cfg()) == {"WH": [], "CD": [], "CP": list(range(6))}


def test_hri_masks_thresholds_are_strict():
    f_h = np.array([[0.0, 5.0], [8.0, 8.0], [5.0, 0.0], [6.0, 0.0]])
    table = _hri_table_2(np.arange(4.0), F_H=f_h, F_R=-f_h)
    # o_lat = 5 = threshold: no CD; o_lat = o_par = 8: CD (ties go to CD), not CP;
    # o_par = 5 = threshold: no CP; o_par = 6: CP
    assert _masks(table, _hri_cfg()) == {"WH": [0, 2], "CD": [1], "CP": [3]}
    f_h = np.array([[3.0, 4.0], [5.0, 0.0], [6.0, 0.0], [0.0, 0.0]])
    table = _hri_table_2(np.arange(4.0), F_H=f_h, F_R=-f_h)
    # CD alone expected: hypot(3, 4) = 5 and hypot(5, 0) = 5 are not above 5
    assert _masks(table, _hri_cfg(), ("WH", "CD")) == {"WH": [0, 1, 3], "CD": [2], "CP": [2]}


def test_hri_masks_cp_from_the_first_sample_at_the_peak_speed():
    table = _hri_table_2([0, 0, 0, 0, 1, 2, 3, 4, 5], F_H=(10.0, 0.0), F_R=(-10.0, 0.0))
    # speed (central differences, dt 1 s): 0 0 0 0.5 1 1 1 1 1; the peak 1 is first
    # reached at sample 4
    cfg = _hri_cfg(direction_min_speed_m_s=0.1, cp_after_peak_fraction=1.0)
    assert _masks(table, cfg)["CP"] == [4, 5, 6, 7, 8]


def test_hri_masks_cp_window_before_the_last_fast_sample():
    f_h = np.array([[10.0, 0.0]] * 7 + [[0.0, 0.0]] * 2)
    table = _hri_table_2([0, 1, 2, 3, 4, 4.5, 4.5, 4.5, 4.5], F_H=f_h, F_R=-f_h)
    # speed 1 1 1 1 0.75 0.25 0 0 0: last sample above 0.25 is 4 (t = 4 s); window 2 s:
    # CP from t >= 2 s where the partners oppose (samples 0-6)
    cfg = _hri_cfg(direction_min_speed_m_s=0.1, cp_window_before_stop_s=2.0,
                   stop_speed_m_s=0.25)
    assert _masks(table, cfg)["CP"] == [2, 3, 4, 5, 6]


def test_hri_masks_cp_window_without_a_stop_ends_at_the_last_sample():
    table = _hri_table_2(np.arange(9.0), F_H=(10.0, 0.0), F_R=(-10.0, 0.0))
    # no sample faster than 5 m/s: the stop is the last sample (t = 8 s), window 2 s
    cfg = _hri_cfg(cp_window_before_stop_s=2.0, stop_speed_m_s=5.0)
    assert _masks(table, cfg)["CP"] == [6, 7, 8]



# ------------------------------------------------------------------------------------------
# pHHI candidate masks at their exact thresholds (Section 2.1.5; issue 14, point 6).
#
# Every threshold of ``hhi_candidate_masks`` is strict, as documented ("above", "below"):
# hand-made tables put the speed, the yaw rate, the opposition rise and the height above the
# rest level exactly on their limits (binary-exact values), with and without the airborne
# restriction.

T_2 = np.arange(6) * 0.5


STEP = np.array([0.0, 0.0, 10.0, 10.0, 10.0, 10.0])  # opposition switched on at t = 1 s


def _table_2(**cols):
    z = np.zeros(T_2.size)
    base = {c: z for c in ("pos_x", "pos_y", "pos_z", "rot_x", "F_E_y", "F_E_z", "F_S_y",
                           "F_S_z", "tau_E_x", "tau_S_x")}
    return pd.DataFrame({"time": T_2, **base, **cols})


def _cfg_3(**kw):
    # no smoothing (1 sample), baseline = running minimum (0 before the step)
    return seg_hhi(**{"smoothing_s": 0.1, "baseline_window_s": 100.0,
                      "baseline_quantile": 0.0, "restrict_to_airborne": False,
                      "conflict_reference": "trailing_quantile", **kw})


def _masks_2(table, cfg):
    return {k: np.flatnonzero(v).tolist() for k, v in hhi_candidate_masks(table, cfg, []).items()}


def test_hhi_rates_exactly_at_their_thresholds_are_not_candidates():
    # pos_y = rot_x = t: speed and yaw rate exactly 1 (central differences of a line)
    table = _table_2(pos_y=T_2.copy(), rot_x=T_2.copy(), F_E_y=STEP, F_S_y=-STEP,
                   tau_E_x=STEP, tau_S_x=-STEP)
    cfg = _cfg_3(ht_speed_threshold_m_s=1.0, hr_yaw_rate_threshold_rad_s=1.0,
               ct_max_speed_m_s=1.0, cr_max_yaw_rate_rad_s=1.0)
    # not faster than the HT/HR thresholds, not slower than the CT/CR limits
    assert _masks_2(table, cfg) == {"HT": [], "HR": [], "CT": [], "CR": []}
    cfg = _cfg_3(ht_speed_threshold_m_s=0.5, hr_yaw_rate_threshold_rad_s=0.5,
               ct_max_speed_m_s=1.5, cr_max_yaw_rate_rad_s=1.5)
    everywhere = list(range(6))
    # opposition rise 10 from t = 1 s; the object moves (1.5 m / 1.5 rad over the run):
    # a considerable movement keeps only the core samples
    assert _masks_2(table, cfg) == {"HT": everywhere, "HR": everywhere, "CT": [2, 3, 4, 5],
                                  "CR": [2, 3, 4, 5]}


def test_hhi_opposition_rise_exactly_at_its_threshold_is_no_conflict():
    table = _table_2(F_E_y=STEP, F_S_y=-STEP, tau_E_x=STEP, tau_S_x=-STEP)
    # static object, rise = min(|10|, |-10|) - 0 = 10
    on_limit = _cfg_3(ct_force_threshold_N=10.0, cr_torque_threshold_Nm=10.0)
    assert _masks_2(table, on_limit) == {"HT": [], "HR": [], "CT": [], "CR": []}
    below = _cfg_3(ct_force_threshold_N=9.0, cr_torque_threshold_Nm=9.0)
    assert _masks_2(table, below) == {"HT": [], "HR": [], "CT": [2, 3, 4, 5], "CR": [2, 3, 4, 5]}


def test_hhi_airborne_height_exactly_at_the_lift_height_is_not_airborne():
    # rest = median of pos_x at t <= 1 s: (0, 0.125, 0.25) -> 0.125; airborne when
    # pos_x - 0.125 > 0.25 (sample 3: exactly 0.25, not airborne); the HT threshold -1
    # makes HT the airborne mask itself
    table = _table_2(pos_x=np.array([0.0, 0.125, 0.25, 0.375, 0.4375, 0.75]))
    cfg = _cfg_3(restrict_to_airborne=True, rest_window_s=1.0, lift_height_m=0.25,
               ht_speed_threshold_m_s=-1.0)
    assert _masks_2(table, cfg)["HT"] == [4, 5]



# ------------------------------------------------------------------------------------------
# Episodes, config lookup and defaults of the automatic segmentation (issue 14, point 6).
#
# ``mask_to_episodes`` closes gaps shorter than ``gap_close_s`` and drops episodes shorter than
# ``min_duration_s``; both comparisons allow 1e-12 s of rounding, so a gap or a duration that
# equals its limit only up to float rounding of the sample times (0.6 - 0.4 =
# 0.19999999999999996) counts as equal, and an exact tie counts as "not shorter".

def _episodes_2(time, mask, min_duration_s=0.0, gap_close_s=0.0):
    s, e = A.mask_to_episodes(np.asarray(time, float), np.asarray(mask, bool),
                              min_duration_s, gap_close_s)
    return np.column_stack([s, e]).tolist()


def _held_conflict():
    """Static object, opposing forces and torques of 10 from t = 1 s to the end (+ dt)."""
    t = np.arange(6) * 0.5
    z = np.zeros(6)
    step = np.array([0.0, 0.0, 10.0, 10.0, 10.0, 10.0])
    table = pd.DataFrame({"time": t, "pos_x": z, "pos_y": z, "pos_z": z, "rot_x": z,
                          "F_E_y": step, "F_E_z": z, "F_S_y": -step, "F_S_z": z,
                          "tau_E_x": step, "tau_S_x": -step})
    hhi = {**CFG["hhi"], "smoothing_s": 0.1, "baseline_window_s": 100.0,
           "baseline_quantile": 0.0, "restrict_to_airborne": False,
            "conflict_reference": "trailing_quantile",
           "ct_force_threshold_N": 9.0, "cr_torque_threshold_Nm": 9.0}
    return table, seg_cfg({"hhi": hhi})  # a section passing only hhi


# ------------------------------------------------------------------ matching limits
def _ct_then_cr(force_rows, torque_rows, **kw):
    t = np.arange(10) * 0.5
    z = np.zeros(10)
    f = np.zeros(10)
    f[force_rows] = 10.0
    tq = np.zeros(10)
    tq[torque_rows] = 10.0
    table = pd.DataFrame({"time": t, "pos_x": z, "pos_y": z, "pos_z": z, "rot_x": z,
                          "F_E_y": f, "F_E_z": z, "F_S_y": -f, "F_S_z": z,
                          "tau_E_x": tq, "tau_S_x": -tq})
    hhi = {**CFG["hhi"], "smoothing_s": 0.1, "baseline_window_s": 100.0,
           "baseline_quantile": 0.0, "restrict_to_airborne": False,
            "conflict_reference": "trailing_quantile",
           "ct_force_threshold_N": 9.0, "cr_torque_threshold_Nm": 9.0,
           "min_duration_s": 0.3, "gap_close_s": 0.2, **kw}
    return A.segment_trial(table, ["CT", "CR"], seg_cfg({"hhi": hhi}), "hhi")


# ------------------------------------------------------------------ pHHI extent and dip split
def _hhi(n, dt, **cols):
    z = np.zeros(n)
    base = {c: z for c in ("pos_x", "pos_y", "pos_z", "rot_x", "F_E_y", "F_E_z", "F_S_y",
                           "F_S_z", "tau_E_x", "tau_S_x")}
    return pd.DataFrame({"time": np.arange(n) * dt, **base, **cols})


def _hhi_cfg(**kw):
    return seg_hhi(**{"smoothing_s": 0.1, "baseline_window_s": 100.0,
                      "baseline_quantile": 0.0, "restrict_to_airborne": False,
                      "conflict_reference": "trailing_quantile", **kw})


def _on(masks):
    return {k: np.flatnonzero(v).tolist() for k, v in masks.items()}


# ------------------------------------------------------------------ gaps
def test_two_episodes_with_a_short_gap_merge():
    t = np.arange(7.0)
    # [0, 2) and [3, 5): gap 1 s < 1.5 s
    assert _episodes_2(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=1.5) == [[0.0, 5.0]]
    assert _episodes_2(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=0.5) == [[0.0, 2.0], [3.0, 5.0]]


def test_each_gap_is_measured_from_the_episode_before_it():
    # [0, 1), [2, 3), [4, 5): both gaps 1 s < 1.5 s (the second is 3 s after the first end)
    assert _episodes_2(np.arange(6.0), [1, 0, 1, 0, 1, 0], gap_close_s=1.5) == [[0.0, 5.0]]


def test_a_gap_equal_to_gap_close_is_kept_up_to_rounding():
    t = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2]
    # gap 0.6 - 0.4 = 0.19999999999999996 s: equal to 0.2 s within the 1e-12 tolerance
    assert _episodes_2(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=0.2) == [[0.0, 0.4], [0.6, 1.0]]
    # an exact tie with the tolerance edge: (1 + 1e-12) - 1e-12 == 1.0, gap 1 s kept
    t = np.arange(7.0)
    assert _episodes_2(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=1.0 + 1e-12) == [
        [0.0, 2.0], [3.0, 5.0]]


# ------------------------------------------------------------------ durations
def test_a_duration_equal_to_min_duration_is_kept_up_to_rounding():
    t = [0.0, 0.1, 0.4, 0.7, 1.0]
    # [0.4, 0.7): 0.29999999999999993 s, equal to 0.3 s within the tolerance
    assert _episodes_2(t, [0, 0, 1, 0, 0], min_duration_s=0.3) == [[0.4, 0.7]]
    # exact tie with the tolerance edge: (2 + 1e-12) - 1e-12 == 2.0
    assert _episodes_2(np.arange(5.0), [0, 1, 1, 0, 0], min_duration_s=2.0 + 1e-12) == [
        [1.0, 3.0]]
    assert _episodes_2(np.arange(5.0), [0, 1, 1, 0, 0], min_duration_s=2.5) == []


# ------------------------------------------------------------------ config lookup, defaults
def test_study_cfg_accepts_the_typed_section_or_its_study_part():
    assert A._study_cfg(TCFG, "hhi") is TCFG.hhi
    assert A._study_cfg(TCFG, "hri") is TCFG.hri
    assert A._study_cfg(TCFG.hhi, "hhi") is TCFG.hhi
    assert A._study_cfg(TCFG.hri, "hri") is TCFG.hri
    with pytest.raises(TypeError, match="got SegmentationHri; .* its SegmentationHhi part"):
        A._study_cfg(TCFG.hri, "hhi")
    with pytest.raises(TypeError, match="got dict"):  # no dict: the stage takes the model
        A._study_cfg(CFG, "hhi")


def test_the_force_method_reading_a_key_the_events_rule_did_not_pass_names_it():
    """``method: events`` passes only ``hri.method`` and ``hri.events``
    (hapsal.plan.params.segmentation_keys): the force segmentation, which reads the other
    hri keys, stops naming the first one it reads instead of using some default."""
    passed = seg_cfg({"hri": {"method": "events", "events": CFG["hri"]["events"]}})
    with pytest.raises(ConfigError, match="^" + re.escape(
            "test: segmentation.hri.smoothing_s: not passed by the rule.")):
        segment_trial(_hri_table(), ["WH"], passed, "hri")


def test_detect_candidates_defaults_to_phhi():
    table, cfg = _held_conflict()
    cand = A.detect_candidates(table, [], cfg)
    assert cand.columns.tolist() == ["t_start", "t_end", "behaviour"]
    assert cand.values.tolist() == [[1.0, 3.0, "CT"], [1.0, 3.0, "CR"]]


def test_segment_trial_defaults_to_phhi():
    table, cfg = _held_conflict()
    seg = A.segment_trial(table, ["CT"], cfg)
    assert seg.values.tolist() == [[1.0, 3.0, "CT", "auto"]]
    assert seg.attrs["dropped"] == [{"t_start": 1.0, "t_end": 3.0, "behaviour": "CR",
                                     "reason": "kind_not_expected"}]
    assert seg.attrs["missing"] == []


def test_detect_candidates_names_an_unknown_study():
    table = pd.DataFrame({"time": [0.0, 1.0]})
    # the pHRI subsection passes the key check (unknown studies are checked as pHRI)
    with pytest.raises(ValueError, match="^" + re.escape(
            "study='hrx': unknown study; use 'hhi' or 'hri'") + "$"):
        A.detect_candidates(table, [], TCFG.hri, study="hrx")


def test_segment_trial_clips_an_overlap_within_the_tolerance():
    # candidates CT [1, 3) and CR [2.5, 5): CR starts 0.5 s before CT ends, within 1 s
    seg = _ct_then_cr(slice(2, 6), slice(5, 10), overlap_tolerance_s=1.0)
    assert seg.values.tolist() == [[1.0, 3.0, "CT", "auto"], [3.0, 5.0, "CR", "auto"]]


def test_segment_trial_clipped_episode_must_last_min_duration():
    # candidates CT [1, 3) and CR [2, 3): CR clipped to [3, 3) lasts 0 s < 0.3 s; the
    # longer CT alone is matched
    seg = _ct_then_cr(slice(2, 6), slice(4, 6), overlap_tolerance_s=1.0)
    assert seg.values.tolist() == [[1.0, 3.0, "CT", "auto"]]
    assert seg.attrs["missing"] == [(1, "CR")]


def test_hhi_conflict_extent_onset_level_is_strict():
    c = np.array([0.0, 1.0, 10.0, 10.0, 1.0, 0.0, 2.0, 10.0, 2.0, 0.0])
    table = _hhi(10, 0.5, F_E_y=c, F_S_y=-c, tau_E_x=c, tau_S_x=-c)
    cfg = _hhi_cfg(ct_force_threshold_N=9.0, cr_torque_threshold_Nm=9.0,
                   ct_onset_force_N=1.0, cr_onset_torque_Nm=1.0)
    # static object; opposition 1 = the onset level is not above it: the first conflict is
    # its core (2, 3) only; the second grows over the 2s around its core (6-8)
    m = _on(A.hhi_candidate_masks(table, cfg, []))
    assert m["CT"] == [2, 3, 6, 7, 8] and m["CR"] == [2, 3, 6, 7, 8]


def test_hhi_conflict_ends_at_motion_exactly_at_the_speed_limit():
    c = np.array([0.0, 0.0, 10.0, 2.0, 2.0, 2.0])
    p = np.array([0.0, 0.0, 0.0, 0.0, 0.5, 1.0])  # rate (dt 0.5 s): 0 0 0 0.5 1 1
    table = _hhi(6, 0.5, pos_y=p, rot_x=p, F_E_y=c, F_S_y=-c, tau_E_x=c, tau_S_x=-c)
    cfg = _hhi_cfg(ct_force_threshold_N=9.0, cr_torque_threshold_Nm=9.0,
                   ct_onset_force_N=1.0, cr_onset_torque_Nm=1.0,
                   ct_max_speed_m_s=0.5, cr_max_yaw_rate_rad_s=0.5,
                   ht_speed_threshold_m_s=5.0, hr_yaw_rate_threshold_rad_s=5.0)
    # core at sample 2; sample 3 moves at exactly the limit: motion, the conflict ends
    m = _on(A.hhi_candidate_masks(table, cfg, []))
    assert m["CT"] == [2] and m["CR"] == [2]


def test_hhi_dip_split_only_for_repeated_kinds():
    p = np.array([0.0, 2.0, 4.0, 4.5, 5.0, 7.0, 9.0])
    # rate (central differences, dt 1 s): 2 2 1.25 0.5 1.25 2 2; peaks 2 on both sides,
    # 0.5 x 2 = 1: sample 3 is a dip
    table = _hhi(7, 1.0, pos_y=p, rot_x=p)
    cfg = _hhi_cfg(ht_speed_threshold_m_s=0.1, hr_yaw_rate_threshold_rad_s=0.1,
                   split_dip_ratio=0.5)
    split = [0, 1, 2, 4, 5, 6]
    whole = list(range(7))
    m = _on(A.hhi_candidate_masks(table, cfg, ["HT", "HT", "HR", "HR"]))
    assert (m["HT"], m["HR"]) == (split, split)
    m = _on(A.hhi_candidate_masks(table, cfg, ["HT", "HR", "HT", "HR"]))
    assert (m["HT"], m["HR"]) == (whole, whole)
    m = _on(A.hhi_candidate_masks(table, cfg, ["HR", "HT", "HT"]))
    assert (m["HT"], m["HR"]) == (split, whole)
    m = _on(A.hhi_candidate_masks(table, cfg, ["HT", "HR", "HR"]))
    assert (m["HT"], m["HR"]) == (whole, split)



# ------------------------------------------------------------------------------------------
# Signals of the event-based pHRI parking onset (3.2.1.3; issue 14, point 6).

def _cand(*rows):
    return pd.DataFrame(list(rows), columns=["t_start", "t_end", "behaviour"])


def _matched(cand, expected, tol, **kw):
    m, _, missing = match_sequence(cand, expected, tol, **kw)
    return m[["t_start", "t_end", "behaviour"]].values.tolist(), missing


def test_match_without_candidates():
    m, dropped, missing = match_sequence(_cand(), ["HT", "CT"], 0.2)
    assert m.empty and dropped.empty and missing == [0, 1]


def test_match_default_min_duration_is_zero():
    assert _matched(_cand((0.0, 0.5, "HT")), ["HT"], 0.2) == ([[0.0, 0.5, "HT"]], [])


def test_match_counts_dominate_durations():
    # one 10 s CT alone, or a 0.1 s HT then a 0.1 s CT: two matches beat one
    cand = _cand((5.0, 15.0, "CT"), (5.5, 5.6, "HT"), (6.0, 6.1, "CT"))
    assert _matched(cand, ["HT", "CT"], 0.2) == ([[5.5, 5.6, "HT"], [6.0, 6.1, "CT"]], [])


def test_match_prefers_the_longer_candidate_at_negative_times():
    cand = _cand((-10.0, -9.5, "HT"), (-9.0, -1.0, "HT"))
    assert _matched(cand, ["HT"], 0.2) == ([[-9.0, -1.0, "HT"]], [])


def test_match_needs_a_later_start():
    # same start: the two cannot follow each other; the longer CT is kept
    cand = _cand((0.0, 1.0, "HT"), (0.0, 2.0, "CT"))
    assert _matched(cand, ["HT", "CT"], 1.0) == ([[0.0, 2.0, "CT"]], [0])
    # one candidate cannot serve two expected behaviours
    assert _matched(_cand((0.0, 1.0, "HT")), ["HT", "HT"], 2.0) == ([[0.0, 1.0, "HT"]], [1])


def test_match_abutting_episodes_without_tolerance():
    cand = _cand((0.0, 1.0, "HT"), (1.0, 2.0, "CT"))
    assert _matched(cand, ["HT", "CT"], 0.0) == ([[0.0, 1.0, "HT"], [1.0, 2.0, "CT"]], [])


def test_match_duration_tie_with_the_tolerance_edge():
    # (1 + 1e-12) - 1e-12 == 1.0: 1 s episodes last min_duration_s
    cand = _cand((0.0, 1.0, "HT"), (1.0, 2.0, "CT"))
    assert _matched(cand, ["HT", "CT"], 0.2, min_duration_s=1.0 + 1e-12) == (
        [[0.0, 1.0, "HT"], [1.0, 2.0, "CT"]], [])


def test_match_skips_a_too_short_candidate_and_takes_the_next():
    cand = _cand((0.0, 0.1, "HT"), (1.0, 2.0, "HT"))
    assert _matched(cand, ["HT"], 0.2, min_duration_s=0.5) == ([[1.0, 2.0, "HT"]], [])


def test_sample_period_needs_two_strictly_increasing_samples():
    assert A._sample_period(np.array([0.0, 0.5])) == 0.5
    msg = ("^" + re.escape("torque table column 'time': needs >= 2 strictly increasing "
                           "samples; sort the table by time and drop duplicate time stamps")
           + "$")
    for bad in ([0.0], [0.0, 0.5, 0.5], [0.0, 1.0, 0.5]):
        with pytest.raises(ValueError, match=msg):
            A._sample_period(np.array(bad))


def test_opposition_only_for_opposite_signs():
    a = np.array([0.5, 0.5, -2.0, 1.0, 0.0])
    b = np.array([0.5, -0.25, 3.0, 0.0, -1.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no division by a zero component
        assert A._opposition(a, b).tolist() == [0.0, 0.25, 2.0, 0.0, 0.0]


def test_label_samples_after_an_empty_segment_with_the_same_start():
    seg = _cand((1.0, 1.0, "CR"), (1.0, 2.0, "HT"))
    assert A.label_samples(np.array([0.5, 1.0, 1.5, 2.0]), seg).tolist() == [
        "", "HT", "HT", ""]


def test_label_samples_rejects_an_overlap_with_the_segment_before():
    seg = _cand((0.0, 1.0, "HT"), (1.0, 3.0, "CT"), (2.0, 4.0, "HR"))
    with pytest.raises(ValueError, match="^" + re.escape(
            "segments: must be sorted by t_start and non-overlapping; sort them and resolve "
            "overlaps (see load_annotation)") + "$"):
        A.label_samples(np.arange(5.0), seg)
