"""``hapsal segment`` (Section 2.1.5), ``hapsal agreement``, ``hapsal
agreement-by-resolution``, ``hapsal segmentation-readings`` and ``hapsal matched-sequences``."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from hapsal.cli import (
    CliError,
    _add_config_args,
    _add_raw_io_args,
    _pairs,
    _raw_io,
    _read_json,
    _section,
)

if TYPE_CHECKING:
    import pandas as pd


def cmd_segment(args: argparse.Namespace) -> None:
    """Segment trials into behaviours (Section 2.1.5); annotation files take precedence."""
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.segmentation.stage import segment_diagnostics, segment_trial_files, uses_events

    cfg = _section(args, "segmentation")
    raws: dict = {}
    io_cfg, subject = None, None
    if uses_events(args.study, cfg):
        if not args.raw or len(args.raw) != len(args.inputs):
            raise CliError(
                f"--raw: {len(args.raw or [])} raw trial(s) for {len(args.inputs)} input(s); "
                "the event-based pHRI segmentation reads each trial's sidecar events. Fix: "
                "pass --raw with one raw trial per input, in the same order (or set "
                "segmentation.hri.method: forces)."
            )
        raws = dict(zip(args.inputs, args.raw, strict=True))
        # the raw sidecars are read through the subject's import spec, as the torque stage
        io_cfg, subject = _raw_io(args), args.subject
    pairs = _pairs(args.inputs, args.outputs)
    metas = [_read_json(Path(t).with_suffix(".json")) for t, _ in pairs]
    given = _annotations_by_trial(args.annotations or [])
    unmatched = sorted(set(given) - {str(m["trial"]) for m in metas})
    if unmatched:
        raise CliError(f"--annotations: {', '.join(str(given[t]) for t in unmatched)}: no "
                       f"input trial {', '.join(unmatched)}. Fix: pass each annotation with "
                       "its trial's torque table in --inputs (or drop it).")
    done = []
    for (torque_path, out_path), meta in zip(pairs, metas, strict=True):
        annotation = given.get(str(meta["trial"]))
        if annotation is None and args.annotation_dir:
            cand = Path(args.annotation_dir) / f"{meta['trial']}.annotation.csv"
            annotation = cand if cand.exists() else None
        seg, inputs = segment_trial_files(args.study, cfg, torque_path, meta, annotation,
                                          raws.get(torque_path), q_start=args.q_start,
                                          io_cfg=io_cfg, subject=subject)
        done.append((seg, out_path, inputs))
    for seg, out_path, inputs in done:  # every trial segmented before anything is written
        write_csv(seg, out_path)
        # the Q_START reading shapes the event segments: record it beside the diagnostics
        q0 = {"q_start": args.q_start} if uses_events(args.study, cfg) else {}
        write_provenance(out_path, inputs, cfg.as_dict(), "segment",
                         extra={"segmentation": segment_diagnostics(seg), **q0})


def _annotations_by_trial(paths: list[str]) -> dict[str, Path]:
    """``--annotations`` files by trial: ``<trial>.annotation.csv`` names its trial."""
    out: dict[str, Path] = {}
    for p in map(Path, paths):
        trial = p.name.removesuffix(".annotation.csv")
        if trial == p.name or not trial:
            raise CliError(f"--annotations: {p}: not named <trial>.annotation.csv. Fix: name "
                           "the file after its trial, e.g. T01.annotation.csv.")
        if trial in out:
            raise CliError(f"--annotations: {out[trial]} and {p}: two annotations of trial "
                           f"{trial}. Fix: pass one file per trial.")
        out[trial] = p
    return out


def _trial_of(path: str, suffix: str) -> tuple[str, str]:
    """(subject folder, trial) of a per-trial file ``<subject>/<trial><suffix>``."""
    p = Path(path)
    return p.parent.name, p.name.removesuffix(suffix)


def check_same_trials(torque: list[str], segments: list[str], truth: list[str]) -> None:
    """The agreement's three file lists must name the same trials in the same order
    (``<subject>/<trial>.parquet``, ``.csv``, ``.truth.csv``): a shifted list would compare
    one trial's segments with another's truth without any error."""
    if not len(torque) == len(segments) == len(truth):
        raise CliError(f"--torque, --segments and --truth: {len(torque)}, {len(segments)} "
                       f"and {len(truth)} file(s). Fix: pass one of each per trial.")
    for t, s, g in zip(torque, segments, truth, strict=True):
        want = _trial_of(t, ".parquet")
        got = {"--segments": (_trial_of(s, ".csv"), s),
               "--truth": (_trial_of(g, ".truth.csv"), g)}
        for flag, (trial, path) in got.items():
            if trial != want:
                raise CliError(f"{path}: {flag} names trial {trial[1]} of {trial[0]}, but "
                               f"its torque table {t} is trial {want[1]} of {want[0]}. Fix: "
                               "pass the three lists in the same trial order "
                               "(<subject>/<trial>.parquet, .csv, .truth.csv).")


def agreement_trials(args: argparse.Namespace):
    """(time, segments, truth, name) of each trial of ``--torque --segments --truth``, read
    one at a time, after :func:`check_same_trials`."""
    import pandas as pd

    check_same_trials(args.torque, args.segments, args.truth)
    return ((pd.read_parquet(t, columns=["time"])["time"].to_numpy(), pd.read_csv(s),
             pd.read_csv(g), s)
            for t, s, g in zip(args.torque, args.segments, args.truth, strict=True))


def cmd_agreement(args: argparse.Namespace) -> None:
    """Frame-wise agreement of the automatic segmentation with the twin's ground truth."""
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.segmentation.agreement import agreement_of_trials

    classes = args.classes
    table = agreement_of_trials(agreement_trials(args), classes)
    inputs = [p for s, g in zip(args.segments, args.truth, strict=True) for p in (s, g)]
    write_csv(table, args.out)
    from hapsal.report.summarize import to_markdown

    Path(args.out).with_suffix(".md").write_text(to_markdown(table))
    write_provenance(args.out, inputs, {"classes": classes}, "agreement")


def trial_groups(torque: list[str], twin_trials: pd.DataFrame, key: str,
                 table_path: str) -> list[str]:
    """The ``key`` column of ``twin_trials`` (:func:`hapsal.cli.twins.cmd_twin_trials`) for
    each torque table, matched by the subject and trial of its ``.json`` sidecar."""
    if key not in twin_trials.columns:
        raise CliError(f"{table_path}: column {key!r} missing (found "
                       f"{list(twin_trials.columns)}). Fix: rebuild it with `hapsal "
                       "twin-trials`.")
    by = {(str(s), str(t)): str(v) for s, t, v in
          zip(twin_trials["subject"], twin_trials["trial"], twin_trials[key], strict=True)}
    out = []
    for t in torque:
        meta = _read_json(Path(t).with_suffix(".json"))
        ident = (str(meta.get("subject")), str(meta.get("trial")))
        if ident not in by:
            raise CliError(f"{table_path}: no row for subject {ident[0]} trial {ident[1]} "
                           f"(of {t}). Fix: pass the twin-trials table of the same simulated "
                           "trials (a recorded trial has no twin and no ground truth).")
        out.append(by[ident])
    return out


def cmd_agreement_by_resolution(args: argparse.Namespace) -> None:
    """pHHI segmentation agreement with the twin's truth per conflict resolution of the
    twin (``twin.conflict_mode``; docs/segmentation_pHHI.md, "By conflict resolution")."""
    import pandas as pd

    from hapsal.config_models import ResolutionProbabilities
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.segmentation.agreement import agreement, agreement_by_group

    trials = agreement_trials(args)  # checks the three lists before anything is read
    twin_trials = pd.read_csv(args.twin_trials)
    groups = trial_groups(args.torque, twin_trials, "conflict_mode", args.twin_trials)
    results = [agreement(time, seg, truth, args.classes) for time, seg, truth, _ in trials]
    # the twin's resolutions in config order (twin_hhi.conflict.resolution_probabilities)
    table = agreement_by_group(results, groups, ResolutionProbabilities.model_fields)
    write_csv(table, args.out)
    inputs = [args.twin_trials, *args.segments, *args.truth]
    write_provenance(args.out, inputs, {"classes": args.classes, "group": "conflict_mode"},
                     "agreement-by-resolution")


def cmd_segmentation_readings(args: argparse.Namespace) -> None:
    """pHHI segmentation agreement with the twin's truth under each reading of 2.1.5."""
    import pandas as pd

    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.segmentation.readings import readings_agreement

    cfg = _section(args, "segmentation")
    trials = ((pd.read_parquet(t), _read_json(Path(t).with_suffix(".json")).get("scenario"),
               pd.read_csv(g), t) for t, g in zip(args.torque, args.truth, strict=True))
    table = readings_agreement(trials, cfg, args.classes)
    write_csv(table, args.out)
    write_provenance(args.out, [*args.torque, *args.truth], cfg.as_dict(),
                     "segmentation-readings")


def cmd_matched_sequences(args: argparse.Namespace) -> None:
    """Per trial, the behaviour sequence the pHHI matcher used (Table 2.1 or an alternative;
    hapsal.segmentation.sequences), from the segment files' provenance."""
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.segmentation.sequences import matched_sequences_table

    table = matched_sequences_table(args.provenance, args.sidecars)
    write_csv(table, args.out)
    write_provenance(args.out, [*args.provenance, *args.sidecars], {}, "matched-sequences")


def add_commands(sub) -> None:
    """Register the segment, agreement subcommand(s)."""
    p = sub.add_parser("segment", help="behaviour segmentation (2.1.5)")
    _add_config_args(p)
    p.add_argument("--study", choices=["hhi", "hri"], default="hhi")
    p.add_argument("--inputs", nargs="+", required=True, help="torque tables")
    p.add_argument("--outputs", nargs="+", required=True)
    p.add_argument("--annotations", nargs="+", default=None,
                   help="manual annotations <trial>.annotation.csv; each replaces the "
                   "automatic segmentation of its trial (the workflow passes these)")
    p.add_argument("--annotation-dir", default=None,
                   help="folder searched for <trial>.annotation.csv of trials that "
                   "--annotations does not cover (by-hand use)")
    p.add_argument("--raw", nargs="+", default=None,
                   help="pHRI: raw trials (with .json sidecars), one per input, for the events")
    _add_raw_io_args(p)
    # the controller's constants, not hri_events (which imports pandas): building the
    # parser stays free of the scientific stack (docs/speed.md, start-up cost)
    from hapsal.hri.controller import Q_STARTS, ControllerParams

    p.add_argument("--q-start", choices=Q_STARTS,
                   default=ControllerParams.__dataclass_fields__["q_start"].default,
                   help="pHRI events: Q_START of eq. 3.2 as the recording controller read it "
                   "(twin_hri.controller.q_start; the workflow passes it): trial_start = "
                   "object position at the start message, estimate = at the turn proactive")
    p.set_defaults(func=cmd_segment)

    p = sub.add_parser("segmentation-readings",
                       help="pHHI segmentation vs ground truth under each reading of 2.1.5")
    _add_config_args(p)
    p.add_argument("--torque", nargs="+", required=True, help="pHHI torque tables (+ .json)")
    p.add_argument("--truth", nargs="+", required=True, help="their .truth.csv, same order")
    p.add_argument("--classes", nargs="+", required=True)
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_segmentation_readings)

    p = sub.add_parser("agreement", help="segmentation vs ground truth")
    p.add_argument("--torque", nargs="+", required=True)
    p.add_argument("--segments", nargs="+", required=True)
    p.add_argument("--truth", nargs="+", required=True)
    p.add_argument("--classes", nargs="+", required=True)
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_agreement)

    p = sub.add_parser("agreement-by-resolution",
                       help="pHHI segmentation vs ground truth per twin conflict resolution")
    p.add_argument("--torque", nargs="+", required=True, help="pHHI torque tables (+ .json)")
    p.add_argument("--segments", nargs="+", required=True, help="their segments, same order")
    p.add_argument("--truth", nargs="+", required=True, help="their .truth.csv, same order")
    p.add_argument("--twin-trials", required=True,
                   help="the twin-trials table of the same trials (`hapsal twin-trials`)")
    p.add_argument("--classes", nargs="+", required=True)
    p.add_argument("--out", required=True,
                   help="CSV (columns: hapsal.segmentation.agreement.GROUP_COLUMNS)")
    p.set_defaults(func=cmd_agreement_by_resolution)

    p = sub.add_parser("matched-sequences",
                       help="per pHHI trial: Table 2.1's sequence or the alternative matched")
    p.add_argument("--provenance", nargs="+", required=True,
                   help="segment provenance files <trial>.csv.prov.json")
    p.add_argument("--sidecars", nargs="+", required=True,
                   help="the trials' torque sidecars <trial>.json, in the same order")
    p.add_argument("--out", required=True, help="CSV (columns: hapsal.segmentation.sequences)")
    p.set_defaults(func=cmd_matched_sequences)
