"""Tests of ``hapsal.segmentation.stage`` (src/hapsal/segmentation/stage.py), by behaviour."""

from __future__ import annotations

import json
import logging
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from segmentation_data import fake_readers, seg_cfg, write_annotation

import hapsal.io.readers as readers
from hapsal.config import ConfigError
from hapsal.segmentation import stage as stage_mod
from hapsal.segmentation.stage import segment_diagnostics, segment_trial_files, uses_events

# ------------------------------------------------------------------------------------------
# Tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# The stage on one trial's files (annotation / logged events / force patterns, Section 2.1.5,
# 3.2.1.2), what it logs and records as provenance, the event inputs of a raw pHRI trial, and
# the complete text of the input errors (they must name the file, the field and the fix).

ROOT = Path(__file__).resolve().parents[2]


CFG = seg_cfg(yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())[
    "segmentation"])


FS = 125.0


# ------------------------------------------------------------------ the stage on files
def _hri_torque(tmp_path: Path, duration=4.0) -> Path:
    t = np.arange(0.0, duration, 1 / FS)
    z = np.zeros_like(t)
    table = pd.DataFrame({"time": t, "pos_x": 0.35 + z, "pos_y": z, "F_H_x": z, "F_H_y": z,
                          "F_R_x": z, "F_R_y": z})
    path = tmp_path / "T01.parquet"
    table.to_parquet(path)
    return path


def _hri_meta(proactive):
    return {"study": "hri", "scenario": "TS3", "trial": "T01",
            "events": {"start_s": 0.0, "robot_proactive_s": proactive,
                       "robot_follower_s": [], "target_switch_s": None,
                       "target_reached_s": None, "parked_s": 4.0}}


# ------------------------------------------------------------------ method choice
def test_uses_events_only_for_hri_with_the_events_method():
    with pytest.raises(ConfigError, match=re.escape(  # required: no code default (issue 24)
            "test: segmentation.hri.method: not passed by the rule")):
        uses_events("hri", seg_cfg({"hri": {}}))
    assert uses_events("hri", seg_cfg({"hri": {"method": "events"}})) is True
    assert uses_events("hri", seg_cfg({"hri": {"method": "forces"}})) is False
    assert uses_events("hhi", seg_cfg({"hri": {"method": "events"}})) is False
    assert uses_events("hhi", seg_cfg({})) is False  # pHHI reads no hri key


def test_segment_diagnostics_of_an_empty_segmentation():
    seg = pd.DataFrame(columns=["t_start", "t_end", "behaviour", "method"])
    assert segment_diagnostics(seg) == {"method": None, "segments_found": 0}
    seg.attrs["missing"] = [(np.int64(0), np.str_("CT"))]
    d = segment_diagnostics(seg)
    assert d == {"method": None, "segments_found": 0, "missing": [[0, "CT"]]}
    assert type(d["missing"][0][0]) is int and type(d["missing"][0][1]) is str


def test_plain_turns_numpy_scalars_into_python():
    assert type(stage_mod._plain(np.float64(2.5))) is float
    assert type(stage_mod._plain(np.int64(3))) is int
    assert stage_mod._plain("CT") == "CT"


def test_segment_trial_files_events_branch_logs_and_returns_inputs(monkeypatch, tmp_path,
                                                                  caplog):
    torque = _hri_torque(tmp_path)
    raw = tmp_path / "raw" / "T01.parquet"
    meta = _hri_meta([0.8])
    calls = fake_readers(monkeypatch, meta, None)
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.stage"):
        seg, inputs = segment_trial_files("hri", CFG, torque, {"scenario": "TS3",
                                                               "trial": "T01"}, raw_path=raw)
    # TS3 expects CD; the robot turns proactive at 0.8 s: a follower lead-in is harmony
    assert seg["behaviour"].tolist() == ["WH", "CD"]
    np.testing.assert_allclose(seg[["t_start", "t_end"]].to_numpy(), [[0.0, 0.8], [0.8, 4.0]])
    assert set(seg["method"]) == {"events"}
    assert inputs == [torque, str(raw.with_suffix(".json"))]
    assert calls == [("sidecar", raw.with_suffix(".json"))]
    msgs = [r.getMessage() for r in caplog.records if r.name == "hapsal.segmentation.stage"]
    assert msgs == [
        "segment: events of T01: start_s=0.000(logged) robot_proactive_s=[0.800](logged) "
        "robot_follower_s=[](logged) target_switch_s=none(none) target_reached_s=none(none) "
        "parked_s=4.000(logged)",
        "segment: trial T01 (TS3, events): 2 segment(s) found for 1 expected, 0 candidate(s) "
        "dropped, 0 expected behaviour(s) missing",
    ]


def test_segment_trial_files_events_branch_logs_missing(monkeypatch, tmp_path, caplog):
    torque = _hri_torque(tmp_path)
    meta = _hri_meta([])  # never proactive: the expected CD cannot be placed
    del meta["trial"]  # the raw file's stem names the trial then
    fake_readers(monkeypatch, meta, None)
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.stage"):
        seg, _ = segment_trial_files("hri", CFG, torque,
                                     {"scenario": "TS3"}, raw_path=tmp_path / "T09.parquet")
    assert seg["behaviour"].tolist() == ["WH"]
    assert seg.attrs["missing"] == [(0, "CD")]
    msgs = [r.getMessage() for r in caplog.records if r.name == "hapsal.segmentation.stage"]
    assert msgs[0].startswith("segment: events of T09: start_s=0.000(logged)")
    assert msgs[1:] == [
        "segment: expected behaviour(s) not placed: [(0, 'CD')]",
        "segment: trial None (TS3, events): 1 segment(s) found for 1 expected, 0 candidate(s) "
        "dropped, 1 expected behaviour(s) missing",
    ]


def test_segment_trial_files_force_pattern_branch(monkeypatch, tmp_path, caplog):
    torque = tmp_path / "T02.parquet"
    pd.DataFrame({"time": [0.0, 0.5, 1.0]}).to_parquet(torque)
    seen = {}

    def fake_segment_trial(table, expected, cfg, study):
        seen.update(columns=list(table.columns), expected=expected, cfg=cfg, study=study)
        seg = pd.DataFrame({"t_start": [0.0], "t_end": [0.5], "behaviour": ["HR"],
                            "method": ["auto"]})
        seg.attrs["dropped"] = [{"t_start": 0.6, "t_end": 0.9, "behaviour": "HT",
                                 "reason": "kind_not_expected"}]
        seg.attrs["missing"] = [(1, "CT")]
        return seg

    monkeypatch.setattr(stage_mod, "segment_trial", fake_segment_trial)
    cfg = seg_cfg({"hhi": {}, "hri": {"method": "events"}})
    with caplog.at_level(logging.INFO, logger="hapsal.segmentation.stage"):
        seg, inputs = segment_trial_files("hhi", cfg, torque, {"scenario": "Sc1",
                                                               "trial": "T02"})
    assert seen == {"columns": ["time"], "expected": ["HR", "CT"], "cfg": cfg, "study": "hhi"}
    assert inputs == [torque] and seg["behaviour"].tolist() == ["HR"]
    msgs = [r.getMessage() for r in caplog.records if r.name == "hapsal.segmentation.stage"]
    assert msgs == ["segment: trial T02 (Sc1, auto): 1 segment(s) found for 2 expected, "
                    "1 candidate(s) dropped, 1 expected behaviour(s) missing"]


def test_segment_trial_files_annotation_wins_over_events(tmp_path):
    ann = tmp_path / "T01.annotation.csv"
    ann.write_text("t_start,t_end,behaviour\n0.0,1.0,WH\n")
    torque = _hri_torque(tmp_path)
    seg, inputs = segment_trial_files("hri", CFG, torque, {"scenario": "TS1"}, ann,
                                      raw_path="never/read.parquet")
    assert seg["method"].tolist() == ["annotation"] and inputs == [torque, ann]


def test_annotation_label_of_the_other_study_is_an_error(tmp_path):
    # a pHRI behaviour (WH) in a pHHI annotation: the file, the row, the label and the
    # study's own classes (hapsal.protocol.HHI_BEHAVIOURS), nothing segmented
    ann = write_annotation(tmp_path, "t_start,t_end,behaviour\n0.0,1.0,HT\n1.0,2.0,WH\n")
    torque = _hri_torque(tmp_path)
    msg = (f"{ann}: row 2, column 'behaviour': 'WH' is not a pHHI behaviour (it is a pHRI "
           "one). Fix: use one of ['HT', 'CT', 'HR', 'CR'].")
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        segment_trial_files("hhi", CFG, torque, {"scenario": "Sc1"}, ann)
    ann.write_text("t_start,t_end,behaviour\n0.0,1.0,HT\n")
    msg = (f"{ann}: row 1, column 'behaviour': 'HT' is not a pHRI behaviour (it is a pHHI "
           "one). Fix: use one of ['WH', 'CD', 'CP'].")
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        segment_trial_files("hri", CFG, torque, {"scenario": "TS1"}, ann)


def test_annotation_outside_the_recording_is_an_error(tmp_path):
    # an annotation counted from 0 for a recording on an epoch clock (time ~1.7e9 s)
    torque = tmp_path / "T01.parquet"
    pd.DataFrame({"time": 1.7e9 + np.arange(0, 4.0, 0.5)}).to_parquet(torque)
    ann = write_annotation(tmp_path, "t_start,t_end,behaviour\n0.0,1.0,HT\n1.0,2.5,CR\n")
    msg = (f"{ann}: row 1: segment [0, 1) s (HT) does not overlap the recording's time range "
           "[1700000000, 1700000003.5] s (first to last sample; 2 of 2 row(s) outside). Fix: "
           "annotate in the recording's own time base: t_start and t_end in the seconds of "
           "the trial's time column (e.g. add 1700000000 s to times counted from the "
           "recording's first sample).")
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        segment_trial_files("hhi", CFG, torque, {"scenario": "Sc1"}, ann)


def test_annotation_partly_outside_the_recording_is_clipped_and_logged(tmp_path, caplog):
    torque = tmp_path / "T01.parquet"
    pd.DataFrame({"time": 10.0 + np.arange(0, 4.0, 0.5)}).to_parquet(torque)  # 10 .. 13.5 s
    ann = write_annotation(tmp_path, "t_start,t_end,behaviour\n9.0,11.0,HT\n12.0,20.0,CR\n")
    with caplog.at_level(logging.WARNING, logger="hapsal.segmentation.auto"):
        seg, _ = segment_trial_files("hhi", CFG, torque, {"scenario": "Sc1"}, ann)
    # clipped to [first sample, last sample + one period): the labels cover 10 .. 13.5 s
    assert seg[["t_start", "t_end"]].to_numpy().tolist() == [[10.0, 11.0], [12.0, 14.0]]
    assert [r.getMessage() for r in caplog.records] == [
        f"{ann}: row 1: segment [9, 11) s (HT) reaches outside the recording [10, 13.5] s; "
        "clipped to [10, 11) s",
        f"{ann}: row 2: segment [12, 20) s (CR) reaches outside the recording [10, 13.5] s; "
        "clipped to [12, 14) s"]


def test_segment_trial_files_bad_scenario_message(tmp_path):
    # the inner reason is hapsal.protocol's; the stage adds the file, the field and the fix
    pattern = (re.escape("t.parquet: scenario 'Sc1' is not a hri scenario (") + ".*Sc1.*"
               + re.escape("). Fix: correct 'scenario' in the trial's sidecar.") + "$")
    with pytest.raises(ValueError, match=pattern):
        segment_trial_files("hri", CFG, "t.parquet", {"scenario": "Sc1"})



# ------------------------------------------------------------------------------------------
# More tests written against surviving mutants of ``hapsal.segmentation`` (issue 14, point 6).
#
# Hand-worked cases for the pooled agreement's degenerate tables (no frames, one frame, one
# class: NaN where a share is undefined, and no division warnings), the error texts, the
# annotation order checks, the stage's event inputs and provenance, the helpers of the
# automatic segmentation (run ids, run ranges, dip split, baseline, conflict growth) and the
# exact thresholds of the candidate masks (Section 2.1.5, 3.2.1.3): every boundary is strict
# (``>``), as documented.

# ------------------------------------------------------------------ annotation order checks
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


# ------------------------------------------------------------------ stage
def test_segment_trial_files_annotation_columns(tmp_path):
    ann = write_annotation(tmp_path, "t_start,t_end,behaviour\n0.0,1.0,WH\n")
    seg, _ = segment_trial_files("hri", CFG, _hri_torque(tmp_path), {"scenario": "TS1"}, ann)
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



# ------------------------------------------------------------------------------------------
# Stage functions called directly (issue 14, point 1): what each hapsal subcommand runs.
#
# Each test feeds a hand-made input to one stage function and checks values worked out by
# hand (row counts, kept samples, labels, counts), not the function's own formula.

def _segments(rows):
    return pd.DataFrame(rows, columns=["t_start", "t_end", "behaviour"])


# ----------------------------------------------------------------------------- segment
def test_segment_trial_files_annotation_wins_and_bad_scenario_is_named(tmp_path):
    ann = tmp_path / "T01.annotation.csv"
    ann.write_text("t_start,t_end,behaviour\n0.0,1.0,HT\n1.5,2.0,CR\n")
    torque = _hri_torque(tmp_path)  # only its time column is read
    seg, inputs = segment_trial_files("hhi", seg_cfg({}), torque, {"scenario": "Sc1"}, ann)
    assert list(seg["behaviour"]) == ["HT", "CR"] and set(seg["method"]) == {"annotation"}
    assert inputs == [torque, ann]
    assert segment_diagnostics(seg) == {"method": "annotation", "segments_found": 2}
    with pytest.raises(ValueError, match=r"t.parquet: scenario 'ES9' is not a hhi scenario"):
        segment_trial_files("hhi", seg_cfg({}), "t.parquet", {"scenario": "ES9"}, ann)


def test_segment_diagnostics_lists_dropped_and_missing():
    seg = _segments([(0.0, 1.0, "HT")]).assign(method="auto")
    seg.attrs["dropped"] = [{"behaviour": "CP", "t_start": np.float64(2.0), "reason": "order"}]
    seg.attrs["missing"] = [(np.int64(1), "CP")]
    d = segment_diagnostics(seg)
    assert d == {"method": "auto", "segments_found": 1,
                 "dropped": [{"behaviour": "CP", "t_start": 2.0, "reason": "order"}],
                 "missing": [[1, "CP"]]}
    json.dumps(d)  # JSON-ready
