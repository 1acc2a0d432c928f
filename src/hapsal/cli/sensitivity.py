"""``hapsal twin-sensitivity-*``: the twin sensitivity analysis (thin shells; issue 13).

* ``twin-sensitivity-design`` -- draw the M variants (``hapsal.twin.sensitivity``);
* ``twin-sensitivity-variant`` -- one variant: simulate the pHHI dyads with the variant's
  twin config, then run the Chapter 2 stages in-process through the stage commands of
  :func:`hapsal.cli.main` (simulate-hhi, torque, segment, features, dataset, train-eval:
  the same code and flags as the default rules) in a scratch directory, and write the
  variant's accuracies and claims (``hapsal.classification.sensitivity``);
* ``twin-sensitivity-summary`` -- tables, figure and Markdown summary over the variants.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import shutil
import tempfile
from pathlib import Path

OUT_TABLES = ("claims", "accuracy", "parameter_sensitivity", "variants")
FEATURE_SETS = ("FSB", "FPB", "TSB", "TPB", "WSB", "WPB")


def _read_design(path: str | Path):
    import pandas as pd

    return pd.read_csv(path, dtype={"variant": str, "block": str})


def _design(args: argparse.Namespace) -> None:
    from hapsal.io.atomic import write_csv, write_parquet
    from hapsal.twin.sensitivity import check_parameters, draw_variants

    sens = json.loads(args.params_json)
    check_parameters(json.loads(args.twin_json), sens["parameters"])
    table = draw_variants(sens["parameters"], sens["m"], sens["seed"], sens["method"])
    write_csv(table, args.out)
    write_parquet(table, Path(args.out).with_suffix(".parquet"))


@contextlib.contextmanager
def _scratch(work_dir: str | None, variant: str):
    """The variant's work directory: ``work_dir`` (kept), else a temporary one (removed)."""
    if work_dir:
        Path(work_dir).mkdir(parents=True, exist_ok=True)
        yield Path(work_dir)
        return
    tmp = Path(tempfile.mkdtemp(prefix=f"hapsal_twin_sensitivity_{variant}_"))
    try:
        yield tmp
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def run_chapter2(twin_cfg: dict, cfg: dict, subjects: list[tuple[str, int]],
                 trials: list[str], work: Path, n_jobs: int = 1) -> dict:
    """Simulate ``subjects`` with ``twin_cfg`` and run the Chapter 2 stages in ``work``.

    Calls the stage commands in-process with the flags the rules use; ``cfg`` holds the
    sections ``io``, ``segmentation``, ``features``, ``classification`` and ``hhi``.
    Returns the run directories: ``{"sets": {set: dir}, "folds": {subject: dir}}``.
    """
    from hapsal.cli import main

    def js(x) -> str:
        return json.dumps(x, sort_keys=True)

    tids = [t.split(":")[0] for t in trials]
    feats = []
    for subject, seed in subjects:
        raw, tq, seg = (work / d / subject for d in ("raw", "torque", "segments"))
        main(["simulate-hhi", "--params-json", js(twin_cfg), "--subject", subject,
              "--seed", str(seed), "--trials", *trials, "--out-dir", str(raw)])
        main(["torque", "--study", "hhi", "--params-json", js(cfg["io"]), "--subject", subject,
              "--inputs", *[str(raw / f"{t}.parquet") for t in tids],
              "--outputs", *[str(tq / f"{t}.parquet") for t in tids]])
        main(["segment", "--study", "hhi", "--params-json", js(cfg["segmentation"]),
              "--inputs", *[str(tq / f"{t}.parquet") for t in tids],
              "--outputs", *[str(seg / f"{t}.csv") for t in tids]])
        feats.append(str(work / "features" / f"{subject}.parquet"))
        main(["features", "--study", "hhi", "--params-json", js(cfg["features"]),
              "--torque", *[str(tq / f"{t}.parquet") for t in tids],
              "--segments", *[str(seg / f"{t}.csv") for t in tids], "--out", feats[-1]])
        for d in (raw, tq, seg):  # the 1 kHz trials are not needed past the features
            shutil.rmtree(d, ignore_errors=True)
    rate = cfg["classification"]["hhi"]["rate_hz"]
    dataset = str(work / "dataset.parquet")
    main(["dataset", "--inputs", *feats, "--source-rate-hz", str(cfg["hhi"]["sample_rate_hz"]),
          *(["--rate-hz", str(rate)] if rate else []), "--out", dataset])
    cls = js(cfg["classification"])
    common = ["train-eval", "--study", "hhi", "--params-json", cls, "--dataset", dataset,
              "--model", "rf", "--n-jobs", str(n_jobs)]
    out = {"sets": {}, "folds": {}}
    for fset in FEATURE_SETS:
        out["sets"][fset] = str(work / "runs" / fset)
        main([*common, "--feature-set", fset, "--out-dir", out["sets"][fset]])
    for subject, _ in subjects:
        out["folds"][subject] = str(work / "loso" / subject)
        main([*common, "--feature-set", "WPB", "--held-out", subject,
              "--out-dir", out["folds"][subject]])
    return out


def _variant(args: argparse.Namespace) -> None:
    from hapsal.classification.sensitivity import variant_tables
    from hapsal.cli.robustness import _split_pairs
    from hapsal.config import validate_section
    from hapsal.io.atomic import write_csv, write_json
    from hapsal.report.provenance import write_provenance
    from hapsal.report.summarize import split_runs_table
    from hapsal.twin.sensitivity import parameter_ranges, variant_config, variant_values

    cfg = json.loads(args.config_json)
    sens = cfg["twin_sensitivity"]
    names = [k for k, _, _ in parameter_ranges(sens["parameters"])]
    values = variant_values(_read_design(args.design), args.variant, names)
    twin = variant_config(cfg["twin_hhi"], values)
    subjects = []
    for s in args.subjects:
        name, _, seed = s.partition(":")
        subjects.append((name, int(seed)))
    test = cfg["classification"]["hhi"]["test_trials"]
    test_str = ",".join(test) if isinstance(test, list) else str(test)
    with _scratch(args.work_dir, args.variant) as work:
        dirs = run_chapter2(twin, cfg, subjects, args.trials, work, args.n_jobs)
        sets = list(dirs["sets"])
        runs = split_runs_table([args.variant] * len(sets), sets, list(dirs["sets"].values()),
                                [test_str] * len(sets))
        pairs = _split_pairs(runs, list(dirs["sets"].values()))
        folds = [json.loads((Path(d) / "metrics.json").read_text())["accuracy"]
                 for d in dirs["folds"].values()]
    alpha = validate_section("statistics", cfg["statistics"], what="--config-json")["alpha"]
    accuracy, claims = variant_tables(args.variant, runs, pairs, folds, alpha)
    out = Path(args.out_dir)
    write_json({"variant": args.variant, "values": values, "twin_hhi": twin},
               out / "twin_hhi.json")
    write_csv(runs, out / "runs.csv")
    write_csv(accuracy, out / "accuracy.csv")
    write_csv(claims, out / "claims.csv")
    for name in ("runs.csv", "accuracy.csv", "claims.csv"):
        write_provenance(out / name, [args.design], {"variant": args.variant, "values": values},
                         "twin_sensitivity_variant")


def _summary(args: argparse.Namespace) -> None:
    import pandas as pd

    from hapsal.classification import sensitivity as cs
    from hapsal.figures.sensitivity import figure_twin_sensitivity
    from hapsal.io.atomic import atomic_write, write_csv, write_parquet
    from hapsal.report.provenance import write_provenance
    from hapsal.twin.sensitivity import SOBOL_MIN_BASE, parameter_ranges

    sens = json.loads(args.params_json)
    names = [k for k, _, _ in parameter_ranges(sens["parameters"])]
    design = _read_design(args.design)
    read = {"dtype": {"variant": str}}
    acc = pd.concat([pd.read_csv(Path(d) / "accuracy.csv", **read) for d in args.variant_dirs],
                    ignore_index=True)
    claims = pd.concat([pd.read_csv(Path(d) / "claims.csv", **read) for d in args.variant_dirs],
                       ignore_index=True)
    design = design[design["variant"].isin(set(acc["variant"]))].reset_index(drop=True)
    spread = cs.accuracy_spread(acc)
    sobol, note = cs.sobol_first_order(design, acc, names, SOBOL_MIN_BASE, sens["seed"])
    tables = {
        "claims": cs.claim_fractions(claims),
        "accuracy": spread,
        "parameter_sensitivity": cs.parameter_sensitivity(
            cs.rank_correlations(design, acc, names), sobol, note),
        "variants": cs.variants_table(design, acc, claims),
    }
    out = Path(args.out_dir)
    inputs = [args.design] + [str(Path(d) / n) for d in args.variant_dirs
                              for n in ("accuracy.csv", "claims.csv")]
    for name, df in tables.items():
        write_csv(df, out / f"{name}.csv")
        write_parquet(df, out / f"{name}.parquet")
        write_provenance(out / f"{name}.csv", inputs, sens, "twin_sensitivity_summary")
    figure_twin_sensitivity(tables["variants"], names, list(pd.unique(acc["run"])),
                            out / "fig_twin_sensitivity")
    text = cs.summary_markdown(tables["claims"], spread, tables["parameter_sensitivity"],
                               sens["parameters"], sens["method"], sens["seed"], note)
    atomic_write(out / "summary.md", lambda tmp: tmp.write_text(text))


def add_sensitivity_commands(sub) -> None:
    p = sub.add_parser("twin-sensitivity-design", help="draw the twin variants (design table)")
    p.add_argument("--params-json", required=True, help="the twin_sensitivity section")
    p.add_argument("--twin-json", required=True, help="the twin_hhi section (keys checked)")
    p.add_argument("--out", required=True, help="design CSV (a .parquet copy beside it)")
    p.set_defaults(func=_design)

    p = sub.add_parser("twin-sensitivity-variant",
                       help="one twin variant: simulate pHHI, Chapter 2 analysis, claims")
    p.add_argument("--config-json", required=True,
                   help="sections twin_hhi, twin_sensitivity, io, segmentation, features, "
                        "classification, hhi (JSON object)")
    p.add_argument("--design", required=True)
    p.add_argument("--variant", required=True)
    p.add_argument("--subjects", nargs="+", required=True, help="SUBJECT:SEED ...")
    p.add_argument("--trials", nargs="+", required=True, help="TRIAL:SCENARIO ...")
    p.add_argument("--n-jobs", type=int, default=1, help="cores for the forests")
    p.add_argument("--work-dir", default=None,
                   help="keep the intermediate files here (default: a temporary directory)")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_variant)

    p = sub.add_parser("twin-sensitivity-summary", help="tables and figure over the variants")
    p.add_argument("--params-json", required=True, help="the twin_sensitivity section")
    p.add_argument("--design", required=True)
    p.add_argument("--variant-dirs", nargs="+", required=True)
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_summary)
