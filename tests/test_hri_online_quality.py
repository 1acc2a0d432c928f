"""Online classification quality against the ground truth, and xy task metrics (3.2.2.1.1)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hapsal.hri.online_quality import summarise_online_quality, trial_online_quality
from hapsal.hri.task_metrics import trial_task_metrics

DT = 0.008


def _trial(n, mode, proc, raw=None):
    t = np.arange(n) * DT
    return pd.DataFrame({"time": t, "ctrl_mode": mode, "ctrl_proc_pred": proc,
                         "ctrl_raw_pred": proc if raw is None else raw})


def test_hand_made_trial_counts_votes_fractions_latency_and_false_switches():
    n = 300
    mode = np.zeros(n, int)
    proc = np.zeros(n, int)
    raw = np.zeros(n, int)
    # proactive at sample 50 (classifier from 51); votes at 70, 80, ..., the last at 150 says
    # CD and the robot becomes a follower there; re-estimate at 200, proactive to the end,
    # a false CP decision at 220 (truth WH) ends it
    mode[50:150] = 1
    raw[51:150] = 1
    proc[70:150] = 1
    proc[150] = 2
    mode[200:220] = 1
    raw[201:220] = 3
    proc[220] = 3
    truth = pd.DataFrame({"t_start": [0.0, 120 * DT, 170 * DT], "t_end": [120 * DT, 170 * DT,
                                                                          n * DT],
                          "behaviour": ["WH", "CD", "WH"]})
    meta = {"subject": "S", "trial": "V01", "scenario": "ES2", "condition": "C3",
            "human_targets": ["B", "E"], "geometry": {"targets": {"B": [0.65, 0.1]}},
            "events": {"robot_proactive_s": [50 * DT, 200 * DT],
                       "robot_follower_s": [150 * DT, 220 * DT]}}
    tab = _trial(n, mode, proc, raw).assign(ctrl_target_x=0.62, ctrl_target_y=0.14)
    q = trial_online_quality(tab, truth, meta)
    assert q["t_estimate_s"] == pytest.approx(50 * DT)
    assert q["target_error_m"] == pytest.approx(0.05)            # 3-4-5: (0.03, 0.04)
    # votes: 70..140 (8, WH; 120-149 are CD in truth -> 120, 130, 140 wrong), 150 (CD, right),
    # 220 (CP vs WH, wrong)
    assert q["n_votes"] == 10
    assert q["n_votes_correct"] == 5 + 1
    # WH after the first estimate: 50..119 and 170..299 -> 70 + 130 samples; proactive in
    # 50..119 (70) and 200..219 (20)
    assert q["n_wh_after_estimate"] == 200 and q["n_wh_after_estimate_proactive"] == 90
    assert q["n_conflicts"] == 1 and q["n_detected"] == 1
    assert q["latency_mean_s"] == pytest.approx(30 * DT)
    assert q["false_switches"] == 1 and q["false_CP"] == 1 and q["false_CD"] == 0
    assert q["false_switch_delay_mean_s"] == pytest.approx(20 * DT)
    # the 20 raw predictions from the sample after each hand-over: 20 WH, then 19 CP + 1 None
    assert (q["handover_raw_n"], q["handover_raw_WH"], q["handover_raw_CP"]) == (40, 20, 19)
    s = summarise_online_quality(pd.DataFrame([q, {**q, "trial": "V02"}])).iloc[0]
    assert s["pp_accuracy"] == pytest.approx(0.6) and s["wh_proactive_frac"] == pytest.approx(0.45)
    assert (s["conflicts"], s["detected"], s["false_CP"]) == (2, 2, 2)
    assert s["votes_per_trial"] == 10 and s["latency_mean_s"] == pytest.approx(30 * DT)


def test_missed_conflict_and_never_estimated():
    n = 100
    mode = np.r_[np.zeros(10, int), np.ones(90, int)]
    truth = pd.DataFrame({"t_start": [0.0, 40 * DT], "t_end": [40 * DT, n * DT],
                          "behaviour": ["WH", "CP"]})
    meta = {"events": {"robot_proactive_s": [10 * DT], "robot_follower_s": []}}
    q = trial_online_quality(_trial(n, mode, np.zeros(n, int)), truth, meta)
    assert q["n_conflicts"] == 1 and q["n_detected"] == 0 and np.isnan(q["latency_mean_s"])
    meta = {"events": {"robot_proactive_s": [], "robot_follower_s": []}}
    q = trial_online_quality(_trial(n, np.zeros(n, int), np.zeros(n, int)), truth, meta)
    assert q["n_wh_after_estimate"] == 0 and not q["estimated"] and q["n_votes"] == 0
    with pytest.raises(ValueError, match="ctrl_mode"):
        trial_online_quality(pd.DataFrame({"time": [0.0]}), truth, {"trial": "V9"})


def test_trial_task_metrics_are_in_the_xy_plane():
    n = 101
    t = np.arange(n) * 0.01
    x = 0.1 * t                                    # constant 0.1 m/s along x
    tab = pd.DataFrame({"time": t, "pos_x": x, "pos_y": 0.0 * t,
                        "H_Fx": 3.0, "H_Fy": 4.0, "H_Fz": 12.0,    # |F_xy| = 5, Fz carried
                        "H_Tx": 0.0, "H_Ty": 0.0, "H_Tz": 0.0})
    meta = {"sensors": {"H": {"position_m": [0.2, 0.0, 0.0],
                              "rotation_sensor_to_object": np.eye(3).tolist()}},
            "parked": False, "duration_s": 1.01}
    m = trial_task_metrics(tab, meta)
    assert m["F_H_AVE"] == pytest.approx(5.0)          # not sqrt(25 + 144) = 13
    assert m["P_AVE"] == pytest.approx(3.0 * 0.1)
    assert m["V_AVE"] == pytest.approx(0.1) and m["TCT"] == pytest.approx(1.0)
    assert m["parked"] is False and m["duration_s"] == 1.01
