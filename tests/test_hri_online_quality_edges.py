"""Edge cases of the online-quality counts (issue 14, point 6: surviving mutants).

Hand-made controller logs at dt = 0.1 s (window 2, hop 3 unless stated): one- and two-sample
tables, pauses in the ground truth, a sidecar without events, votes that run to the last
sample, switches at the edges of a conflict run and after the table's end.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from hapsal.hri.online_quality import trial_online_quality

pytestmark = pytest.mark.filterwarnings("ignore:Mean of empty slice:RuntimeWarning")


def _log(mode, pp, raw=None):
    n = len(mode)
    return pd.DataFrame({"time": np.arange(n) * 0.1, "ctrl_mode": np.asarray(mode),
                         "ctrl_proc_pred": np.asarray(pp),
                         "ctrl_raw_pred": np.zeros(n, int) if raw is None else np.asarray(raw)})


def _truth(*runs):
    return pd.DataFrame(runs, columns=["t_start", "t_end", "behaviour"])


def _events(pro, fol):
    return {"trial": "V01", "events": {"robot_proactive_s": pro, "robot_follower_s": fol}}


def test_one_and_two_sample_logs_use_dt_1_and_the_sample_step():
    # one sample: dt falls back to 1 s; a one-sample CD while proactive, switch at 1.5 s:
    # the run ends at 0 + dt = 1 s, so the switch is late (missed)
    one = trial_online_quality(_log([1], [0]), _truth((0.0, 0.1, "CD")),
                               _events([0.0], [1.5]), 2, 3)
    assert (one["n_conflicts"], one["n_detected"]) == (1, 0)
    assert one["handover_raw_n"] == 0 and one["n_votes"] == 0
    hit = trial_online_quality(_log([1], [0]), _truth((0.0, 0.1, "CD")),
                               _events([0.0], [0.9]), 2, 3)
    assert hit["n_detected"] == 1 and hit["latency_mean_s"] == pytest.approx(0.9)
    # two samples: dt = 0.1 s, so the switch at 0.1 s is sample 1 and the hand-over window
    # starts at sample 2 (empty), not at sample 1
    two = trial_online_quality(_log([0, 1], [0, 0], raw=[0, 1]), _truth((0.0, 0.2, "WH")),
                               _events([0.1], []), 2, 3)
    assert two["handover_raw_n"] == 0 and two["t_estimate_s"] == 0.1


def test_pauses_in_the_truth_are_not_wh_and_a_sidecar_without_events():
    log = _log([0, 1, 1, 1, 1, 1], [0] * 6)
    truth = _truth((0.0, 0.2, "WH"), (0.4, 0.6, "WH"))  # pause 0.2-0.4 s
    q = trial_online_quality(log, truth, _events([0.0], []), 2, 3)
    assert q["n_wh_after_estimate"] == 4 and q["n_wh_after_estimate_proactive"] == 3
    bare = trial_online_quality(log, truth, {"trial": "V02"}, 2, 3)
    assert not bare["estimated"] and math.isnan(bare["t_estimate_s"])
    assert (bare["n_votes"], bare["n_votes_correct"], bare["handover_raw_n"]) == (0, 0, 0)
    assert bare["false_switches"] == 0 and bare["n_wh_after_estimate"] == 0


def test_votes_run_to_the_last_sample_and_stop_at_a_missing_decision():
    # proactive from sample 4 to the end (30 samples): votes at 6, 9, ..., 27; the next
    # would be sample 30, one past the end
    n = 30
    mode = np.r_[np.zeros(4, int), np.ones(n - 4, int)]
    pp = np.r_[np.zeros(6, int), np.ones(n - 6, int)]
    q = trial_online_quality(_log(mode, pp), _truth((0.0, 3.0, "WH")), _events([0.4], []),
                             2, 3)
    assert (q["n_votes"], q["n_votes_correct"]) == (8, 8)
    # a gap in the processed log (0 at sample 12) ends the counting there
    pp2 = pp.copy()
    pp2[12] = 0
    assert trial_online_quality(_log(mode, pp2), _truth((0.0, 3.0, "WH")),
                                _events([0.4], []), 2, 3)["n_votes"] == 2


def test_the_decision_that_ends_a_proactive_phase_counts_only_if_logged():
    # proactive 4..11, follower from 12 (a vote position: 6, 9, 12)
    n = 20
    mode = np.zeros(n, int)
    mode[4:12] = 1
    pp = np.zeros(n, int)
    pp[6:12] = 1
    truth = _truth((0.0, 2.0, "WH"))
    # nothing logged at 12 (the switch had another cause): votes 6, 9 only
    assert trial_online_quality(_log(mode, pp), truth, _events([0.4], [1.2]), 2,
                                3)["n_votes"] == 2
    # a logged WH decision at 12 counts as the third vote (and is right)
    pp[12] = 1
    q = trial_online_quality(_log(mode, pp), truth, _events([0.4], [1.2]), 2, 3)
    assert (q["n_votes"], q["n_votes_correct"]) == (3, 3)


def test_switch_timing_at_the_edges_of_a_conflict_run():
    n = 30
    mode = np.r_[np.zeros(3, int), np.ones(n - 3, int)]
    log = _log(mode, np.zeros(n, int))
    truth = _truth((0.0, 2.0, "WH"), (2.0, 2.5, "CD"), (2.5, 3.0, "WH"))
    t = log["time"].to_numpy()
    last = float(t[24])  # the run's last sample, 2.4 s
    q = trial_online_quality(log, truth, _events([0.3], [last]), 2, 3)
    assert q["n_detected"] == 1 and q["latency_mean_s"] == pytest.approx(last - 2.0)
    end = float(t[24] + 0.1)  # exactly one sample after the run: not this conflict's
    assert trial_online_quality(log, truth, _events([0.3], [end]), 2, 3)["n_detected"] == 0
    # two conflicts, neither answered by a switch: both missed
    truth2 = _truth((0.0, 1.0, "WH"), (1.0, 1.5, "CD"), (1.5, 2.0, "WH"), (2.0, 2.5, "CP"),
                    (2.5, 3.0, "WH"))
    q2 = trial_online_quality(log, truth2, _events([0.3], []), 2, 3)
    assert (q2["n_conflicts"], q2["n_detected"]) == (2, 0)


def test_false_switches_after_the_end_and_at_the_proactive_instant():
    n = 30
    log = _log(np.ones(n, int), np.r_[np.zeros(29, int), 3])
    # the last sample is WH, the one before CD: a switch logged after the table's end is
    # judged at the last sample
    truth = _truth((0.0, 2.8, "WH"), (2.8, 2.9, "CD"), (2.9, 3.0, "WH"))
    q = trial_online_quality(log, truth, _events([0.0], [5.0]), 2, 3)
    assert q["false_switches"] == 1 and q["false_CP"] == 1
    assert q["false_switch_delay_mean_s"] == pytest.approx(5.0)
    # a switch at the very time of a proactive switch: delay 0 from that one
    q = trial_online_quality(log, _truth((0.0, 3.0, "WH")), _events([0.0, 1.5], [1.5]), 2, 3)
    assert q["false_switches"] == 1 and q["false_switch_delay_mean_s"] == 0.0
