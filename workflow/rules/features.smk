# Space- and plane-based wrench metrics (Section 2.3, Table 2.2, 2.4.1) at the recording
# rate for every labelled sample: one job (one table) per subject.


rule features_hhi:
    input:
        table=expand("results/hhi/torque/{{subject}}/{trial}.parquet", trial=HHI_TRIALS),
        segments=expand(
            "results/hhi/segments/{{subject}}/{trial}.csv", trial=HHI_TRIALS
        ),
    output:
        features="results/hhi/features/{subject}.parquet",
        prov="results/hhi/features/{subject}.parquet.prov.json",
    log:
        "results/logs/features_hhi/{subject}.log",
    benchmark:
        "results/benchmarks/features_hhi/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(HHI_RAW_SUBJECTS) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=15,
    params:
        cfg=lambda w: section("features"),
    shell:
        "hapsal features --study hhi --params-json {params.cfg:q} --torque {input.table}"
        " --segments {input.segments} --out {output.features} > {log} 2>&1"


# Feature-level subjects (`source: features`, docs/data_formats.md): per-trial tables of the
# 30 plane-based metrics (Table 2.4) with labels, validated and written as the same
# features table; they join the Chapter 2 dataset directly (no raw trials).
rule import_features_hhi:
    input:
        tables=lambda w: [feature_trial(w.subject, t) for t in HHI_TRIALS],
        spec=lambda w: [str(IMPORT_SPECS[w.subject])] if IMPORT_SPECS[w.subject] else [],
    output:
        features="results/hhi/features/{subject}.parquet",
        prov="results/hhi/features/{subject}.parquet.prov.json",
    log:
        "results/logs/import_features_hhi/{subject}.log",
    wildcard_constraints:
        subject="|".join(HHI_FEATURE_LEVEL) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        cfg=lambda w: subject_io_param(w.subject),
        trials=hhi_trial_args,
        classes=" ".join(config["classification"]["hhi"]["classes"]),
    shell:
        "hapsal import-features --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --trials {params.trials} --inputs {input.tables} --classes {params.classes}"
        " --out {output.features} > {log} 2>&1"
