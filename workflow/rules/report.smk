# Paper comparison, manifest of every result file, and the self-contained HTML report
# (`snakemake --report results/report.html`).


from hapsal.report.comparison import INPUTS as COMPARISON_ROLES


def paper_comparison_inputs(wildcards):
    """Role -> file of every input the paper comparison reads (the roles and their places
    under results/: hapsal.report.comparison.INPUTS); the rule passes them by role."""
    roles = []
    if stage_on("chapter2"):
        roles += [
            *[f"{t}_hhi" for t in ("classification", "loso", "mdi_ranking", "mcnemar")],
            *[f"confusion_{s}_hhi" for s in ("FSB", "FPB", "WPB")],
            "ci_hhi",
            "dataset_prov_hhi",
            "segmentation_agreement_hhi",
        ]
        if HHI_SPLITS:
            roles += [f"repeated_splits{n}_hhi" for n in ("_claims", "_summary", "")]
        if RATE_RUNS:
            roles.append("rate_sensitivity_hhi")
        if ABLATION_SETS:
            roles.append("label_ablation_hhi")
    if chapter3_targets():
        roles += [
            "ci_hri",
            "metrics_hri",
            *[f"{t}_hri" for t in ("tukey", "rm_anova", "anova", "task_metrics")],
        ]
    paths = {r: f"results/{COMPARISON_ROLES[r][0]}" for r in roles}
    if chapter3_targets():  # the Chapter 3 tables beyond the paper's own
        role_of = {f"results/{rel}": r for r, (rel, _) in COMPARISON_ROLES.items()}
        paths |= {role_of[p]: p for p in hri_comparison_inputs()}
    return paths


def role_args(input, *skip):
    """``--input ROLE=PATH ...`` of a rule's named inputs (empty when there are none)."""
    pairs = [f"{role}={path}" for role, path in input.items() if role not in skip]
    return " ".join(["--input", *pairs]) if pairs else ""


rule paper_comparison:
    input:
        unpack(paper_comparison_inputs),
        reference=config["paper_reference"],
    output:
        report(
            "results/paper_comparison.md",
            caption="../report/comparison.rst",
            category="0. Summary",
        ),
    log:
        "results/logs/paper_comparison.log",
    benchmark:
        "results/benchmarks/paper_comparison/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        alpha=config["statistics"]["alpha"],
        inputs=lambda w, input: role_args(input, "reference"),
    shell:
        "hapsal paper-comparison --reference {input.reference} {params.inputs}"
        " --alpha {params.alpha} --out {output} > {log} 2>&1"


# Every file under results/ with its sha256 and the rule that declares it: the table
# file -> rule comes from the workflow's own rules (their declared output patterns), passed
# as a parameter; files no rule declares are named as such (and the repository's own
# results/README.md as "repository").
rule manifest:
    input:
        all_targets(report=False) + ["results/paper_comparison.md"],
    output:
        "results/MANIFEST.tsv",
    log:
        "results/logs/manifest.log",
    benchmark:
        "results/benchmarks/manifest/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        rules=lambda w: declared_outputs_json(),
        results=lambda w, output: out_dir(output),
    shell:
        "hapsal manifest --results {params.results} --rules-json {params.rules:q}"
        " --out {output} > {log} 2>&1"


rule record_environment:
    output:
        config=report(
            "results/provenance/config_used.yaml",
            caption="../report/environment.rst",
            category="0. Summary",
        ),
        versions=report(
            "results/provenance/software_versions.tsv",
            caption="../report/environment.rst",
            category="0. Summary",
        ),
    log:
        "results/logs/record_environment.log",
    benchmark:
        "results/benchmarks/record_environment/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        cfg=lambda w: json.dumps(config, sort_keys=True),
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal record-env --config-json {params.cfg:q} --out-dir {params.out}"
        " > {log} 2>&1"
