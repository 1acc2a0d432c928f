# Chapter 3 (pHRI): twin of the training experiments (TS1-TS16 x 2, Table 3.1), the same
# torque/segmentation/feature stages, the WH/CD/CP random forest (24/8 trial split), then
# the validation experiments (ES1-ES3 x C1-C3 x 2) with that forest running online in C3.


rule simulate_hri_training:
    output:
        **_sim_outputs(HRI_TRAIN_TRIALS),
    log:
        "results/logs/simulate_hri_training/{subject}.log",
    benchmark:
        "results/benchmarks/simulate_hri_training/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(subjects("hri", "training", "simulated")) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        cfg=lambda w: section("twin_hri"),
        seed=lambda w: seed_of(w.subject),
    shell:
        "hapsal simulate-hri --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --seed {params.seed} --experiment training"
        " --out-dir raw/hri/{wildcards.subject} > {log} 2>&1"


rule simulate_hri_validation:
    input:
        model="results/hri/classification/WPB_rf/model.pkl",
    output:
        **_sim_outputs(HRI_VALID_TRIALS),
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
        cfg=lambda w: section("twin_hri"),
        seed=lambda w: seed_of(w.subject),
    shell:
        "hapsal simulate-hri --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --seed {params.seed} --experiment validation --model {input.model}"
        " --out-dir raw/hri/{wildcards.subject} > {log} 2>&1"


rule torque_hri:
    input:
        raw=lambda w: [raw_trial("hri", w.subject, t) for t in HRI_TRAIN_TRIALS],
        spec=lambda w: import_files(w.subject, "hri", HRI_TRAIN_TRIALS),
    output:
        table=expand(
            "results/hri/torque/{{subject}}/{trial}.parquet", trial=HRI_TRAIN_TRIALS
        ),
        sidecar=expand(
            "results/hri/torque/{{subject}}/{trial}.json", trial=HRI_TRAIN_TRIALS
        ),
        prov=expand(
            "results/hri/torque/{{subject}}/{trial}.parquet.prov.json",
            trial=HRI_TRAIN_TRIALS,
        ),
    log:
        "results/logs/torque_hri/{subject}.log",
    benchmark:
        "results/benchmarks/torque_hri/{subject}.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=lambda w: subject_io_param(w.subject),
    shell:
        "hapsal torque --study hri --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --inputs {input.raw} --outputs {output.table} > {log} 2>&1"


rule segment_hri:
    input:
        table=expand(
            "results/hri/torque/{{subject}}/{trial}.parquet", trial=HRI_TRAIN_TRIALS
        ),
        # event-based segmentation: the raw sidecars' events (ctrl_mode log as fallback)
        raw=lambda w: [raw_trial("hri", w.subject, t) for t in HRI_TRAIN_TRIALS],
        sidecar=lambda w: [
            str(Path(raw_trial("hri", w.subject, t)).with_suffix(".json"))
            for t in HRI_TRAIN_TRIALS
        ],
    output:
        segments=expand(
            "results/hri/segments/{{subject}}/{trial}.csv", trial=HRI_TRAIN_TRIALS
        ),
    log:
        "results/logs/segment_hri/{subject}.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=lambda w: section("segmentation"),
        annotations=lambda w: (
            f"--annotation-dir {annotation_dir(w.subject, 'hri')}"
            if annotation_dir(w.subject, "hri")
            else ""
        ),
    shell:
        "hapsal segment --study hri --params-json {params.cfg:q} {params.annotations}"
        " --inputs {input.table} --raw {input.raw} --outputs {output.segments}"
        " > {log} 2>&1"


rule segmentation_agreement_hri:
    input:
        table=expand(
            "results/hri/torque/{subject}/{trial}.parquet",
            subject=subjects("hri", "training", "simulated"),
            trial=HRI_TRAIN_TRIALS,
        ),
        segments=expand(
            "results/hri/segments/{subject}/{trial}.csv",
            subject=subjects("hri", "training", "simulated"),
            trial=HRI_TRAIN_TRIALS,
        ),
        truth=expand(
            "raw/hri/{subject}/{trial}.truth.csv",
            subject=subjects("hri", "training", "simulated"),
            trial=HRI_TRAIN_TRIALS,
        ),
    output:
        csv="results/tables/segmentation_agreement_hri.csv",
        md="results/tables/segmentation_agreement_hri.md",
    log:
        "results/logs/segmentation_agreement_hri.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        classes=" ".join(config["classification"]["hri"]["classes"]),
    shell:
        "hapsal agreement --torque {input.table} --segments {input.segments}"
        " --truth {input.truth} --classes {params.classes} --out {output.csv} > {log} 2>&1"


rule features_hri:
    input:
        table=expand(
            "results/hri/torque/{{subject}}/{trial}.parquet", trial=HRI_TRAIN_TRIALS
        ),
        segments=expand(
            "results/hri/segments/{{subject}}/{trial}.csv", trial=HRI_TRAIN_TRIALS
        ),
    output:
        features="results/hri/features/{subject}.parquet",
    log:
        "results/logs/features_hri/{subject}.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=lambda w: section("features"),
    shell:
        "hapsal features --study hri --params-json {params.cfg:q} --torque {input.table}"
        " --segments {input.segments} --out {output.features} > {log} 2>&1"


rule dataset_hri:
    input:
        expand("results/hri/features/{subject}.parquet", subject=HRI_TRAIN_SUBJECTS),
    output:
        "results/hri/dataset.parquet",
    log:
        "results/logs/dataset_hri.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        rate=HRI_RATE,
    shell:
        "hapsal dataset --inputs {input} --source-rate-hz {params.rate}"
        " --out {output} > {log} 2>&1"


rule train_rf_hri:
    input:
        "results/hri/dataset.parquet",
    output:
        run_files("results/hri/classification/WPB_rf", extra=["mdi.csv", "model.pkl"]),
    log:
        "results/logs/train_rf_hri.log",
    benchmark:
        "results/benchmarks/train_rf_hri/WPB.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        cfg=lambda w: section("classification"),
    shell:
        "hapsal train-eval --study hri --params-json {params.cfg:q} --dataset {input}"
        " --feature-set WPB --model rf --save-model"
        " --out-dir results/hri/classification/WPB_rf > {log} 2>&1"


rule compare_hri:
    input:
        "results/hri/classification/WPB_rf/predictions.parquet",
    output:
        ci="results/hri/compare/ci.csv",
        mcnemar="results/hri/compare/mcnemar.csv",
    log:
        "results/logs/compare_hri.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=lambda w: section("classification"),
    shell:
        "hapsal compare --params-json {params.cfg:q} --names WPB_rf --predictions {input}"
        " --out-dir results/hri/compare > {log} 2>&1"


rule task_metrics_hri:
    input:
        expand("raw/hri/{{subject}}/{trial}.parquet", trial=HRI_VALID_TRIALS),
    output:
        "results/hri/task_metrics/{subject}.csv",
    log:
        "results/logs/task_metrics_hri/{subject}.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=lambda w: section("twin_hri"),
    shell:
        "hapsal task-metrics --params-json {params.cfg:q} --inputs {input}"
        " --out {output} > {log} 2>&1"


rule online_quality_hri:
    input:
        trials=lambda w: hri_online_trials(),
        truth=lambda w: [
            t.replace(".parquet", ".truth.csv") for t in hri_online_trials()
        ],
    output:
        table="results/tables/online_quality_hri.csv",
        md="results/tables/online_quality_hri.md",
        per_trial="results/hri/online_quality_trials.csv",
    log:
        "results/logs/online_quality_hri.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=lambda w: section("twin_hri"),
    shell:
        "hapsal online-quality --params-json {params.cfg:q} --inputs {input.trials}"
        " --out {output.table}"
        " --per-trial {output.per_trial} > {log} 2>&1"
