# Figures of Chapters 2 and 3 (PNG and PDF, fixed metadata so reruns give equal bytes).


rule figure_2_5:
    input:
        tables=f"results/hhi/torque/{FIG25_SUBJECT}",
        segments=f"results/hhi/segments/{FIG25_SUBJECT}",
    output:
        report(
            _fig("fig2_5_wrench_patterns"),
            caption="../report/fig2_5.rst",
            category="1. pHHI raw",
        ),
    log:
        "results/logs/figure_2_5.log",
    benchmark:
        "results/benchmarks/figure_2_5/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        stem=lambda w, output: str(Path(output[0]).with_suffix("")),
        tables=[f"results/hhi/torque/{FIG25_SUBJECT}/{t}.parquet" for t in FIG25_TRIALS],
        segments=[f"results/hhi/segments/{FIG25_SUBJECT}/{t}.csv" for t in FIG25_TRIALS],
    shell:
        "hapsal figure wrench-patterns --tables {params.tables} --segments {params.segments}"
        " --out {params.stem} > {log} 2>&1"


rule figures_chapter2:
    input:
        runs=[f"{d}/confusion.csv" for d in HHI_RUNS.values()],
        forward="results/tables/forward_selection_hhi.csv",
        loso="results/tables/loso_confusion_hhi.csv",
    output:
        report(
            [
                f
                for n in (
                    "fig2_7_force_sets",
                    "fig2_8_torque_sets",
                    "fig2_9_wrench_sets",
                    "fig2_10_svm_mlp",
                    "fig2_11_loso",
                    "fig2_12_forward_selection",
                    "fig2_13_selected_subsets",
                )
                for f in _fig(n)
            ],
            caption="../report/classification.rst",
            category="3. pHHI classification",
        ),
    log:
        "results/logs/figures_chapter2.log",
    benchmark:
        "results/benchmarks/figures_chapter2/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        cfg=stage_params("figures"),
        names=" ".join(HHI_RUNS),
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal figure chapter2 --params-json {params.cfg:q} --names {params.names}"
        " --confusions {input.runs} --forward {input.forward}"
        " --loso-confusion {input.loso} --out-dir {params.out} > {log} 2>&1"


rule figures_robustness_hhi:
    input:
        splits="results/tables/repeated_splits_hhi.csv",
        default="results/tables/classification_hhi.csv",
        rates="results/tables/rate_sensitivity_hhi.csv",
    output:
        report(
            _fig("fig2_repeated_splits") + _fig("fig2_rate_sensitivity"),
            caption="../report/classification.rst",
            category="3. pHHI classification",
        ),
    log:
        "results/logs/figures_robustness_hhi.log",
    benchmark:
        "results/benchmarks/figures_robustness_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        rate=HHI_RATE_KEY,
        out=lambda w, output: out_dir(output),
    shell:
        "hapsal robustness figures --splits {input.splits} --default-runs {input.default}"
        " --rates {input.rates} --default-rate-hz {params.rate} --out-dir {params.out}"
        " > {log} 2>&1"


rule figures_chapter3:
    input:
        confusion="results/hri/classification/WPB_rf/confusion.csv",
        trials=lambda w: stage_inputs(hri_fig39_trials() + hri_fig39_truth()),
        # a recorded subject's import.yaml and sidecars (its trials are read through them)
        meta=lambda w: fig39_meta_files(),
        metrics="results/tables/task_metrics_hri.csv",
        tukey="results/tables/tukey_hri.csv",
        tukey_oracle=lambda w: (
            ["results/tables/tukey_oracle_hri.csv"] if HRI_EXTRA_CONDITIONS else []
        ),
    output:
        report(
            _fig("fig3_7_confusion")
            + _fig("fig3_9_online_c3")
            + _fig("fig3_10_task_metrics"),
            caption="../report/hri.rst",
            category="4. pHRI",
        ),
    log:
        "results/logs/figures_chapter3.log",
    benchmark:
        "results/benchmarks/figures_chapter3/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        oracle=lambda w, input: (
            f"--tukey-oracle {input.tukey_oracle[0]}" if input.tukey_oracle else ""
        ),
        out=lambda w, output: out_dir(output),
        io=lambda w: fig39_io_flag(),
        trials=lambda w: hri_fig39_trials(),
        truth=lambda w: hri_fig39_truth(),
    shell:
        "hapsal figure chapter3 --confusion {input.confusion} --trials {params.trials}"
        " --truth {params.truth} --metrics {input.metrics} --tukey {input.tukey}"
        " --out-dir {params.out}"
        " {params.oracle} {params.io} > {log} 2>&1"
