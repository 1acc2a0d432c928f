"""``hapsal figure ...`` subcommands (thin shells over hapsal.figures)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from hapsal.cli import _add_raw_io_args, _raw_io


def _wrench(args: argparse.Namespace) -> None:
    from hapsal.figures.chapter2 import figure_wrench_patterns

    titles = []
    for t in args.tables:
        meta = json.loads(Path(t).with_suffix(".json").read_text())
        titles.append(f"{meta['subject']} {meta['trial']} ({meta['scenario']})")
    figure_wrench_patterns(args.tables, args.segments, titles, args.out)


def _chapter2(args: argparse.Namespace) -> None:
    from hapsal.cli import _section
    from hapsal.figures.chapter2 import chapter2_figures

    marks = _section(args, "figures").forward_marks
    if args.confusions:  # explicit files (the rule's declared inputs)
        from hapsal.figures.chapter2 import chapter2_figures_from

        if not (args.names and len(args.names) == len(args.confusions)
                and args.forward and args.loso_confusion):
            raise ValueError("--confusions needs --names (one per file), --forward and "
                             "--loso-confusion. Fix: pass all four (or only --results).")
        chapter2_figures_from(dict(zip(args.names, args.confusions, strict=True)),
                              args.loso_confusion, args.forward, args.out_dir, marks)
        return
    chapter2_figures(args.results, args.out_dir, marks)


def _chapter3(args: argparse.Namespace) -> None:
    from hapsal.figures.chapter3 import chapter3_figures

    chapter3_figures(args.confusion, args.trials, args.metrics, args.tukey, args.out_dir,
                     tukey_oracle=args.tukey_oracle, truth=args.truth, io_cfg=_raw_io(args),
                     subject=args.subject)


def add_figure_commands(sub, add_config_args) -> None:
    p = sub.add_parser("figure", help="make figures")
    fsub = p.add_subparsers(dest="figure", required=True)

    q = fsub.add_parser("wrench-patterns", help="Figure 2.5")
    q.add_argument("--tables", nargs="+", required=True)
    q.add_argument("--segments", nargs="+", required=True)
    q.add_argument("--out", required=True, help="output stem (.png and .pdf)")
    q.set_defaults(func=_wrench)

    q = fsub.add_parser("chapter2", help="Figures 2.7-2.13")
    add_config_args(q)
    q.add_argument("--results", default="results",
                   help="results folder of the workflow's layout (without --confusions)")
    q.add_argument("--names", nargs="+", default=None, help="run names (FSB_rf, ..., forward_<n>)")
    q.add_argument("--confusions", nargs="+", default=None, help="their confusion.csv, same order")
    q.add_argument("--forward", default=None, help="forward_selection_hhi.csv")
    q.add_argument("--loso-confusion", default=None, help="loso_confusion_hhi.csv")
    q.add_argument("--out-dir", required=True)
    q.set_defaults(func=_chapter2)

    q = fsub.add_parser("chapter3", help="Figures 3.7, 3.9, 3.10")
    q.add_argument("--confusion", required=True)
    q.add_argument("--trials", nargs="+", required=True,
                   help="Fig. 3.9 trials (<subject>/<trial>.parquet, sidecar beside)")
    q.add_argument("--truth", nargs="*", default=[],
                   help="ground truth <subject>/<trial>.truth.csv of some of --trials, matched "
                        "by subject folder and trial name and shaded; a trial without one is "
                        "drawn unshaded")
    q.add_argument("--metrics", required=True)
    q.add_argument("--tukey", required=True)
    q.add_argument("--tukey-oracle", default=None, help="all-conditions Tukey (C3_oracle)")
    q.add_argument("--out-dir", required=True)
    _add_raw_io_args(q)  # a recorded subject's trials: read through its io, as its torque job
    q.set_defaults(study="hri", func=_chapter3)
