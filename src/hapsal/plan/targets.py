"""The default targets of the workflow and the role -> file inputs of the report rules, as
functions of a :class:`~hapsal.plan.study.Plan` (``stages`` switches Chapter 2, Chapter 3
and the report off; an empty study drops its targets)."""

from __future__ import annotations

from hapsal.plan.study import Plan


def fig(name: str) -> list[str]:
    """A figure's two files (PNG and PDF) under results/figures/."""
    return [f"results/figures/{name}.png", f"results/figures/{name}.pdf"]


def chapter2_figures(plan: Plan) -> list[str]:
    figs = fig("fig2_7_force_sets") + fig("fig2_13_selected_subsets")
    if plan.fig25_subject and len(plan.fig25_trials) == 2:
        figs += fig("fig2_5_wrench_patterns")
    return figs


def robustness_targets(plan: Plan) -> list[str]:
    targets = []
    if plan.hhi_splits:
        targets += ["results/tables/repeated_splits_summary_hhi.csv"]
    if plan.rate_runs:
        targets += ["results/tables/rate_sensitivity_hhi.csv"]
    if plan.hhi_splits and plan.rate_runs:
        targets += fig("fig2_repeated_splits") + fig("fig2_rate_sensitivity")
    if plan.ablation_sets:
        targets += ["results/tables/label_ablation_hhi.csv"]
    return targets


def chapter2_targets(plan: Plan) -> list[str]:
    readings = (["results/tables/segmentation_readings_hhi.csv",
                 "results/tables/segmentation_by_resolution_hhi.csv",
                 "results/tables/twin_trials_hhi.csv"] if plan.hhi_simulated else [])
    return ["results/tables/segmentation_agreement_hhi.csv", *readings,
            "results/tables/classification_hhi.csv",
            *chapter2_figures(plan), *robustness_targets(plan)]


def chapter3_figures(plan: Plan) -> list[str]:
    if not (plan.hri_train_subjects and plan.hri_valid_subjects):
        return []
    return fig("fig3_7_confusion")


def chapter3_targets(plan: Plan) -> list[str]:
    if not plan.hri_train_subjects:
        return []
    targets = ["results/tables/segmentation_agreement_hri.csv", "results/hri/compare/ci.csv"]
    if plan.hri_valid_subjects:
        targets += ["results/tables/anova_hri.csv"]
    if plan.hri_online_trials():
        targets += ["results/tables/online_quality_hri.csv"]
    if plan.handover_sensitivity_subjects():
        targets += ["results/tables/handover_sensitivity_hri.csv"]
    # not the deviations table (rule deviations_hri): outside `all` for the budget of
    # docs/speed.md section 7, read by the paper comparison when a run left it
    return targets + chapter3_figures(plan)


REPORT_TARGETS = ("results/paper_comparison.md", "results/at_a_glance.md",
                  "results/MANIFEST.tsv", "results/provenance/config_used.yaml")


def all_targets(plan: Plan, report: bool = True) -> list[str]:
    """Every default target; ``report=False``: without the report (the manifest's inputs)."""
    targets = []
    if plan.hhi_subjects:
        # each subject's torque folder (Plan.stage_dirs): the tables of every trial
        targets += [f"results/hhi/torque/{s}" for s in plan.study_subjects["hhi"]]
        if plan.stage_on("chapter2"):
            targets += chapter2_targets(plan)
    if plan.stage_on("chapter3"):
        targets += chapter3_targets(plan)
    if report and plan.stage_on("report"):
        targets += list(REPORT_TARGETS)
    return targets


def hri_comparison_inputs(plan: Plan) -> list[str]:
    """Chapter 3 tables the paper comparison reads beyond the paper's own (ours)."""
    out = []
    if plan.hri_extra_conditions and plan.hri_valid_subjects:
        out.append("results/tables/tukey_oracle_hri.csv")
    if plan.hri_online_trials():
        out.append("results/tables/online_quality_hri.csv")
    if plan.handover_sensitivity_subjects():
        out.append("results/tables/handover_sensitivity_hri.csv")
    return out


def paper_comparison_inputs(plan: Plan, files: dict[str, str],
                            twin_sensitivity_run: bool = False,
                            cohort_redraws_run: bool = False,
                            deviations_run: bool = False,
                            hri_rate_run: bool = False) -> dict[str, str]:
    """Role -> file of every input the paper comparison reads; ``files`` is the workflow's
    layout (workflow/paper_comparison_inputs.yaml: role -> path). ``twin_sensitivity_run``:
    a `snakemake twin_sensitivity` run left its claims summary (a target outside `all`, read
    only when it exists, docs/twin_sensitivity.md "In the paper comparison");
    ``cohort_redraws_run``: likewise a `snakemake cohort_redraws_hri` run left its summary;
    ``deviations_run``: a `snakemake deviations_hri` run left the deviations table;
    ``hri_rate_run``: a `snakemake hri_rate_125` run left the pHRI rate table."""
    roles = []
    if plan.stage_on("chapter2"):
        roles += [*[f"{t}_hhi" for t in ("classification", "loso", "mdi_ranking", "mcnemar")],
                  *[r for r in files if r.startswith("confusion_")],
                  "ci_hhi", "dataset_prov_hhi", "segmentation_agreement_hhi"]
        if plan.hhi_raw_subjects:  # rule matched_sequences_hhi (segmentation.smk)
            roles.append("matched_sequences_hhi")
        if plan.hhi_simulated:  # rules segmentation_readings_hhi, ..._by_resolution_hhi
            roles += ["segmentation_readings_hhi", "segmentation_by_resolution_hhi",
                      "twin_trials_hhi"]
        if twin_sensitivity_run:
            roles.append("twin_sensitivity_claims_hhi")
        if plan.hhi_splits:
            roles += [f"repeated_splits{n}_hhi" for n in ("_claims", "_summary", "")]
        if plan.rate_runs:
            roles.append("rate_sensitivity_hhi")
        if plan.ablation_sets:
            roles.append("label_ablation_hhi")
    chapter3 = bool(chapter3_targets(plan))
    if chapter3:
        roles += ["ci_hri", "metrics_hri", "dataset_prov_hri",
                  *[f"{t}_hri" for t in ("tukey", "rm_anova", "anova", "task_metrics")]]
        if cohort_redraws_run:
            roles.append("cohort_redraws_summary_hri")
        if deviations_run and plan.deviations_subjects():
            roles.append("deviations_hri")
        if hri_rate_run:
            roles.append("rate_sensitivity_hri")
    paths = {r: files[r] for r in roles}
    if chapter3:  # the Chapter 3 tables beyond the paper's own
        role_of = {path: r for r, path in files.items()}
        paths |= {role_of[p]: p for p in hri_comparison_inputs(plan)}
    return paths


def glance_inputs(plan: Plan, files: dict[str, str], reference: str) -> dict[str, str]:
    """Role -> file of the README's results block (``files``: workflow/glance_inputs.yaml);
    Chapter 2 and 3 rows only where those stages run."""
    roles = ["config_used"]
    prov = "results/hri/compare/ci.csv.prov.json"
    if plan.stage_on("chapter2"):
        roles += ["classification_hhi", "loso_hhi", "segmentation_agreement_hhi"]
        prov = files["provenance"]
    if chapter3_targets(plan):
        roles += ["ci_hri", "metrics_hri", "segmentation_agreement_hri"]
        if plan.hri_valid_subjects:
            roles += ["task_metrics_hri", "tukey_hri"]
    return {r: files[r] for r in roles} | {"provenance": prov, "reference": reference}


def role_args(inputs: dict[str, str], *skip: str) -> str:
    """``--input ROLE=PATH ...`` of a rule's named inputs (empty when there are none)."""
    pairs = [f"{role}={path}" for role, path in inputs.items() if role not in skip]
    return " ".join(["--input", *pairs]) if pairs else ""


def factor_names(names: list[str]) -> str:
    """One regex for file-name regexes that are a product stems x extensions (as
    ``expand`` makes them), else their alternation."""
    if len(names) == 1:
        return names[0]
    parts = [n.split("\\.", 1) if "\\." in n else [n, ""] for n in names]
    stems = list(dict.fromkeys(p[0] for p in parts))
    exts = list(dict.fromkeys(f"\\.{p[1]}" if p[1] else "" for p in parts))
    if len(stems) * len(exts) == len(set(names)):
        return f"(?:{'|'.join(stems)})(?:{'|'.join(exts)})"
    return f"(?:{'|'.join(names)})"


def declared_outputs(rules: list[tuple[str, list[str]]],
                     directories: list[tuple[str, list[str]]] = ()) -> list[list[str]]:
    """``[[regex, rule], ...]`` from (rule name, output regexes) pairs: outputs of one rule
    in one folder share one regex (the table stays small enough for a command line).
    ``directories``: (rule name, regexes of its ``directory()`` outputs), whose every file
    below is the rule's."""
    table = [[f"{rx.removesuffix('$')}/.+$", name]
             for name, regexes in directories for rx in regexes]
    for name, regexes in rules:
        by_dir: dict[str, list[str]] = {}
        for pattern in regexes:
            folder, _, fname = pattern.removesuffix("$").rpartition("/")
            by_dir.setdefault(folder, []).append(fname)
        table += [[f"{folder}/{factor_names(n)}$", name] for folder, n in by_dir.items()]
    return table
