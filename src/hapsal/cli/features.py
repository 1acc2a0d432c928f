"""``hapsal features | import-features | dataset`` (Sections 2.3, 2.4.1, 2.4.2)."""

from __future__ import annotations

import argparse
from pathlib import Path

from hapsal.cli import _add_config_args, _read_json, _section, _subject_io


def cmd_features(args: argparse.Namespace) -> None:
    """Space- and plane-based wrench metrics at every labelled sample (2.3, 2.4.1)."""
    import pandas as pd

    from hapsal.features.table import build_labelled_table
    from hapsal.io.atomic import write_parquet
    from hapsal.io.schema import PARTNERS
    from hapsal.report.provenance import write_provenance

    cfg = _section(args, "features")
    trials = ((pd.read_parquet(t), pd.read_csv(s), _read_json(Path(t).with_suffix(".json")))
              for t, s in zip(args.torque, args.segments, strict=True))
    out, rates = build_labelled_table(trials, PARTNERS[args.study], cfg.eps, where=args.out)
    # Each trial keeps its recorded rate; the dataset stage reads it from here.
    write_parquet(out, args.out, metadata={"sample_rate_hz": rates})
    write_provenance(args.out, list(args.torque) + list(args.segments), cfg.as_dict(),
                     "features")


def cmd_import_features(args: argparse.Namespace) -> None:
    """Feature-level subject: per-trial tables of the 30 plane-based metrics (2.4.1)."""
    from hapsal.features.imported import import_feature_subject
    from hapsal.io.atomic import write_parquet
    from hapsal.io.feature_tables import annotation_beside
    from hapsal.report.provenance import write_provenance

    io_cfg = _subject_io(args)
    subj = getattr(io_cfg, "subject", None) or {}  # the subject's import.yaml block
    scenarios = {**dict(t.split(":") for t in args.trials), **(subj.get("scenarios") or {})}
    table, rates = import_feature_subject(
        args.inputs, args.subject, scenarios, subj.get("features"), args.classes,
        subj.get("sample_rate_hz"), subj.get("time_source", "column"),
    )
    write_parquet(table, args.out, metadata={"sample_rate_hz": rates})
    extra = [annotation_beside(p) for p in args.inputs]
    spec = subj.get("import_spec")
    inputs = list(args.inputs) + [str(p) for p in extra if p.is_file()] + (
        [spec] if spec and Path(spec).is_file() else [])
    write_provenance(args.out, inputs, io_cfg.as_dict(), "import_features")


def cmd_dataset(args: argparse.Namespace) -> None:
    """Pool subjects' features and decimate to the classification rate (2.4.2).

    Each trial's recording rate comes from its feature table (``sample_rate_hz`` per trial
    in the Parquet metadata, written by ``hapsal features`` / ``hapsal import-features``);
    ``--source-rate-hz`` is only the fallback for tables without it.
    """
    import pandas as pd

    from hapsal.classification.stage import build_dataset
    from hapsal.io.atomic import write_parquet
    from hapsal.io.feature_tables import trial_rates
    from hapsal.report.provenance import write_provenance

    tables, used = [], {}
    for path in args.inputs:
        df = pd.read_parquet(path)
        rates = trial_rates(path, df, args.source_rate_hz)
        tables.append((df, rates))
        used[str(path)] = rates
    df = build_dataset(tables, args.rate_hz)
    write_parquet(df, args.out)
    write_provenance(
        args.out, args.inputs,
        {"source_rate_hz": args.source_rate_hz, "rate_hz": args.rate_hz,
         "trial_rates_hz": used}, "dataset",
    )


def add_commands(sub) -> None:
    """Register the features, import-features, dataset subcommand(s)."""
    p = sub.add_parser("features", help="wrench metrics per labelled sample (2.3)")
    _add_config_args(p)
    p.add_argument("--study", choices=["hhi", "hri"], default="hhi")
    p.add_argument("--torque", nargs="+", required=True)
    p.add_argument("--segments", nargs="+", required=True)
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_features)

    p = sub.add_parser("import-features", help="feature-level subject (30 plane-based "
                       "metrics per trial) -> features table")
    _add_config_args(p)
    p.add_argument("--study", choices=["hhi"], default="hhi")
    p.add_argument("--subject", required=True)
    p.add_argument("--trials", nargs="+", required=True, help="TRIAL:SCENARIO ...")
    p.add_argument("--inputs", nargs="+", required=True, help="per-trial feature tables")
    p.add_argument("--classes", nargs="+", required=True)
    p.add_argument("--import-spec", default=None, help="the subject's import.yaml")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_import_features)

    p = sub.add_parser("dataset", help="pool and decimate features")
    p.add_argument("--inputs", nargs="+", required=True)
    p.add_argument("--source-rate-hz", type=float, default=None,
                   help="fallback rate for feature tables that do not record theirs")
    p.add_argument("--rate-hz", type=float, default=None)
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_dataset)
