# Behaviour segmentation (Section 2.1.5 pHHI, 3.2.1.3 pHRI): pHHI from pose (harmonious) and
# force/torque changes (conflicting), guided by each scenario's expected behaviours (Table
# 2.1); pHRI from the trial's logged events (the raw sidecars; ctrl_mode log as fallback).
# One definition for both studies (their trial plans differ, hence one rule each). An
# annotation file beside a recorded trial replaces the automatic segmentation.
for _study in STUDIES:

    rule:
        name:
            f"segment_{_study}"
        input:
            table=f"results/{_study}/torque/{{subject}}",
            # pHRI event-based segmentation reads the raw trials and their sidecars
            raw=lambda w, st=_study: stage_inputs(segment_raw_files(st, w.subject)),
            # ... read through the subject's import.yaml (recorded), as the torque stage
            meta=lambda w, st=_study: stage_inputs(
                raw_meta_files(w.subject, st, STUDY_TRIALS[st]) if st == "hri" else []
            ),
            # a recorded trial's manual annotation replaces its automatic segmentation
            annotation=lambda w, st=_study: annotation_files(w.subject, st),
        output:
            # <trial>.csv and .csv.prov.json of every trial (Plan.stage_dirs)
            segments=directory(f"results/{_study}/segments/{{subject}}"),
        log:
            f"results/logs/segment_{_study}/{{subject}}.log",
        benchmark:
            f"results/benchmarks/segment_{_study}/{{subject}}.tsv"
        wildcard_constraints:
            subject="|".join(STUDY_SUBJECTS[_study]) or "NO_SUBJECT",
        priority: chain_priority(_study)
        conda:
            "../envs/hapsal.yaml"
        threads: 1
        resources:
            mem_mb=1500,
            runtime=15,
        params:
            cfg=SEGMENTATION[_study],
            study=_study,
            annotations=lambda w, input: (
                f"--annotations {input.annotation}" if input.annotation else ""
            ),
            raw=lambda w, st=_study: (
                f"--raw {' '.join(files)}"
                if (files := segment_raw_files(st, w.subject))
                else ""
            ),
            tables=lambda w, st=_study: study_files(
                "results/{study}/torque/{subject}/{trial}.parquet",
                st,
                [w.subject],
                STUDY_TRIALS[st],
            ),
            segments=lambda w, st=_study: study_files(
                "results/{study}/segments/{subject}/{trial}.csv",
                st,
                [w.subject],
                STUDY_TRIALS[st],
            ),
            # pHRI: Q_START as the controller that produced the recording reads it
            q_start=Q_START_ARG[_study],
            io=lambda w, st=_study: _params.raw_io_flag(
                config, SUBJECT_IO[w.subject], st, w.subject
            ),
        shell:
            "hapsal segment --study {params.study} --params-json {params.cfg:q}"
            " {params.annotations} --inputs {params.tables} {params.raw} {params.q_start}"
            " {params.io}"
            " --outputs {params.segments} > {log} 2>&1"


# Frame-wise agreement of the automatic segmentation with the twins' ground truth.
rule segmentation_agreement:
    input:
        table=lambda w: stage_inputs(truth_files(AGREEMENT_TABLE, w.study)),
        segments=lambda w: stage_inputs(truth_files(AGREEMENT_SEGMENTS, w.study)),
        truth=lambda w: stage_inputs(truth_files(AGREEMENT_TRUTH, w.study)),
    output:
        csv=report(
            "results/tables/segmentation_agreement_{study}.csv",
            caption="../report/segmentation.rst",
            category="2. Segmentation",
        ),
        md="results/tables/segmentation_agreement_{study}.md",
        prov="results/tables/segmentation_agreement_{study}.csv.prov.json",
    log:
        "results/logs/segmentation_agreement/{study}.log",
    benchmark:
        "results/benchmarks/segmentation_agreement/{study}.tsv"
    wildcard_constraints:
        study="|".join(STUDIES),
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        classes=lambda w: CLASSES[w.study],
        table=lambda w: truth_files(AGREEMENT_TABLE, w.study),
        segments=lambda w: truth_files(AGREEMENT_SEGMENTS, w.study),
        truth=lambda w: truth_files(AGREEMENT_TRUTH, w.study),
    shell:
        "hapsal agreement --torque {params.table} --segments {params.segments}"
        " --truth {params.truth} --classes {params.classes} --out {output.csv} > {log} 2>&1"


# Per pHHI trial, the sequence the matcher used: Table 2.1's or a documented alternative
# (issue 22; read from the segment files' provenance, so those files stay as they are).
rule matched_sequences_hhi:
    input:
        stage_inputs(
            study_files("results/hhi/segments/{subject}/{trial}.csv.prov.json", "hhi")
            + study_files("results/hhi/torque/{subject}/{trial}.json", "hhi")
        ),
    output:
        csv="results/hhi/segments/matched_sequences.csv",
        prov="results/hhi/segments/matched_sequences.csv.prov.json",
    log:
        "results/logs/matched_sequences_hhi.log",
    benchmark:
        "results/benchmarks/matched_sequences_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        prov=study_files("results/hhi/segments/{subject}/{trial}.csv.prov.json", "hhi"),
        sidecar=study_files("results/hhi/torque/{subject}/{trial}.json", "hhi"),
    shell:
        "hapsal matched-sequences --provenance {params.prov} --sidecars {params.sidecar}"
        " --out {output.csv} > {log} 2>&1"


# Ours (twin only): the pHHI segmentation agreement per way the twin's conflicts ended
# (twin.conflict_mode; docs/segmentation_pHHI.md, "By conflict resolution").
rule segmentation_by_resolution_hhi:
    input:
        trials=stage_inputs(
            truth_files(AGREEMENT_TABLE, "hhi")
            + truth_files(AGREEMENT_SEGMENTS, "hhi")
            + truth_files(AGREEMENT_TRUTH, "hhi")
        ),
        twin_trials="results/tables/twin_trials_hhi.csv",
    output:
        csv=report(
            "results/tables/segmentation_by_resolution_hhi.csv",
            caption="../report/segmentation.rst",
            category="2. Segmentation",
        ),
        prov="results/tables/segmentation_by_resolution_hhi.csv.prov.json",
    log:
        "results/logs/segmentation_by_resolution_hhi.log",
    benchmark:
        "results/benchmarks/segmentation_by_resolution_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        classes=CLASSES["hhi"],
        table=truth_files(AGREEMENT_TABLE, "hhi"),
        segments=truth_files(AGREEMENT_SEGMENTS, "hhi"),
        truth=truth_files(AGREEMENT_TRUTH, "hhi"),
    shell:
        "hapsal agreement-by-resolution --torque {params.table} --segments {params.segments}"
        " --truth {params.truth} --twin-trials {input.twin_trials}"
        " --classes {params.classes} --out {output.csv} > {log} 2>&1"


# Ours (twin only): the pHHI segmentation under each reading of Section 2.1.5's conflict
# direction, against the ground truth (hapsal.segmentation.readings).
rule segmentation_readings_hhi:
    input:
        stage_inputs(
            truth_files(AGREEMENT_TABLE, "hhi") + truth_files(AGREEMENT_TRUTH, "hhi")
        ),
    output:
        csv="results/tables/segmentation_readings_hhi.csv",
        prov="results/tables/segmentation_readings_hhi.csv.prov.json",
    log:
        "results/logs/segmentation_readings_hhi.log",
    benchmark:
        "results/benchmarks/segmentation_readings_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        cfg=SEGMENTATION["hhi"],
        classes=CLASSES["hhi"],
        table=truth_files(AGREEMENT_TABLE, "hhi"),
        truth=truth_files(AGREEMENT_TRUTH, "hhi"),
    shell:
        "hapsal segmentation-readings --params-json {params.cfg:q} --torque {params.table}"
        " --truth {params.truth} --classes {params.classes} --out {output.csv} > {log} 2>&1"
