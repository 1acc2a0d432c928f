# pHHI digital twin (Section 2.1): one job per simulated dyad writes its 12 raw trials,
# their sidecars and the twin's ground truth (used only to validate segmentation).


rule simulate_hhi:
    output:
        # <trial>.parquet, .json (sidecar) and .truth.csv of every trial (Plan.stage_dirs)
        trials=directory("raw/hhi/{subject}"),
    log:
        "results/logs/simulate_hhi/{subject}.log",
    benchmark:
        "results/benchmarks/simulate_hhi/{subject}.tsv"
    wildcard_constraints:
        subject="|".join(HHI_SIMULATED) or "NO_SIMULATED_SUBJECT",
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        cfg=stage_params("twin_hhi"),
        seed=lambda w: seed_of(w.subject),
        trials=hhi_trial_args,
        out=lambda w, output: output.trials,
    shell:
        "hapsal simulate-hhi --params-json {params.cfg:q} --subject {wildcards.subject}"
        " --seed {params.seed} --trials {params.trials}"
        " --out-dir {params.out} > {log} 2>&1"


# Ours (twin only): how each simulated pHHI trial ended (script or duration cap) and how
# its conflicts were resolved (hapsal.classification.robustness.twin_trial_endings).
rule twin_trials_hhi:
    input:
        stage_inputs(
            study_files("raw/hhi/{subject}/{trial}.json", "hhi", HHI_SIMULATED)
        ),
    output:
        csv="results/tables/twin_trials_hhi.csv",
        prov="results/tables/twin_trials_hhi.csv.prov.json",
    log:
        "results/logs/twin_trials_hhi.log",
    benchmark:
        "results/benchmarks/twin_trials_hhi/all.tsv"
    conda:
        "../envs/hapsal.yaml"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        sidecars=study_files("raw/hhi/{subject}/{trial}.json", "hhi", HHI_SIMULATED),
    shell:
        "hapsal twin-trials --sidecars {params.sidecars} --out {output.csv} > {log} 2>&1"
