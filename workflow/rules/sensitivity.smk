# Twin sensitivity analysis (issue 13, beyond the paper; docs/twin_phhi.md, "Twin sensitivity
# analysis"): `snakemake twin_sensitivity`, not in `all`. M variants of the pHHI twin
# drawn from config/sections/twin_sensitivity.yaml; one job per variant re-simulates the
# simulated pHHI dyads of the subject sheet and reruns the Chapter 2 analysis as jobs of
# the default run's rules on the variant's paths.


rule twin_sensitivity_design:
    output:
        csv=f"{SENS_DIR}/design.csv",
        parquet=f"{SENS_DIR}/design.parquet",
    log:
        "results/logs/twin_sensitivity_design.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=SENS_JSON,
        twin=stage_params("twin_hhi"),
    shell:
        "hapsal twin-sensitivity-design --params-json {params.cfg:q}"
        " --twin-json {params.twin:q} --out {output.csv} > {log} 2>&1"


# One variant = the Chapter 2 rules of the default run (`use rule ... with:`: the same
# shell commands) on the variant's paths, with the variant's twin_hhi section as the twin's
# param (its per-variant config), so the analysis is written once. The per-variant config is
# built at DAG time from the same seeded design the design job writes
# (hapsal.twin.variants); the 1 kHz tables are temp(): removed once the features and the
# segmentation agreement are made (their small JSON sidecars and provenance stay).
use rule simulate_hhi as twin_sensitivity_simulate_hhi with:
    output:
        parquet=temp(sens_trials("raw/hhi/{subject}/{trial}.parquet")),
        sidecar=sens_trials("raw/hhi/{subject}/{trial}.json"),
        truth=temp(sens_trials("raw/hhi/{subject}/{trial}.truth.csv")),
    log:
        f"{SENS_VDIR}/logs/simulate_hhi/{{subject}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/simulate_hhi/{{subject}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,
    params:
        cfg=sens_twin_param,
        seed=lambda w: seed_of(w.subject),
        trials=hhi_trial_args,
        out=lambda w, output: out_dir(output),


use rule torque_hhi as twin_sensitivity_torque_hhi with:
    input:
        raw=sens_trials("raw/hhi/{subject}/{trial}.parquet"),
        sidecar=sens_trials("raw/hhi/{subject}/{trial}.json"),
        spec=[],
    output:
        table=temp(sens_trials("hhi/torque/{subject}/{trial}.parquet")),
        # the sidecars are read beside the tables by the later stages: kept (small)
        sidecar=sens_trials("hhi/torque/{subject}/{trial}.json"),
        prov=sens_trials("hhi/torque/{subject}/{trial}.parquet.prov.json"),
    log:
        f"{SENS_VDIR}/logs/torque_hhi/{{subject}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/torque_hhi/{{subject}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,
    # (`with: params` replaces all of them) a variant's trials are its per-trial files
    params:
        cfg=lambda w: SUBJECT_IO[w.subject],
        study="hhi",
        raw=lambda w, input: list(input.raw),
        tables=lambda w, output: list(output.table),


use rule segment_hhi as twin_sensitivity_segment_hhi with:
    input:
        table=sens_trials("hhi/torque/{subject}/{trial}.parquet"),
        raw=[],
        sidecar=[],
        annotation=[],
    output:
        segments=temp(sens_trials("hhi/segments/{subject}/{trial}.csv")),
        prov=sens_trials("hhi/segments/{subject}/{trial}.csv.prov.json"),
    log:
        f"{SENS_VDIR}/logs/segment_hhi/{{subject}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/segment_hhi/{{subject}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,
    params:
        cfg=SEGMENTATION["hhi"],
        study="hhi",
        annotations="",
        raw="",
        q_start=Q_START_ARG["hhi"],
        io=lambda w: _params.raw_io_flag(
            config, SUBJECT_IO[w.subject], "hhi", w.subject
        ),
        tables=lambda w, input: list(input.table),
        segments=lambda w, output: list(output.segments),


use rule features as twin_sensitivity_features with:
    input:
        table=sens_trials("{study}/torque/{subject}/{trial}.parquet"),
        segments=sens_trials("{study}/segments/{subject}/{trial}.csv"),
    output:
        features=temp(f"{SENS_VDIR}/{{study}}/features/{{subject}}.parquet"),
        prov=f"{SENS_VDIR}/{{study}}/features/{{subject}}.parquet.prov.json",
    log:
        f"{SENS_VDIR}/logs/features/{{study}}_{{subject}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/features/{{study}}_{{subject}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,
    params:
        cfg=FEATURES,
        table=lambda w, input: list(input.table),
        segments=lambda w, input: list(input.segments),


# The variant's dataset pools its simulated dyads only (recorded subjects have no twin).
use rule dataset as twin_sensitivity_dataset with:
    input:
        expand(
            f"{SENS_VDIR}/{{study}}/features/{{subject}}.parquet",
            subject=HHI_SIMULATED,
            allow_missing=True,
        ),
    output:
        data=temp(f"{SENS_VDIR}/{{study}}/dataset.parquet"),
        prov=f"{SENS_VDIR}/{{study}}/dataset.parquet.prov.json",
    log:
        f"{SENS_VDIR}/logs/dataset/{{study}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/dataset/{{study}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,


use rule train_rf_hhi as twin_sensitivity_train_rf_hhi with:
    input:
        f"{SENS_VDIR}/hhi/dataset.parquet",
    output:
        run_files(f"{SENS_VDIR}/hhi/classification/{{fset}}_rf", extra=["mdi.csv"]),
    log:
        f"{SENS_VDIR}/logs/train_rf_hhi/{{fset}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/train_rf_hhi/{{fset}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,


use rule loso_fold_hhi as twin_sensitivity_loso_fold_hhi with:
    input:
        f"{SENS_VDIR}/hhi/dataset.parquet",
    output:
        run_files(f"{SENS_VDIR}/hhi/loso/{{subject}}", extra=["mdi.csv"]),
    log:
        f"{SENS_VDIR}/logs/loso_fold_hhi/{{subject}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/loso_fold_hhi/{{subject}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,


# The variant's segmentation against its twin's ground truth (issue 22: kappa per variant).
use rule segmentation_agreement as twin_sensitivity_segmentation_agreement with:
    input:
        table=sens_trials("{study}/torque/{subject}/{trial}.parquet", HHI_SIMULATED),
        segments=sens_trials("{study}/segments/{subject}/{trial}.csv", HHI_SIMULATED),
        truth=sens_trials("raw/{study}/{subject}/{trial}.truth.csv", HHI_SIMULATED),
    output:
        csv=f"{SENS_VDIR}/segmentation_agreement_{{study}}.csv",
        md=f"{SENS_VDIR}/segmentation_agreement_{{study}}.md",
        prov=f"{SENS_VDIR}/segmentation_agreement_{{study}}.csv.prov.json",
    log:
        f"{SENS_VDIR}/logs/segmentation_agreement/{{study}}.log",
    benchmark:
        f"{SENS_VDIR}/benchmarks/segmentation_agreement/{{study}}.tsv"
    wildcard_constraints:
        **SENS_WILDCARDS,
    params:
        classes=lambda w: CLASSES[w.study],
        table=lambda w, input: list(input.table),
        segments=lambda w, input: list(input.segments),
        truth=lambda w, input: list(input.truth),


rule twin_sensitivity_variant:
    input:
        design=f"{SENS_DIR}/design.csv",
        sets=expand(
            f"{SENS_VDIR}/hhi/classification/{{fset}}_rf/metrics.json",
            fset=FEATURE_SETS,
            allow_missing=True,
        ),
        folds=lambda w: (
            expand(
                f"{SENS_VDIR}/hhi/loso/{{subject}}/metrics.json",
                variant=w.variant,
                subject=HHI_SIMULATED,
            )
            if HHI_SIMULATED
            else _fail(SENS_NO_SUBJECT)
        ),
        # how each simulated trial ended (script or duration cap): twin_trials.csv
        sidecars=sens_trials("raw/hhi/{subject}/{trial}.json", HHI_SIMULATED),
    output:
        runs=f"{SENS_VDIR}/runs.csv",
        accuracy=f"{SENS_VDIR}/accuracy.csv",
        claims=f"{SENS_VDIR}/claims.csv",
        twin=f"{SENS_VDIR}/twin_hhi.json",
        twin_trials=f"{SENS_VDIR}/twin_trials.csv",
    log:
        "results/logs/twin_sensitivity_variant/{variant}.log",
    wildcard_constraints:
        variant=r"\d+",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=SENS_JSON,
        twin=stage_params("twin_hhi"),
        alpha=stage_params.value("statistics.alpha"),
        test=SENS_TEST_TRIALS,
        sets=" ".join(FEATURE_SETS),
        set_dirs=lambda w, input: " ".join(str(Path(f).parent) for f in input.sets),
        fold_dirs=lambda w, input: " ".join(str(Path(f).parent) for f in input.folds),
        out=lambda w, output: str(Path(output.runs).parent),
    shell:
        "hapsal twin-sensitivity-variant --params-json {params.cfg:q}"
        " --twin-json {params.twin:q} --alpha {params.alpha} --test-trials {params.test:q}"
        " --design {input.design} --variant {wildcards.variant}"
        " --feature-sets {params.sets} --set-dirs {params.set_dirs}"
        " --fold-dirs {params.fold_dirs} --sidecars {input.sidecars}"
        " --out-dir {params.out} > {log} 2>&1"


rule twin_sensitivity_summary:
    input:
        design=f"{SENS_DIR}/design.csv",
        variants=expand(
            f"{SENS_DIR}/variants/{{variant}}/{{name}}.csv",
            variant=SENS_VARIANTS,
            name=["accuracy", "claims", "segmentation_agreement_hhi", "twin_trials"],
        ),
    output:
        tables=expand(
            f"{SENS_DIR}/{{name}}.{{ext}}", name=SENS_TABLES, ext=["csv", "parquet"]
        ),
        png=report(
            f"{SENS_DIR}/fig_twin_sensitivity.png",
            caption="../report/sensitivity.rst",
            category="5. Twin sensitivity",
        ),
        pdf=f"{SENS_DIR}/fig_twin_sensitivity.pdf",
        summary=f"{SENS_DIR}/summary.md",
    log:
        "results/logs/twin_sensitivity_summary.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=SENS_JSON,
        dirs=" ".join(f"{SENS_DIR}/variants/{v}" for v in SENS_VARIANTS),
        out=lambda w, output: str(Path(output.summary).parent),
    shell:
        "hapsal twin-sensitivity-summary --params-json {params.cfg:q}"
        " --design {input.design} --variant-dirs {params.dirs} --out-dir {params.out}"
        " > {log} 2>&1"


# Target (not in `all`): snakemake --cores 2 twin_sensitivity [--config 'twin_sensitivity={m: 100}']
rule twin_sensitivity:
    input:
        rules.twin_sensitivity_summary.output,
