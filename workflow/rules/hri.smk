# Chapter 3 (pHRI): twin of the training experiments (TS1-TS16 x 2, Table 3.1), the same
# torque/segmentation/feature/dataset stages as pHHI (torque.smk ... classification.smk,
# one rule set with a {study} wildcard), the WH/CD/CP random forest (24/8 trial split), then
# the validation experiments (ES1-ES3 x C1-C3 x 2) with that forest running online in C3.
# The validation trials depend on the trained forest, so they are results
# (results/hri/validation/), and they pass through the torque stage like every trial.


rule simulate_hri_training:
    output:
        # <trial>.parquet, .json, .truth.csv of every training trial (Plan.stage_dirs)
        trials=directory("raw/hri/{subject}"),
    log:
        "results/logs/simulate_hri_training/{subject}.log",
    benchmark:
        "results/benchmarks/simulate_hri_training/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(subjects("hri", "training", "simulated")) or "NO_SUBJECT",
    priority: HRI_CHAIN_PRIORITY
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        # the training twin reads neither the validation plan nor the task-metric threshold
        cfg=stage_params("twin_hri", drop=("validation", *TWIN_HRI_NOT_SIMULATED)),
        seed=lambda w: seed_of(w.subject),
        out=lambda w, output: output.trials,
    shell:
        "hapsal simulate-hri --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --seed {params.seed} --experiment training"
        " --out-dir {params.out} > {log} 2>&1"


rule simulate_hri_validation:
    input:
        model="results/hri/classification/WPB_rf/model.pkl",
    output:
        trials=directory(f"{HRI_VALIDATION_DIR}/{{subject}}"),
    log:
        "results/logs/simulate_hri_validation/{subject}.log",
    benchmark:
        "results/benchmarks/simulate_hri_validation/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(subjects("hri", "validation", "simulated")) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        cfg=stage_params("twin_hri", drop=TWIN_HRI_NOT_SIMULATED),
        seed=lambda w: seed_of(w.subject),
        out=lambda w, output: output.trials,
    shell:
        "hapsal simulate-hri --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --seed {params.seed} --experiment validation --model {input.model}"
        " --out-dir {params.out} > {log} 2>&1"


# Task metrics (3.2.2.1.1) from the torque stage's object-frame tables; the trial sidecars
# give whether and when the trial parked.
rule task_metrics_hri:
    input:
        torque="results/hri/torque/{subject}",
        sidecar=lambda w: stage_inputs(validation_sidecars(w.subject)),
    output:
        table="results/hri/task_metrics/{subject}.csv",
        prov="results/hri/task_metrics/{subject}.csv.prov.json",
    log:
        "results/logs/task_metrics_hri/{subject}.log",
    benchmark:
        "results/benchmarks/task_metrics_hri/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(HRI_VALID_SUBJECTS) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=stage_params(
            "twin_hri", "task_threshold_frac", "task_window", "task_speed_filter_s"
        ),
        # a recorded subject's sidecars are read through its import.yaml (torque stage)
        io=lambda w: _params.recorded_io_flag(
            SUBJECT_IO[w.subject], w.subject, IMPORT_SPECS[w.subject]
        ),
        torque=lambda w: study_files(
            "results/hri/torque/{subject}/{trial}.parquet",
            "hri",
            [w.subject],
            HRI_VALID_TRIALS,
        ),
        sidecars=lambda w: validation_sidecars(w.subject),
    shell:
        "hapsal task-metrics --params-json {params.cfg:q} --torque {params.torque}"
        " --sidecars {params.sidecars} {params.io} --out {output.table} > {log} 2>&1"


rule online_quality_hri:
    input:
        trials=lambda w: stage_inputs(hri_online_trials()),
    output:
        table="results/tables/online_quality_hri.csv",
        md="results/tables/online_quality_hri.md",
        prov="results/tables/online_quality_hri.csv.prov.json",
        per_trial="results/hri/online_quality_trials.csv",
        per_trial_prov="results/hri/online_quality_trials.csv.prov.json",
    log:
        "results/logs/online_quality_hri.log",
    benchmark:
        "results/benchmarks/online_quality_hri/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=stage_params("twin_hri", "controller.vote_window", "controller.vote_hop"),
        trials=lambda w: hri_online_trials(),
        truth=lambda w: [
            t.replace(".parquet", ".truth.csv") for t in hri_online_trials()
        ],
    shell:
        "hapsal online-quality --params-json {params.cfg:q} --inputs {params.trials}"
        " --truth {params.truth} --out {output.table}"
        " --per-trial {output.per_trial} > {log} 2>&1"


# Ours (twin-only, not in the paper): C3 / C3_oracle effect vs C1 with the first hand-over
# forced at fixed times, beside the measured hand-over times (hapsal.hri.handover_sensitivity;
# twin_hri.handover_sensitivity: 66 short trials of the first 2 simulated validation subjects).
rule handover_sensitivity_hri:
    input:
        model="results/hri/classification/WPB_rf/model.pkl",
    output:
        table="results/tables/handover_sensitivity_hri.csv",
        trials="results/hri/handover_sensitivity_trials.csv",
        prov="results/tables/handover_sensitivity_hri.csv.prov.json",
        trials_prov="results/hri/handover_sensitivity_trials.csv.prov.json",
        fig=_fig("handover_sensitivity_hri"),
    log:
        "results/logs/handover_sensitivity_hri.log",
    benchmark:
        "results/benchmarks/handover_sensitivity_hri/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        cfg=stage_params("twin_hri", drop=HANDOVER_DROPS),
        subjects=lambda w: " ".join(
            f"{s}:{seed_of(s)}" for s in handover_sensitivity_subjects()
        ),
        stem=lambda w, output: str(Path(output.fig[0]).with_suffix("")),
    shell:
        "hapsal handover-sensitivity --params-json {params.cfg:q}"
        " --subjects {params.subjects} --model {input.model}"
        " --out {output.table} --trials-out {output.trials}"
        " --figure {params.stem} > {log} 2>&1"


# Ours: the deviations table of docs/chapter3_reading.md measured on the twin, each
# reading of the text changed alone (hapsal.hri.deviations; twin_hri.deviations).
rule deviations_hri:
    output:
        table="results/tables/deviations_hri.csv",
        trials="results/hri/deviations_trials.csv",
        prov="results/tables/deviations_hri.csv.prov.json",
        trials_prov="results/hri/deviations_trials.csv.prov.json",
    log:
        "results/logs/deviations_hri.log",
    benchmark:
        "results/benchmarks/deviations_hri/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        cfg=stage_params("twin_hri", drop=("handover_sensitivity", "cohort_redraws")),
        subjects=lambda w: " ".join(f"{s}:{seed_of(s)}" for s in deviations_subjects()),
    shell:
        "hapsal deviations --params-json {params.cfg:q} --subjects {params.subjects}"
        " --out {output.table} --trials-out {output.trials} > {log} 2>&1"


# Ours, not in `all`: `snakemake cohort_redraws_hri` re-draws the validation cohort
# twin_hri.cohort_redraws.R times (new seeds) with the trained forest online in C3, and
# reports each Section 3.2.2.1.1 statement as "holds in x of R" (hapsal.hri.cohorts).
rule cohort_redraws_hri:
    input:
        model="results/hri/classification/WPB_rf/model.pkl",
    output:
        per_cohort="results/tables/cohort_redraws_hri.csv",
        summary="results/tables/cohort_redraws_hri_summary.csv",
        # a report of its own: paper_comparison.md (in `all`) never reads this target
        report="results/cohort_redraws_hri.md",
    log:
        "results/logs/cohort_redraws_hri.log",
    benchmark:
        "results/benchmarks/cohort_redraws_hri/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=120,
    params:
        cfg=stage_params("twin_hri"),
        alpha=stage_params.value("statistics.alpha"),
        subjects=lambda w: " ".join(
            f"{s}:{seed_of(s)}" for s in subjects("hri", "validation", "simulated")
        ),
    shell:
        "hapsal cohort-redraws --params-json {params.cfg:q}"
        " --subjects {params.subjects} --model {input.model} --alpha {params.alpha}"
        " --out {output.per_cohort} --summary {output.summary}"
        " --report {output.report} > {log} 2>&1"
