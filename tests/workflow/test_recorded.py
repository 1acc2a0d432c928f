"""Tests of the workflow (Snakefile, workflow/rules): recorded."""

from __future__ import annotations

import copy
import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.io
import yaml
from scipy.spatial.transform import Rotation
from workflow_copy import TEST_CONFIG, copy_repo, planned_jobs, snakemake

from hapsal.config import load_workflow_config
from hapsal.features.imported import TABLE_2_4_RANK
from hapsal.features.sets import plane_based_names
from hapsal.twin.hhi import simulate_subject

# ------------------------------------------------------------------------------------------
# Bringing one's own recordings, end to end on the tiny config (README, issue 11).
#
# A foreign-format pHHI subject R01 (the other lab's column names, torques in N*mm,
# positions in mm, a w-last quaternion, 120 Hz, no time column, no sidecars: everything in
# its import.yaml) and a feature-level subject F01 (per-trial .mat files of the 30
# plane-based metrics in Table 2.4 order with numeric label codes) join the two simulated
# 1 kHz dyads of the tiny config. Both fixtures are made here: R01's signals come from the
# pHHI twin run at 120 Hz (physics_substeps 9, i.e. ~1 kHz integration), F01's features
# are the plane-based columns of S02's feature table. Chapter 3 and the report are off
# (this is Chapter 2 data).

ONLY_CH2 = "chapter2_only.yaml"


R01_ROW = "R01\thhi\tmain\trecorded\t\trecorded/R01"


F01_ROW = "F01\thhi\tmain\tfeatures\t\trecorded/F01"


PLAN = [("T01", "Sc4"), ("T02", "Sc5")]  # the tiny config's trial order


NAMES = {"E": "a", "S": "b"}  # the other lab calls the sensors a and b


CODES = {"HT": 1, "CT": 2, "HR": 3, "CR": 4}


# Jobs that depend on the set of pHHI subjects (with Chapter 3 and the report off).
# The twin-only label ablation's features and dataset (features_truth_hhi, dataset_truth_hhi)
# and the segmentation agreement use the simulated dyads only, so they must not rerun;
# the ablation table compares with the auto-label WPB/FPB runs, so it does.
AGGREGATES = {"dataset": 1, "train_rf_hhi": 6, "train_alt_hhi": 2,
              "forward_hhi_01_03": 1, "compare": 1, "summarize_hhi": 1,
              "figures_chapter2": 1, "all": 1,
              # Chapter 2 robustness: K = 2 repeated splits (one job fits a split's 6 sets;
              # the draw T02 is the default split: the classification forests), 25/50 Hz
              "train_split_hhi": 1, "repeated_splits_hhi": 1, "figures_robustness_hhi": 1,
              "dataset_rate_hhi": 1, "train_rate_hhi": 1, "rate_sensitivity_hhi": 1,
              "label_ablation_hhi": 1}


def _snakemake(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return snakemake(cwd, *args, configfiles=(TEST_CONFIG, ONLY_CH2))


def _planned(cwd: Path, *targets: str) -> dict[str, int]:
    return planned_jobs(cwd, *targets, configfiles=(TEST_CONFIG, ONLY_CH2))


def _with_rows(work: Path, *rows: str):
    sheet = work / "config/test/subjects.tsv"
    original = sheet.read_text()

    class _Rows:
        def __enter__(self):
            sheet.write_text(original.rstrip("\n") + "\n" + "\n".join(rows) + "\n")

        def __exit__(self, *exc):
            sheet.write_text(original)

    return _Rows()


def make_foreign_subject(folder: Path, config: dict) -> None:
    """R01 as the other lab exported it: CSV, own names, N*mm, mm, quaternion, 120 Hz."""
    from hapsal.config_models import typed

    twin = copy.deepcopy(config["twin_hhi"])
    twin.update(sample_rate_hz=120, physics_substeps=9)
    folder.mkdir(parents=True)
    column_map = {}
    for sim in simulate_subject(typed("twin_hhi", twin), "R01", 1101, PLAN):
        d = sim.data
        out = pd.DataFrame()
        for k, tag in NAMES.items():
            for axis in "xyz":
                out[f"force_{axis}_{tag}"] = d[f"{k}_F{axis}"]
                out[f"moment_{axis}_{tag}"] = d[f"{k}_T{axis}"] * 1000.0  # N*mm
                column_map[f"{k}_F{axis}"] = f"force_{axis}_{tag}"
                column_map[f"{k}_T{axis}"] = f"moment_{axis}_{tag}"
        for axis in "xyz":
            out[f"box_{axis}_mm"] = d[f"pos_{axis}"] * 1000.0
            column_map[f"pos_{axis}"] = f"box_{axis}_mm"
        quat = Rotation.from_euler("XYZ", d[["rot_x", "rot_y", "rot_z"]].to_numpy()).as_quat()
        out[["qx", "qy", "qz", "qw"]] = quat  # scalar last, as scipy / ROS write it
        out.to_csv(folder / f"{sim.meta['trial']}.csv", index=False)  # no time column
        sensors = sim.meta["sensors"]
    spec = {
        "study": "hhi",
        "sample_rate_hz": 120,
        "time_source": "sample_rate",
        "column_map": column_map,
        "units": {f"{k}_T{a}": "N*mm" for k in NAMES for a in "xyz"}
        | {f"pos_{a}": "mm" for a in "xyz"},
        "orientation": {"format": "quaternion_xyzw", "columns": ["qx", "qy", "qz", "qw"]},
        "sensors": {k: {"position_m": sensors[k]["position_m"],
                        "rotation_sensor_to_object": sensors[k]["rotation_sensor_to_object"],
                        "calibration": "Mini40/SI-40-2"} for k in NAMES},
        "scenarios": dict(PLAN),
    }
    (folder / "import.yaml").write_text(yaml.safe_dump(spec, sort_keys=False))


def make_feature_subject(folder: Path, source: Path) -> None:
    """F01: one .mat per trial, a 30-column matrix in Table 2.4 order plus label codes."""
    folder.mkdir(parents=True)
    feats = pd.read_parquet(source)
    for trial, block in feats.groupby("trial"):
        scipy.io.savemat(folder / f"{trial}.mat", {
            "features": block[list(TABLE_2_4_RANK)].to_numpy(),
            "label": block["label"].map(CODES).to_numpy(dtype=float),
            "time": block["time"].to_numpy(),
        })
    (folder / "import.yaml").write_text(yaml.safe_dump({
        "study": "hhi", "sample_rate_hz": 1000,
        "features": {"order": "table_2_4_rank", "label_codes": {v: k for k, v in CODES.items()}},
    }))


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    work = copy_repo(tmp_path_factory.mktemp("recorded"))
    (work / ONLY_CH2).write_text("stages: {chapter3: false, report: false}\n")
    config = load_workflow_config(work / "config/config.yaml", (work / TEST_CONFIG,))
    make_foreign_subject(work / "recorded/R01", config)
    _snakemake(work, "--cores", "2")  # the simulated dyads alone
    make_feature_subject(work / "recorded/F01", work / "results/hhi/features/S02.parquet")
    return work


@pytest.mark.slow
def test_adding_a_foreign_subject_plans_only_its_jobs_and_the_aggregates(work):
    assert _planned(work) == {}
    with _with_rows(work, R01_ROW):
        jobs = _planned(work)
    own = {"torque_hhi": 1, "segment_hhi": 1, "features": 1}
    assert jobs == {**own, **AGGREGATES, "loso_fold_hhi": 3}
    with _with_rows(work, F01_ROW):
        jobs = _planned(work)
    assert jobs == {"import_features_hhi": 1, **AGGREGATES, "loso_fold_hhi": 3}


@pytest.mark.slow
def test_foreign_and_feature_level_subjects_run_next_to_simulated_ones(work):
    with _with_rows(work, R01_ROW, F01_ROW):
        _snakemake(work, "--cores", "2")
        r = work / "results"
        # R01 kept its 120 Hz through torque and features.
        torque = pd.read_parquet(r / "hhi/torque/R01/T01.parquet")
        np.testing.assert_allclose(np.diff(torque["time"]), 1 / 120.0, rtol=1e-9)
        side = json.loads((r / "hhi/torque/R01/T01.json").read_text())
        assert side["sample_rate_hz"] == 120 and side["subject"] == "R01"
        assert side["scenario"] == "Sc4" and "warnings" not in side
        import pyarrow.parquet as pq
        meta = json.loads(pq.read_schema(r / "hhi/features/R01.parquet").metadata[b"hapsal"])
        assert meta == {"sample_rate_hz": {"T01": 120.0, "T02": 120.0}}
        # The dataset thinned each trial from its own rate to the training rate.
        target = load_workflow_config(work / "config/config.yaml", (work / TEST_CONFIG,))[
            "classification"]["hhi"]["rate_hz"]
        assert 1000 % target != 0 or 120 % target != 0  # R01's ratio is not an integer
        data = pd.read_parquet(r / "hhi/dataset.parquet")
        feats = {s: pd.read_parquet(r / f"hhi/features/{s}.parquet") for s in ("S01", "R01")}
        for s, rate in (("S01", 1000), ("R01", 120)):
            n_in = feats[s].groupby("trial").size()
            n_out = data[data["subject"] == s].groupby("trial").size()
            # One row per grid point k / target <= last row time (n - 1) / rate.
            expected = (np.floor((n_in - 1) * target / rate + 1e-9) + 1).astype(int)
            assert (n_out == expected).all(), (s, n_in, n_out)
        # F01 has only plane-based metrics: in WPB runs, out of FSB/TSB/WSB (and said so).
        f01 = data[data["subject"] == "F01"]
        assert len(f01) > 0 and f01[plane_based_names()].notna().all().all()
        assert f01["M_EE_F"].isna().all()
        for fset in ("FSB", "TSB", "WSB"):
            m = json.loads((r / f"hhi/classification/{fset}_rf/metrics.json").read_text())
            assert m["excluded_subjects"] == ["F01"]
        for fset in ("FPB", "TPB", "WPB"):
            m = json.loads((r / f"hhi/classification/{fset}_rf/metrics.json").read_text())
            assert "excluded_subjects" not in m
        preds = pd.read_parquet(r / "hhi/classification/WPB_rf/predictions.parquet")
        assert {"S01", "S02", "R01", "F01"} <= set(preds["subject"])
        wsb = pd.read_parquet(r / "hhi/classification/WSB_rf/predictions.parquet")
        assert "F01" not in set(wsb["subject"])
        loso = pd.read_csv(r / "tables/loso_hhi.csv")
        assert {"L1O_R01", "L1O_F01", "L1O_S01", "L1O_S02"} <= set(loso["run"])
        table = pd.read_csv(r / "tables/classification_hhi.csv").set_index("run")
        assert table.loc["WSB_rf", "ci_n_subjects"] == 3  # S01, S02, R01
        assert table.loc["WPB_rf", "ci_n_subjects"] == 4
        assert _planned(work) == {}

        # A label annotation beside a feature-level table is an input of that import.
        ann = work / "recorded/F01/T01.annotation.csv"
        ann.write_text("t_start,t_end,behaviour\n0.0,1.0,HT\n")
        try:
            jobs = _planned(work)
        finally:
            ann.unlink()
        assert jobs["import_features_hhi"] == 1
        assert not {"torque_hhi", "segment_hhi", "features"} & set(jobs)
        assert _planned(work) == {}

        # Editing one subject's import.yaml re-runs that subject's jobs and the aggregates.
        spec_path = work / "recorded/R01/import.yaml"
        spec = yaml.safe_load(spec_path.read_text())
        spec["sensors"]["E"]["calibration"] = "Mini40/SI-80-4"
        spec_path.write_text(yaml.safe_dump(spec, sort_keys=False))
        jobs = _planned(work)
        assert jobs == {"torque_hhi": 1, "segment_hhi": 1, "features": 1, **AGGREGATES,
                        "loso_fold_hhi": 4}


@pytest.mark.slow
def test_adding_or_editing_an_annotation_reruns_the_subjects_segmentation(tmp_path):
    """A recorded trial's <trial>.annotation.csv is a declared input of the subject's
    segment job: adding one, or editing it, plans that job again (and nothing upstream)."""
    import os

    work = copy_repo(tmp_path / "annotated")
    (work / ONLY_CH2).write_text("stages: {chapter3: false, report: false}\n")
    config = load_workflow_config(work / "config/config.yaml", (work / TEST_CONFIG,))
    make_foreign_subject(work / "recorded/R01", config)
    target = "results/hhi/segments/R01"  # the subject's segment folder (Plan.stage_dirs)
    seg_file = work / target / "T02.csv"
    ann = work / "recorded/R01/T02.annotation.csv"
    with _with_rows(work, R01_ROW):
        _snakemake(work, "--cores", "1", target)
        assert pd.read_csv(seg_file)["method"].eq("auto").all()
        assert _planned(work, target) == {}
        ann.write_text("t_start,t_end,behaviour\n0.5,2.0,HT\n2.5,4.0,CT\n")  # added
        assert _planned(work, target) == {"segment_hhi": 1}
        _snakemake(work, "--cores", "1", target)
        seg = pd.read_csv(seg_file)
        assert list(seg["behaviour"]) == ["HT", "CT"] and seg["method"].eq("annotation").all()
        assert _planned(work, target) == {}
        ann.write_text("t_start,t_end,behaviour\n0.5,2.0,HT\n")  # edited
        # the folder's mtime is the one Snakemake keeps in it
        later = (work / target / ".snakemake_timestamp").stat().st_mtime + 10
        os.utime(ann, (later, later))
        assert _planned(work, target) == {"segment_hhi": 1}


def test_duplicate_and_unplanned_trial_files_of_a_recorded_subject(tmp_path):
    """Two files of one trial stop the workflow naming both; a trial file outside the
    trial plan (T13.csv for the tiny config's 2 trials) is a warning naming it."""
    work = copy_repo(tmp_path / "dup")
    (work / ONLY_CH2).write_text("stages: {chapter3: false, report: false}\n")
    folder = work / "recorded/R01"
    folder.mkdir(parents=True)
    for name in ("T01.csv", "T02.csv", "T13.csv"):  # DAG building only looks at names
        (folder / name).write_text("x\n")
    target = ("--workflow-profile", "none", "-n", "results/hhi/torque/R01")
    with _with_rows(work, R01_ROW):
        proc = _snakemake(work, *target)
        assert ("hapsal: warning: recorded/R01/T13.csv: trial not in the trial plan "
                "(hhi.trial_order / twin_hri training or validation plan); the workflow "
                "ignores it. Fix: rename it after a planned trial, or move it out of the "
                "subject's folder.") in proc.stdout + proc.stderr
        (folder / "T01.parquet").write_text("x\n")
        proc = snakemake(work, *target, configfiles=(TEST_CONFIG, ONLY_CH2), check=False)
        assert proc.returncode != 0
        assert ("subject R01: trial T01 has 2 files: recorded/R01/T01.parquet and "
                "recorded/R01/T01.csv. Fix: keep one of them (move the other out of "
                "'recorded/R01').") in proc.stdout + proc.stderr


def test_figure_3_9_of_a_recorded_validation_subject_reads_its_trials_through_its_io(
        tmp_path):
    """Fig. 3.9 draws the first validation subject's C3 trials; when that subject is
    recorded (CSV, import.yaml), the figure job is passed the subject's io and declares its
    import.yaml, as the subject's torque and task-metrics jobs are; a simulated subject's
    figure job gets no io (its Parquet and sidecars are read as the twin wrote them)."""
    from recorded_data import recorded_hri_subject

    work = copy_repo(tmp_path / "fig39")
    folder = work / "recorded/RV00"
    recorded_hri_subject(folder)  # T01.csv and import.yaml; the plan's trials as names
    for k in range(1, 16):  # the tiny plan's 15 validation trials (C1-C3, C3_oracle)
        (folder / f"V{k:02d}.csv").write_text("x\n")  # DAG building only looks at names
        (folder / f"V{k:02d}.json").write_text("{}\n")  # a validation trial's condition
    (folder / "T01.csv").unlink()
    (folder / "T01.json").unlink()
    sheet = work / "config/test/subjects.tsv"
    rows = sheet.read_text().splitlines()
    first_valid = next(i for i, r in enumerate(rows) if "\tvalidation\t" in r)
    target = ("-n", "-p", "--forcerun", "figures_chapter3", "results/figures/fig3_9_online_c3.png")
    simulated = snakemake(work, *target).stdout
    assert "hapsal figure chapter3" in simulated and "--io-json" not in simulated.split(
        "hapsal figure chapter3")[1].split("\n\n")[0]
    rows.insert(first_valid, "RV00\thri\tvalidation\trecorded\t\trecorded/RV00")
    sheet.write_text("\n".join(rows) + "\n")
    out = snakemake(work, *target).stdout
    job = out[out.index("rule figures_chapter3"):]
    job = job[:job.index("hapsal figure chapter3")] + job[job.index("hapsal figure chapter3"):
                                                          ].split("\n\n")[0]
    assert "recorded/RV00/import.yaml" in job and "recorded/RV00/V03.csv" in job
    assert "--subject RV00 --io-json" in job
