"""``hapsal robustness ...``: Chapter 2 robustness tables and figures (thin shells).

* ``repeated-splits`` — per-split results, their summary per feature set and the claims
  "holds in x of K splits" (``hapsal.classification.repeated``);
* ``rate-sensitivity`` — WPB accuracy vs training rate;
* ``label-ablation`` — automatic vs ground-truth labels (twin only);
* ``figures`` — the per-split distribution and the rate curve.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hapsal.config_models import Bootstrap


def _write_table(df, path: Path, inputs, record: Mapping, step: str) -> None:
    """``df`` as CSV and Markdown, with its provenance (``record``: the config written)."""
    from hapsal.io.atomic import atomic_write, write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.report.summarize import to_markdown

    write_csv(df, path)
    atomic_write(path.with_suffix(".md"), lambda tmp: tmp.write_text(to_markdown(df)))
    write_provenance(path, inputs, record, step)


def _ci_of_runs(dirs, boot: Bootstrap) -> list[dict]:
    import pandas as pd

    from hapsal.classification.evaluation import bootstrap_ci

    return [bootstrap_ci(pd.read_parquet(Path(d) / "predictions.parquet"), boot.n_boot,
                         boot.seed, boot.level) for d in dirs]


def _split_pairs(runs, dirs):
    """McNemar's test of every claim pair on each split's common test samples."""
    import pandas as pd

    from hapsal.classification.claims import PAIRS
    from hapsal.classification.evaluation import mcnemar_paired

    where = {(r.split, r.feature_set): d for r, d in zip(runs.itertuples(), dirs, strict=True)}
    acc = {(r.split, r.feature_set): r.accuracy for r in runs.itertuples()}
    key = ["subject", "trial", "time"]
    rows = []
    for split in sorted(runs["split"].unique()):
        preds = {s: pd.read_parquet(Path(where[(split, s)]) / "predictions.parquet")
                 for s in runs.loc[runs["split"] == split, "feature_set"]}
        for a, b in sorted({p for members in PAIRS.values() for p in members}):
            m = preds[a].merge(preds[b], on=key, suffixes=("_a", "_b"))
            res = mcnemar_paired(m["y_true_a"].to_numpy(), m["y_pred_a"].to_numpy(),
                                 m["y_pred_b"].to_numpy())
            rows.append({"split": split, "a": a, "b": b, "accuracy_a": acc[(split, a)],
                         "accuracy_b": acc[(split, b)], **res})
    return pd.DataFrame(rows)


def _alpha(value: float, what: str = "--alpha") -> float:
    """``statistics.alpha`` as the rule passes it (``--alpha``, required, like ``hapsal
    paper-comparison --alpha``), checked against the statistics schema. Never read from the
    config of the current directory: a stage takes its config from its rule (issue 24)."""
    from hapsal.config_models import params_section

    return params_section("statistics", {"alpha": value}, what=what).alpha


def _classification_part(args: argparse.Namespace, *path: str) -> Any:
    """``classification.<path>`` of the rule's ``--params-json`` (the part of the
    classification section the rule passes, nested as in the section), typed (e.g.
    :class:`~hapsal.config_models.Bootstrap`)."""
    from hapsal.config_models import params_section

    node = params_section("classification", json.loads(args.params_json))
    for key in path:
        node = getattr(node, key)
    return node


def _repeated_splits(args: argparse.Namespace) -> None:
    import pandas as pd

    from hapsal.classification.repeated import claim_table, split_summary
    from hapsal.report.summarize import split_runs_table

    alpha = _alpha(args.alpha)
    cfg = _classification_part(args, "hhi", "repeated_splits")
    runs = split_runs_table(args.splits, args.feature_sets, args.dirs, args.test_trials)
    pairs = _split_pairs(runs, args.dirs)
    loso = None
    if args.loso:
        loso = float(pd.read_csv(args.loso).set_index("run").loc["L1O_mean", "accuracy_pct"])
    out = Path(args.out_dir)
    inputs = [Path(d) / n for d in args.dirs for n in ("metrics.json", "predictions.parquet")]
    inputs += [args.loso] if args.loso else []
    for name, df in (("repeated_splits_hhi", runs),
                     ("repeated_splits_summary_hhi", split_summary(runs)),
                     ("repeated_splits_pairs_hhi", pairs),
                     ("repeated_splits_claims_hhi", claim_table(runs, pairs, loso, alpha))):
        _write_table(df, out / f"{name}.csv", inputs, {**cfg.as_dict(), "alpha": alpha},
                     "repeated_splits")


def _rate_sensitivity(args: argparse.Namespace) -> None:
    from hapsal.report.summarize import rate_table

    boot = _classification_part(args, "bootstrap")
    table = rate_table(args.rates, args.dirs, _ci_of_runs(args.dirs, boot))
    inputs = [Path(d) / n for d in args.dirs for n in ("metrics.json", "predictions.parquet")]
    _write_table(table, Path(args.out), inputs, boot.as_dict(), "rate_sensitivity")


def _label_ablation(args: argparse.Namespace) -> None:
    from hapsal.report.summarize import ablation_table

    boot = _classification_part(args, "bootstrap")
    table = ablation_table(args.labels, args.dirs, _ci_of_runs(args.dirs, boot))
    inputs = [Path(d) / n for d in args.dirs for n in ("metrics.json", "predictions.parquet")]
    _write_table(table, Path(args.out), inputs, boot.as_dict(), "label_ablation")


def _figures(args: argparse.Namespace) -> None:
    import pandas as pd

    from hapsal.figures.chapter2 import figure_rate_sensitivity, figure_repeated_splits

    out = Path(args.out_dir)
    default = pd.read_csv(args.default_runs) if args.default_runs else None
    figure_repeated_splits(pd.read_csv(args.splits), out / "fig2_repeated_splits", default)
    figure_rate_sensitivity(pd.read_csv(args.rates), out / "fig2_rate_sensitivity",
                            args.default_rate_hz)


def add_robustness_commands(sub) -> None:
    p = sub.add_parser("robustness", help="Chapter 2 robustness tables and figures")
    rsub = p.add_subparsers(dest="robustness", required=True)

    q = rsub.add_parser("repeated-splits", help="K repeated trial splits: tables")
    q.add_argument("--params-json", required=True,
                   help="classification part {hhi: {repeated_splits: ...}}")
    q.add_argument("--splits", nargs="+", required=True, help="split id per run")
    q.add_argument("--feature-sets", nargs="+", required=True, help="feature set per run")
    q.add_argument("--dirs", nargs="+", required=True, help="train-eval output dir per run")
    q.add_argument("--test-trials", nargs="+", required=True,
                   help="comma-joined test trials per run")
    q.add_argument("--loso", default=None, help="loso_hhi.csv (claim: L1O close to split)")
    q.add_argument("--alpha", type=float, required=True,
                   help="significance level of the claims (the rule passes statistics.alpha)")
    q.add_argument("--out-dir", required=True)
    q.set_defaults(func=_repeated_splits)

    for name, func, what in (("rate-sensitivity", _rate_sensitivity, "--rates"),
                             ("label-ablation", _label_ablation, "--labels")):
        q = rsub.add_parser(name, help=f"{name.replace('-', ' ')} table")
        q.add_argument("--params-json", required=True,
                       help="classification part {bootstrap: ...}")
        if what == "--rates":
            q.add_argument("--rates", nargs="+", type=float, required=True, help="Hz per run")
        else:
            q.add_argument("--labels", nargs="+", required=True, help="label source per run")
        q.add_argument("--dirs", nargs="+", required=True, help="train-eval output dir per run")
        q.add_argument("--out", required=True)
        q.set_defaults(func=func)

    q = rsub.add_parser("figures", help="per-split distribution and rate curve")
    q.add_argument("--splits", required=True, help="repeated_splits_hhi.csv")
    q.add_argument("--default-runs", default=None, help="classification_hhi.csv (marked)")
    q.add_argument("--rates", required=True, help="rate_sensitivity_hhi.csv")
    q.add_argument("--default-rate-hz", type=float, default=None)
    q.add_argument("--out-dir", required=True)
    q.set_defaults(func=_figures)
