# Task performance statistics (Section 3.2.2.1.1): per scenario and metric, one-way ANOVA
# across C1-C3 with Tukey post-hoc (as in the paper) and, beside it, a repeated-measures
# ANOVA (the design is within-subject); with extra conditions (C3_oracle, ours) also a
# one-way ANOVA + Tukey over all conditions (*_oracle_hri.csv).


rule statistics_hri:
    input:
        expand("results/hri/task_metrics/{subject}.csv", subject=HRI_VALID_SUBJECTS),
    output:
        **(
            {
                "anova_oracle": "results/tables/anova_oracle_hri.csv",
                "tukey_oracle": "results/tables/tukey_oracle_hri.csv",
            }
            if HRI_EXTRA_CONDITIONS
            else {}
        ),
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
