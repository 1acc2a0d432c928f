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
