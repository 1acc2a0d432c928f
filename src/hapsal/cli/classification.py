"""``hapsal train-eval | compare`` (Sections 2.4.2, 2.5)."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path
from typing import TYPE_CHECKING

from hapsal.cli import CliError, _add_config_args, _section

if TYPE_CHECKING:
    from hapsal.config_models import Classification

log = logging.getLogger(__name__)


def cmd_train_eval(args: argparse.Namespace) -> None:
    """Train one classifier on one feature set and evaluate it (2.4.2, 2.5).

    With ``--features-list`` and several ``--n-features``, one process fits one model per
    subset size (forward selection in chunks: one read and one start-up for all of them);
    ``--out-dir`` then contains ``{n}``. With several ``--feature-set`` names (one repeated
    split's six sets), ``--out-dir`` contains ``{fset}`` and each set is a run of its own
    (its own subject exclusion, split and row cap), read from one load of the dataset.
    Each fit is the same as in a job of its own.
    """
    import pandas as pd
    import pyarrow.parquet as pq

    from hapsal.features.sets import feature_set
    from hapsal.io.schema import PARTNERS

    cfg = _section(args, "classification")
    fsets = args.feature_set
    if args.features_list:
        if len(fsets) > 1:
            raise CliError("--features-list takes one --feature-set (the ranking's). Fix: "
                           "give one name.")
        ranked = list(pd.read_csv(args.features_list)["feature"])
        sizes = args.n_features or [None]
        if len(sizes) > 1 and "{n}" not in args.out_dir:
            raise CliError("--n-features has several sizes but --out-dir has no '{n}'. "
                           "Fix: e.g. --out-dir results/hhi/forward/{n}.")
        groups = [(fsets[0], [(ranked[:n], args.out_dir.replace("{n}", str(n)))
                              for n in sizes])]
    else:
        if len(fsets) > 1 and "{fset}" not in args.out_dir:
            raise CliError("--feature-set has several names but --out-dir has no '{fset}'. "
                           "Fix: e.g. --out-dir results/hhi/splits/001/{fset}_rf.")
        groups = [(f, [(feature_set(f, partners=PARTNERS[args.study]),
                        args.out_dir.replace("{fset}", f))]) for f in fsets]
    # Only the columns these runs use: one fold / split job reads a fraction of the table.
    used = list(dict.fromkeys(f for _, runs in groups for features, _ in runs
                              for f in features))
    absent = [c for c in used if c not in pq.read_schema(args.dataset).names]
    if absent:
        raise CliError(f"{args.dataset}: feature column(s) {absent} missing. Fix: rebuild "
                       "the dataset (hapsal dataset) from complete feature tables.")
    base = ["subject", "trial", "time", "label"]
    table = pd.read_parquet(args.dataset, columns=[*base, *used])
    for fset, runs in groups:
        # the columns (and their order) one run of this set alone would have read
        own = list(dict.fromkeys(f for features, _ in runs for f in features))
        _train_eval_runs(args, cfg, table[[*base, *own]] if len(groups) > 1 else table,
                         own, fset, runs)


def _train_eval_runs(args: argparse.Namespace, cfg: Classification, df, used: list[str],
                     fset: str, runs: list[tuple[list[str], str]]) -> None:
    """Fit and write every ``(features, out_dir)`` of one feature set on one split."""
    from hapsal.classification.models import estimator_params
    from hapsal.classification.selection import loso_split, split_trials
    from hapsal.classification.stage import cap_train_rows, save_model_bundle, train_eval
    from hapsal.io.atomic import write_csv, write_json, write_parquet
    from hapsal.io.feature_tables import subjects_with_features
    from hapsal.report.provenance import write_provenance

    study_cfg = getattr(cfg, args.study)
    classes = study_cfg.classes
    # Feature-level subjects have no space-based metrics: FSB/TSB/WSB runs leave them out.
    df, excluded = subjects_with_features(df, used)
    for subject in excluded:
        log.warning("subject %s has no %s features; left out of this run", subject, fset)
    if args.held_out:
        train, test = loso_split(df, args.held_out)
    else:
        train, test = split_trials(df, args.test_trials or study_cfg.test_trials)
    params = estimator_params(getattr(cfg.models, args.model))
    if args.n_jobs is not None and "n_jobs" in params:
        params["n_jobs"] = args.n_jobs  # the job's cores; forest results do not depend on it
    train = cap_train_rows(train, params.pop("max_train_samples", None), cfg.seed)
    run = {"study": args.study, "model": args.model, "feature_set": fset,
           "held_out": args.held_out, "excluded_subjects": excluded}
    for features, out_dir in runs:
        res = train_eval(train, test, features, classes, args.model, params, cfg.seed, run)
        out = Path(out_dir)
        write_parquet(res.predictions, out / "predictions.parquet")
        write_json(res.summary, out / "metrics.json")
        write_csv(res.confusion.rename_axis("true").reset_index(), out / "confusion.csv")
        if res.mdi is not None:
            write_csv(res.mdi, out / "mdi.csv")
        if args.save_model:
            save_model_bundle(res.model, features, classes, out / "model.pkl")
        for name in ("predictions.parquet", "metrics.json", "confusion.csv"):
            write_provenance(out / name, [args.dataset], cfg.as_dict(), "train_eval")


def cmd_compare(args: argparse.Namespace) -> None:
    """Bootstrap CIs for every run and McNemar tests between feature sets (beyond paper)."""
    import pandas as pd

    from hapsal.classification.stage import compare_runs
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance

    cfg = _section(args, "classification")
    boot = cfg.bootstrap
    preds = {name: pd.read_parquet(path)
             for name, path in zip(args.names, args.predictions, strict=True)}
    ci, mcnemar = compare_runs(preds, [tuple(p.split(":")) for p in args.pairs],
                               boot.n_boot, boot.seed, boot.level)
    write_csv(ci, Path(args.out_dir) / "ci.csv")
    write_csv(mcnemar, Path(args.out_dir) / "mcnemar.csv")
    for f in ("ci.csv", "mcnemar.csv"):
        write_provenance(Path(args.out_dir) / f, args.predictions, boot.as_dict(),
                         "compare")


def add_commands(sub) -> None:
    """Register the train-eval, compare subcommand(s)."""
    p = sub.add_parser("train-eval", help="train and evaluate one classifier")
    _add_config_args(p)
    p.add_argument("--study", choices=["hhi", "hri"], default="hhi")
    p.add_argument("--dataset", required=True)
    p.add_argument("--feature-set", nargs="+", default=["WPB"],
                   help="feature set(s); several: --out-dir with {fset}")
    p.add_argument("--features-list", default=None, help="ranked features CSV (mdi.csv)")
    p.add_argument("--n-features", type=int, nargs="+", default=None,
                   help="subset size(s) of --features-list; several: --out-dir with {n}")
    p.add_argument("--model", choices=["rf", "svm", "mlp"], default="rf")
    p.add_argument("--held-out", default=None, help="subject left out (L1O)")
    p.add_argument("--test-trials", nargs="+", default=None,
                   help="test trial ids (default: classification.<study>.test_trials)")
    p.add_argument("--n-jobs", type=int, default=None,
                   help="cores of the job (overrides models.<model>.n_jobs)")
    p.add_argument("--save-model", action="store_true")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=cmd_train_eval)

    p = sub.add_parser("compare", help="bootstrap CIs and McNemar tests")
    _add_config_args(p)
    p.add_argument("--names", nargs="+", required=True)
    p.add_argument("--predictions", nargs="+", required=True)
    p.add_argument("--pairs", nargs="*", default=[], help="A:B run-name pairs")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=cmd_compare)
