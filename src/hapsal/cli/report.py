"""``hapsal summarize-hhi | stats-hri | paper-comparison | manifest`` subcommands."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from hapsal.report.manifest import MANIFEST_EXCLUDE  # noqa: F401  (re-exported)


# The rules pass figures.forward_marks and statistics.alpha from the validated config as
# arguments; a hand call names them too (no default re-read from a checkout), checked here
# with the bounds of their schema (hapsal.config_models.Figures / Statistics).
def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a subset size >= 1 (figures.forward_marks). Fix: give positive "
            "integers, e.g. --forward-marks 5 10.")
    return value


def _open_fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a level in (0, 1) (statistics.alpha). Fix: give e.g. "
            "--alpha 0.05.")
    return value


def _summarize_hhi(args: argparse.Namespace) -> None:
    import pandas as pd

    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.report.summarize import forward_table, loso_tables, run_table, to_markdown

    out = Path(args.out_dir)
    ci = pd.read_csv(args.ci)
    table = run_table(args.names, args.dirs, ci)
    main = table[~table["run"].str.startswith(("L1O_", "forward_"))]
    loso, loso_conf = loso_tables(table, args.names, args.dirs)
    ranking = pd.read_csv(args.mdi)
    fwd = forward_table(table, ranking)
    keep = [f"forward_{n}" for n in args.forward_marks]
    if len(fwd):
        keep.append(f"forward_{int(fwd.loc[fwd['accuracy'].idxmax(), 'n_features'])}")
    selected = table[table["run"].isin(keep)]
    summary = pd.concat([main, selected], ignore_index=True)
    mcn = pd.read_csv(args.mcnemar)
    inputs = [Path(d) / "metrics.json" for d in args.dirs] + [args.ci, args.mcnemar, args.mdi]
    for name, df in (
        ("classification_hhi", summary), ("loso_hhi", loso), ("loso_confusion_hhi", loso_conf),
        ("forward_selection_hhi", fwd), ("mdi_ranking_hhi", ranking), ("mcnemar_hhi", mcn),
    ):
        write_csv(df, out / f"{name}.csv")
        (out / f"{name}.md").write_text(to_markdown(df))
        write_provenance(out / f"{name}.csv", inputs, {}, "summarize_hhi")


def _stats_hri(args: argparse.Namespace) -> None:
    import pandas as pd

    from hapsal.cli import _section
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance
    from hapsal.report.summarize import to_markdown
    from hapsal.statistics.task_performance import TASK_METRICS, task_statistics

    cfg = _section(args, "statistics")
    metrics = list(TASK_METRICS)
    tm = pd.concat([pd.read_csv(p) for p in args.inputs], ignore_index=True)
    out = Path(args.out_dir)
    tables = task_statistics(tm, metrics, alpha=cfg.alpha, effsize=cfg.effect_size,
                             correction=cfg.rm_correction)
    write_csv(tm, out / "task_metrics_hri.csv")
    md = ["# pHRI task metrics: statistics", "",
          "Tables without suffix: the paper's family C1-C3; `_oracle`: all conditions "
          "including C3_oracle (ours).", ""]
    for k, df in tables.items():
        write_csv(df, out / f"{k}_hri.csv")
        write_provenance(out / f"{k}_hri.csv", args.inputs, cfg.as_dict(), "stats_hri")
        md += [f"## {k}", "", to_markdown(df)]
    (out / "statistics_hri.md").write_text("\n".join(md))


def _comparison_inputs(args: argparse.Namespace) -> dict[str, Path]:
    """Role -> path: the files of ``--layout`` found under ``--results`` (if given), then
    every ``--input ROLE=PATH`` (which wins)."""
    from hapsal.cli import CliError
    from hapsal.config import safe_load_yaml
    from hapsal.report.comparison import inputs_from_layout

    inputs = {}
    if args.results:
        layout = Path(args.layout)
        if not layout.is_file():
            raise CliError(f"{layout}: --layout file not found. Fix: pass the workflow's "
                           "workflow/paper_comparison_inputs.yaml (role: path), or --input "
                           "ROLE=PATH per role.")
        inputs = inputs_from_layout(args.results, safe_load_yaml(layout.read_text()) or {})
    for pair in args.input or ():
        role, sep, path = pair.partition("=")
        if not sep or not role or not path:
            raise CliError(f"--input {pair!r}: not ROLE=PATH. Fix: give e.g. "
                           "--input classification_hhi=results/tables/classification_hhi.csv.")
        inputs[role] = Path(path)
    if not inputs:
        raise CliError("paper-comparison: no input files. Fix: pass --input ROLE=PATH ... "
                       "(roles: hapsal paper-comparison --help) or --results DIR.")
    return inputs


def _paper_comparison(args: argparse.Namespace) -> None:
    from hapsal.report.comparison import paper_comparison

    text = paper_comparison(args.reference, _comparison_inputs(args), args.alpha)
    tmp = Path(args.out + ".tmp")
    tmp.write_text(text)
    tmp.replace(args.out)


def _manifest(args: argparse.Namespace) -> None:
    from hapsal.report.manifest import declared_rule_of, result_files

    root = Path(args.results)
    files = result_files(root)
    # The workflow's declared outputs, [[regex, rule], ...], name each file's rule.
    rule_of = declared_rule_of(files, json.loads(args.rules_json), root)
    _write_manifest(args.out, files, rule_of)


def _write_manifest(out, files, rule_of) -> None:
    import pandas as pd

    from hapsal.io.atomic import atomic_write
    from hapsal.report.provenance import manifest_rows

    table = pd.DataFrame(manifest_rows(files, rule_of))
    atomic_write(out, lambda tmp: table.to_csv(tmp, sep="\t", index=False))


def _record_env(args: argparse.Namespace) -> None:
    import pandas as pd
    import yaml

    from hapsal.io.atomic import atomic_write
    from hapsal.report.provenance import code_version, package_versions

    out = Path(args.out_dir)
    cfg = json.loads(args.config_json)
    atomic_write(out / "config_used.yaml",
                 lambda tmp: tmp.write_text(yaml.safe_dump(cfg, sort_keys=True)))
    rows = [{"package": k, "version": v} for k, v in package_versions().items()]
    rows.append({"package": "hapsal (git describe)", "version": code_version()["git_describe"]})
    table = pd.DataFrame(rows)
    atomic_write(out / "software_versions.tsv",
                 lambda tmp: table.to_csv(tmp, sep="\t", index=False))


def add_report_commands(sub, add_config_args) -> None:
    p = sub.add_parser("record-env", help="config used and software versions")
    p.add_argument("--config-json", required=True)
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_record_env)

    p = sub.add_parser("summarize-hhi", help="Chapter 2 summary tables")
    p.add_argument("--names", nargs="+", required=True)
    p.add_argument("--dirs", nargs="+", required=True)
    p.add_argument("--ci", required=True)
    p.add_argument("--mcnemar", required=True)
    p.add_argument("--mdi", required=True)
    p.add_argument("--forward-marks", nargs="*", type=_positive_int, required=True,
                   help="subset sizes kept in the summary (the rule passes "
                        "figures.forward_marks; none: only the optimum)")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_summarize_hhi)

    p = sub.add_parser("stats-hri", help="ANOVA/Tukey/RM-ANOVA of the pHRI task metrics")
    add_config_args(p)
    p.add_argument("--inputs", nargs="+", required=True)
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=_stats_hri)

    from hapsal.report.comparison_inputs import INPUTS

    roles = "\n".join(f"  {role:<28} {what}" for role, what in INPUTS.items())
    p = sub.add_parser(
        "paper-comparison", help="results/paper_comparison.md",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="The paper's figures beside ours (hapsal.report.comparison), from the "
                    "files given by role.\nThe workflow passes its declared inputs as "
                    "--input ROLE=PATH; by hand, --results DIR takes\nevery role's file "
                    "present under DIR (the workflow's layout) and --input overrides one.\n"
                    "Chapter 2 is reported when classification_hhi is given, Chapter 3 when "
                    "ci_hri is.\n\nroles (content):\n" + roles)
    p.add_argument("--reference", required=True, help="config/paper_reference.yaml")
    p.add_argument("--input", nargs="+", action="extend", metavar="ROLE=PATH", default=None,
                   help="input files by role (see the list above)")
    p.add_argument("--results", default=None,
                   help="take every role's file present under this results folder, at its "
                        "place in --layout")
    p.add_argument("--layout", default="workflow/paper_comparison_inputs.yaml",
                   help="role: path of the workflow's results layout (with --results)")
    p.add_argument("--alpha", type=_open_fraction, required=True,
                   help="significance level of the Chapter 3 statements (the rule passes "
                        "statistics.alpha)")
    p.add_argument("--out", required=True)
    p.set_defaults(func=_paper_comparison)

    p = sub.add_parser("manifest", help="results/MANIFEST.tsv")
    p.add_argument("--results", default="results")
    p.add_argument("--rules-json", required=True,
                   help="[[regex, rule], ...] of the workflow's declared outputs (the rule's "
                        "params): names each file's rule")
    p.add_argument("--out", required=True)
    p.set_defaults(func=_manifest)


# ----------------------------------------------------------------- results at a glance
def _glance_inputs(args: argparse.Namespace) -> dict[str, Path]:
    """Role -> path: the files found under ``--results`` (and ``--reference``), then every
    ``--input ROLE=PATH`` (which wins)."""
    from hapsal.cli import CliError
    from hapsal.config import safe_load_yaml
    from hapsal.report.comparison import inputs_from_layout
    from hapsal.report.glance import INPUTS

    inputs: dict[str, Path] = {}
    if args.results:
        layout = Path(args.layout)
        if not layout.is_file():
            raise CliError(f"{layout}: --layout file not found. Fix: pass the workflow's "
                           "workflow/glance_inputs.yaml (role: path), or --input ROLE=PATH.")
        inputs = inputs_from_layout(args.results, safe_load_yaml(layout.read_text()) or {},
                                    roles=INPUTS, what="at-a-glance")
        inputs.pop("reference", None)  # a repository file: --reference names it
    if args.reference:
        inputs["reference"] = Path(args.reference)
    for pair in args.input or ():
        role, sep, path = pair.partition("=")
        if not sep or not role or not path:
            raise CliError(f"--input {pair!r}: not ROLE=PATH. Fix: give e.g. "
                           "--input loso_hhi=results/tables/loso_hhi.csv.")
        inputs[role] = Path(path)
    return inputs


def _glance(args: argparse.Namespace) -> None:
    from hapsal.io.atomic import atomic_write
    from hapsal.report.glance import render_glance

    text = render_glance(_glance_inputs(args))
    atomic_write(args.out, lambda tmp: tmp.write_text(text))


def _check_readme(args: argparse.Namespace) -> None:
    from hapsal.cli import CliError
    from hapsal.io.atomic import atomic_write
    from hapsal.report.glance import compare_block, readme_block, replace_block

    for path, what in ((args.readme, "--readme"), (args.glance, "--glance")):
        if not Path(path).is_file():
            raise CliError(f"{path}: {what} file not found. Fix: give the README and the "
                           "results/at_a_glance.md of a finished run (snakemake --cores 2).")
    readme = Path(args.readme).read_text()
    glance = Path(args.glance).read_text()
    diff = compare_block(readme_block(readme, args.readme), glance,
                         strict_commit=args.strict_commit)
    if not diff:
        print(f"{args.readme}: results block matches {args.glance}")
        return
    if args.write:
        new = replace_block(readme, glance, args.readme)
        atomic_write(args.readme, lambda tmp: tmp.write_text(new))
        print(f"{args.readme}: results block rewritten from {args.glance}")
        return
    print("\n".join(diff))
    raise CliError(f"{args.readme}: the results block between the glance markers differs from "
                   f"{args.glance} (diff above). Fix: if the run is the one to publish, run "
                   f"`hapsal report check-readme --readme {args.readme} --glance {args.glance} "
                   "--write` and commit the README.")


def add_glance_commands(sub) -> None:
    """Register ``hapsal report glance`` and ``hapsal report check-readme``."""
    from hapsal.report.comparison_inputs import GLANCE_INPUTS as INPUTS  # no pandas

    roles = "\n".join(f"  {role:<28} {what}" for role, what in INPUTS.items())
    p = sub.add_parser("report", help="results at a glance: render, compare with the README")
    rsub = p.add_subparsers(dest="report_command", required=True)
    g = rsub.add_parser(
        "glance", help="results/at_a_glance.md from a run's tables (hapsal.report.glance)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="The README's results block from the files given by role.\n\nroles "
                    "(places: workflow/glance_inputs.yaml):\n" + roles)
    g.add_argument("--input", nargs="+", action="extend", metavar="ROLE=PATH", default=None)
    g.add_argument("--results", default=None,
                   help="take every role's file present under this results folder")
    g.add_argument("--reference", default=None, help="config/paper_reference.yaml")
    g.add_argument("--layout", default="workflow/glance_inputs.yaml",
                   help="role -> path under results/ (with --results)")
    g.add_argument("--out", required=True)
    g.set_defaults(func=_glance)
    c = rsub.add_parser("check-readme",
                        help="compare the README's results block with a run's at_a_glance.md")
    c.add_argument("--readme", default="README.md")
    c.add_argument("--glance", default="results/at_a_glance.md")
    c.add_argument("--write", action="store_true",
                   help="replace the README's block with the run's (instead of failing)")
    c.add_argument("--strict-commit", action="store_true",
                   help="also compare the commit named in the Run: line")
    c.set_defaults(func=_check_readme)
