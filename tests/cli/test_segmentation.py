"""``hapsal segment --study hri --q-start``: the event segmentation's Q_START (eq. 3.2) is the
reading the command line names, and the provenance records it.

The trial is the hand-made one of tests/segmentation/test_hri_events.py: a follower lead-in moves
the object from (1, 0) to (0, 0) before the robot turns proactive at 2 s, so the readings
disagree: ``estimate`` (Q_START = (0, 0)) finds the robot's parking conflict at 4.5 s,
``trial_start`` (Q_START = (1, 0)) makes the human the nearer partner and finds none.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from recorded_data import features_inputs, hapsal

from hapsal.cli import main

PARAMS = json.dumps({"hri": {"method": "events",
                             "events": {"reaction_s": 0.35, "smoothing_s": 0.2}}})


def _files(tmp_path):
    t = np.arange(800) * 0.01
    tau = np.clip(t - 2.0, 0.0, 3.5)
    x = np.where(t < 2.0, 1.0 - 0.5 * t,
                 0.3 * (tau / 2 - 3.5 / (4 * np.pi) * np.sin(2 * np.pi * tau / 3.5)))
    torque = tmp_path / "torque" / "T01.parquet"
    torque.parent.mkdir()
    pd.DataFrame({"time": t, "pos_x": x, "pos_y": 0.0, "F_H_x": 10.0 + 8.0 * np.abs(t - 4.5),
                  "F_H_y": 0.0, "F_R_x": -5.0, "F_R_y": 0.0}).to_parquet(torque)
    meta = {"subject": "S01", "trial": "T01", "scenario": "TS5", "robot_target": "B",
            "human_targets": ["A", "A"],
            "geometry": {"targets": {"B": [0.525, 0.0], "A": [0.8, 0.0]}},
            "events": {"start_s": 0.0, "robot_proactive_s": [2.0], "robot_follower_s": [],
                       "target_switch_s": None, "parked_s": 8.0}}
    torque.with_suffix(".json").write_text(json.dumps(meta))
    raw = tmp_path / "raw" / "T01.csv"  # only its sidecar is read (the events are logged)
    raw.parent.mkdir()
    eye = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    raw.with_suffix(".json").write_text(json.dumps(
        {**meta, "study": "hri", "sample_rate_hz": 100.0, "units": {},
         "sensors": {k: {"position_m": [0, 0, 0], "rotation_sensor_to_object": eye}
                     for k in ("H", "R")}}))
    return torque, raw


@pytest.mark.parametrize("q_start, rows", [
    ("estimate", [[0.0, 4.5, "WH"], [4.5, 8.0, "CP"]]),
    ("trial_start", [[0.0, 8.0, "WH"]]),
])
def test_segment_uses_the_q_start_reading_it_is_given(tmp_path, q_start, rows):
    torque, raw = _files(tmp_path)
    out = tmp_path / "seg" / "T01.csv"
    main(["segment", "--study", "hri", "--params-json", PARAMS, "--inputs", str(torque),
          "--raw", str(raw), "--q-start", q_start, "--outputs", str(out)])
    seg = pd.read_csv(out)
    got = seg[["t_start", "t_end", "behaviour"]].values.tolist()
    assert [[pytest.approx(a, abs=1e-9), pytest.approx(b, abs=1e-9), c] for a, b, c in rows] \
        == got
    prov = json.loads((tmp_path / "seg" / "T01.csv.prov.json").read_text())
    assert prov["q_start"] == q_start


def test_segment_default_q_start_is_trial_start(tmp_path):
    torque, raw = _files(tmp_path)
    out = tmp_path / "seg" / "T01.csv"
    main(["segment", "--study", "hri", "--params-json", PARAMS, "--inputs", str(torque),
          "--raw", str(raw), "--outputs", str(out)])
    assert pd.read_csv(out)["behaviour"].tolist() == ["WH"]
    assert json.loads((tmp_path / "seg" / "T01.csv.prov.json").read_text())["q_start"] \
        == "trial_start"


def test_segment_rejects_an_unknown_q_start(tmp_path, capsys):
    torque, raw = _files(tmp_path)
    with pytest.raises(SystemExit):
        main(["segment", "--study", "hri", "--params-json", PARAMS, "--inputs", str(torque),
              "--raw", str(raw), "--q-start", "start", "--outputs", str(tmp_path / "o.csv")])
    assert "invalid choice: 'start'" in capsys.readouterr().err



# ------------------------------------------------------------------------------------------
# The `hapsal` command line on reviewers' own files.

def test_segment_provenance_records_the_diagnostics(tmp_path):
    import json

    torque, _ = features_inputs(tmp_path)
    ann = tmp_path / "ann"
    ann.mkdir()
    (ann / "T01.annotation.csv").write_text("t_start,t_end,behaviour\n0.0,0.05,HT\n")
    out = tmp_path / "seg" / "T01.csv"
    proc = hapsal("segment", "--params-json", "{}", "--inputs", str(torque), "--outputs",
                  str(out), "--annotation-dir", str(ann))
    assert proc.returncode == 0, proc.stderr
    prov = json.loads(Path(str(out) + ".prov.json").read_text())
    assert prov["segmentation"] == {"method": "annotation", "segments_found": 1}
    assert ("hapsal: info: segment: trial T01 (Sc1, annotation): 1 segment(s) found for"
            in proc.stderr)


def test_segment_reads_the_annotations_on_its_command_line(tmp_path, capsys):
    """``--annotations`` (what the workflow passes: the declared inputs) names each trial's
    file; it wins over a folder's file, is recorded as an input, and a misnamed or unmatched
    file is a one-line error with nothing written."""
    import json

    from hapsal.cli import main

    torque, _ = features_inputs(tmp_path)
    given = tmp_path / "given" / "T01.annotation.csv"
    given.parent.mkdir()
    given.write_text("t_start,t_end,behaviour\n0.0,0.03,HT\n0.03,0.09,CR\n")
    folder = tmp_path / "folder"
    folder.mkdir()
    (folder / "T01.annotation.csv").write_text("t_start,t_end,behaviour\n0.0,0.05,HT\n")
    out = tmp_path / "seg" / "T01.csv"
    main(["segment", "--params-json", "{}", "--inputs", str(torque), "--outputs", str(out),
          "--annotations", str(given), "--annotation-dir", str(folder)])
    seg = pd.read_csv(out)
    assert list(seg["behaviour"]) == ["HT", "CR"] and set(seg["method"]) == {"annotation"}
    prov = json.loads(Path(str(out) + ".prov.json").read_text())
    assert prov["segmentation"] == {"method": "annotation", "segments_found": 2}
    assert any(str(given) in json.dumps(v) for v in prov.values())
    capsys.readouterr()
    for bad, phrase in ((tmp_path / "given" / "T01.csv", "not named <trial>.annotation.csv"),
                        (tmp_path / "given" / "T09.annotation.csv", "no input trial T09")):
        bad.write_text("t_start,t_end,behaviour\n0.0,0.05,HT\n")
        out2 = tmp_path / "seg2" / "T01.csv"
        with pytest.raises(SystemExit) as ex:
            main(["segment", "--params-json", "{}", "--inputs", str(torque), "--outputs",
                  str(out2), "--annotations", str(bad)])
        assert ex.value.code == 2
        err = capsys.readouterr().err.strip()
        assert phrase in err and "Fix:" in err and "\n" not in err
        assert not out2.parent.exists() or not any(out2.parent.iterdir())


def test_segment_without_the_rules_hri_method_stops_naming_the_key(tmp_path):
    """The method is read strictly (issue 24): a rule that stopped passing
    ``segmentation.hri.method`` gets one line naming it, not the code's old ``events``."""
    torque, raw = _files(tmp_path)
    out = tmp_path / "seg" / "T01.csv"
    params = json.dumps({"hri": {"events": {"reaction_s": 0.35, "smoothing_s": 0.2}}})
    proc = hapsal("segment", "--study", "hri", "--params-json", params, "--inputs", str(torque),
                  "--raw", str(raw), "--outputs", str(out), cwd=tmp_path)
    assert proc.returncode != 0
    assert proc.stderr.strip() == (
        "hapsal: error: --params-json: segmentation.hri.method: not passed by the rule. Fix: "
        "add 'hri.method' to the rule's stage_params('segmentation', ...) in workflow/rules/, "
        "or run the stage by hand with --config FILE (the whole config).")
    assert not out.exists()


def test_segment_hri_reads_a_recorded_trial_through_its_import_spec(tmp_path):
    """P01's sidecar holds the scenario and events; study, rate, units and sensors are in
    its import.yaml. Torque and segment read the trial through the same spec, so both pass
    (without --import-spec the segment stage reported those keys missing)."""
    from recorded_data import ROOT, recorded_hri_subject

    raw = recorded_hri_subject(tmp_path / "P01")
    spec, torque = str(tmp_path / "P01/import.yaml"), tmp_path / "torque/T01.parquet"
    cfg = str(ROOT / "config/config.yaml")
    main(["torque", "--study", "hri", "--config", cfg, "--subject", "P01", "--import-spec",
          spec, "--inputs", str(raw), "--outputs", str(torque)])
    out = tmp_path / "seg/T01.csv"
    main(["segment", "--study", "hri", "--params-json", PARAMS, "--config", cfg,
          "--import-spec", spec, "--subject", "P01", "--inputs", str(torque),
          "--raw", str(raw), "--outputs", str(out)])
    seg = pd.read_csv(out)
    assert seg[["behaviour", "method"]].values.tolist() == [["WH", "events"]]
    prov = json.loads(Path(f"{out}.prov.json").read_text())
    assert {Path(p).name for p in prov["inputs"]} == {"T01.json", "import.yaml", "T01.csv",
                                                      "T01.parquet"}


def _by_resolution_files(tmp_path, mode_of: dict[str, str]):
    """Two hand-made pHHI trials of 10 frames: T01 segmented right, T02 missing half its CT."""
    torque, segments, truth = [], [], []
    rows = []
    for trial, auto_ct in (("T01", 0.6), ("T02", 0.8)):
        d = tmp_path / trial
        d.mkdir()
        t = d / f"{trial}.parquet"
        pd.DataFrame({"time": np.arange(10) * 0.1}).to_parquet(t)
        t.with_suffix(".json").write_text(json.dumps({"subject": "S01", "trial": trial}))
        s, g = d / f"{trial}.csv", d / f"{trial}.truth.csv"
        pd.DataFrame({"t_start": [auto_ct], "t_end": [1.0], "behaviour": ["CT"]}).to_csv(
            s, index=False)
        pd.DataFrame({"t_start": [0.6], "t_end": [1.0], "behaviour": ["CT"]}).to_csv(
            g, index=False)
        torque.append(str(t))
        segments.append(str(s))
        truth.append(str(g))
        if trial in mode_of:
            rows.append({"subject": "S01", "trial": trial, "scenario": "Sc1",
                         "ended": "script", "duration_s": 1.0, "conflict_mode": mode_of[trial]})
    table = tmp_path / "twin_trials.csv"
    pd.DataFrame(rows).to_csv(table, index=False)
    return ["--torque", *torque, "--segments", *segments, "--truth", *truth,
            "--twin-trials", str(table), "--classes", "HT", "CT", "HR", "CR"], table


def test_agreement_by_resolution_pools_the_trials_of_each_conflict_mode(tmp_path):
    args, _ = _by_resolution_files(tmp_path, {"T01": "hold_weakens", "T02": "subject_yields"})
    out = tmp_path / "by_resolution.csv"
    main(["agreement-by-resolution", *args, "--out", str(out)])
    ct = pd.read_csv(out).query("`class` == 'CT'").set_index("group")
    # the config's order (subject_yields before hold_weakens), then the pooled rows
    assert ct.index.tolist() == ["subject_yields", "hold_weakens", "all"]
    assert ct["recall"].tolist() == pytest.approx([0.5, 1.0, 0.75])
    assert ct.loc["subject_yields", "share_of_misses"] == pytest.approx(1.0)
    assert ct["trials"].tolist() == [1, 1, 2]


def test_agreement_by_resolution_names_a_trial_missing_from_the_twin_trials(tmp_path, capsys):
    args, table = _by_resolution_files(tmp_path, {"T01": "compromise"})
    out = tmp_path / "by_resolution.csv"
    with pytest.raises(SystemExit):
        main(["agreement-by-resolution", *args, "--out", str(out)])
    assert not out.exists()
    err = capsys.readouterr().err
    assert err.startswith(f"hapsal: error: {table}: no row for subject S01 trial T02 (of ")


def test_agreement_rejects_segments_of_another_trial(tmp_path, capsys):
    # a shifted --segments list would compare T01's truth with T02's segments silently
    args, _ = _by_resolution_files(tmp_path, {"T01": "compromise", "T02": "compromise"})
    i, j = args.index("--segments") + 1, args.index("--truth")
    args[i:j] = args[i:j][::-1]
    for cmd in ("agreement", "agreement-by-resolution"):
        call = [cmd, *args] if cmd == "agreement-by-resolution" else [
            cmd, *[a for k, a in enumerate(args) if k < args.index("--twin-trials")
                   or k > args.index("--twin-trials") + 1]]
        out = tmp_path / f"{cmd}.csv"
        with pytest.raises(SystemExit):
            main([*call, "--out", str(out)])
        assert not out.exists()
        err = capsys.readouterr().err
        assert err.startswith(f"hapsal: error: {args[i]}: --segments names trial T02 of T02, "
                              f"but its torque table {args[1]} is trial T01 of T01. Fix: ")
