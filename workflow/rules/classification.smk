# Chapter 2 classification (Sections 2.4.2, 2.5): six feature sets with the random forest
# (trial split 8/4), SVM and MLP on WPB, leave-one-subject-out on WPB (one job per fold),
# MDI ranking and forward selection (one job per subset size), bootstrap CIs and McNemar.


# Pool a study's subjects and decimate to its classification rate
# (`classification.<study>.rate_hz`; null = the recording rate).
rule dataset:
    input:
        lambda w: expand(
            "results/{study}/features/{subject}.parquet",
            study=w.study,
            subject=DATASET_SUBJECTS[w.study],
        ),
    output:
        data="results/{study}/dataset.parquet",
        prov="results/{study}/dataset.parquet.prov.json",
    log:
        "results/logs/dataset/{study}.log",
    benchmark:
        "results/benchmarks/dataset/{study}.tsv"
    wildcard_constraints:
        study="|".join(STUDIES),
    priority: lambda w: chain_priority(w.study)
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=6000,
        runtime=10,
    params:
        rate=lambda w: RATE_ARG[w.study],
        source=lambda w: SOURCE_RATE[w.study],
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
        cfg=TRAIN["hhi", "rf"],
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set {wildcards.fset} --model rf"
        " --n-jobs {threads} --out-dir {params.out} > {log} 2>&1"


# The pHRI forest (24/8 trial split, 3.2.1.3), saved for the online classifier of C3.
rule train_rf_hri:
    input:
        "results/hri/dataset.parquet",
    output:
        run_files("results/hri/classification/WPB_rf", extra=["mdi.csv", "model.pkl"]),
    log:
        "results/logs/train_rf_hri/WPB.log",
    benchmark:
        "results/benchmarks/train_rf_hri/WPB.tsv"
    priority: HRI_CHAIN_PRIORITY
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        cfg=TRAIN["hri", "rf"],
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal train-eval --study hri --params-json {params.cfg:q} --dataset {input}"
        " --feature-set WPB --model rf --save-model"
        " --n-jobs {threads} --out-dir {params.out} > {log} 2>&1"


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
        cfg=lambda w: TRAIN["hhi", w.model],
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set WPB --model {wildcards.model}"
        " --out-dir {params.out} > {log} 2>&1"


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
        cfg=TRAIN_HELD_OUT,
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set WPB --model rf --held-out {wildcards.subject}"
        " --n-jobs {threads} --out-dir {params.out} > {log} 2>&1"


# Forward selection in chunks of `classification.hhi.forward_chunk` subset sizes: one job
# (one start-up, one read) per chunk; chunk 1 gives one job per subset size.
for _ns in FORWARD_CHUNKS:

    rule:
        name:
            f"forward_hhi_{_ns[0]:02d}_{_ns[-1]:02d}"
        input:
            data="results/hhi/dataset.parquet",
            ranking="results/hhi/classification/WPB_rf/mdi.csv",
        output:
            [f for n in _ns for f in run_files(f"results/hhi/forward/{n}", ["mdi.csv"])],
        log:
            f"results/logs/forward_hhi/{_ns[0]:02d}_{_ns[-1]:02d}.log",
        benchmark:
            f"results/benchmarks/forward_hhi/{_ns[0]:02d}_{_ns[-1]:02d}.tsv"
        priority: 1
        conda:
            "../envs/hapsal.yaml"
        threads: 1
        resources:
            mem_mb=4000,
            runtime=30,
        params:
            cfg=TRAIN["hhi", "rf"],
            ns=" ".join(str(n) for n in _ns),
            # results/hhi/forward/{n}: the command fills in each subset size
            out=lambda w, output: str(Path(out_dir(output)).parent / "{n}"),
        shell:
            "hapsal train-eval --study hhi --params-json {params.cfg:q}"
            " --dataset {input.data} --features-list {input.ranking}"
            " --n-features {params.ns} --model rf --n-jobs {threads}"
            " --out-dir {params.out:q} > {log} 2>&1"


# Bootstrap CIs of every run and McNemar tests between runs (beyond the paper).
rule compare:
    input:
        lambda w: [f"{d}/predictions.parquet" for d in COMPARE_RUNS[w.study].values()],
    output:
        ci="results/{study}/compare/ci.csv",
        mcnemar="results/{study}/compare/mcnemar.csv",
        prov=[
            "results/{study}/compare/ci.csv.prov.json",
            "results/{study}/compare/mcnemar.csv.prov.json",
        ],
    log:
        "results/logs/compare/{study}.log",
    benchmark:
        "results/benchmarks/compare/{study}.tsv"
    wildcard_constraints:
        study="|".join(STUDIES),
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        cfg=BOOTSTRAP,
        names=lambda w: " ".join(COMPARE_RUNS[w.study]),
        pairs=lambda w: " ".join(COMPARE_PAIRS[w.study]),
        out=lambda w, output: out_dir([output.ci]),
    shell:
        "hapsal compare --params-json {params.cfg:q} --names {params.names}"
        " --predictions {input} --pairs {params.pairs} --out-dir {params.out}"
        " > {log} 2>&1"


rule summarize_hhi:
    input:
        runs=[f"{d}/metrics.json" for d in HHI_RUNS.values()],
        confusion=[f"{d}/confusion.csv" for d in HHI_RUNS.values()],
        ci="results/hhi/compare/ci.csv",
        mcnemar="results/hhi/compare/mcnemar.csv",
        mdi="results/hhi/classification/WPB_rf/mdi.csv",
    output:
        # each table as CSV, its Markdown copy and its provenance
        **{
            f"{name}{suffix}": f"results/tables/{name}_hhi{ext}"
            for name in SUMMARY_HHI_TABLES
            for suffix, ext in (
                ("", ".csv"),
                ("_md", ".md"),
                ("_prov", ".csv.prov.json"),
            )
        },
    log:
        "results/logs/summarize_hhi.log",
    benchmark:
        "results/benchmarks/summarize_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        names=" ".join(HHI_RUNS),
        dirs=" ".join(HHI_RUNS.values()),
        out=lambda w, output: out_dir(output),
        marks=" ".join(str(n) for n in stage_params.value("figures.forward_marks")),
    shell:
        "hapsal summarize-hhi --names {params.names} --dirs {params.dirs}"
        " --ci {input.ci} --mcnemar {input.mcnemar} --mdi {input.mdi}"
        " --forward-marks {params.marks} --out-dir {params.out} > {log} 2>&1"


# ---------------------------------------------------------------- Chapter 2 robustness
# Beyond the paper (docs/chapter2_reading.md, "Robustness"): K repeated trial splits (one job per
# split fits its six feature sets: one start-up and one read of the dataset; a draw that repeats
# the default split reads the classification table's forests, SPLIT_DIRS), WPB at several
# training rates, and (twin only) the same forests on the ground-truth labels. The default
# split, rate and labels of the paper table are unchanged.


rule train_split_hhi:
    input:
        "results/hhi/dataset.parquet",
    output:
        [
            f
            for fset in FEATURE_SETS
            for f in run_files(
                f"results/hhi/splits/{{split}}/{fset}_rf", extra=["mdi.csv"]
            )
        ],
    log:
        "results/logs/train_split_hhi/{split}.log",
    benchmark:
        "results/benchmarks/train_split_hhi/{split}.tsv"
    wildcard_constraints:
        split=r"\d+",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        cfg=TRAIN_HELD_OUT,
        test=lambda w: " ".join(HHI_SPLITS[w.split]),
        fsets=" ".join(FEATURE_SETS),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set {params.fsets} --model rf --test-trials {params.test}"
        " --n-jobs {threads} --out-dir results/hhi/splits/{wildcards.split}/{{fset}}_rf"
        " > {log} 2>&1"


rule repeated_splits_hhi:
    input:
        runs=[
            f"{SPLIT_DIRS[k, s]}/{n}"
            for k, s in SPLIT_RUNS
            for n in ("metrics.json", "predictions.parquet")
        ],
        loso="results/tables/loso_hhi.csv",
    output:
        [
            f"results/tables/repeated_splits{n}_hhi.{ext}"
            for n in ("", "_summary", "_pairs", "_claims")
            for ext in ("csv", "md", "csv.prov.json")
        ],
    log:
        "results/logs/repeated_splits_hhi.log",
    benchmark:
        "results/benchmarks/repeated_splits_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=stage_params("classification", "hhi.repeated_splits"),
        splits=" ".join(k for k, _ in SPLIT_RUNS),
        sets=" ".join(s for _, s in SPLIT_RUNS),
        dirs=" ".join(SPLIT_DIRS[k, s] for k, s in SPLIT_RUNS),
        test=" ".join(",".join(HHI_SPLITS[k]) for k, _ in SPLIT_RUNS),
        alpha=stage_params.value("statistics.alpha"),
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal robustness repeated-splits --params-json {params.cfg:q}"
        " --splits {params.splits} --feature-sets {params.sets} --dirs {params.dirs}"
        " --test-trials {params.test} --loso {input.loso} --alpha {params.alpha}"
        " --out-dir {params.out} > {log} 2>&1"


rule dataset_rate_hhi:
    input:
        expand("results/hhi/features/{subject}.parquet", subject=HHI_SUBJECTS),
    output:
        data="results/hhi/rates/{rate}/dataset.parquet",
        prov="results/hhi/rates/{rate}/dataset.parquet.prov.json",
    log:
        "results/logs/dataset_rate_hhi/{rate}.log",
    benchmark:
        "results/benchmarks/dataset_rate_hhi/{rate}.tsv"
    wildcard_constraints:
        rate=r"[0-9.]+",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=6000,
        runtime=10,
    params:
        source=SOURCE_RATE["hhi"],
    shell:
        "hapsal dataset --inputs {input} --source-rate-hz {params.source}"
        " --rate-hz {wildcards.rate} --out {output.data} > {log} 2>&1"


rule train_rate_hhi:
    input:
        "results/hhi/rates/{rate}/dataset.parquet",
    output:
        run_files("results/hhi/rates/{rate}/WPB_rf", extra=["mdi.csv"]),
    log:
        "results/logs/train_rate_hhi/{rate}.log",
    benchmark:
        "results/benchmarks/train_rate_hhi/{rate}.tsv"
    wildcard_constraints:
        rate=r"[0-9.]+",
    # the longest pHHI jobs (the 250 Hz forest): start first among the ready ones
    priority: 2
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=lambda w: 4000 if float(w.rate) <= 250 else 16000,
        runtime=lambda w: 30 if float(w.rate) <= 250 else 120,
    params:
        cfg=TRAIN["hhi", "rf"],
        study="hhi",
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal train-eval --study {params.study} --params-json {params.cfg:q}"
        " --dataset {input} --feature-set WPB --model rf --n-jobs {threads}"
        " --out-dir {params.out} > {log} 2>&1"


rule rate_sensitivity_hhi:
    input:
        [
            f"{d}/{n}"
            for d in RATE_RUNS.values()
            for n in ("metrics.json", "predictions.parquet")
        ],
    output:
        csv="results/tables/rate_sensitivity_hhi.csv",
        md="results/tables/rate_sensitivity_hhi.md",
        prov="results/tables/rate_sensitivity_hhi.csv.prov.json",
    log:
        "results/logs/rate_sensitivity_hhi.log",
    benchmark:
        "results/benchmarks/rate_sensitivity_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=BOOTSTRAP,
        args=rate_table_args(list(RATE_RUNS)),
    shell:
        "hapsal robustness rate-sensitivity --params-json {params.cfg:q}"
        " --rates {params.args[0]} --dirs {params.args[1]} --out {output.csv} > {log} 2>&1"


# Not in `all`: WPB at the full 1 kHz (minutes of CPU; its cost: results/benchmarks/train_rate_hhi/).
# The same table as rate_sensitivity_hhi with the 1 kHz run added.
use rule rate_sensitivity_hhi as wpb_rate_1000 with:
    input:
        [
            f"{d}/{n}"
            for d in list(RATE_RUNS.values()) + ["results/hhi/rates/1000/WPB_rf"]
            for n in ("metrics.json", "predictions.parquet")
        ],
    output:
        csv="results/tables/rate_sensitivity_1000_hhi.csv",
        md="results/tables/rate_sensitivity_1000_hhi.md",
        prov="results/tables/rate_sensitivity_1000_hhi.csv.prov.json",
    log:
        "results/logs/wpb_rate_1000.log",
    benchmark:
        "results/benchmarks/wpb_rate_1000/all.tsv"
    params:
        cfg=BOOTSTRAP,
        args=rate_table_args(list(RATE_RUNS) + ["1000"]),


# Not in `all`: the pHRI forest trained at the 125 Hz control rate itself, beside the
# default `classification.hri.rate_hz` (docs/chapter3_reading.md "Training rate";
# `snakemake --cores 2 hri_rate_125` writes results/tables/rate_sensitivity_hri.csv).
use rule dataset_rate_hhi as dataset_rate_hri with:
    input:
        expand(
            "results/hri/features/{subject}.parquet", subject=DATASET_SUBJECTS["hri"]
        ),
    output:
        data="results/hri/rates/{rate}/dataset.parquet",
        prov="results/hri/rates/{rate}/dataset.parquet.prov.json",
    log:
        "results/logs/dataset_rate_hri/{rate}.log",
    benchmark:
        "results/benchmarks/dataset_rate_hri/{rate}.tsv"
    params:
        source=SOURCE_RATE["hri"],


use rule train_rate_hhi as train_rate_hri with:
    input:
        "results/hri/rates/{rate}/dataset.parquet",
    output:
        run_files("results/hri/rates/{rate}/WPB_rf", extra=["mdi.csv"]),
    log:
        "results/logs/train_rate_hri/{rate}.log",
    benchmark:
        "results/benchmarks/train_rate_hri/{rate}.tsv"
    params:
        cfg=TRAIN["hri", "rf"],
        study="hri",
        out=lambda w, output: out_dir(output),


use rule rate_sensitivity_hhi as hri_rate_125 with:
    input:
        [
            f"{d}/{n}"
            for d in HRI_RATE_RUNS.values()
            for n in ("metrics.json", "predictions.parquet")
        ],
    output:
        csv="results/tables/rate_sensitivity_hri.csv",
        md="results/tables/rate_sensitivity_hri.md",
        prov="results/tables/rate_sensitivity_hri.csv.prov.json",
    log:
        "results/logs/hri_rate_125.log",
    benchmark:
        "results/benchmarks/hri_rate_125/all.tsv"
    params:
        cfg=BOOTSTRAP,
        args=(" ".join(HRI_RATE_RUNS), " ".join(HRI_RATE_RUNS.values())),


# Label-source ablation (twin only): features labelled by the twin's ground truth, all
# simulated dyads in one job (about 1 s of CPU per dyad; one start-up instead of one each).
rule features_truth_hhi:
    input:
        table=expand("results/hhi/torque/{subject}", subject=HHI_SIMULATED),
        truth=expand("raw/hhi/{subject}", subject=HHI_SIMULATED),
    output:
        features="results/hhi/ablation_truth/features.parquet",
        prov="results/hhi/ablation_truth/features.parquet.prov.json",
    log:
        "results/logs/features_truth_hhi.log",
    benchmark:
        "results/benchmarks/features_truth_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=6000,
        runtime=20,
    params:
        cfg=FEATURES,
        table=study_files(
            "results/hhi/torque/{subject}/{trial}.parquet", "hhi", HHI_SIMULATED
        ),
        truth=study_files("raw/hhi/{subject}/{trial}.truth.csv", "hhi", HHI_SIMULATED),
    shell:
        "hapsal features --study hhi --params-json {params.cfg:q} --torque {params.table}"
        " --segments {params.truth} --out {output.features} > {log} 2>&1"


rule dataset_truth_hhi:
    input:
        "results/hhi/ablation_truth/features.parquet",
    output:
        data="results/hhi/ablation_truth/dataset.parquet",
        prov="results/hhi/ablation_truth/dataset.parquet.prov.json",
    log:
        "results/logs/dataset_truth_hhi.log",
    benchmark:
        "results/benchmarks/dataset_truth_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=6000,
        runtime=10,
    params:
        rate=RATE_ARG["hhi"],
        source=SOURCE_RATE["hhi"],
    shell:
        "hapsal dataset --inputs {input} --source-rate-hz {params.source} {params.rate}"
        " --out {output.data} > {log} 2>&1"


rule train_truth_hhi:
    input:
        "results/hhi/ablation_truth/dataset.parquet",
    output:
        run_files("results/hhi/ablation_truth/{fset}_rf", extra=["mdi.csv"]),
    log:
        "results/logs/train_truth_hhi/{fset}.log",
    benchmark:
        "results/benchmarks/train_truth_hhi/{fset}.tsv"
    wildcard_constraints:
        fset="|".join(FEATURE_SETS),
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        cfg=TRAIN["hhi", "rf"],
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal train-eval --study hhi --params-json {params.cfg:q} --dataset {input}"
        " --feature-set {wildcards.fset} --model rf --n-jobs {threads}"
        " --out-dir {params.out} > {log} 2>&1"


rule label_ablation_hhi:
    input:
        [
            f"{d}/{n}"
            for d in ABLATION_DIRS
            for n in ("metrics.json", "predictions.parquet")
        ],
    output:
        csv="results/tables/label_ablation_hhi.csv",
        md="results/tables/label_ablation_hhi.md",
        prov="results/tables/label_ablation_hhi.csv.prov.json",
    log:
        "results/logs/label_ablation_hhi.log",
    benchmark:
        "results/benchmarks/label_ablation_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=BOOTSTRAP,
        labels=" ".join(["auto", "truth"] * len(ABLATION_SETS)),
        dirs=" ".join(ABLATION_DIRS),
    shell:
        "hapsal robustness label-ablation --params-json {params.cfg:q}"
        " --labels {params.labels} --dirs {params.dirs} --out {output.csv} > {log} 2>&1"
