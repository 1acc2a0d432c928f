# Helpers shared by all rules: config/sheet validation, subject and trial lists,
# per-stage config sections passed to the `hapsal` command line.

import json
import sys
from pathlib import Path

import pandas as pd
from snakemake.utils import validate

validate(config, schema="../schemas/config.schema.yaml")

# The rules call the package's own command line from the running interpreter's env.
_bin = Path(sys.executable).parent / "hapsal"
HAPSAL = str(_bin) if _bin.exists() else f"{sys.executable} -m hapsal.cli"


def _fail(message):
    raise ValueError(message)


def load_subject_sheet(path):
    """Read and validate the subject sheet (one row per subject)."""
    if not Path(path).exists():
        _fail(f"{path}: subject sheet not found. Fix: set `subjects:` in the config.")
    sheet = pd.read_csv(path, sep="\t", dtype=str, keep_default_na=False, comment="#")
    validate(sheet, schema="../schemas/subjects.schema.yaml")
    dup = sheet["subject"][sheet["subject"].duplicated()].unique()
    if len(dup):
        _fail(
            f"{path}: column 'subject': duplicate id(s) {', '.join(dup)}. "
            "Fix: give every subject a unique id."
        )
    for row in sheet.itertuples():
        if row.source == "simulated" and not row.seed:
            _fail(
                f"{path}: subject {row.subject}: 'seed' is empty for a simulated subject. "
                "Fix: give an integer seed."
            )
        if row.source == "recorded":
            if not row.path:
                _fail(
                    f"{path}: subject {row.subject}: 'path' is empty for a recorded subject. "
                    "Fix: point it at the folder holding the subject's trial files."
                )
            if not Path(row.path).is_dir() or not any(Path(row.path).iterdir()):
                _fail(
                    f"{path}: subject {row.subject}: folder '{row.path}' is missing or empty. "
                    "Fix: copy the recorded trials there (docs/data_formats.md)."
                )
    return sheet.set_index("subject", drop=False)


SUBJECTS = load_subject_sheet(config["subjects"])


def _check_orphan_raw_folders():
    """Trial files under raw/<study>/ must belong to a subject row."""
    for study in ("hhi", "hri"):
        base = Path("raw") / study
        if not base.is_dir():
            continue
        known = set(SUBJECTS.index[SUBJECTS["study"] == study])
        for d in sorted(p for p in base.iterdir() if p.is_dir()):
            if d.name not in known and any(d.glob("*.parquet")):
                _fail(
                    f"{d}: has trial files but no row in {config['subjects']}. Fix: add a "
                    f"row for subject '{d.name}' or move the folder out of raw/."
                )


_check_orphan_raw_folders()


def subjects(study, experiment=None, source=None):
    sel = SUBJECTS[SUBJECTS["study"] == study]
    if experiment is not None:
        sel = sel[sel["experiment"] == experiment]
    if source is not None:
        sel = sel[sel["source"] == source]
    return list(sel.index)


def seed_of(subject):
    return int(SUBJECTS.loc[subject, "seed"])


def section(name):
    """Canonical JSON of one config section (a param: a change re-runs only its users)."""
    return json.dumps(config[name], sort_keys=True, separators=(",", ":"))


# ---------------------------------------------------------------- pHHI trial plan
HHI_SCENARIO = {
    f"T{i + 1:02d}": sc for i, sc in enumerate(config["hhi"]["trial_order"])
}
HHI_TRIALS = list(HHI_SCENARIO)
HHI_SUBJECTS = subjects("hhi")
HHI_SIMULATED = subjects("hhi", source="simulated")


def hhi_trial_args(wildcards=None):
    return " ".join(f"{t}:{s}" for t, s in HHI_SCENARIO.items())


def raw_trial(study, subject, trial):
    """Path of one raw trial: the twin's output, or the recorded file in the sheet's path."""
    row = SUBJECTS.loc[subject]
    if row["source"] == "simulated":
        return f"raw/{study}/{subject}/{trial}.parquet"
    for ext in ("parquet", "csv", "mat"):
        cand = Path(row["path"]) / f"{trial}.{ext}"
        if cand.exists():
            return str(cand)
    _fail(
        f"{config['subjects']}: subject {subject}: no file {trial}.parquet/.csv/.mat in "
        f"'{row['path']}'. Fix: add the trial or correct the path."
    )


def annotation_dir(subject, study):
    row = SUBJECTS.loc[subject]
    return row["path"] if row["source"] == "recorded" else ""


# ---------------------------------------------------------------- targets
STAGES = config.get("stages", {})


def stage_on(name):
    return STAGES.get(name, True)


def all_targets():
    targets = []
    if HHI_SUBJECTS:
        targets += expand(
            "results/hhi/torque/{subject}/{trial}.parquet",
            subject=HHI_SUBJECTS,
            trial=HHI_TRIALS,
        )
        if stage_on("chapter2"):
            targets += chapter2_targets()
    if stage_on("chapter3"):
        targets += chapter3_targets()
    if stage_on("report"):
        targets += report_targets()
    return targets
