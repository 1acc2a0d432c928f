"""More tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).

Hand-worked cases for the pooled agreement's degenerate tables (no frames, one frame, one
class: NaN where a share is undefined, and no division warnings), the error texts, the
annotation order checks, the stage's event inputs and provenance, the helpers of the
automatic segmentation (run ids, run ranges, dip split, baseline, conflict growth) and the
exact thresholds of the candidate masks (Section 2.1.5, 3.2.1.3): every boundary is strict
(``>``), as documented.
"""

from __future__ import annotations

import logging
import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from sklearn.exceptions import UndefinedMetricWarning

import hapsal.io.readers as readers
from hapsal.segmentation import auto as A
from hapsal.segmentation.agreement import agreement, agreement_of_trials, agreement_table
from hapsal.segmentation.auto import load_annotation
from hapsal.segmentation.stage import segment_diagnostics, segment_trial_files

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]
FS = 125.0
COLS = ["class", "n_truth", "n_auto", "n_both", "recall", "precision", "accuracy", "kappa"]


def _exact(msg: str) -> str:
    return "^" + re.escape(msg) + "$"


# ------------------------------------------------------------------ pooled agreement
def _pooled(cm, labels=("HT", "pause")):
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # the guards avoid 0/0
        return agreement_table([{"labels": list(labels), "confusion": np.array(cm)}])


def test_agreement_table_of_one_frame_truth_ht_auto_pause():
    tbl = _pooled([[0, 1], [0, 0]])  # one result only
    assert tbl.columns.tolist() == COLS
    row = tbl.iloc[0]
    assert row[["class", "n_truth", "n_auto", "n_both"]].tolist() == ["HT", 1, 0, 0]
    assert row["recall"] == 0.0 and np.isnan(row["precision"])
    # one active frame, not equal: accuracy 0; p_o = 0, p_e = (0*1 + 1*0)/1 = 0: kappa 0
    assert row["accuracy"] == 0.0 and row["kappa"] == 0.0


def test_agreement_table_of_only_pause_frames_is_undefined():
    row = _pooled([[0, 0], [0, 5]]).iloc[0]
    assert row[["n_truth", "n_auto", "n_both"]].tolist() == [0, 0, 0]
    # no active frame, no HT frame, one class only (p_e = 1): all shares undefined
    assert np.isnan(row[["recall", "precision", "accuracy", "kappa"]].astype(float)).all()


def test_agreement_table_of_only_ht_frames_has_kappa_undefined():
    row = _pooled([[4, 0], [0, 0]]).iloc[0]
    assert row[["recall", "precision", "accuracy"]].tolist() == [1.0, 1.0, 1.0]
    assert np.isnan(row["kappa"])  # p_o = p_e = 1


def test_agreement_table_of_no_frames():
    row = _pooled([[0, 0], [0, 0]]).iloc[0]
    assert np.isnan(row[["recall", "precision", "accuracy", "kappa"]].astype(float)).all()


def test_agreement_table_without_classes_keeps_its_columns():
    tbl = _pooled([[3]], labels=("pause",))
    assert tbl.empty and tbl.columns.tolist() == COLS


def test_agreement_table_errors_full_text():
    with pytest.raises(ValueError, match=_exact(
            "agreement_table: no per-trial results given; segment at least one trial")):
        agreement_table([])
    a = {"labels": ["HT", "pause"], "confusion": np.zeros((2, 2), int)}
    b = {"labels": ["CT", "pause"], "confusion": np.zeros((2, 2), int)}
    with pytest.raises(ValueError, match=_exact(
            "agreement_table: trials use different class lists; use the same classes")):
        agreement_table([a, b])


def test_agreement_names_a_behaviour_outside_the_classes():
    t = np.arange(4) * 0.5
    auto = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["CR"]})
    truth = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["HT"]})
    with pytest.raises(ValueError, match=_exact(
            "agreement: segment behaviour(s) ['CR'] are not in classes=['HT', 'CT']; pass "
            "the study's behaviour classes")):
        agreement(t, auto, truth, ["HT", "CT"])


def test_agreement_of_pause_only_trial_has_no_accuracy():
    t = np.arange(4) * 0.5
    empty = pd.DataFrame(columns=["t_start", "t_end", "behaviour"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no mean of an empty selection
        warnings.simplefilter("ignore", UndefinedMetricWarning)  # kappa of one class
        r = agreement(t, empty, empty, ["HT"])
    assert np.isnan(r["accuracy"]) and r["n_frames"] == 4
    assert r["confusion"].tolist() == [[0, 0], [0, 4]]


def test_agreement_of_trials_with_one_class(caplog):
    t = np.arange(4) * 0.5
    seg = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["HT"]})
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.agreement"):
        tbl = agreement_of_trials([(t, seg, seg, "a.csv")], ["HT"])
    assert tbl["class"].tolist() == ["HT"] and tbl["accuracy"].tolist() == [1.0]
    # 4 frames, HT 2 / pause 2 in both: p_o = 1, p_e = (2*2 + 2*2)/16 = 1/2, kappa 1
    assert [r.getMessage() for r in caplog.records if r.name.endswith("agreement")] == [
        "agreement: 1 trial(s), 4 frame(s), pooled accuracy 1.0000, kappa 1.0000"]


# ------------------------------------------------------------------ annotation order checks
def _ann(tmp_path, text):
    p = tmp_path / "T01.annotation.csv"
    p.write_text(text)
    return p


def test_load_annotation_equal_starts_are_an_overlap(tmp_path):
    p = _ann(tmp_path, "t_start,t_end,behaviour\n0,1,HT\n0,2,CT\n")
    with pytest.raises(ValueError, match=_exact(
            f"{p}: row 2: t_start=0.0 overlaps the previous segment ending at 1.0. Fix: make "
            "the segments non-overlapping.")):
        load_annotation(p)


def test_load_annotation_overlap_with_the_row_before_only(tmp_path):
    p = _ann(tmp_path, "t_start,t_end,behaviour\n0,1,HT\n1,3,CT\n2,4,HR\n")
    with pytest.raises(ValueError, match=_exact(
            f"{p}: row 3: t_start=2.0 overlaps the previous segment ending at 3.0. Fix: make "
            "the segments non-overlapping.")):
        load_annotation(p)


def test_load_annotation_close_starts(tmp_path):
    seg = load_annotation(_ann(tmp_path, "t_start,t_end,behaviour\n0,0.5,HT\n0.5,0.75,CT\n"))
    assert seg[["t_start", "t_end"]].to_numpy().tolist() == [[0.0, 0.5], [0.5, 0.75]]


# ------------------------------------------------------------------ stage
def test_segment_trial_files_annotation_columns(tmp_path):
    ann = _ann(tmp_path, "t_start,t_end,behaviour\n0.0,1.0,WH\n")
    seg, _ = segment_trial_files("hri", CFG, "t.parquet", {"scenario": "TS1"}, ann)
    assert seg.columns.tolist() == ["t_start", "t_end", "behaviour", "method"]


def test_segment_diagnostics_lists_dropped_candidates_as_python_values():
    seg = pd.DataFrame({"t_start": [0.0], "t_end": [1.0], "behaviour": ["HT"],
                        "method": ["auto"]})
    seg.attrs["dropped"] = [{"t_start": np.float64(1.5), "t_end": np.float64(2.0),
                             "behaviour": "CT", "reason": "surplus_or_order"}]
    d = segment_diagnostics(seg)
    assert d == {"method": "auto", "segments_found": 1,
                 "dropped": [{"t_start": 1.5, "t_end": 2.0, "behaviour": "CT",
                              "reason": "surplus_or_order"}]}
    assert type(d["dropped"][0]["t_start"]) is float


def _events_files(monkeypatch, tmp_path, events):
    t = np.arange(0.0, 4.0, 1 / FS)
    z = np.zeros_like(t)
    torque = tmp_path / "T01_torque.parquet"
    pd.DataFrame({"time": t, "pos_x": 0.35 + z, "pos_y": z, "F_H_x": z, "F_H_y": z,
                  "F_R_x": z, "F_R_y": z}).to_parquet(torque)
    meta = {"study": "hri", "scenario": "TS3", "trial": "T05", "events": events}
    raw = pd.DataFrame({"time": t, "ctrl_mode": (t >= 0.8).astype(float)})
    monkeypatch.setattr(readers, "read_sidecar", lambda path, defaults=None: meta)
    monkeypatch.setattr(readers, "read_table", lambda path: raw)
    return torque


def test_segment_trial_files_events_from_the_ctrl_mode_log(monkeypatch, tmp_path, caplog):
    events = {"start_s": 0.0, "target_switch_s": None, "target_reached_s": None,
              "parked_s": 4.0}
    torque = _events_files(monkeypatch, tmp_path, events)
    raw_path = tmp_path / "raw" / "T01.parquet"
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.stage"):
        seg, inputs = segment_trial_files("hri", CFG, torque, {"scenario": "TS3"},
                                          raw_path=raw_path)
    # the log turns proactive at 0.8 s: follower lead-in WH, then the expected CD
    assert seg["behaviour"].tolist() == ["WH", "CD"]
    np.testing.assert_allclose(seg[["t_start", "t_end"]].to_numpy(), [[0.0, 0.8], [0.8, 4.0]])
    assert inputs == [torque, str(raw_path.with_suffix(".json")), str(raw_path)]
    # the sidecar's trial name (not the file stem) names the trial in the log
    msgs = [r.getMessage() for r in caplog.records if r.name == "hapsal.segmentation.stage"]
    assert msgs[0] == (
        "segment: events of T05: start_s=0.000(logged) robot_proactive_s=[0.800](ctrl_mode) "
        "robot_follower_s=[](ctrl_mode) target_switch_s=none(none) "
        "target_reached_s=none(none) parked_s=4.000(logged)")


def test_segment_trial_files_event_errors_name_the_sidecar(monkeypatch, tmp_path):
    events = {"start_s": 0.0, "robot_proactive_s": [0.0], "robot_follower_s": [],
              "target_switch_s": None, "target_reached_s": None, "parked_s": 9.0}
    torque = _events_files(monkeypatch, tmp_path, events)
    raw_path = tmp_path / "raw" / "T01.parquet"
    spath = raw_path.with_suffix(".json")
    with pytest.raises(ValueError, match="^" + re.escape(f"{spath}: events.parked_s: 9.0 s ")):
        segment_trial_files("hri", CFG, torque, {"scenario": "TS3"}, raw_path=raw_path)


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


def _grow(core, support, moving, yaw=None, y=None, z=None, rot=1.0, trans=1.0):
    n = len(core)
    pose = {k: np.zeros(n) if v is None else np.asarray(v, float)
            for k, v in (("yaw", yaw), ("y", y), ("z", z))}
    b = lambda v: np.asarray(v, bool)  # noqa: E731
    return A._grow_to_onset(b(core), b(support), b(moving), pose, rot, trans).tolist()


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
        A.hhi_candidate_masks(table, CFG["hhi"], [])


def test_hhi_airborne_rest_level_over_the_closed_rest_window():
    t = np.arange(6) * 0.5
    z = np.zeros(6)
    table = pd.DataFrame({"time": t, "pos_x": [0.0, 0.1, 0.2, 0.28, 0.32, 0.5],
                          "pos_y": z, "pos_z": z, "rot_x": z, "F_E_y": z, "F_E_z": z,
                          "F_S_y": z, "F_S_z": z, "tau_E_x": z, "tau_S_x": z})
    cfg = dict(CFG["hhi"], smoothing_s=0.1, rest_window_s=1.0, lift_height_m=0.2,
               ht_speed_threshold_m_s=-1.0, restrict_to_airborne=True)
    # rest = median of the samples at t <= 1.0 s: (0, 0.1, 0.2) -> 0.1; airborne when
    # pos_x - 0.1 > 0.2; the HT threshold -1 makes HT the airborne mask itself
    ht = A.hhi_candidate_masks(table, cfg, [])["HT"]
    assert ht.tolist() == [False, False, False, False, True, True]


# ------------------------------------------------------------------ pHRI masks
def _hri_table(pos_x, pos_y=None, F_H=(0.0, 0.0), F_R=(0.0, 0.0)):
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
    return cfg


def _masks(table, cfg, expected=("CD", "WH", "CP")):
    m = A.hri_candidate_masks(table, cfg, list(expected))
    return {k: np.flatnonzero(v).tolist() for k, v in m.items()}


def test_hri_masks_missing_column_full_text():
    with pytest.raises(ValueError, match=_exact(
            "torque table (pHRI segmentation): missing column(s) ['F_R_y']; the torque stage "
            "must write them (docs/data_formats.md, 'Torque table'); available: ['time', "
            "'pos_x', 'pos_y', 'F_H_x', 'F_H_y', 'F_R_x']")):
        A.hri_candidate_masks(_hri_table(np.arange(3.0)).drop(columns="F_R_y"), _hri_cfg(), [])


def test_hri_masks_without_a_motion_direction_find_nothing():
    # 1 m/s everywhere (np.gradient of t), exactly the direction and WH thresholds: no
    # direction is ever defined (u = 0), so no opposition; not faster than WH either
    table = _hri_table(np.arange(9.0), F_H=(2.0, 2.0), F_R=(-3.0, -3.0))
    cfg = _hri_cfg(direction_min_speed_m_s=1.0, wh_speed_threshold_m_s=1.0,
                   cd_force_threshold_N=1.0, cp_force_threshold_N=1.0)
    assert _masks(table, cfg) == {"WH": [], "CD": [], "CP": []}


def test_hri_masks_lateral_opposition_with_changing_signs_is_cd():
    f_h = np.array([[0.0, 10.0]] * 4 + [[0.0, -10.0]] * 4)
    table = _hri_table(np.arange(8.0), F_H=f_h, F_R=-f_h)
    # along x: o_lat = min(10, 10) = 10 > 5, o_par = 0
    assert _masks(table, _hri_cfg()) == {"WH": [], "CD": list(range(8)), "CP": []}


def test_hri_masks_lateral_axis_is_u_rotated_by_plus_90_degrees():
    t = np.arange(6.0)
    table = _hri_table(0.6 * t, 0.8 * t, F_H=(10.0, 0.0), F_R=(0.0, -20.0))
    # u = (0.6, 0.8), n = (-0.8, 0.6): F_H.u = 6, F_R.u = -16 -> o_par = 6;
    # F_H.n = -8, F_R.n = -12 (same sign) -> o_lat = 0: a parking-type opposition
    assert _masks(table, _hri_cfg()) == {"WH": [], "CD": [], "CP": list(range(6))}


def test_hri_masks_thresholds_are_strict():
    f_h = np.array([[0.0, 5.0], [8.0, 8.0], [5.0, 0.0], [6.0, 0.0]])
    table = _hri_table(np.arange(4.0), F_H=f_h, F_R=-f_h)
    # o_lat = 5 = threshold: no CD; o_lat = o_par = 8: CD (ties go to CD), not CP;
    # o_par = 5 = threshold: no CP; o_par = 6: CP
    assert _masks(table, _hri_cfg()) == {"WH": [0, 2], "CD": [1], "CP": [3]}
    f_h = np.array([[3.0, 4.0], [5.0, 0.0], [6.0, 0.0], [0.0, 0.0]])
    table = _hri_table(np.arange(4.0), F_H=f_h, F_R=-f_h)
    # CD alone expected: hypot(3, 4) = 5 and hypot(5, 0) = 5 are not above 5
    assert _masks(table, _hri_cfg(), ("WH", "CD")) == {"WH": [0, 1, 3], "CD": [2], "CP": [2]}


def test_hri_masks_cp_from_the_first_sample_at_the_peak_speed():
    table = _hri_table([0, 0, 0, 0, 1, 2, 3, 4, 5], F_H=(10.0, 0.0), F_R=(-10.0, 0.0))
    # speed (central differences, dt 1 s): 0 0 0 0.5 1 1 1 1 1; the peak 1 is first
    # reached at sample 4
    cfg = _hri_cfg(direction_min_speed_m_s=0.1, cp_after_peak_fraction=1.0)
    assert _masks(table, cfg)["CP"] == [4, 5, 6, 7, 8]


def test_hri_masks_cp_window_before_the_last_fast_sample():
    f_h = np.array([[10.0, 0.0]] * 7 + [[0.0, 0.0]] * 2)
    table = _hri_table([0, 1, 2, 3, 4, 4.5, 4.5, 4.5, 4.5], F_H=f_h, F_R=-f_h)
    # speed 1 1 1 1 0.75 0.25 0 0 0: last sample above 0.25 is 4 (t = 4 s); window 2 s:
    # CP from t >= 2 s where the partners oppose (samples 0-6)
    cfg = _hri_cfg(direction_min_speed_m_s=0.1, cp_window_before_stop_s=2.0,
                   stop_speed_m_s=0.25)
    assert _masks(table, cfg)["CP"] == [2, 3, 4, 5, 6]


def test_hri_masks_cp_window_without_a_stop_ends_at_the_last_sample():
    table = _hri_table(np.arange(9.0), F_H=(10.0, 0.0), F_R=(-10.0, 0.0))
    # no sample faster than 5 m/s: the stop is the last sample (t = 8 s), window 2 s
    cfg = _hri_cfg(cp_window_before_stop_s=2.0, stop_speed_m_s=5.0)
    assert _masks(table, cfg)["CP"] == [6, 7, 8]
