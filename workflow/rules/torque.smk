# Import + validate trials (twin or recorded) and sum torques in the object frame (eq. 2.1):
# one job per subject, one auditable table (+ sidecar, provenance) per trial. One definition
# for every trial plan: pHHI, the pHRI training trials and the pHRI closed-loop validation
# trials (read from results/hri/validation/, where the twin writes them). The io parameter is
# the subject's own (global io + its import.yaml), so editing one subject's import spec
# re-runs only that subject's jobs and the aggregates.
TORQUE_PLANS = {
    "torque_hhi": ("hhi", HHI_TRIALS, HHI_RAW_SUBJECTS, raw_trial),
    "torque_hri": ("hri", HRI_TRAIN_TRIALS, HRI_TRAIN_SUBJECTS, raw_trial),
    "torque_hri_validation": (
        "hri",
        HRI_VALID_TRIALS,
        HRI_VALID_SUBJECTS,
        lambda study, s, t: validation_trial(s, t),
    ),
}

for _name, (_study, _trials, _subjects, _trial_file) in TORQUE_PLANS.items():

    rule:
        name:
            _name
        input:
            raw=lambda w, st=_study, tr=_trials, f=_trial_file: stage_inputs(
                [f(st, w.subject, t) for t in tr]
            ),
            spec=lambda w, st=_study, tr=_trials: import_files(w.subject, st, tr),
        output:
            # <trial>.parquet, .json (sidecar), .parquet.prov.json (Plan.stage_dirs)
            tables=directory(f"results/{_study}/torque/{{subject}}"),
        log:
            f"results/logs/{_name}/{{subject}}.log",
        benchmark:
            f"results/benchmarks/{_name}/{{subject}}.tsv"
        wildcard_constraints:
            subject="|".join(_subjects) or "NO_SUBJECT",
        priority: chain_priority(_study)
        conda:
            "../envs/hapsal.yaml"
        threads: 1
        resources:
            mem_mb=1500,
            runtime=20,
        params:
            cfg=lambda w: SUBJECT_IO[w.subject],
            study=_study,
            raw=lambda w, st=_study, tr=_trials, f=_trial_file: [
                f(st, w.subject, t) for t in tr
            ],
            tables=lambda w, st=_study, tr=_trials: study_files(
                "results/{study}/torque/{subject}/{trial}.parquet", st, [w.subject], tr
            ),
        shell:
            "hapsal torque --study {params.study} --params-json {params.cfg:q}"
            " --subject {wildcards.subject} --inputs {params.raw}"
            " --outputs {params.tables} > {log} 2>&1"
