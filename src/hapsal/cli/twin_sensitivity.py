"""``hapsal twin-sensitivity-*``: the twin sensitivity analysis (thin shells; issue 13).

* ``twin-sensitivity-design`` -- draw the M variants (``hapsal.twin.variants``);
* ``twin-sensitivity-variant`` -- one variant's accuracies and claims
  (``hapsal.classification.robustness``) from its Chapter 2 runs; the workflow makes those
  runs with the default run's rules on the variant's paths and twin config
  (workflow/rules/sensitivity.smk), so this command drives no other stage;
* ``twin-sensitivity-summary`` -- tables, figure and Markdown summary over the variants.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from hapsal.cli import CliError

if TYPE_CHECKING:
    from hapsal.config_models import TwinSensitivity

OUT_TABLES = ("claims", "accuracy", "parameter_sensitivity", "variants")
#: A variant's segmentation agreement table (the workflow's rule writes it in the variant's
#: folder): its kappa is the ``segmentation_kappa`` column of the variants table.
AGREEMENT = "segmentation_agreement_hhi.csv"
#: How the variant's simulated trials ended (``--sidecars`` of the variant command).
TWIN_TRIALS = "twin_trials.csv"


def _sensitivity(args: argparse.Namespace) -> TwinSensitivity:
    """The ``twin_sensitivity`` section of ``--params-json`` as its typed model (the
    Snakefile validated and coerced it, :func:`hapsal.twin.variants.coerce_section`)."""
    from hapsal.config_models import typed

    return typed("twin_sensitivity", json.loads(args.params_json), "--params-json")


def _read_design(path: str | Path):
    import pandas as pd

    return pd.read_csv(path, dtype={"variant": str, "block": str})


def _design(args: argparse.Namespace) -> None:
    from hapsal.config import validate_section
    from hapsal.io.atomic import write_csv, write_parquet
    from hapsal.twin.variants import check_parameters, draw_variants

    sens = _sensitivity(args)
    # The boundary: the given twin_hhi once, then each range end's derived section.
    twin = validate_section("twin_hhi", json.loads(args.twin_json), what="--twin-json")
    check_parameters(twin, sens.parameters,
                     lambda derived: validate_section("twin_hhi", derived, "variant"))
    table = draw_variants(sens.parameters, sens.m, sens.seed, sens.method)
    write_csv(table, args.out)
    write_parquet(table, Path(args.out).with_suffix(".parquet"))


def _read_sidecars(paths: list[str]) -> dict[str, dict]:
    """The variant's raw trial sidecars by path (:func:`hapsal.cli.twins.read_sidecar_json`)."""
    from hapsal.cli.twins import read_sidecar_json

    return read_sidecar_json(paths)


def _variant(args: argparse.Namespace) -> None:
    """Tables of one variant from its Chapter 2 runs (made by the workflow's rules)."""
    from hapsal.classification.robustness import twin_trial_endings, variant_tables
    from hapsal.cli.robustness import _split_pairs
    from hapsal.io.atomic import write_csv, write_json
    from hapsal.report.provenance import write_provenance
    from hapsal.report.summarize import split_runs_table
    from hapsal.twin.variants import parameter_ranges, variant_config, variant_values

    if len(args.feature_sets) != len(args.set_dirs):
        raise CliError(f"--feature-sets has {len(args.feature_sets)} names but --set-dirs "
                       f"{len(args.set_dirs)} folders. Fix: give one run folder per set.")
    sens = _sensitivity(args)
    names = [k for k, _, _ in parameter_ranges(sens.parameters)]
    values = variant_values(_read_design(args.design), args.variant, names)
    twin = variant_config(json.loads(args.twin_json), values)
    n = len(args.set_dirs)
    runs = split_runs_table([args.variant] * n, args.feature_sets, args.set_dirs,
                            [args.test_trials] * n)
    pairs = _split_pairs(runs, args.set_dirs)
    folds = [json.loads((Path(d) / "metrics.json").read_text())["accuracy"]
             for d in args.fold_dirs]
    accuracy, claims = variant_tables(args.variant, runs, pairs, folds, args.alpha)
    endings = twin_trial_endings(_read_sidecars(args.sidecars))
    out = Path(args.out_dir)
    write_json({"variant": args.variant, "values": values, "twin_hhi": twin},
               out / "twin_hhi.json")
    write_csv(runs, out / "runs.csv")
    write_csv(accuracy, out / "accuracy.csv")
    write_csv(claims, out / "claims.csv")
    write_csv(endings, out / TWIN_TRIALS)
    inputs = [args.design] + [str(Path(d) / "metrics.json")
                              for d in [*args.set_dirs, *args.fold_dirs]]
    for name in ("runs.csv", "accuracy.csv", "claims.csv"):
        write_provenance(out / name, inputs, {"variant": args.variant, "values": values},
                         "twin_sensitivity_variant")
    write_provenance(out / TWIN_TRIALS, list(args.sidecars), {"variant": args.variant},
                     "twin_sensitivity_variant")


def _summary(args: argparse.Namespace) -> None:
    import pandas as pd

    from hapsal.classification import robustness as cs
    from hapsal.figures.twin_sensitivity import figure_twin_sensitivity
    from hapsal.io.atomic import atomic_write, write_csv, write_parquet
    from hapsal.report.provenance import write_provenance
    from hapsal.report.twin_sensitivity import summary_markdown
    from hapsal.twin.variants import SOBOL_MIN_BASE, parameter_ranges

    sens = _sensitivity(args)
    names = [k for k, _, _ in parameter_ranges(sens.parameters)]
    design = _read_design(args.design)
    read = {"dtype": {"variant": str}}
    # each variant's accuracy table read once: pooled below, and it names its variant
    accs = [pd.read_csv(Path(d) / "accuracy.csv", **read) for d in args.variant_dirs]
    acc = pd.concat(accs, ignore_index=True)
    claims = pd.concat([pd.read_csv(Path(d) / "claims.csv", **read) for d in args.variant_dirs],
                       ignore_index=True)
    design = design[design["variant"].isin(set(acc["variant"]))].reset_index(drop=True)
    kappa, endings = {}, {}
    for d, a in zip(args.variant_dirs, accs, strict=True):
        variant = str(a["variant"].iloc[0])
        kappa[variant] = cs.segmentation_kappa(pd.read_csv(Path(d) / AGREEMENT))
        endings[variant] = pd.read_csv(Path(d) / TWIN_TRIALS,
                                       dtype={"subject": str, "trial": str})
    spread = cs.accuracy_spread(acc)
    sobol, note = cs.sobol_first_order(design, acc, names, SOBOL_MIN_BASE, sens.seed)
    tables = {
        "claims": cs.claim_fractions(claims),
        "accuracy": spread,
        "parameter_sensitivity": cs.parameter_sensitivity(
            cs.rank_correlations(design, acc, names), sobol, note),
        "variants": cs.variants_table(design, acc, claims, kappa, endings),
    }
    out = Path(args.out_dir)
    inputs = [args.design] + [str(Path(d) / n) for d in args.variant_dirs
                              for n in ("accuracy.csv", "claims.csv", AGREEMENT, TWIN_TRIALS)]
    for name, df in tables.items():
        write_csv(df, out / f"{name}.csv")
        write_parquet(df, out / f"{name}.parquet")
        write_provenance(out / f"{name}.csv", inputs, sens.as_dict(),
                         "twin_sensitivity_summary")
    figure_twin_sensitivity(tables["variants"], names, list(pd.unique(acc["run"])),
                            out / "fig_twin_sensitivity")
    text = summary_markdown(tables["claims"], spread, tables["parameter_sensitivity"],
                               sens.parameters, sens.method, sens.seed, note, kappa,
                               endings)
    atomic_write(out / "summary.md", lambda tmp: tmp.write_text(text))


def add_sensitivity_commands(sub) -> None:
    p = sub.add_parser("twin-sensitivity-design", help="draw the twin variants (design table)")
    p.add_argument("--params-json", required=True, help="the twin_sensitivity section")
    p.add_argument("--twin-json", required=True, help="the twin_hhi section (keys checked)")
    p.add_argument("--out", required=True, help="design CSV (a .parquet copy beside it)")
    p.set_defaults(func=_design)

    p = sub.add_parser("twin-sensitivity-variant",
                       help="one twin variant: accuracies and claims from its Chapter 2 runs")
    p.add_argument("--params-json", required=True, help="the twin_sensitivity section")
    p.add_argument("--twin-json", required=True, help="the (default) twin_hhi section")
    p.add_argument("--alpha", type=float, required=True, help="statistics.alpha")
    p.add_argument("--test-trials", required=True,
                   help="classification.hhi.test_trials, comma-joined (as the runs table)")
    p.add_argument("--design", required=True)
    p.add_argument("--variant", required=True)
    p.add_argument("--feature-sets", nargs="+", required=True, help="FSB FPB ...")
    p.add_argument("--set-dirs", nargs="+", required=True,
                   help="the variant's train-eval folder of each feature set, in that order")
    p.add_argument("--fold-dirs", nargs="+", required=True,
                   help="the variant's WPB leave-one-subject-out folds")
    p.add_argument("--sidecars", nargs="+", required=True,
                   help="the raw JSON sidecars of the variant's simulated trials (how each "
                        "ended: twin_trials.csv)")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_variant)

    p = sub.add_parser("twin-sensitivity-summary", help="tables and figure over the variants")
    p.add_argument("--params-json", required=True, help="the twin_sensitivity section")
    p.add_argument("--design", required=True)
    p.add_argument("--variant-dirs", nargs="+", required=True)
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_summary)
