# Import + validate raw trials (twin or recorded) and sum torques in the object frame
# (eq. 2.1): one job per subject, one auditable table (+ sidecar, provenance) per trial.
# The io parameter is the subject's own (global io + its import.yaml), so editing one
# subject's import spec re-runs only that subject's jobs and the aggregates.


rule torque_hhi:
    input:
        raw=lambda w: [raw_trial("hhi", w.subject, t) for t in HHI_TRIALS],
        spec=lambda w: import_files(w.subject, "hhi", HHI_TRIALS),
    output:
        table=expand("results/hhi/torque/{{subject}}/{trial}.parquet", trial=HHI_TRIALS),
        sidecar=expand("results/hhi/torque/{{subject}}/{trial}.json", trial=HHI_TRIALS),
        prov=expand(
            "results/hhi/torque/{{subject}}/{trial}.parquet.prov.json",
            trial=HHI_TRIALS,
        ),
    log:
        "results/logs/torque_hhi/{subject}.log",
    benchmark:
        "results/benchmarks/torque_hhi/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(HHI_RAW_SUBJECTS) or "NO_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        cfg=lambda w: subject_io_param(w.subject),
    shell:
        "hapsal torque --study hhi --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --inputs {input.raw} --outputs {output.table} > {log} 2>&1"
