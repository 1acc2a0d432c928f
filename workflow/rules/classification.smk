# Chapter 2 classification (Sections 2.4.2, 2.5): six feature sets with the random forest
# (trial split 8/4), SVM and MLP on WPB, leave-one-subject-out on WPB (one job per fold),
# MDI ranking and forward selection (one job per subset size), bootstrap CIs and McNemar.


rule dataset_hhi:
    input:
        expand("results/hhi/features/{subject}.parquet", subject=HHI_SUBJECTS),
    output:
        data="results/hhi/dataset.parquet",
        prov="results/hhi/dataset.parquet.prov.json",
    log:
        "results/logs/dataset_hhi.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=6000,
        runtime=10,
    params:
        rate=f"--rate-hz {HHI_RATE}" if HHI_RATE else "",
        source=config["hhi"]["sample_rate_hz"],
    shell:
        "hapsal dataset --inputs {input} --source-rate-hz {params.source} {params.rate}"
        " --out {output.data} > {log} 2>&1"


rule train_rf_hhi:
    input:
        "results/hhi/dataset.parquet",
    output:
        run_files("results/hhi/classification/{fset}_rf", extra=["mdi.csv"]),
    log:
        "results/logs/train_rf_hhi/{fset}.log",
    benchmark:
        "results/benchmarks/train_rf_hhi/{fset}.tsv"
    wildcard_constraints:
        fset="|".join(FEATURE_SETS),
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        cfg=lambda w: section("classification"),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set {wildcards.fset} --model rf"
        " --out-dir results/hhi/classification/{wildcards.fset}_rf > {log} 2>&1"


rule train_alt_hhi:
    input:
        "results/hhi/dataset.parquet",
    output:
        run_files("results/hhi/classification/WPB_{model}"),
    log:
        "results/logs/train_alt_hhi/{model}.log",
    benchmark:
        "results/benchmarks/train_alt_hhi/{model}.tsv"
    wildcard_constraints:
        model="|".join(ALT_MODELS),
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        cfg=lambda w: section("classification"),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set WPB --model {wildcards.model}"
        " --out-dir results/hhi/classification/WPB_{wildcards.model} > {log} 2>&1"


rule loso_fold_hhi:
    input:
        "results/hhi/dataset.parquet",
    output:
        run_files("results/hhi/loso/{subject}", extra=["mdi.csv"]),
    log:
        "results/logs/loso_fold_hhi/{subject}.log",
    benchmark:
        "results/benchmarks/loso_fold_hhi/{subject}.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        cfg=lambda w: section("classification"),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set WPB --model rf --held-out {wildcards.subject}"
        " --out-dir results/hhi/loso/{wildcards.subject} > {log} 2>&1"


rule forward_hhi:
    input:
        data="results/hhi/dataset.parquet",
        ranking="results/hhi/classification/WPB_rf/mdi.csv",
    output:
        run_files("results/hhi/forward/{n}", extra=["mdi.csv"]),
    log:
        "results/logs/forward_hhi/{n}.log",
    benchmark:
        "results/benchmarks/forward_hhi/{n}.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        cfg=lambda w: section("classification"),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input.data}"
        " --features-list {input.ranking} --n-features {wildcards.n} --model rf"
        " --out-dir results/hhi/forward/{wildcards.n} > {log} 2>&1"


rule compare_hhi:
    input:
        [f"{d}/predictions.parquet" for d in HHI_RUNS.values()],
    output:
        ci="results/hhi/compare/ci.csv",
        mcnemar="results/hhi/compare/mcnemar.csv",
        prov=[
            "results/hhi/compare/ci.csv.prov.json",
            "results/hhi/compare/mcnemar.csv.prov.json",
        ],
    log:
        "results/logs/compare_hhi.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        cfg=lambda w: section("classification"),
        names=" ".join(HHI_RUNS),
        pairs=" ".join(MCNEMAR_PAIRS),
    shell:
        "hapsal compare --params-json {params.cfg:q} --names {params.names}"
        " --predictions {input} --pairs {params.pairs} --out-dir results/hhi/compare"
        " > {log} 2>&1"


rule summarize_hhi:
    input:
        runs=[f"{d}/metrics.json" for d in HHI_RUNS.values()],
        confusion=[f"{d}/confusion.csv" for d in HHI_RUNS.values()],
        ci="results/hhi/compare/ci.csv",
        mcnemar="results/hhi/compare/mcnemar.csv",
        mdi="results/hhi/classification/WPB_rf/mdi.csv",
    output:
        classification="results/tables/classification_hhi.csv",
        classification_md="results/tables/classification_hhi.md",
        loso="results/tables/loso_hhi.csv",
        loso_confusion="results/tables/loso_confusion_hhi.csv",
        forward="results/tables/forward_selection_hhi.csv",
        mdi="results/tables/mdi_ranking_hhi.csv",
        mdi_md="results/tables/mdi_ranking_hhi.md",
        mcnemar="results/tables/mcnemar_hhi.csv",
        mcnemar_md="results/tables/mcnemar_hhi.md",
    log:
        "results/logs/summarize_hhi.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        names=" ".join(HHI_RUNS),
        dirs=" ".join(HHI_RUNS.values()),
    shell:
        "hapsal summarize-hhi --names {params.names} --dirs {params.dirs}"
        " --ci {input.ci} --mcnemar {input.mcnemar} --mdi {input.mdi}"
        " --out-dir results/tables > {log} 2>&1"
