# Space- and plane-based wrench metrics (Section 2.3, Table 2.2, 2.4.1; pHRI 3.2.1.3) at the
# recording rate for every labelled sample: one job (one table) per subject, both studies.


rule features:
    input:
        table="results/{study}/torque/{subject}",
        segments="results/{study}/segments/{subject}",
    output:
        features="results/{study}/features/{subject}.parquet",
        prov="results/{study}/features/{subject}.parquet.prov.json",
    log:
        "results/logs/features/{study}_{subject}.log",
    benchmark:
        "results/benchmarks/features/{study}_{subject}.tsv"
    wildcard_constraints:
        study="|".join(STUDIES),
        subject="|".join(HHI_RAW_SUBJECTS + HRI_TRAIN_SUBJECTS) or "NO_SUBJECT",
    priority: lambda w: chain_priority(w.study)
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=15,
    params:
        cfg=FEATURES,
        table=lambda w: study_files(
            "results/{study}/torque/{subject}/{trial}.parquet", w.study, [w.subject]
        ),
        segments=lambda w: study_files(
            "results/{study}/segments/{subject}/{trial}.csv", w.study, [w.subject]
        ),
    shell:
        "hapsal features --study {wildcards.study} --params-json {params.cfg:q}"
        " --torque {params.table} --segments {params.segments} --out {output.features}"
        " > {log} 2>&1"


# Feature-level subjects (`source: features`, docs/data_formats.md): per-trial tables of the
# 30 plane-based metrics (Table 2.4) with labels, validated and written as the same
# features table; they join the Chapter 2 dataset directly (no raw trials).
rule import_features_hhi:
    input:
        tables=lambda w: [feature_trial(w.subject, t) for t in HHI_TRIALS],
        spec=lambda w: [str(IMPORT_SPECS[w.subject])] if IMPORT_SPECS[w.subject] else [],
        annotation=lambda w: feature_annotation_files(w.subject),
    output:
        features="results/hhi/features/{subject}.parquet",
        prov="results/hhi/features/{subject}.parquet.prov.json",
    log:
        "results/logs/import_features_hhi/{subject}.log",
    benchmark:
        "results/benchmarks/import_features_hhi/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(HHI_FEATURE_LEVEL) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        cfg=lambda w: SUBJECT_IO[w.subject],
        trials=hhi_trial_args,
        classes=CLASSES["hhi"],
    shell:
        "hapsal import-features --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --trials {params.trials} --inputs {input.tables} --classes {params.classes}"
        " --out {output.features} > {log} 2>&1"
