"""Tests of the workflow (Snakefile, workflow/rules): faults."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml
from recorded_data import trial_frame as _trial_frame
from recorded_data import write_trial as _write_trial
from workflow_copy import HANG_S, SNAKEMAKE, TEST_CONFIG, copy_repo, snakemake

# ------------------------------------------------------------------------------------------
# Fault injection: every bad input stops with one clear line and leaves no partial output.
#
# CLI-level cases (``hapsal torque`` / ``hapsal segment`` on small recorded pHHI trials built
# here, then corrupted) check that stderr is exactly one ``hapsal: error:`` line naming the
# file, the offending column/row/value and a ``Fix:``, and that no output file remains.
# Snakemake-level cases run ``snakemake -n`` in a scratch copy of the workflow (tiny config)
# with a broken subject sheet, raw folder or config value. The last case kills a run mid-job
# (``kill -9`` of the process group) and checks that ``--rerun-incomplete`` reproduces the
# bytes of a clean run.

# ------------------------------------------------------------------ workflow copies
def _copy_repo(dst: Path) -> Path:
    return copy_repo(dst)


def _snakemake(cwd: Path, *args: str, configfiles: tuple[str, ...] = (TEST_CONFIG,),
               timeout: float = HANG_S) -> subprocess.CompletedProcess:
    # niced, as these tests always ran: they yield the cores to un-niced work beside them
    return snakemake(cwd, *args, configfiles=configfiles, check=False, nice=True,
                     timeout=timeout)


def _dry_run_fails(cwd: Path, *phrases: str,
                   configfiles: tuple[str, ...] = (TEST_CONFIG,)) -> str:
    proc = _snakemake(cwd, "-n", "--cores", "1", configfiles=configfiles)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0, text
    for phrase in phrases:
        assert phrase in text, f"{phrase!r} not in:\n{text}"
    assert not (cwd / "results").exists()
    return text


def _add_sheet_row(work: Path, row: str) -> None:
    sheet = work / "config/test/subjects.tsv"
    sheet.write_text(sheet.read_text().rstrip("\n") + "\n" + row + "\n")


# ------------------------------------------------------------------ case 12
# S01's torque folder (one directory() output per subject, Plan.stage_dirs) and a file in it
TARGET = "results/hhi/torque/S01"
TARGET_FILE = f"{TARGET}/T01.parquet"


def _digests(work: Path) -> dict[str, str]:
    """sha256 of every output under raw/ and results/ (logs and benchmarks hold times).

    Hidden ``.<name>.*.tmp`` files of the atomic writer are skipped: a kill -9 inside a
    write may leave one, and it is never an output.
    """
    files = sorted(
        p for top in ("raw", "results") for p in (work / top).rglob("*")
        if p.is_file() and "logs" not in p.parts and "benchmarks" not in p.parts
        and not (p.name.startswith(".") and p.name.endswith(".tmp"))
    )
    return {str(p.relative_to(work)): hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


_BLOCK_HOOK = '''
"""Test hook: block the process that writes $HAPSAL_TEST_BLOCK_AFTER right after writing it."""
import os

if os.environ.get("HAPSAL_TEST_BLOCK_AFTER"):
    from pathlib import Path

    import hapsal.io.atomic as _atomic

    _target = Path(os.environ["HAPSAL_TEST_BLOCK_AFTER"]).resolve()
    _orig = _atomic.write_parquet

    def write_parquet(df, path, *args, **kwargs):
        out = _orig(df, path, *args, **kwargs)
        if Path(path).resolve() == _target:
            Path(os.environ["HAPSAL_TEST_BLOCK_MARKER"]).touch()
            import threading

            threading.Event().wait()  # until killed
        return out

    _atomic.write_parquet = write_parquet
'''


def test_dry_run_of_the_clean_copy_succeeds(tmp_path: Path) -> None:
    """Control for cases 7-10: the unmodified copy plans its jobs."""
    work = _copy_repo(tmp_path)
    proc = _snakemake(work, "-n", "--cores", "1")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "simulate_hhi" in proc.stdout


# ------------------------------------------------------------------ case 7
@pytest.mark.parametrize("state", ["missing", "empty", "partial"])
def test_recorded_subject_without_files(tmp_path: Path, state: str) -> None:
    work = _copy_repo(tmp_path)
    folder = work / "recorded" / "R01"
    if state in ("empty", "partial"):
        folder.mkdir(parents=True)
    if state == "partial":  # T01 present, T02 of the trial plan missing
        _write_trial(folder, _trial_frame(n=10))
    _add_sheet_row(work, "R01\thhi\tmain\trecorded\t\trecorded/R01")
    if state == "partial":
        _dry_run_fails(work, "subject R01", "no file T02.parquet/.csv/.mat", "Fix:")
    else:
        _dry_run_fails(
            work, "subject R01", "folder 'recorded/R01' is missing or empty",
            "Fix: copy the recorded trials there",
        )


# ------------------------------------------------------------------ cases 1-6 in the DAG
def test_failed_torque_job_leaves_no_partial_outputs(tmp_path: Path) -> None:
    """A recorded subject whose T02 is bad: the job fails and T01's outputs are removed.

    ``hapsal torque`` writes trial by trial, so T01 is on disk when T02 fails; Snakemake
    must delete the failed job's outputs, and the log holds the one-line error.
    """
    work = _copy_repo(tmp_path)
    folder = work / "recorded" / "R01"
    _write_trial(folder, _trial_frame(), name="T01")
    _write_trial(folder, _trial_frame(rate_hz=950.0), name="T02")
    _add_sheet_row(work, "R01\thhi\tmain\trecorded\t\trecorded/R01")
    proc = _snakemake(work, "--cores", "1", "results/hhi/torque/R01")
    assert proc.returncode != 0, proc.stdout + proc.stderr
    assert "Error in rule torque_hhi" in proc.stdout + proc.stderr
    out_dir = work / "results/hhi/torque/R01"
    assert not out_dir.exists() or sorted(p.name for p in out_dir.iterdir()) == []
    log = (work / "results/logs/torque_hhi/R01.log").read_text()
    lines = [ln for ln in log.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("hapsal: error: recorded/R01/T02.parquet:")
    assert "declared sample_rate_hz 1000 Hz" in lines[0] and "Fix:" in lines[0]


# ------------------------------------------------------------------ case 8
def test_raw_folder_without_subject_row(tmp_path: Path) -> None:
    work = _copy_repo(tmp_path)
    _write_trial(work / "raw/hhi/S77", _trial_frame(n=10))
    _dry_run_fails(
        work, "raw/hhi/S77: has trial files but no row in config/test/subjects.tsv",
        "Fix: add a row for subject 'S77'",
    )


# ------------------------------------------------------------------ case 9
def test_duplicate_subject_id(tmp_path: Path) -> None:
    work = _copy_repo(tmp_path)
    _add_sheet_row(work, "S01\thhi\tmain\tsimulated\t1099\t")
    _dry_run_fails(
        work, "column 'subject': duplicate id(s) S01", "Fix: give every subject a unique id"
    )


# ------------------------------------------------------------------ case 9b: import specs
def test_bad_import_spec_stops_the_dry_run(tmp_path: Path) -> None:
    work = _copy_repo(tmp_path)
    folder = work / "recorded" / "R01"
    _write_trial(folder, _trial_frame(n=10))
    _write_trial(folder, _trial_frame(n=10), name="T02")
    (folder / "import.yaml").write_text("study: hhi\nunits: {E_Fx: lbf}\n")
    _add_sheet_row(work, "R01\thhi\tmain\trecorded\t\trecorded/R01")
    _dry_run_fails(work, "recorded/R01/import.yaml: units.E_Fx: 'lbf' is not one of",
                   "Fix: correct `units.E_Fx`")


def test_feature_level_subject_must_be_phhi(tmp_path: Path) -> None:
    work = _copy_repo(tmp_path)
    (work / "recorded/F01").mkdir(parents=True)
    (work / "recorded/F01/T01.csv").write_text("x\n")
    _add_sheet_row(work, "F01\thri\ttraining\tfeatures\t\trecorded/F01")
    _dry_run_fails(work, "subject F01: source 'features' is for pHHI (Chapter 2) subjects only")


# ------------------------------------------------------------------ case 10
@pytest.mark.parametrize(
    ("override", "instance", "problem"),
    [
        (
            {"classification": {"models": {"rf": {"n_estimators": 0}}}},
            "classification.models.rf.n_estimators",
            "0 is less than the minimum of 1",
        ),
        (
            {"twin_hhi": {"sample_rate_hz": -1000}},
            "twin_hhi.sample_rate_hz",
            "-1000 is less than the minimum of 100",
        ),
    ],
    ids=["rf_n_estimators_0", "twin_hhi_sample_rate_negative"],
)
def test_config_value_outside_schema(
    tmp_path: Path, override: dict, instance: str, problem: str
) -> None:
    work = _copy_repo(tmp_path)
    (work / "bad.yaml").write_text(yaml.safe_dump(override))
    _dry_run_fails(
        work, f"config: {instance}: {problem}. Fix: correct `{instance}`",
        configfiles=(TEST_CONFIG, "bad.yaml"),
    )



def test_config_without_an_hhi_only_key_stops_at_validation_not_with_a_key_error(
    tmp_path: Path,
) -> None:
    """``common.smk`` indexes ``classification.hhi.forward_max``: a config without it must
    stop at the schema (HhiStudy requires it), naming the key, before the rules read it."""
    work = _copy_repo(tmp_path)
    for rel in ("config/sections/classification.yaml", TEST_CONFIG):
        path = work / rel
        lines = path.read_text().splitlines(keepends=True)
        kept = [ln for ln in lines if not ln.lstrip().startswith("forward_max:")]
        assert len(kept) == len(lines) - 1, rel  # the key was there, once
        path.write_text("".join(kept))
    text = _dry_run_fails(work, "config: classification.hhi: 'forward_max' is a required "
                                "property. Fix: correct `classification.hhi`")
    assert "KeyError" not in text


def test_hhi_only_key_under_hri_stops_the_dry_run(tmp_path: Path) -> None:
    work = _copy_repo(tmp_path)
    (work / "bad.yaml").write_text(yaml.safe_dump(
        {"classification": {"hri": {"rate_sensitivity_hz": [25]}}}))
    _dry_run_fails(
        work, "config: classification.hri: Additional properties are not allowed "
              "('rate_sensitivity_hz' was unexpected). Fix: correct `classification.hri`",
        configfiles=(TEST_CONFIG, "bad.yaml"),
    )

@pytest.mark.slow
def test_killed_run_resumes_to_same_bytes(tmp_path: Path) -> None:
    clean = _copy_repo(tmp_path / "clean")
    proc = _snakemake(clean, "--cores", "1", TARGET, timeout=HANG_S)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    reference = _digests(clean)
    assert TARGET_FILE in reference and "raw/hhi/S01/T02.parquet" in reference

    work = _copy_repo(tmp_path / "killed")
    # Kill at a well-defined point, not after a timer: a sitecustomize hook (active only in
    # this run's processes) makes the simulate job block right after it has written its
    # first trial, and touches a marker; the kill comes once the marker exists, so the job
    # is always mid-way however slow the machine is.
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(_BLOCK_HOOK)
    first = work / "raw/hhi/S01/T01.parquet"
    marker = tmp_path / "blocked.marker"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(hook), *filter(None, [os.environ.get("PYTHONPATH")])]),
        "HAPSAL_TEST_BLOCK_AFTER": str(first), "HAPSAL_TEST_BLOCK_MARKER": str(marker)}
    run = subprocess.Popen(
        [*SNAKEMAKE, "--configfile", TEST_CONFIG, "--cores", "1", TARGET],
        cwd=work, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True, env=env,
    )
    try:
        # No timed assertion: wait for the marker (or the run ending, which is a failure).
        while not marker.exists() and run.poll() is None:
            time.sleep(0.05)
        assert marker.exists(), "the simulate job ended without reaching the kill point"
        assert first.exists()
        os.killpg(run.pid, signal.SIGKILL)  # the job's shell and hapsal share the group
    finally:
        if run.poll() is None:
            try:
                os.killpg(run.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        run.wait()
    assert not (work / "raw/hhi/S01/T02.parquet").exists(), "job was not killed mid-way"
    assert not (work / TARGET_FILE).exists()
    assert list((work / ".snakemake/incomplete").glob("*")), "killed job not marked incomplete"

    # A kill -9 leaves Snakemake's lock behind; Snakemake says so and names --unlock.
    locked = _snakemake(work, "--rerun-incomplete", "--cores", "1", TARGET, timeout=HANG_S)
    assert locked.returncode != 0
    assert "--unlock" in locked.stdout + locked.stderr
    unlock = _snakemake(work, "--unlock", "--cores", "1", TARGET, timeout=HANG_S)
    assert unlock.returncode == 0, unlock.stdout + unlock.stderr
    resume = _snakemake(work, "--rerun-incomplete", "--cores", "1", TARGET, timeout=HANG_S)
    assert resume.returncode == 0, resume.stdout + resume.stderr
    assert _digests(work) == reference
