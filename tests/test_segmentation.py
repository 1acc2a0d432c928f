"""Tests for hapsal.segmentation (auto segmentation, annotations, labels, agreement)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from sklearn.metrics import cohen_kappa_score

from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.segmentation.auto import (
    expected_sequence,
    label_samples,
    load_annotation,
    mask_to_episodes,
    match_sequence,
    segment_trial,
)

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]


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


# --------------------------------------------------------------------------- auto, pHHI
def test_sc4_cr_ht_ct_found_with_boundaries():
    events = [("CR", 7.0, 9.0), ("HT", 10.0, 12.0), ("CT", 13.5, 16.0)]
    table = _hhi_table(events)
    seg = segment_trial(table, expected_sequence("hhi", "Sc4"), CFG, "hhi")
    assert list(seg.columns) == ["t_start", "t_end", "behaviour", "method"]
    assert (seg["method"] == "auto").all()
    # HT boundaries: min-jerk speed crosses 0.05 m/s at ~12 % of the movement (0.24 s)
    _close(seg, [("CR", 7.0, 9.0), ("HT", 10.24, 11.76), ("CT", 13.5, 16.0)], tol=0.25)
    assert seg.attrs["missing"] == []


def test_sc1_hr_yaw_ramp_then_ct():
    events = [("HR", 7.0, 9.0), ("CT", 11.0, 13.0)]
    table = _hhi_table(events, seed=1)
    seg = segment_trial(table, ["HR", "CT"], CFG, "hhi")
    # yaw-rate threshold 0.15 rad/s vs peak 1.875 * 0.8 / 2 = 0.75 rad/s -> tau ~ 0.095
    _close(seg, [("HR", 7.19, 8.81), ("CT", 11.0, 13.0)], tol=0.25)


def test_two_consecutive_ht_split_at_speed_dip():
    # Two translations that blend (second starts before the first has stopped)
    events = [("HR", 7.0, 8.5), ("HT", 9.5, 11.5), ("HT", 11.3, 13.3), ("HR", 14.5, 16.0)]
    table = _hhi_table(events, seed=2)
    seg = segment_trial(table, expected_sequence("hhi", "Sc5"), CFG, "hhi")
    assert list(seg["behaviour"]) == ["HR", "HT", "HT", "HR"]
    ht = seg[seg["behaviour"] == "HT"]
    assert ht["t_end"].iloc[0] <= ht["t_start"].iloc[1]
    assert 11.0 < ht["t_end"].iloc[0] < 11.8 and 11.0 < ht["t_start"].iloc[1] < 11.8


def test_pause_and_nonexpected_kind_dropped():
    # A CR episode in a scenario that expects only HR, CT is dropped and reported.
    events = [("HR", 7.0, 9.0), ("CR", 10.0, 11.0), ("CT", 13.0, 15.0)]
    table = _hhi_table(events, seed=3)
    seg = segment_trial(table, ["HR", "CT"], CFG, "hhi")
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
    seg = segment_trial(table, ["HR", "CT"], CFG, "hhi")
    assert list(seg["behaviour"]) == ["HR"]
    assert seg.attrs["missing"] == [(1, "CT")]


def test_missing_config_key_and_column_errors():
    table = _hhi_table([("HR", 7.0, 9.0)])
    bad = {k: v for k, v in CFG["hhi"].items() if k != "ct_force_threshold_N"}
    with pytest.raises(ValueError, match="ct_force_threshold_N"):
        segment_trial(table, ["HR"], {"hhi": bad}, "hhi")
    with pytest.raises(ValueError, match="tau_S_x"):
        segment_trial(table.drop(columns="tau_S_x"), ["HR"], CFG, "hhi")
    with pytest.raises(ValueError, match="WH"):
        segment_trial(table, ["WH"], CFG, "hhi")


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


def test_hri_wh_cd_cp():
    seg = segment_trial(_hri_table(), ["WH", "CD", "WH", "CP"], CFG, "hri")
    assert list(seg["behaviour"]) == ["WH", "CD", "WH", "CP"]
    cd = seg.iloc[1]
    cp = seg.iloc[3]
    assert abs(cd["t_start"] - 4.5) < 0.3 and abs(cd["t_end"] - 6.5) < 0.3
    assert abs(cp["t_start"] - 7.0) < 0.3 and abs(cp["t_end"] - 9.0) < 0.3
    # robot lagging behind a leading human (1-4 s) is harmony, not parking conflict
    assert seg.iloc[0]["t_start"] < 1.0 and seg.iloc[0]["t_end"] > 4.3


def test_expected_sequences_tables():
    assert expected_sequence("hhi", "Sc2") == ["CR", "HT", "HT", "HR"]
    assert expected_sequence("hri", "TS11") == ["CD", "WH", "CP"]
    with pytest.raises(ValueError, match="Sc7"):
        expected_sequence("hhi", "Sc7")


# --------------------------------------------------------------------------- matching rule
def _cands(rows):
    return pd.DataFrame(rows, columns=["t_start", "t_end", "behaviour"])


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


# --------------------------------------------------------------------------- annotations
def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "S01_T03.annotation.csv"
    p.write_text(text)
    return p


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


# --------------------------------------------------------------------------- agreement
def test_agreement_hand_case():
    t = np.arange(10) + 0.5  # frames at 0.5 ... 9.5
    truth = pd.DataFrame({"t_start": [0.0, 5.0], "t_end": [4.0, 8.0], "behaviour": ["HT", "CT"]})
    auto = pd.DataFrame({"t_start": [1.0, 4.0], "t_end": [4.0, 7.0], "behaviour": ["HT", "CT"]})
    # truth: HT HT HT HT P  CT CT CT P P
    # auto : P  HT HT HT CT CT CT P  P P
    r = agreement(t, auto, truth, ["HT", "CT", "HR", "CR"])
    assert r["per_class"]["HT"]["recall"] == pytest.approx(3 / 4)
    assert r["per_class"]["HT"]["precision"] == pytest.approx(1.0)
    assert r["per_class"]["CT"]["recall"] == pytest.approx(2 / 3)
    assert r["per_class"]["CT"]["precision"] == pytest.approx(2 / 3)
    assert np.isnan(r["per_class"]["HR"]["recall"])
    # non-pause frames: 0..7 (8 frames), equal at 1,2,3,5,6 -> 5/8
    assert r["accuracy"] == pytest.approx(5 / 8)
    # hand kappa: p_o = 7/10; marginals truth (HT4, CT3, P3), auto (HT3, CT3, P4)
    p_e = (4 * 3 + 3 * 3 + 3 * 4) / 100
    assert r["kappa"] == pytest.approx((0.7 - p_e) / (1 - p_e))
    tbl = agreement_table([r, r])
    ht = tbl.set_index("class").loc["HT"]
    assert ht["n_truth"] == 8 and ht["n_both"] == 6 and ht["recall"] == pytest.approx(0.75)
    assert tbl["kappa"].iloc[0] == pytest.approx(r["kappa"])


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
