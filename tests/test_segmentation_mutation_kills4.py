"""Episodes, config lookup and defaults of the automatic segmentation (issue 14, point 6).

``mask_to_episodes`` closes gaps shorter than ``gap_close_s`` and drops episodes shorter than
``min_duration_s``; both comparisons allow 1e-12 s of rounding, so a gap or a duration that
equals its limit only up to float rounding of the sample times (0.6 - 0.4 =
0.19999999999999996) counts as equal, and an exact tie counts as "not shorter".
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from hapsal.segmentation import auto as A

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]


def _episodes(time, mask, min_duration_s=0.0, gap_close_s=0.0):
    s, e = A.mask_to_episodes(np.asarray(time, float), np.asarray(mask, bool),
                              min_duration_s, gap_close_s)
    return np.column_stack([s, e]).tolist()


# ------------------------------------------------------------------ gaps
def test_two_episodes_with_a_short_gap_merge():
    t = np.arange(7.0)
    # [0, 2) and [3, 5): gap 1 s < 1.5 s
    assert _episodes(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=1.5) == [[0.0, 5.0]]
    assert _episodes(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=0.5) == [[0.0, 2.0], [3.0, 5.0]]


def test_each_gap_is_measured_from_the_episode_before_it():
    # [0, 1), [2, 3), [4, 5): both gaps 1 s < 1.5 s (the second is 3 s after the first end)
    assert _episodes(np.arange(6.0), [1, 0, 1, 0, 1, 0], gap_close_s=1.5) == [[0.0, 5.0]]


def test_a_gap_equal_to_gap_close_is_kept_up_to_rounding():
    t = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2]
    # gap 0.6 - 0.4 = 0.19999999999999996 s: equal to 0.2 s within the 1e-12 tolerance
    assert _episodes(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=0.2) == [[0.0, 0.4], [0.6, 1.0]]
    # an exact tie with the tolerance edge: (1 + 1e-12) - 1e-12 == 1.0, gap 1 s kept
    t = np.arange(7.0)
    assert _episodes(t, [1, 1, 0, 1, 1, 0, 0], gap_close_s=1.0 + 1e-12) == [
        [0.0, 2.0], [3.0, 5.0]]


# ------------------------------------------------------------------ durations
def test_a_duration_equal_to_min_duration_is_kept_up_to_rounding():
    t = [0.0, 0.1, 0.4, 0.7, 1.0]
    # [0.4, 0.7): 0.29999999999999993 s, equal to 0.3 s within the tolerance
    assert _episodes(t, [0, 0, 1, 0, 0], min_duration_s=0.3) == [[0.4, 0.7]]
    # exact tie with the tolerance edge: (2 + 1e-12) - 1e-12 == 2.0
    assert _episodes(np.arange(5.0), [0, 1, 1, 0, 0], min_duration_s=2.0 + 1e-12) == [
        [1.0, 3.0]]
    assert _episodes(np.arange(5.0), [0, 1, 1, 0, 0], min_duration_s=2.5) == []


# ------------------------------------------------------------------ config lookup, defaults
def test_study_cfg_accepts_the_section_the_subsection_or_the_whole_config():
    assert A._study_cfg({"segmentation": CFG}, "hhi") is CFG["hhi"]
    assert A._study_cfg(CFG, "hri") is CFG["hri"]
    assert A._study_cfg(CFG["hhi"], "hhi") is CFG["hhi"]
    assert A._study_cfg(CFG["hri"], "hri") is CFG["hri"]


def test_detect_candidates_defaults_to_phhi():
    t = np.arange(6) * 0.5
    z = np.zeros(6)
    step = np.array([0.0, 0.0, 10.0, 10.0, 10.0, 10.0])
    table = pd.DataFrame({"time": t, "pos_x": z, "pos_y": z, "pos_z": z, "rot_x": z,
                          "F_E_y": step, "F_E_z": z, "F_S_y": -step, "F_S_z": z,
                          "tau_E_x": step, "tau_S_x": -step})
    hhi = {**CFG["hhi"], "smoothing_s": 0.1, "baseline_window_s": 100.0,
           "baseline_quantile": 0.0, "restrict_to_airborne": False,
           "ct_force_threshold_N": 9.0, "cr_torque_threshold_Nm": 9.0}
    # static object, opposing forces and torques of 10 from t = 1 s to the end (+ dt)
    cand = A.detect_candidates(table, [], {"segmentation": {"hhi": hhi}})
    assert cand.values.tolist() == [[1.0, 3.0, "CT"], [1.0, 3.0, "CR"]]
