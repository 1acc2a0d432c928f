"""The `hapsal` command line on reviewers' own files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.stats import f_oneway


def _hapsal(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hapsal.cli", *args],
                          capture_output=True, text=True)


@pytest.fixture
def long_csv(tmp_path):
    rng = np.random.default_rng(3)
    rows = []
    for s in range(6):
        for c, shift in (("C1", 0.0), ("C2", 1.0), ("C3", 2.5)):
            rows.append({"subject": f"P{s}", "condition": c,
                         "force": 5.0 + shift + 0.3 * s + rng.normal(0, 0.4)})
    path = tmp_path / "metrics.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def test_anova_command_writes_tables_equal_to_the_library(long_csv, tmp_path):
    out = tmp_path / "stats"
    proc = _hapsal("anova", "--input", str(long_csv), "--dv", "force", "--between",
                   "condition", "--within", "condition", "--subject", "subject",
                   "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    # independent reference: scipy's one-way ANOVA, not the library call the CLI makes
    df = pd.read_csv(long_csv)
    ref = f_oneway(*(g["force"].to_numpy() for _, g in df.groupby("condition")))
    anova = pd.read_csv(out / "anova.csv")
    assert anova.loc[0, "F"] == pytest.approx(ref.statistic, rel=1e-10)
    assert anova.loc[0, "p_unc"] == pytest.approx(ref.pvalue, rel=1e-8)
    assert (anova.loc[0, "ddof1"], anova.loc[0, "ddof2"]) == (2, 15)
    tukey = pd.read_csv(out / "tukey.csv")
    assert list(tukey["A"] + tukey["B"]) == ["C1C2", "C1C3", "C2C3"]
    # C3 - C1 = 2.5 by construction (noise sd 0.4 / sqrt(6))
    diff = tukey.loc[(tukey["A"] == "C1") & (tukey["B"] == "C3"), "diff"].iloc[0]
    assert diff == pytest.approx(-2.5, abs=0.6)
    assert {"ci_low", "ci_high", "p_tukey"} <= set(tukey.columns)
    rm = pd.read_csv(out / "rm_anova.csv")
    assert rm.loc[0, "p_GG_corr"] < 0.05


def test_anova_command_rejects_within_without_subject(long_csv, tmp_path):
    proc = _hapsal("anova", "--input", str(long_csv), "--dv", "force", "--between",
                   "condition", "--within", "condition", "--out", str(tmp_path / "x"))
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("hapsal: error: --within and --subject go together")


def test_anova_command_names_a_missing_column(long_csv, tmp_path):
    proc = _hapsal("anova", "--input", str(long_csv), "--dv", "speed", "--between",
                   "condition", "--out", str(tmp_path / "x"))
    assert proc.returncode == 2
    assert "speed" in proc.stderr and "metrics.csv" in proc.stderr
    assert not (tmp_path / "x" / "anova.csv").exists()


# ----------------------------------------------------------------------------- logging
def _features_inputs(tmp_path):
    """One 10-sample torque table (+ sidecar) and its segments: 3 HT and 3 CP samples."""
    import json

    t = np.arange(10) / 100.0
    cols = {"time": t}
    for k, fx in (("E", 10.0), ("S", -4.0)):
        for a in "xyz":
            cols[f"F_{k}_{a}"] = np.full(10, fx if a == "x" else 0.0)
            cols[f"tau_{k}_{a}"] = np.full(10, 0.5 if a == "z" else 0.0)
    torque = tmp_path / "T01.parquet"
    pd.DataFrame(cols).to_parquet(torque)
    torque.with_suffix(".json").write_text(json.dumps(
        {"subject": "S01", "trial": "T01", "scenario": "Sc1", "sample_rate_hz": 100.0}))
    seg = tmp_path / "T01.csv"
    seg.write_text("t_start,t_end,behaviour\n0.02,0.05,HT\n0.07,0.2,CP\n")
    return torque, seg


def test_log_level_sets_the_stage_report_and_not_the_outputs(tmp_path, capsys):
    from hapsal.cli import main

    torque, seg = _features_inputs(tmp_path)
    outs = {}
    for level in ("INFO", "WARNING", "DEBUG"):
        out = tmp_path / level / "features.parquet"
        argv = ["features", "--params-json", '{"eps": 1e-9}', "--torque", str(torque),
                "--segments", str(seg), "--out", str(out)]
        main(argv if level == "INFO" else ["--log-level", level, *argv])  # INFO: default
        outs[level] = (out.read_bytes(), capsys.readouterr().err)
    info = outs["INFO"][1].splitlines()
    assert info == ["hapsal: info: features: 1 trial(s), 10 sample(s) read, 6 labelled "
                    "sample(s) kept; rows per class: CP=3, HT=3"]
    assert outs["WARNING"][1] == ""
    assert outs["INFO"][0] == outs["WARNING"][0] == outs["DEBUG"][0]  # same bytes


def test_log_level_rejects_unknown_levels():
    proc = _hapsal("--log-level", "LOUD", "anova", "--help")
    assert proc.returncode == 2 and "invalid choice: 'LOUD'" in proc.stderr


def test_segment_provenance_records_the_diagnostics(tmp_path):
    import json

    torque, _ = _features_inputs(tmp_path)
    ann = tmp_path / "ann"
    ann.mkdir()
    (ann / "T01.annotation.csv").write_text("t_start,t_end,behaviour\n0.0,0.05,HT\n")
    out = tmp_path / "seg" / "T01.csv"
    proc = _hapsal("segment", "--params-json", "{}", "--inputs", str(torque), "--outputs",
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

    torque, _ = _features_inputs(tmp_path)
    given = tmp_path / "given" / "T01.annotation.csv"
    given.parent.mkdir()
    given.write_text("t_start,t_end,behaviour\n0.0,0.03,HT\n0.03,0.09,CP\n")
    folder = tmp_path / "folder"
    folder.mkdir()
    (folder / "T01.annotation.csv").write_text("t_start,t_end,behaviour\n0.0,0.05,HT\n")
    out = tmp_path / "seg" / "T01.csv"
    main(["segment", "--params-json", "{}", "--inputs", str(torque), "--outputs", str(out),
          "--annotations", str(given), "--annotation-dir", str(folder)])
    seg = pd.read_csv(out)
    assert list(seg["behaviour"]) == ["HT", "CP"] and set(seg["method"]) == {"annotation"}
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
