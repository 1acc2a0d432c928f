# Task performance statistics (Section 3.2.2.1.1): per scenario and metric, one-way ANOVA
# across C1-C3 with Tukey post-hoc (as in the paper) and, beside it, a repeated-measures
# ANOVA (the design is within-subject).


rule statistics_hri:
    input:
        expand("results/hri/task_metrics/{subject}.csv", subject=HRI_VALID_SUBJECTS),
    output:
        metrics="results/tables/task_metrics_hri.csv",
        anova="results/tables/anova_hri.csv",
        tukey="results/tables/tukey_hri.csv",
        rm_anova="results/tables/rm_anova_hri.csv",
        md="results/tables/statistics_hri.md",
    log:
        "results/logs/statistics_hri.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=lambda w: section("statistics"),
    shell:
        "hapsal stats-hri --params-json {params.cfg:q} --inputs {input}"
        " --out-dir results/tables > {log} 2>&1"
