"""``hapsal task-metrics | online-quality`` (Section 3.2.2)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from hapsal.cli import (
    CliError,
    _add_config_args,
    _add_raw_io_args,
    _raw_io,
    _read_json,
    _section,
    _sidecar_of,
)

if TYPE_CHECKING:
    from hapsal.config_models import Io

#: Sidecar keys a validation trial's task-metrics row needs.
TRIAL_KEYS = ("subject", "trial", "scenario", "condition")


def _validation_sidecar(path: str, io_cfg: Io | None, subject: str | None) -> dict:
    """A validation trial's sidecar; with the subject's io (``--io-json`` /
    ``--import-spec``) its missing keys come from the import spec, as in the torque stage.
    A sidecar still lacking a key of :data:`TRIAL_KEYS` stops naming it."""
    if io_cfg is None:
        meta = _read_json(path)
    else:
        from hapsal.io.readers import read_trial_sidecar

        meta = read_trial_sidecar(Path(path), "hri", io_cfg, subject)
    missing = [k for k in TRIAL_KEYS if meta.get(k) is None]
    if missing:
        raise CliError(
            f"{path}: keys: missing {missing} (a task-metrics row needs {list(TRIAL_KEYS)}). "
            "Fix: add them to the sidecar (condition: C1, C2 or C3), or pass the subject's "
            "import.yaml (--import-spec, --subject) for subject, trial and scenario.")
    return meta


def cmd_task_metrics(args: argparse.Namespace) -> None:
    """Task metrics V_AVE, F_H_AVE, P_AVE, TCT (xy plane) per validation trial (3.2.2.1.1)."""
    import pandas as pd

    from hapsal.hri.task_metrics import (
        object_frame_task_metrics,
        task_metrics_table,
        trial_task_metrics,
    )
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance

    cfg = _section(args, "twin_hri")
    if bool(args.inputs) == bool(args.torque):
        raise CliError("give either --inputs (raw trials) or --torque (torque tables, with "
                       "--sidecars). Fix: pass one of them.")
    if args.torque:  # the torque stage's object-frame tables + the raw trials' sidecars
        sidecars = args.sidecars or []
        if len(sidecars) != len(args.torque):
            raise CliError(f"--sidecars has {len(sidecars)} paths for {len(args.torque)} "
                           "--torque tables. Fix: give each table's raw sidecar, same order.")
        pairs, metrics = list(zip(args.torque, sidecars, strict=True)), object_frame_task_metrics
    else:
        pairs, metrics = [(p, _sidecar_of(p)) for p in args.inputs], trial_task_metrics
    io_cfg = _raw_io(args)
    metas = [_validation_sidecar(s, io_cfg, args.subject) for _, s in pairs]
    trials = ((pd.read_parquet(p), m) for (p, _), m in zip(pairs, metas, strict=True))
    write_csv(task_metrics_table(trials, cfg.task_threshold_frac, metrics,
                                 cfg.task_window,
                                 float(cfg.task_speed_filter_s)), args.out)
    inputs = [p for pair in pairs for p in pair] if args.torque else args.inputs
    write_provenance(args.out, inputs, cfg.as_dict(), "task_metrics")


def cmd_online_quality(args: argparse.Namespace) -> None:
    """Online classification quality of C3 (and C3_oracle) trials against the ground truth."""
    import pandas as pd

    from hapsal.hri.online_quality import online_quality_tables
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.report.summarize import to_markdown

    ctl = _section(args, "twin_hri").controller
    if len(args.truth) != len(args.inputs):
        raise CliError(f"--truth has {len(args.truth)} file(s) for {len(args.inputs)} trial(s). "
                       "Fix: give each trial's <trial>.truth.csv, in the order of --inputs.")
    for truth in args.truth:
        if not Path(truth).is_file():
            raise CliError(f"{truth}: ground truth not found (simulated trials only). Fix: "
                           "pass raw trials of simulated subjects and their truth files.")
    trials = ((pd.read_parquet(p), pd.read_csv(t), _read_json(_sidecar_of(p)))
              for p, t in zip(args.inputs, args.truth, strict=True))
    table, per_trial = online_quality_tables(trials, ctl.vote_window, ctl.vote_hop)
    write_csv(table, args.out)
    write_csv(per_trial, args.per_trial)
    Path(str(args.out).removesuffix(".csv") + ".md").write_text(to_markdown(table))
    for out in (args.out, args.per_trial):
        write_provenance(out, [*args.inputs, *args.truth], ctl.as_dict(), "online_quality")

def cmd_handover_sensitivity(args: argparse.Namespace) -> None:
    """C3 / C3_oracle effect vs C1 with the hand-over forced at fixed times (ours)."""
    import pickle

    from hapsal.figures.chapter3 import figure_handover_sensitivity
    from hapsal.hri.handover_sensitivity import handover_sensitivity
    from hapsal.hri.online import OnlineClassifier
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance

    cfg = _section(args, "twin_hri")
    hs = cfg.handover_sensitivity
    subjects = _subject_specs(args.subjects)
    online = None
    if args.model:
        with open(args.model, "rb") as fh:
            online = OnlineClassifier.from_bundle(pickle.load(fh), cfg)
    table, trials = handover_sensitivity(cfg, subjects, hs.times_s, hs.repetitions, online)
    write_csv(table, args.out)
    write_csv(trials, args.trials_out)
    figure_handover_sensitivity(table, trials, args.figure)
    for out in (args.out, args.trials_out):
        write_provenance(out, [args.model] if args.model else [], cfg.as_dict(),
                         "handover_sensitivity")


def cmd_deviations(args: argparse.Namespace) -> None:
    """The Chapter 3 deviations table on the twin (ours; docs/chapter3_reading.md)."""
    from hapsal.hri.deviations import deviation_summary, deviation_trials
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance

    cfg = _section(args, "twin_hri")
    trials = deviation_trials(cfg, _subject_specs(args.subjects),
                              cfg.deviations.repetitions, ("C1", "C2", "C3_oracle"),
                              args.variants)
    table = deviation_summary(trials)  # computed before anything is written
    write_csv(table, args.out)
    write_csv(trials, args.trials_out)
    for out in (args.out, args.trials_out):
        write_provenance(out, [], cfg.as_dict(), "deviations")


def _subject_specs(specs) -> list[tuple[str, int]]:
    out = []
    for spec in specs:
        name, _, seed = spec.partition(":")
        if not seed.lstrip("-").isdigit():
            raise CliError(f"--subjects {spec!r}: expected NAME:SEED (e.g. RV01:3001). Fix: "
                           "give each subject as its name and integer seed.")
        out.append((name, int(seed)))
    return out


def cmd_cohort_redraws(args: argparse.Namespace) -> None:
    """Each 3.2.2.1.1 statement over R re-drawn validation cohorts (ours)."""
    import pickle

    from hapsal.hri.cohorts import cohort_redraws, summarise_cohorts
    from hapsal.hri.online import OnlineClassifier
    from hapsal.io.atomic import write_csv

    cfg = _section(args, "twin_hri")
    with open(args.model, "rb") as fh:
        online = OnlineClassifier.from_bundle(pickle.load(fh), cfg)
    per = cohort_redraws(cfg, _subject_specs(args.subjects), cfg.cohort_redraws.R,
                         online, args.alpha)
    write_csv(per, args.out)
    summary = summarise_cohorts(per)
    write_csv(summary, args.summary)
    if args.report:  # the markdown report of its own (hapsal.report.comparison.COHORT_REPORT)
        from hapsal.report.comparison import cohort_redraws_report

        Path(args.report).parent.mkdir(parents=True, exist_ok=True)
        Path(args.report).write_text(cohort_redraws_report(summary))


def add_commands(sub) -> None:
    """Register the task-metrics, online-quality subcommand(s)."""
    p = sub.add_parser("task-metrics", help="V_AVE, F_H_AVE, P_AVE, TCT (3.2.2.1.1)")
    _add_config_args(p)
    p.add_argument("--inputs", nargs="+", default=None, help="raw validation trials")
    p.add_argument("--torque", nargs="+", default=None,
                   help="torque-stage tables of the trials (object frame; instead of --inputs)")
    p.add_argument("--sidecars", nargs="+", default=None,
                   help="with --torque: each trial's raw sidecar (.json), same order")
    p.add_argument("--out", required=True)
    _add_raw_io_args(p)
    p.set_defaults(study="hri")  # the import spec is read for the pHRI study
    p.set_defaults(func=cmd_task_metrics)

    p = sub.add_parser("handover-sensitivity",
                       help="C3/C3_oracle effect vs C1 with forced hand-over times (ours)")
    _add_config_args(p)
    p.add_argument("--subjects", nargs="+", required=True, help="NAME:SEED of each subject")
    p.add_argument("--model", default=None, help="trained pHRI forest (model.pkl) for C3")
    p.add_argument("--out", required=True)
    p.add_argument("--trials-out", required=True)
    p.add_argument("--figure", required=True, help="figure stem (.png and .pdf)")
    p.set_defaults(func=cmd_handover_sensitivity)

    p = sub.add_parser("deviations",
                       help="Chapter 3 deviations table: each reading's effect on C3 vs C1 "
                       "(ours)")
    _add_config_args(p)
    p.add_argument("--subjects", nargs="+", required=True, help="NAME:SEED of each subject")
    p.add_argument("--variants", nargs="+", default=None,
                   help="a subset of the variants (default all; hapsal.hri.deviations)")
    p.add_argument("--out", required=True, help="summary: one row per variant x window")
    p.add_argument("--trials-out", required=True, help="one row per variant x trial")
    p.set_defaults(func=cmd_deviations)

    p = sub.add_parser("cohort-redraws",
                       help="3.2.2.1.1 statements over R re-drawn validation cohorts (ours)")
    _add_config_args(p)
    p.add_argument("--subjects", nargs="+", required=True, help="NAME:SEED of each subject")
    p.add_argument("--model", required=True, help="trained pHRI forest (model.pkl) for C3")
    p.add_argument("--alpha", type=float, default=0.05)
    p.add_argument("--out", required=True)
    p.add_argument("--summary", required=True)
    p.add_argument("--report", default=None,
                   help="markdown report of the summary (the workflow: "
                   "results/cohort_redraws_hri.md)")
    p.set_defaults(func=cmd_cohort_redraws)

    p = sub.add_parser("online-quality", help="C3 online classification vs ground truth")
    _add_config_args(p)
    p.add_argument("--inputs", nargs="+", required=True, help="raw C3 / C3_oracle trials")
    p.add_argument("--truth", nargs="+", required=True,
                   help="each trial's ground truth (<trial>.truth.csv), same order")
    p.add_argument("--out", required=True, help="pooled table (CSV; a .md copy beside it)")
    p.add_argument("--per-trial", required=True, help="per-trial table (CSV)")
    p.set_defaults(func=cmd_online_quality)
