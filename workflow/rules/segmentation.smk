# Behaviour segmentation (Section 2.1.5) from pose (harmonious) and force/torque changes
# (conflicting), guided by each scenario's expected behaviours (Table 2.1). An annotation
# file beside a recorded trial replaces the automatic segmentation.


rule segment_hhi:
    input:
        table=expand("results/hhi/torque/{{subject}}/{trial}.parquet", trial=HHI_TRIALS),
    output:
        segments=expand(
            "results/hhi/segments/{{subject}}/{trial}.csv", trial=HHI_TRIALS
        ),
        prov=expand(
            "results/hhi/segments/{{subject}}/{trial}.csv.prov.json", trial=HHI_TRIALS
        ),
    log:
        "results/logs/segment_hhi/{subject}.log",
    benchmark:
        "results/benchmarks/segment_hhi/{subject}.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        cfg=lambda w: section("segmentation"),
        annotations=lambda w: (
            f"--annotation-dir {annotation_dir(w.subject, 'hhi')}"
            if annotation_dir(w.subject, "hhi")
            else ""
        ),
    shell:
        "hapsal segment --study hhi --params-json {params.cfg:q} {params.annotations}"
        " --inputs {input.table} --outputs {output.segments} > {log} 2>&1"


rule segmentation_agreement_hhi:
    input:
        table=expand(
            "results/hhi/torque/{subject}/{trial}.parquet",
            subject=HHI_SIMULATED,
            trial=HHI_TRIALS,
        ),
        segments=expand(
            "results/hhi/segments/{subject}/{trial}.csv",
            subject=HHI_SIMULATED,
            trial=HHI_TRIALS,
        ),
        truth=expand(
            "raw/hhi/{subject}/{trial}.truth.csv",
            subject=HHI_SIMULATED,
            trial=HHI_TRIALS,
        ),
    output:
        csv=report(
            "results/tables/segmentation_agreement_hhi.csv",
            caption="../report/segmentation.rst",
            category="2. Segmentation",
        ),
        md="results/tables/segmentation_agreement_hhi.md",
        prov="results/tables/segmentation_agreement_hhi.csv.prov.json",
    log:
        "results/logs/segmentation_agreement_hhi.log",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        classes=" ".join(config["classification"]["hhi"]["classes"]),
    shell:
        "hapsal agreement --torque {input.table} --segments {input.segments}"
        " --truth {input.truth} --classes {params.classes} --out {output.csv} > {log} 2>&1"
