# Figures of Chapters 2 and 3 (PNG and PDF, fixed metadata so reruns give equal bytes).

FIG = "results/figures"


def _fig(name):
    return [f"{FIG}/{name}.png", f"{FIG}/{name}.pdf"]


def _first_trial(scenario):
    return next(t for t, s in HHI_SCENARIO.items() if s == scenario)


FIG25_SUBJECT = HHI_SUBJECTS[0] if HHI_SUBJECTS else None
FIG25_TRIALS = [_first_trial(s) for s in ("Sc4", "Sc5") if s in HHI_SCENARIO.values()]


rule figure_2_5:
    input:
        tables=[f"results/hhi/torque/{FIG25_SUBJECT}/{t}.parquet" for t in FIG25_TRIALS],
        segments=[f"results/hhi/segments/{FIG25_SUBJECT}/{t}.csv" for t in FIG25_TRIALS],
    output:
        report(
            _fig("fig2_5_wrench_patterns"),
            caption="../report/fig2_5.rst",
            category="1. pHHI raw",
        ),
    log:
        "results/logs/figure_2_5.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    shell:
        "{HAPSAL} figure wrench-patterns --tables {input.tables} --segments {input.segments}"
        " --out {FIG}/fig2_5_wrench_patterns > {log} 2>&1"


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
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        cfg=lambda w: section("figures"),
    shell:
        "{HAPSAL} figure chapter2 --params-json {params.cfg:q} --results results"
        " --out-dir {FIG} > {log} 2>&1"


def chapter2_figures():
    figs = _fig("fig2_7_force_sets") + _fig("fig2_13_selected_subsets")
    if FIG25_SUBJECT and len(FIG25_TRIALS) == 2:
        figs += _fig("fig2_5_wrench_patterns")
    return figs


rule figures_chapter3:
    input:
        confusion="results/hri/classification/WPB_rf/confusion.csv",
        trials=lambda w: hri_fig39_trials(),
        metrics="results/tables/task_metrics_hri.csv",
        tukey="results/tables/tukey_hri.csv",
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
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    shell:
        "{HAPSAL} figure chapter3 --confusion {input.confusion} --trials {input.trials}"
        " --metrics {input.metrics} --tukey {input.tukey} --out-dir {FIG} > {log} 2>&1"


def hri_fig39_trials():
    """First C3 trial of ES1, ES2 and ES3 of the first validation subject."""
    if not HRI_VALID_SUBJECTS:
        return []
    s = HRI_VALID_SUBJECTS[0]
    picks = []
    for es in ("ES1", "ES2", "ES3"):
        for t, sc, c in HRI_VALID_PLAN:
            if sc == es and c == "C3":
                picks.append(f"raw/hri/{s}/{t}.parquet")
                break
    return picks


def chapter3_figures():
    if not (HRI_TRAIN_SUBJECTS and HRI_VALID_SUBJECTS):
        return []
    return _fig("fig3_7_confusion")
