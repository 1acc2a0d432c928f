"""Event-based pHRI segmentation (Sections 3.2.1.2-3.2.1.3): the reference point of the
parking-conflict onset and the clean-up of the segment rows.

**Reference point.** ``segment_trial_events`` decides which partner's target is nearer, and
the target line ``u``, from ``Q_START`` of eq. 3.2 as the controller that produced the
recording reads it (``q_start``, :func:`hapsal.segmentation.hri_events.apf_q_start`):
``"trial_start"`` (the default, Section 3.1.3) = the object position at the start message,
``"estimate"`` = at the start of the robot's proactive interval. The trial below has a
follower lead-in during which the object moves from (1.0, 0) to (0, 0), so the two readings
disagree about who is nearer:

* ``estimate``, ``Q_START = (0, 0)``: robot target R = (0.525, 0) at 0.525 m, human target
  H = (0.8, 0) at 0.8 m -> the robot is nearer, ``u = +x``, the onset is the robot's parking:
  the lowest human push between the speed peak and the object's coming to rest, which the
  human force's V-shaped dip puts at t = 4.5 s;
* ``trial_start``, ``Q_START = (1.0, 0)``: H at 0.2 m is nearer, ``u = -x``, and the CP-role
  opposition ``min(-F_R.x, F_H.x) = 5 N`` is constant, so no parking conflict is found at all
  (the unit stays WH and its CP is reported missing).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from io_data import io_section, typed_io
from recorded_data import hapsal, recorded_hri_subject
from segmentation_data import fake_readers, seg_cfg, seg_events

from hapsal.config import ConfigError
from hapsal.io.schema import HapsalInputError
from hapsal.segmentation import hri_events as H
from hapsal.segmentation.agreement import agreement
from hapsal.segmentation.auto import expected_sequence
from hapsal.segmentation.hri_events import (
    TrialEvents,
    _merge,
    _signals,
    describe_events,
    hri_method,
    load_event_inputs,
)

DT = 0.01
TIME = np.arange(800) * DT                         # 8 s
R_TARGET, H_TARGET = [0.525, 0.0], [0.8, 0.0]


def _trial() -> tuple[pd.DataFrame, dict]:
    t = TIME
    tau = np.clip(t - 2.0, 0.0, 3.5)
    # follower lead-in: (1, 0) -> (0, 0) at -0.5 m/s; proactive from 2 s: a bell-shaped
    # speed 0.3 sin^2(pi tau / 3.5) (peak at 3.75 s), at rest from 5.5 s at x = 0.525 m
    x = np.where(t < 2.0, 1.0 - 0.5 * t,
                 0.3 * (tau / 2 - 3.5 / (4 * np.pi) * np.sin(2 * np.pi * tau / 3.5)))
    f_h = 10.0 + 8.0 * np.abs(t - 4.5)              # human push along +x, lowest at 4.5 s
    table = pd.DataFrame({"time": t, "pos_x": x, "pos_y": 0.0, "F_H_x": f_h, "F_H_y": 0.0,
                          "F_R_x": -5.0, "F_R_y": 0.0})
    meta = {"scenario": "TS5", "robot_target": "B", "human_targets": ["A", "A"],
            "geometry": {"targets": {"B": R_TARGET, "A": H_TARGET}},
            "events": {"start_s": 0.0, "robot_proactive_s": [2.0], "robot_follower_s": [],
                       "target_switch_s": None, "parked_s": 8.0}}
    return table, meta


CFG = seg_events({"reaction_s": 0.35, "smoothing_s": 0.2})


def test_parking_onset_is_found_from_the_position_where_the_robot_turned_proactive():
    table, meta = _trial()
    assert table.loc[200, ["pos_x", "pos_y"]].tolist() == [0.0, 0.0]  # Q_START at 2 s
    seg = H.segment_trial_events(table, meta, CFG, q_start="estimate")
    assert seg["behaviour"].tolist() == ["WH", "CP"]
    assert seg["t_start"].tolist()[0] == 0.0 and seg["t_end"].tolist()[-1] == 8.0
    assert seg.loc[1, "t_start"] == pytest.approx(4.5, abs=1e-9)
    assert seg.attrs["missing"] == []


def test_trial_start_reading_measures_from_the_first_position_and_finds_no_conflict():
    table, meta = _trial()
    assert table.loc[0, ["pos_x", "pos_y"]].tolist() == [1.0, 0.0]  # Q_START at start_s
    seg = H.segment_trial_events(table, meta, CFG, q_start="trial_start")
    # from (1, 0) the human (0.2 m) is nearer than the robot (0.475 m): u = -x, the
    # opposition is a constant 5 N -> no rise, the unit stays WH, its CP is missing
    assert seg.values.tolist() == [[0.0, 8.0, "WH", "events"]]
    assert seg.attrs["missing"] == [(1, "CP")]


def test_default_q_start_is_the_controllers_default_trial_start():
    from hapsal.hri.controller import ControllerParams

    assert H.Q_START_DEFAULT == ControllerParams.__dataclass_fields__["q_start"].default
    assert H.Q_START_DEFAULT == "trial_start"
    table, meta = _trial()
    seg = H.segment_trial_events(table, meta, CFG)
    assert seg["behaviour"].tolist() == ["WH"]  # as the trial_start reading above


@pytest.mark.parametrize("q_start", ["trial_start", "estimate"])
def test_segment_trial_events_passes_q_start_of_each_proactive_interval(monkeypatch, q_start):
    table, meta = _trial()
    meta["events"].update(robot_proactive_s=[2.0, 6.0], robot_follower_s=[5.0])
    seen = []

    def spy(sig, q0, robot_xy, human_xy, i0, i1, min_part):
        seen.append((q0.tolist(), robot_xy.tolist(), human_xy.tolist(), i0, i1))
        return None

    monkeypatch.setattr(H, "wh_cp_onset", spy)
    H.segment_trial_events(table, meta, CFG, q_start=q_start)
    x6 = float(table.loc[600, "pos_x"])  # object position when the robot turned proactive again
    assert x6 == pytest.approx(0.525, abs=1e-9)
    q2, q6 = ([1.0, 0.0], [1.0, 0.0]) if q_start == "trial_start" else ([0.0, 0.0], [x6, 0.0])
    assert seen == [(q2, R_TARGET, H_TARGET, 200, 500), (q6, R_TARGET, H_TARGET, 600, 800)]


def test_apf_q_start_takes_the_sample_at_or_after_the_event_time():
    time = np.array([0.0, 0.1, 0.2, 0.3])
    pos = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 1.0], [3.0, 1.5]])
    ev = H.TrialEvents(start_s=0.1, proactive_s=(0.15,), follower_s=(), switch_s=None,
                       reached_s=None, parked_s=0.3)
    assert H.apf_q_start(time, pos, ev, 0.15, "trial_start").tolist() == [1.0, 0.5]
    assert H.apf_q_start(time, pos, ev, 0.15, "estimate").tolist() == [2.0, 1.0]
    assert H.apf_q_start(time, pos, ev, 0.9, "estimate").tolist() == [3.0, 1.5]  # clipped


def test_unknown_q_start_is_an_error_naming_the_config_key():
    table, meta = _trial()
    with pytest.raises(ValueError, match=r"q_start 'start'.*twin_hri\.controller\.q_start"):
        H.segment_trial_events(table, meta, CFG, q_start="start")


@pytest.mark.parametrize("q0, nearer", [((0.0, 0.0), "robot"), ((1.0, 0.0), "human")])
def test_wh_cp_onset_measures_distances_and_direction_from_q0(q0, nearer):
    table, _ = _trial()
    sig = H._signals(table, TIME, table[["pos_x", "pos_y"]].to_numpy(), 20)
    i_cp = H.wh_cp_onset(sig, np.asarray(q0), np.asarray(R_TARGET), np.asarray(H_TARGET),
                         200, 800, 20)
    if nearer == "robot":
        assert i_cp == 450  # the human push's lowest point, 4.5 s
    else:  # u = -x: the opposition min(-F_R.u... ) = 5 N never rises: no conflict
        assert i_cp is None


def test_merge_drops_empty_rows_before_joining_touching_rows_of_one_behaviour():
    # an empty CP row (onset at the interval's end) between two WH rows must not keep them
    # apart: drop first, then merge -> one WH segment
    rows = [(0.0, 1.0, "WH"), (1.0, 1.0, "CP"), (1.0, 2.0, "WH"), (2.0, 3.0, "CP"),
            (3.0, 3.0, "WH"), (3.0, 4.0, "CP")]
    seg = H._merge(rows)
    assert seg.values.tolist() == [[0.0, 2.0, "WH", "events"], [2.0, 4.0, "CP", "events"]]



# ------------------------------------------------------------------------------------------
# Event-based pHRI segmentation (hapsal.segmentation.hri_events; 3.2.1.2, 3.2.1.3, Table 3.1).
#
# Hand-made trials follow the Table 3.1 patterns with known events: the event-marked
# boundaries must sit exactly at the event (plus the reaction time after a screen switch), to
# one sample; the WH -> CP boundary, which no event marks, within ``TOL_CP`` of the time the
# hand-made forces/motion change. A twin trial checks the same against the twin's own events.

ROOT = Path(__file__).resolve().parents[2]


SEG_CFG = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())


CFG_2 = SEG_CFG["segmentation"]
TCFG_2 = seg_cfg(CFG_2)


REACT = CFG_2["hri"]["events"]["reaction_s"]


FS = 125.0


DT_2 = 1.0 / FS


MASS = 2.5


#: tolerance of the WH -> CP boundary on hand-made trials: one smoothing window (0.2 s)
TOL_CP = 0.2


START = np.array([0.35, 0.0])


TARGETS = {"A": [0.74, 0.13], "B": [0.65, 0.10], "C": [0.53, 0.06],
           "D": [0.74, -0.13], "E": [0.65, -0.10], "F": [0.53, -0.06]}


def _unit(a, b):
    d = np.asarray(TARGETS[b], float) - np.asarray(a, float)
    return d / np.linalg.norm(d)


def _ramp(t, t0, t1):
    return np.clip((t - t0) / (t1 - t0), 0.0, 1.0)


def _trial_2(scenario, duration, speed_u, f_h_u, u, lateral=None, events=None, seed=0,
           extra_meta=None):
    """Torque table + sidecar of a hand-made trial along direction ``u`` (from START).

    ``speed_u(t)``, ``f_h_u(t)``: object speed and human force along ``u``; ``lateral(t)``:
    opposing lateral forces (CD). The robot is a velocity source: ``F_R = m a - F_H``."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, DT_2)
    v = speed_u(t)
    s = np.cumsum(v) * DT_2
    pos = START + s[:, None] * u[None, :]
    acc = np.gradient(v, t)
    n_vec = np.array([-u[1], u[0]])
    f_h = f_h_u(t)[:, None] * u[None, :]
    if lateral is not None:
        f_h = f_h + lateral(t)[:, None] * n_vec[None, :]
    f_r = MASS * acc[:, None] * u[None, :] - f_h
    f_h = f_h + rng.normal(0, 0.2, f_h.shape)
    f_r = f_r + rng.normal(0, 0.2, f_r.shape)
    table = pd.DataFrame({"time": t, "pos_x": pos[:, 0], "pos_y": pos[:, 1],
                          "F_H_x": f_h[:, 0], "F_H_y": f_h[:, 1],
                          "F_R_x": f_r[:, 0], "F_R_y": f_r[:, 1]})
    robot, h0, h1 = H.TABLE_3_1[scenario]
    ev = {"start_s": 0.0, "robot_proactive_s": [0.0], "robot_follower_s": [],
          "target_switch_s": None, "target_reached_s": None, "parked_s": float(t[-1] + DT_2)}
    ev.update(events or {})
    meta = {"study": "hri", "scenario": scenario, "trial": "T01", "robot_target": robot,
            "human_targets": [h0, h1], "geometry": {"start": START.tolist(),
                                                    "targets": TARGETS},
            "events": ev, **(extra_meta or {})}
    return table, meta


def _still_then_move(t0=0.3, t1=1.0, v=0.15):
    return lambda t: v * _ramp(t, t0, t1)


def _boundaries(seg):
    return list(zip(seg["behaviour"], seg["t_start"].round(6), strict=True))


def _human_nearer_forces(t_cp):
    """Human pushes 5 N, then from t_cp holds back (ramp to -8 N over 0.3 s)."""
    return lambda t: 5.0 * _ramp(t, 0.3, 0.6) - 13.0 * _ramp(t, t_cp, t_cp + 0.3)


def _human_nearer_speed(t_cp):
    return lambda t: 0.2 * _ramp(t, 0.3, 0.9) - 0.2 * _ramp(t, t_cp + 0.1, t_cp + 0.8)


def _robot_nearer(t_park):
    """Human pushes 4 N and the object cruises at 0.2 m/s; from t_park the robot parks: the
    object decelerates to rest over 0.6 s while the human pushes on, up to 10 N."""
    def speed(t):
        return 0.2 * _ramp(t, 0.3, 1.0) - 0.2 * _ramp(t, t_park, t_park + 0.6)

    def force(t):
        return 4.0 * _ramp(t, 0.3, 0.6) + 6.0 * _ramp(t, t_park, t_park + 0.6)

    return speed, force


# --------------------------------------------------------------------------- twin trials
def _twin_trial(scenario, seed):
    from hapsal.config_models import typed
    from hapsal.torque.summation import torque_table
    from hapsal.twin import hri as twin

    cfg = typed("twin_hri", yaml.safe_load((ROOT / "config/sections/twin_hri.yaml")
                                           .read_text())["twin_hri"])
    subj = twin.draw_subject(cfg, seed)
    tr = twin.simulate_training_trial(cfg, subj, scenario, "T01", "RTX", seed)
    table = torque_table(tr.data, tr.meta["sensors"], ("H", "R"))
    ctrl = (tr.data["time"].to_numpy(), tr.data["ctrl_mode"].to_numpy())
    return table, tr.meta, tr.truth, ctrl


# --------------------------------------------------------------------------- command line
def _write_raw(tmp_path, table, meta, name="T01"):
    """A raw-trial stand-in (the segmenter reads only the sidecar and ctrl_mode) + torque."""
    raw = tmp_path / "raw"
    tq = tmp_path / "torque"
    raw.mkdir(exist_ok=True)
    tq.mkdir(exist_ok=True)
    side = {**meta, "sample_rate_hz": FS, "units": {},
            "sensors": {p: {"position_m": [0, 0, 0],
                            "rotation_sensor_to_object": np.eye(3).tolist()} for p in "HR"}}
    (raw / f"{name}.json").write_text(json.dumps(side))
    pd.DataFrame({"time": table["time"], "ctrl_mode": 1}).to_parquet(raw / f"{name}.parquet")
    table.to_parquet(tq / f"{name}.parquet")
    (tq / f"{name}.json").write_text(json.dumps({"scenario": meta["scenario"],
                                                  "trial": name, "study": "hri"}))
    return raw / f"{name}.parquet", tq / f"{name}.parquet"


# --------------------------------------------------------------------------- pieces
def test_behaviour_units_group_the_parking_conflict_with_its_approach():
    assert H.behaviour_units(["CD", "WH", "CP"]) == [("CD",), ("WH", "CP")]
    assert H.behaviour_units(["WH", "CD"]) == [("WH",), ("CD",)]
    assert H.behaviour_units(["WH", "CP"]) == [("WH", "CP")]
    assert H.behaviour_units(["CD", "WH"]) == [("CD",), ("WH",)]
    # every Table 3.1 scenario: two units exactly when the human's target changes
    for sc, (_, h0, h1) in H.TABLE_3_1.items():
        assert len(H.behaviour_units(expected_sequence("hri", sc))) == (2 if h0 != h1 else 1)


def test_mode_switches_from_the_robot_log():
    t = np.arange(10) * 0.1
    pro, fol = H.mode_switches(t, np.array([0, 0, 1, 1, 1, 0, 0, 1, 1, 1]))
    assert pro == pytest.approx([0.2, 0.7]) and fol == pytest.approx([0.5])
    pro, fol = H.mode_switches(t, np.ones(10))
    assert pro == [0.0] and fol == []


def test_target_reached_is_the_start_of_the_final_stay():
    t = np.arange(6) * 0.5
    pos = np.array([[0, 0], [0.9, 0], [1.0, 0], [0.5, 0], [0.99, 0], [1.01, 0]], float)
    assert H.target_reached_time(t, pos, [1.0, 0.0], 0.02) == pytest.approx(2.0)
    assert H.target_reached_time(t, pos[:4], [1.0, 0.0], 0.02) is None


def test_robot_intervals_follow_the_mode_switches():
    ev = H.TrialEvents(0.0, (0.5, 3.0), (2.0,), None, None, 4.0)
    assert H.robot_intervals(ev) == [(0.0, 0.5, False), (0.5, 2.0, True), (2.0, 3.0, False),
                                     (3.0, 4.0, True)]


def test_cp_split_and_onsets_on_a_hand_worked_step():
    # s: -2 for 10 samples, then a ramp over 4 samples, then +6 for 10 samples
    s = np.r_[np.full(10, -2.0), [0.0, 2.0, 4.0, 5.0], np.full(10, 6.0)]
    split, level = H.cp_split(s, 0, s.size, 2)
    assert 11 <= split <= 13 and level < 0
    assert H.rise_onset(s, 0, split, level) == 10  # first sample above the WH level
    assert H.cp_split(-s, 0, s.size, 2) is None  # a falling opposition is no conflict


def test_robot_parking_onset_on_a_hand_worked_case():
    # speed peaks at sample 5, then the object slows to rest at sample 15
    v = np.r_[np.linspace(0, 1, 6), np.linspace(0.9, 0.0, 10), np.zeros(9)]
    push = np.r_[np.full(6, 5.0), [4.0, 3.0, 2.0, 3.0, 4.0], np.linspace(5, 9, 14)]
    # the human eases off until sample 8: from there the object slows although it pushes
    assert H.robot_parking_onset(v, push, 0, v.size, 2) == 8
    # a human who never eases: the robot's parking starts at the speed peak
    assert H.robot_parking_onset(v, np.linspace(4, 9, v.size), 0, v.size, 2) == 5
    assert H.robot_parking_onset(v[:6], push[:6], 0, 6, 2) is None  # it never slows


# --------------------------------------------------------------------------- Table 3.1
def test_wh_only_spans_the_trial():
    table, meta = _trial_2("TS1", 4.0, _still_then_move(), lambda t: 3.0 * _ramp(t, 0.3, 0.6),
                         _unit(START, "B"))
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("WH", 0.0)]
    assert seg["t_end"].iloc[-1] == pytest.approx(4.0, abs=DT_2)
    assert list(seg["method"]) == ["events"]


def test_cd_only_spans_the_trial():
    table, meta = _trial_2("TS3", 4.0, lambda t: 0 * t, lambda t: 0 * t, _unit(START, "B"),
                         lateral=lambda t: -6.0 * _ramp(t, 0.3, 0.8))
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("CD", 0.0)]


def test_wh_then_cd_splits_at_the_switch_plus_reaction():
    table, meta = _trial_2("TS9", 5.0, _still_then_move(), lambda t: 3.0 * _ramp(t, 0.3, 0.6),
                         _unit(START, "B"), events={"target_switch_s": 1.2})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert [b for b, _ in _boundaries(seg)] == ["WH", "CD"]
    assert seg["t_start"].iloc[1] == pytest.approx(1.2 + REACT, abs=1e-9)


def test_cd_then_wh_splits_at_the_switch_plus_reaction():
    table, meta = _trial_2("TS15", 5.0, _still_then_move(), lambda t: 3.0 * _ramp(t, 0.3, 0.6),
                         _unit(START, "E"), events={"target_switch_s": 1.0})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("CD", 0.0), ("WH", round(1.0 + REACT, 6))]


def test_wh_cp_human_nearer_cp_starts_when_the_human_holds_back():
    # TS6: robot B, human C (nearer on the same line); the human starts parking at 1.5 s
    table, meta = _trial_2("TS6", 5.0, _human_nearer_speed(1.5), _human_nearer_forces(1.5),
                         _unit(START, "B"))
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert [b for b, _ in _boundaries(seg)] == ["WH", "CP"]
    assert seg["t_start"].iloc[1] == pytest.approx(1.5, abs=TOL_CP)
    assert seg["t_end"].iloc[-1] == pytest.approx(5.0, abs=DT_2)


def test_wh_cp_robot_nearer_cp_starts_when_the_object_slows_against_the_push():
    # TS5: robot B, human A (farther); a leading human (robot force mirrors it) is harmony
    speed, force = _robot_nearer(2.0)
    table, meta = _trial_2("TS5", 5.0, speed, force, _unit(START, "A"))
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert [b for b, _ in _boundaries(seg)] == ["WH", "CP"]
    assert seg["t_start"].iloc[1] == pytest.approx(2.0, abs=TOL_CP)


def test_cd_wh_cp_events_then_forces():
    # TS11: robot E, human B -> D. CD (lateral opposition) until the switch at 1.0 s + the
    # reaction, then along the E/D line: the robot (E, nearer) parks at 2.4 s.
    speed, force = _robot_nearer(2.4)
    table, meta = _trial_2("TS11", 5.0, speed, force, _unit(START, "D"),
                         lateral=lambda t: 6.0 * (_ramp(t, 0.2, 0.5) - _ramp(t, 1.1, 1.4)),
                         events={"target_switch_s": 1.0})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert [b for b, _ in _boundaries(seg)] == ["CD", "WH", "CP"]
    assert seg["t_start"].iloc[1] == pytest.approx(1.0 + REACT, abs=1e-9)
    assert seg["t_start"].iloc[2] == pytest.approx(2.4, abs=TOL_CP)


def test_follower_lead_in_is_harmony():
    # new training flow: follower until the target estimate at 0.6 s, then proactive (CD)
    table, meta = _trial_2("TS3", 4.0, lambda t: 0 * t, lambda t: 0 * t, _unit(START, "B"),
                         lateral=lambda t: -6.0 * _ramp(t, 0.7, 1.0),
                         events={"robot_proactive_s": [0.6]})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("WH", 0.0), ("CD", 0.6)]
    # a lead-in before a WH, CP unit merges with its WH; Q_START is the position at 0.6 s
    table, meta = _trial_2("TS6", 5.0, _human_nearer_speed(1.5), _human_nearer_forces(1.5),
                         _unit(START, "B"), events={"robot_proactive_s": [0.6]})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert [b for b, _ in _boundaries(seg)] == ["WH", "CP"]
    assert seg["t_start"].iloc[1] == pytest.approx(1.5, abs=TOL_CP)


def test_follower_switch_back_ends_the_conflict():
    table, meta = _trial_2("TS4", 4.0, lambda t: 0 * t, lambda t: 0 * t, _unit(START, "E"),
                         lateral=lambda t: 6.0 * _ramp(t, 0.2, 0.5),
                         events={"robot_follower_s": [2.5]})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("CD", 0.0), ("WH", 2.5)]


# --------------------------------------------------------------------------- fallbacks
def test_mode_events_fall_back_to_the_ctrl_mode_log():
    table, meta = _trial_2("TS3", 4.0, lambda t: 0 * t, lambda t: 0 * t, _unit(START, "B"),
                         lateral=lambda t: -6.0 * _ramp(t, 0.7, 1.0))
    for k in ("robot_proactive_s", "robot_follower_s"):
        del meta["events"][k]
    t = table["time"].to_numpy()
    mode = (t >= 0.8).astype(float)
    seg = H.segment_trial_events(table, meta, TCFG_2, ctrl_mode=(t, mode))
    assert _boundaries(seg) == [("WH", 0.0), ("CD", 0.8)]
    ev = seg.attrs["events"]
    assert ev.source["robot_proactive_s"] == "ctrl_mode" and ev.proactive_s == (0.8,)
    # no log at all: the training protocol's robot is proactive from the start
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("CD", 0.0)]
    assert seg.attrs["events"].source["robot_proactive_s"] == "assumed"


def test_parked_and_reached_fall_back_to_the_recording():
    u = _unit(START, "B")
    table, meta = _trial_2("TS1", 5.0, _human_nearer_speed(1.5), lambda t: 0 * t, u)
    del meta["events"]["parked_s"], meta["events"]["target_reached_s"]
    # put B where the object comes to rest; the rectangle turns green within 2 cm
    end = table[["pos_x", "pos_y"]].to_numpy()[-1]
    meta["geometry"]["targets"] = {**TARGETS, "B": end.tolist()}
    meta["geometry"]["target_tolerance_m"] = 0.02
    seg = H.segment_trial_events(table, meta, TCFG_2)
    ev = seg.attrs["events"]
    assert ev.source["parked_s"] == "trial_end" and ev.parked_s == pytest.approx(5.0)
    assert ev.source["target_reached_s"] == "position"
    d = np.linalg.norm(table[["pos_x", "pos_y"]].to_numpy() - end, axis=1)
    first_in = table["time"].to_numpy()[np.flatnonzero(d <= 0.02)[0]]
    assert ev.reached_s == pytest.approx(first_in)
    del meta["geometry"]["target_tolerance_m"]
    assert H.segment_trial_events(table, meta, TCFG_2).attrs["events"].reached_s is None


def test_never_proactive_and_time_cap():
    # robot never turned proactive, trial ended by the time cap (parked_s null)
    table, meta = _trial_2("TS11", 4.0, _still_then_move(), lambda t: 0 * t, _unit(START, "B"),
                         events={"robot_proactive_s": [], "target_switch_s": 1.0,
                                 "parked_s": None})
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert _boundaries(seg) == [("WH", 0.0)] and seg["t_end"].iloc[0] == pytest.approx(4.0)
    assert seg.attrs["missing"] == [(0, "CD"), (1, "WH"), (2, "CP")]
    assert seg.attrs["events"].source["parked_s"] == "trial_end"


def test_missing_conflict_is_reported_not_invented():
    # TS6 without any holding back: the expected CP cannot be found in the forces
    table, meta = _trial_2("TS6", 4.0, _still_then_move(), lambda t: 0.0 * t,
                         _unit(START, "B"), seed=3)
    table[["F_H_x", "F_H_y", "F_R_x", "F_R_y"]] = 0.0
    seg = H.segment_trial_events(table, meta, TCFG_2)
    assert list(seg["behaviour"]) == ["WH"] and seg.attrs["missing"] == [(1, "CP")]


# --------------------------------------------------------------------------- bad sidecars
@pytest.mark.parametrize(("scenario", "events", "field", "text"), [
    ("TS9", {"target_switch_s": 9.0}, "events.target_switch_s", "outside the recording"),
    ("TS5", {"target_switch_s": 1.0}, "events.target_switch_s", "has no target change"),
    ("TS9", {"target_switch_s": None}, "events.target_switch_s", "missing"),
    ("TS1", {"parked_s": 7.5}, "events.parked_s", "outside the recording"),
    ("TS1", {"robot_proactive_s": [1.0, 0.5]}, "events.robot_proactive_s", "not increasing"),
    ("TS1", {"start_s": "zero"}, "events.start_s", "finite number"),
    ("TS1", {"target_reached_s": 3.5, "parked_s": 3.0}, "events.target_reached_s",
     "after parked_s"),
])
def test_bad_sidecar_is_one_line_naming_file_field_and_fix(scenario, events, field, text):
    table, meta = _trial_2(scenario, 4.0, _still_then_move(), lambda t: 0 * t,
                         _unit(START, "B"), events=events)
    with pytest.raises(HapsalInputError) as err:
        H.segment_trial_events(table, meta, TCFG_2, where="raw/hri/RT01/T01.json")
    msg = str(err.value)
    assert msg.startswith(f"raw/hri/RT01/T01.json: {field}: ") and text in msg
    assert "Fix: " in msg and "\n" not in msg


def test_wh_cp_needs_target_positions():
    table, meta = _trial_2("TS6", 4.0, _still_then_move(), _human_nearer_forces(1.5),
                         _unit(START, "B"))
    del meta["geometry"]
    with pytest.raises(HapsalInputError, match="geometry.targets: no position for target"):
        H.segment_trial_events(table, meta, TCFG_2, where="x.json")


@pytest.mark.parametrize("scenario", ["TS8", "TS11"])
def test_twin_trial_with_known_events(scenario):
    table, meta, truth, ctrl = _twin_trial(scenario, 2101)
    seg = H.segment_trial_events(table, meta, TCFG_2, ctrl_mode=ctrl)
    ev = seg.attrs["events"]
    expected = expected_sequence("hri", scenario)
    got = list(seg["behaviour"])
    # a follower lead-in (WH) may precede the Table 3.1 sequence; nothing else is added
    assert got in (expected, ["WH"] + expected)
    assert seg["t_start"].iloc[0] == pytest.approx(ev.start_s)
    assert seg["t_end"].iloc[-1] == pytest.approx(ev.parked_s)
    assert np.all(seg["t_start"].to_numpy()[1:] == seg["t_end"].to_numpy()[:-1])
    if ev.switch_s is not None:  # the event-marked boundary sits at switch + reaction
        assert seg["t_start"].iloc[got.index("WH", 1)] == pytest.approx(ev.switch_s + REACT)
    res = agreement(table["time"].to_numpy(), seg, truth, ["WH", "CD", "CP"])
    # measured (seed 2101): 0.97 for both on the twin of 3605d5a; 1.00 (TS8) and 0.97 (TS11)
    # on the twin of 3a47319 (follower lead-in, logged events)
    assert res["accuracy"] >= 0.85
    t_cp_truth = truth.loc[truth["behaviour"] == "CP", "t_start"].iloc[0]
    t_cp = seg.loc[seg["behaviour"] == "CP", "t_start"].iloc[0]
    assert abs(t_cp - t_cp_truth) < 0.6


def test_cli_segments_with_events_and_rejects_a_bad_sidecar(tmp_path):
    table, meta = _trial_2("TS9", 5.0, _still_then_move(), lambda t: 3.0 * _ramp(t, 0.3, 0.6),
                         _unit(START, "B"), events={"target_switch_s": 1.2})
    raw1, tq1 = _write_raw(tmp_path, table, meta, "T01")
    bad = json.loads(json.dumps(meta))
    bad["events"]["target_switch_s"] = 12.0
    raw2, tq2 = _write_raw(tmp_path, table, bad, "T02")
    cfg = json.dumps(CFG_2)
    out = tmp_path / "seg"
    proc = hapsal("segment", "--study", "hri", "--params-json", cfg, "--inputs", str(tq1),
                  "--raw", str(raw1), "--outputs", str(out / "T01.csv"))
    assert proc.returncode == 0, proc.stderr
    seg = pd.read_csv(out / "T01.csv")
    assert list(seg["behaviour"]) == ["WH", "CD"]
    assert seg["t_start"].iloc[1] == pytest.approx(1.2 + REACT)
    assert "target_switch_s=1.200(logged)" in proc.stderr  # the rule's log (logging)
    # a bad sidecar in the batch: one line naming it, and no output of the batch is written
    out2 = tmp_path / "seg2"
    proc = hapsal("segment", "--study", "hri", "--params-json", cfg, "--inputs", str(tq1),
                  str(tq2), "--raw", str(raw1), str(raw2), "--outputs", str(out2 / "T01.csv"),
                  str(out2 / "T02.csv"))
    assert proc.returncode == 2
    # T01's info lines (logging) come first; the error is one line
    err = "\n".join(ln for ln in proc.stderr.strip().splitlines()
                    if not ln.startswith("hapsal: info: "))
    assert err.startswith(f"hapsal: error: {raw2.with_suffix('.json')}: events.target_switch_s")
    assert "\n" not in err and not out2.exists()
    # the event method needs the raw trials; the force method does not
    proc = hapsal("segment", "--study", "hri", "--params-json", cfg, "--inputs", str(tq1),
                  "--outputs", str(out2 / "T01.csv"))
    assert proc.returncode == 2 and "--raw" in proc.stderr
    forces = json.loads(cfg)
    forces["hri"]["method"] = "forces"
    proc = hapsal("segment", "--study", "hri", "--params-json", json.dumps(forces),
                  "--inputs", str(tq1), "--outputs", str(out2 / "T01.csv"))
    assert proc.returncode == 0, proc.stderr
    assert set(pd.read_csv(out2 / "T01.csv")["method"]) <= {"auto"}



# ------------------------------------------------------------------------------------------
# Tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# The stage on one trial's files (annotation / logged events / force patterns, Section 2.1.5,
# 3.2.1.2), what it logs and records as provenance, the event inputs of a raw pHRI trial, and
# the complete text of the input errors (they must name the file, the field and the fix).

CFG_3 = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]


def _exact(msg: str) -> str:
    return "^" + re.escape(msg) + "$"


# ------------------------------------------------------------------ raw pHRI event inputs
def _raw_frame(n=5):
    t = np.arange(n) / FS
    return pd.DataFrame({"time": t, "ctrl_mode": (t >= 2 / FS).astype(float)})


WHERE = "raw/hri/S01/T01.json"


def _ev_error(field, problem, fix):
    return _exact(f"{WHERE}: {field}: {problem}. Fix: {fix}.")


def _meta(**events):
    return {"scenario": "TS1", "events": events}


T4 = np.array([0.0, 0.25, 0.5])  # dt = 0.25 s (exact in binary); recording [0, 0.75] s


# robot target 1 m along x, human target 2 m along y (from Q_START = (1, 1)): robot nearer
Q0 = np.array([1.0, 1.0])


NEAR_X, FAR_Y = np.array([2.0, 1.0]), np.array([1.0, 3.0])


def test_hri_method_reads_the_section_or_its_hri_part():
    assert hri_method(seg_cfg({"hri": {"method": "forces"}})) == "forces"
    assert hri_method(seg_cfg({"hri": {"method": "events"}}).hri) == "events"
    # method is required by the schema: left out, an error naming it, not the code's "events"
    for cfg, key in ((seg_cfg({}), "hri"), (seg_cfg({"hri": {}}), "hri.method")):
        with pytest.raises(ConfigError, match="^" + re.escape(
                f"test: segmentation.{key}: not passed by the rule.")):
            hri_method(cfg)


# ------------------------------------------------------------------ describe / diagnostics
def test_describe_events_one_line_with_sources():
    ev = TrialEvents(0.0, (0.8, 2.25), (), 1.5, None, 4.0,
                     {"start_s": "logged", "robot_proactive_s": "ctrl_mode",
                      "robot_follower_s": "assumed", "target_switch_s": "logged",
                      "target_reached_s": "none"})
    assert describe_events("T07", ev) == (
        "T07: start_s=0.000(logged) robot_proactive_s=[0.800, 2.250](ctrl_mode) "
        "robot_follower_s=[](assumed) target_switch_s=1.500(logged) "
        "target_reached_s=none(none) parked_s=4.000(?)")


def test_load_event_inputs_reads_the_raw_table_only_without_mode_events(monkeypatch, tmp_path):
    raw_path = tmp_path / "T01.parquet"
    spath = tmp_path / "T01.json"
    meta = {"events": {"robot_proactive_s": [0.0], "robot_follower_s": []}}
    calls = fake_readers(monkeypatch, meta, _raw_frame())
    got_meta, got_spath, ctrl, used = load_event_inputs(str(raw_path))
    assert got_meta is meta and got_spath == spath and ctrl is None and used == [spath]
    assert calls == [("sidecar", spath)]


@pytest.mark.parametrize("events", [{"robot_proactive_s": [0.0]},
                                    {"robot_follower_s": []}, None, [0.0]])
def test_load_event_inputs_falls_back_to_the_ctrl_mode_log(monkeypatch, tmp_path, events):
    raw_path = tmp_path / "T01.parquet"
    calls = fake_readers(monkeypatch, {"events": events}, _raw_frame())
    _, spath, ctrl, used = load_event_inputs(raw_path)
    assert used == [spath, raw_path]
    assert calls == [("sidecar", spath), ("table", raw_path)]
    np.testing.assert_array_equal(ctrl[0], np.arange(5) / FS)
    np.testing.assert_array_equal(ctrl[1], [0.0, 0.0, 1.0, 1.0, 1.0])


@pytest.mark.parametrize("drop", ["ctrl_mode", "time"])
def test_load_event_inputs_without_a_mode_log(monkeypatch, tmp_path, drop):
    raw_path = tmp_path / "T01.csv"
    fake_readers(monkeypatch, {"events": {}}, _raw_frame().drop(columns=drop))
    _, spath, ctrl, used = load_event_inputs(raw_path)
    assert ctrl is None and used == [spath, raw_path]


def _recorded_io(folder: Path):
    from hapsal.io.importspec import load_import_spec, subject_io

    spec = folder / "import.yaml"
    return typed_io(subject_io(io_section(), load_import_spec(spec, "hri"), spec))


def test_load_event_inputs_reads_a_recorded_trial_through_its_import_spec(tmp_path):
    """The sidecar holds the scenario and events only: study, rate and sensors come from the
    subject's import.yaml, and the ctrl_mode fallback reads the table through its column
    map and units (time in ms) -- as the torque stage reads the same files."""
    raw = recorded_hri_subject(tmp_path / "P01")
    meta, spath, ctrl, used = load_event_inputs(raw, _recorded_io(tmp_path / "P01"), "P01")
    assert (meta["study"], meta["sample_rate_hz"], meta["subject"]) == ("hri", 125, "P01")
    assert meta["sensors"]["H"]["rotation_sensor_to_object"] == np.eye(3).tolist()
    assert used == [spath, tmp_path / "P01/import.yaml", raw]
    np.testing.assert_allclose(ctrl[0], np.arange(300) / 125.0)  # s, not the file's ms
    np.testing.assert_array_equal(ctrl[1], np.zeros(300))


def test_load_event_inputs_without_the_import_spec_names_the_missing_keys(tmp_path):
    raw = recorded_hri_subject(tmp_path / "P01")
    with pytest.raises(HapsalInputError, match=re.escape(
            f"{tmp_path / 'P01/T01.json'}: keys: missing key(s) ['study', 'sample_rate_hz', "
            "'units', 'sensors']. Fix: add them to the sidecar (or to the subject's "
            "import.yaml).")):
        load_event_inputs(raw)


def test_load_event_inputs_needs_no_sidecar_with_the_scenario_in_the_import_spec(tmp_path):
    folder = tmp_path / "P01"
    raw = recorded_hri_subject(folder, scenarios={"T01": "TS1"})
    (folder / "T01.json").unlink()
    meta, _, ctrl, used = load_event_inputs(raw, _recorded_io(folder), "P01")
    assert meta["scenario"] == "TS1" and used == [folder / "import.yaml", raw]
    assert ctrl is not None  # no logged mode events: the ctrl_mode log is read


def test_events_cfg_accepts_every_level_and_names_missing_keys():
    ev = CFG_3["hri"]["events"]
    seg = seg_cfg(CFG_3)
    for cfg in (seg, seg.hri, seg.hri.events):
        assert H._events_cfg(cfg) is seg.hri.events
        assert H._events_cfg(cfg).as_dict() == ev
    with pytest.raises(TypeError, match="got dict"):  # the stage takes the typed section
        H._events_cfg(CFG_3)
    partial = H._events_cfg(seg_cfg({"hri": {"events": {"reaction_s": 0.3}}}))
    assert partial.reaction_s == 0.3
    with pytest.raises(ConfigError, match=_exact(
            "test: segmentation.hri.events.smoothing_s: not passed by the rule. Fix: add "
            "'hri.events.smoothing_s' to the rule's stage_params('segmentation', ...) in "
            "workflow/rules/, or run the stage by hand with --config FILE (the whole "
            "config).")):
        partial.smoothing_s  # noqa: B018


def test_behaviour_units_after_a_wh_cp_pair():
    assert H.behaviour_units(["WH", "CP", "CD"]) == [("WH", "CP"), ("CD",)]
    assert H.behaviour_units(["CD", "WH", "CP"]) == [("CD",), ("WH", "CP")]


def test_mode_switches_threshold_and_proactive_start():
    t = [0.0, 0.1, 0.2, 0.3]
    assert H.mode_switches(t, [1, 0, 0, 1]) == ([0.0, 0.3], [0.1])
    assert H.mode_switches(t, [0, 0.5, 1, 1]) == ([0.2], [])  # 0.5 is not proactive


def test_target_reached_time_boundaries():
    t = np.array([0.0, 0.1, 0.2])
    # distance exactly the tolerance counts as inside (the rectangle turns green)
    pos = np.array([[1.0, 0.0], [0.5, 0.0], [0.5, 0.0]])
    assert H.target_reached_time(t, pos, [0.0, 0.0], 0.5) == 0.1
    # inside all along: the first sample
    assert H.target_reached_time(t, np.zeros((3, 2)), [0.0, 0.0], 0.5) == 0.0
    assert H.target_reached_time(t, pos[::-1], [0.0, 0.0], 0.4) is None


def test_times_scalars_lists_and_errors():
    fix = "write events.robot_follower_s as a list of times in s (since the start message)"
    assert H._times(1.5, WHERE, "robot_follower_s") == (1.5,)
    assert H._times([1.0, 1.0, 2], WHERE, "robot_follower_s") == (1.0, 1.0, 2.0)
    with pytest.raises(ValueError, match=_ev_error(
            "events.robot_follower_s", "must be a list of times, got True", fix)):
        H._times(True, WHERE, "robot_follower_s")
    with pytest.raises(ValueError, match=_ev_error(
            "events.robot_follower_s", "must be a list of times, got 'soon'", fix)):
        H._times("soon", WHERE, "robot_follower_s")
    with pytest.raises(ValueError, match=_ev_error(
            "events.robot_follower_s", "must be a finite number of seconds, got nan", fix)):
        H._times([1.0, float("nan")], WHERE, "robot_follower_s")
    with pytest.raises(ValueError, match=_ev_error(
            "events.robot_follower_s", "times [2.0, 1.0] are not increasing", "sort them")):
        H._times([2.0, 1.0], WHERE, "robot_follower_s")


def test_resolve_events_sources_and_defaults():
    ev = H.resolve_events(_meta(), T4, where=WHERE)
    assert (ev.start_s, ev.proactive_s, ev.follower_s, ev.switch_s, ev.reached_s,
            ev.parked_s) == (0.0, (0.0,), (), None, None, 0.75)
    assert ev.source == {"start_s": "trial_start", "robot_proactive_s": "assumed",
                         "robot_follower_s": "assumed", "parked_s": "trial_end",
                         "target_switch_s": "none", "target_reached_s": "none"}
    ev = H.resolve_events(_meta(start_s=0.25, robot_proactive_s=[0.5], robot_follower_s=[],
                                parked_s=0.75, target_reached_s=0.5), T4, where=WHERE)
    assert (ev.start_s, ev.proactive_s, ev.parked_s, ev.reached_s) == (0.25, (0.5,), 0.75, 0.5)
    assert ev.source == {"start_s": "logged", "robot_proactive_s": "logged",
                         "robot_follower_s": "logged", "parked_s": "logged",
                         "target_switch_s": "none", "target_reached_s": "logged"}


def test_resolve_events_range_is_the_recording_plus_half_a_sample():
    # [t_first - dt/2, t_last + dt/2] = [-0.125, 0.875] is accepted, a hair beyond is not
    ev = H.resolve_events(_meta(start_s=-0.125, parked_s=0.875), T4, where=WHERE)
    assert (ev.start_s, ev.parked_s) == (-0.125, 0.875)
    fix = "log event times in s since the start message, within the trial"
    with pytest.raises(ValueError, match=_ev_error(
            "events.start_s", "-0.126 s is outside the recording [0, 0.75] s", fix)):
        H.resolve_events(_meta(start_s=-0.126), T4, where=WHERE)
    with pytest.raises(ValueError, match=_ev_error(
            "events.parked_s", "0.876 s is outside the recording [0, 0.75] s", fix)):
        H.resolve_events(_meta(parked_s=0.876), T4, where=WHERE)
    with pytest.raises(ValueError, match=_ev_error(
            "events.robot_proactive_s", "0.9 s is outside the recording [0, 0.75] s", fix)):
        H.resolve_events(_meta(robot_proactive_s=[0.9]), T4, where=WHERE)
    # two samples: dt from their spacing; one sample: no spacing, the recording is [t, t]
    ev = H.resolve_events(_meta(start_s=-0.125), T4[:2], where=WHERE)
    assert ev.parked_s == 0.5
    with pytest.raises(ValueError, match=_ev_error(
            "events.parked_s", "0.5 s is outside the recording [0, 0] s", fix)):
        H.resolve_events(_meta(parked_s=0.5), T4[:1], where=WHERE)


def test_resolve_events_errors_full_text():
    with pytest.raises(ValueError, match=_ev_error(
            "events", "must be an object, got [1.0]",
            "write events as {start_s, robot_proactive_s, robot_follower_s, target_switch_s, "
            "target_reached_s, parked_s}")):
        H.resolve_events({"scenario": "TS1", "events": [1.0]}, T4, where=WHERE)
    with pytest.raises(ValueError, match=_ev_error(
            "events.start_s", "must be a finite number of seconds, got 'x'",
            "log the start message time in s")):
        H.resolve_events(_meta(start_s="x"), T4, where=WHERE)
    with pytest.raises(ValueError, match=_ev_error(
            "events.parked_s", "must be a finite number of seconds, got 'x'",
            "log the end message time in s")):
        H.resolve_events(_meta(parked_s="x"), T4, where=WHERE)
    with pytest.raises(ValueError, match=_ev_error(
            "events.parked_s", "0.25 s is not after start_s=0.25 s", "correct the logged times")):
        H.resolve_events(_meta(start_s=0.25, parked_s=0.25), T4, where=WHERE)


def test_robot_intervals_hand_worked():
    def ev(pro, fol, parked=4.0):
        return H.TrialEvents(0.0, tuple(pro), tuple(fol), None, None, parked, {})

    # a repeated proactive mark changes nothing; the later follower mark still counts
    assert H.robot_intervals(ev([1.0, 2.0], [3.0])) == [(0.0, 1.0, False), (1.0, 3.0, True),
                                                        (3.0, 4.0, False)]
    # proactive at the start: no empty follower interval; follower at parked: no empty tail
    assert H.robot_intervals(ev([0.0], [4.0])) == [(0.0, 4.0, True)]


def test_hri_smooth_is_centred_with_edges():
    x = np.array([0.0, 0.0, 3.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(H._smooth(x, 3)[:, 0], [0, 1, 1, 1, 0, 0])
    np.testing.assert_array_equal(H._smooth(x, 1)[:, 0], x)


def test_cp_split_matches_an_independent_least_squares_split(brute_cp_split):
    rng = np.random.default_rng(3)
    for trial in range(60):
        n = int(rng.integers(2, 14))
        s = np.round(rng.normal(size=n + 4), 2)
        i0, i1 = 2, 2 + n
        m, rising = int(rng.integers(1, 4)), bool(trial % 2)
        got = H.cp_split(s, i0, i1, m, rising)
        want = brute_cp_split(s, i0, i1, m, rising)
        if want is None:
            assert got is None
        else:
            assert got[0] == want[0] and got[1] == pytest.approx(want[1])


def test_cp_split_hand_worked_edges():
    assert H.cp_split([0.0, 1, 1, 1, 1, 1], 0, 6, 1) == (1, 0.0)  # first admissible split
    assert H.cp_split([0.0, 0, 0, 0, 0, 1], 0, 6, 1) == (5, 0.0)  # last admissible split
    assert H.cp_split([0.0, 1], 0, 2, 1) == (1, 0.0)  # n == 2 min_part is enough
    assert H.cp_split([0.0, 1, 1], 0, 3, 2) is None  # too short for two parts of 2
    assert H.cp_split([2.0, 2, 2, 2], 0, 4, 1, rising=False) is None  # the mean never falls
    assert H.cp_split([0, 0, 0, 1, 1, 1], 0, 6, 1, rising=False) is None
    # only the window counts
    assert H.cp_split([5.0, 0, 0, 1, 1, 9, 9], 1, 5, 1) == (3, 0.0)


def test_rise_onset_after_the_last_sample_at_or_below_the_level():
    assert H.rise_onset([0.0, 0.5, 1.0, 2.0], 0, 3, 0.5) == 2
    assert H.rise_onset([9.0, 1.0, 2.0, 3.0], 1, 4, 0.0) == 1  # never low: the window start


def test_cp_role_opposition_roles():
    u = np.array([0.0, 1.0])
    f_h = np.array([[0.0, 4.0], [0.0, -2.0]])
    f_r = np.array([[0.0, -3.0], [0.0, 5.0]])
    # robot nearer: the human drives on (far), the robot holds back: min(F_H.u, -F_R.u)
    np.testing.assert_array_equal(H.cp_role_opposition(f_h, f_r, u, True), [3.0, -5.0])
    # human nearer: min(F_R.u, -F_H.u)
    np.testing.assert_array_equal(H.cp_role_opposition(f_h, f_r, u, False), [-4.0, 2.0])


def test_robot_parking_onset_hand_worked_in_its_window():
    v = np.array([0.0, 1, 2, 2, 2, 0, 0, 0, 3, 3, 3])
    f = np.array([5.0, 4, 3, 1, 2, 4, 4, 4, 0, 0, 0])
    # window [0, 8): the object comes to rest at 5; speed peak at 2; lowest push in [2, 5) at 3
    assert H.robot_parking_onset(v, f, 0, 8, 2) == 3
    assert H.robot_parking_onset(np.full(8, 1.0), f[:8], 0, 8, 2) is None


def test_wh_cp_onset_robot_nearer_uses_the_speed_towards_the_far_target():
    vy = np.array([0.0, 1, 2, 2, 2, 0, 0, 0, 3, 3, 3])
    vx = np.array([0.0, 0, 0, 0, 0, 5, 5, 5, 0, 0, 0])  # across u: must not matter
    f_y = np.array([5.0, 4, 3, 1, 2, 4, 4, 4, 0, 0, 0])
    sig = {"vel": np.stack([vx, vy], 1), "f_h": np.stack([np.zeros(11), f_y], 1),
           "f_r": np.zeros((11, 2))}
    assert H.wh_cp_onset(sig, Q0, NEAR_X, FAR_Y, 0, 8, 2) == 3


def test_wh_cp_onset_human_nearer_uses_the_role_opposition():
    f_r_y = np.array([1.0, 1, 1, 5, 5, 5, 5, 5, -9, -9])
    f_h_y = np.array([1.0, 1, 1, -5, -5, -5, -5, -5, 9, 9])
    f_x = np.array([0.0, 0, 0, 0, 0, 0, 0, 0, 0, 0])
    sig = {"f_h": np.stack([f_x + 3.0 * (np.arange(10) > 5), f_h_y], 1),
           "f_r": np.stack([f_x, f_r_y], 1), "vel": np.zeros((10, 2))}
    # human target near (x), robot target far (y): s = min(F_R.u, -F_H.u) = -1, -1, -1, 5, ...
    assert H.wh_cp_onset(sig, Q0, FAR_Y, NEAR_X, 0, 8, 1) == 3
    # equal distances: not robot-nearer (the human's branch)
    assert H.wh_cp_onset(sig, Q0, np.array([1.0, 2.0]), NEAR_X, 0, 8, 1) == 3


def test_target_xy_error_full_text():
    with pytest.raises(ValueError, match=_ev_error(
            "geometry.targets", "no position for target 'B', needed to find the parking "
            "conflict", "write the Figure 3.5 target positions (robot base frame, m) as "
            "geometry.targets")):
        H._target_xy({"geometry": {"targets": {"A": [0, 0]}}}, "B", WHERE)
    np.testing.assert_array_equal(H._target_xy({"geometry": {"targets": {"B": [1, 2]}}}, "B",
                                               WHERE), [1.0, 2.0])



# ------------------------------------------------------------------------------------------
# Episodes, config lookup and defaults of the automatic segmentation (issue 14, point 6).
#
# ``mask_to_episodes`` closes gaps shorter than ``gap_close_s`` and drops episodes shorter than
# ``min_duration_s``; both comparisons allow 1e-12 s of rounding, so a gap or a duration that
# equals its limit only up to float rounding of the sample times (0.6 - 0.4 =
# 0.19999999999999996) counts as equal, and an exact tie counts as "not shorter".

# ------------------------------------------------------------------ pHRI parking onset
def test_wh_cp_onset_looks_only_inside_its_window():
    from hapsal.segmentation.hri_events import wh_cp_onset

    # human target near (x), robot target far (y): s = min(F_R.u, -F_H.u) with u = +y
    s = np.array([0.0, 0, 0, 6, 2, 6, 50, 50, 50, 50])
    sig = {"f_h": np.stack([np.zeros(10), -s], 1), "f_r": np.stack([np.zeros(10), s], 1),
           "vel": np.zeros((10, 2))}
    q0, human, robot = np.array([1.0, 1.0]), np.array([2.0, 1.0]), np.array([1.0, 3.0])
    # window [0, 6): best rising split at 3 (gain 0 + 14^2/3), level 0: onset 3; the
    # large values after the window must not move it
    assert wh_cp_onset(sig, q0, robot, human, 0, 6, 1) == 3



# ------------------------------------------------------------------------------------------
# Signals of the event-based pHRI parking onset (3.2.1.3; issue 14, point 6).

def test_signals_velocity_in_metres_per_second():
    time = np.array([0.0, 0.5, 1.0, 1.5])
    pos = np.column_stack([2.0 * time, -time])  # 2 m/s along x, -1 m/s along y
    f = np.arange(8.0).reshape(4, 2)
    table = pd.DataFrame({"F_H_x": f[:, 0], "F_H_y": f[:, 1],
                          "F_R_x": -f[:, 0], "F_R_y": -f[:, 1]})
    sig = _signals(table, time, pos, 1)  # one-sample windows: no smoothing
    np.testing.assert_allclose(sig["vel"], [[2.0, -1.0]] * 4)
    np.testing.assert_array_equal(sig["f_h"], f)
    np.testing.assert_array_equal(sig["f_r"], -f)


def test_merge_drops_empty_rows_and_joins_touching_ones():
    seg = _merge([(0.0, 1.0, "WH"), (1.0, 1.0, "CP"), (1.0, 2.0, "WH"), (2.5, 3.0, "WH")])
    assert seg.values.tolist() == [[0.0, 2.0, "WH", "events"], [2.5, 3.0, "WH", "events"]]


def test_segment_trial_events_missing_columns_full_text():
    from hapsal.segmentation.hri_events import segment_trial_events

    table = pd.DataFrame({"time": [0.0, 1.0], "pos_x": [0.0, 0.0], "pos_y": [0.0, 0.0]})
    with pytest.raises(ValueError, match="^" + re.escape(
            "torque table: missing column(s) ['F_H_x', 'F_H_y', 'F_R_x', 'F_R_y']; the torque "
            "stage must write them (docs/data_formats.md, 'Torque table')") + "$"):
        segment_trial_events(table, {"scenario": "TS1"},
                             seg_events({"reaction_s": 0.35, "smoothing_s": 0.2}))
