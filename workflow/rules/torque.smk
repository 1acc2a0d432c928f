# Import + validate raw trials (twin or recorded) and sum torques in the object frame
# (eq. 2.1): one job per subject, one auditable table (+ sidecar, provenance) per trial.


rule torque_hhi:
    input:
        raw=lambda w: [raw_trial("hhi", w.subject, t) for t in HHI_TRIALS],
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
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        cfg=lambda w: section("io"),
    shell:
        "hapsal torque --study hhi --params-json {params.cfg:q}"
        " --inputs {input.raw} --outputs {output.table} > {log} 2>&1"
