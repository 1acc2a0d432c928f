"""The trial plans, subject lists and run enumerations of both studies: :func:`build_plan`
(config, subject sheet) -> :class:`Plan`, everything the rules enumerate.

pHHI (Chapter 2): trials ``T01..`` in ``hhi.trial_order`` (Table 2.1 scenarios, 2.1.4);
the runs of Section 2.4.2-2.5 (six feature sets with the forest, SVM/MLP on WPB, one L1O fold
per subject, forward selection over 1..``forward_max`` features) and the robustness runs
beyond the paper (repeated trial splits, training rates, ground-truth label ablation).
pHRI (Chapter 3): the training (Table 3.1) and validation (ES1-ES3 x C1-C3, 3.2.2) plans of
:mod:`hapsal.twin.hri.plans`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import pandas as pd

from hapsal.plan import sheet as sh
from hapsal.protocol import EXPECTED_HHI, FEATURE_SET_NAMES

#: Models besides the forest, fitted on WPB (Section 2.4.2, Figure 2.10).
ALT_MODELS = ("svm", "mlp")
#: Files of one classification run (each with a .prov.json sidecar).
RUN_OUTPUTS = ("predictions.parquet", "metrics.json", "confusion.csv")
#: McNemar pairs of the pHHI runs (Section 2.5; beyond the paper's tables).
MCNEMAR_PAIRS = ("WPB_rf:WSB_rf", "FPB_rf:FSB_rf", "TPB_rf:TSB_rf", "WSB_rf:FSB_rf",
                 "WSB_rf:TSB_rf", "WPB_rf:FPB_rf", "WPB_rf:TPB_rf", "WPB_rf:WPB_svm",
                 "WPB_rf:WPB_mlp")
#: Tables of ``hapsal summarize-hhi`` (each .csv, .md, .csv.prov.json in results/tables/).
SUMMARY_HHI_TABLES = ("classification", "loso", "loso_confusion", "forward_selection",
                      "mdi_ranking", "mcnemar")
#: Where the closed-loop validation trials go: results, not inputs (they need the forest).
HRI_VALIDATION_DIR = "results/hri/validation"
STUDIES = ("hhi", "hri")


def run_files(prefix: str, extra: tuple[str, ...] | list[str] = ()) -> list[str]:
    """The files of one run folder: :data:`RUN_OUTPUTS`, ``extra``, then the provenance."""
    return ([f"{prefix}/{n}" for n in (*RUN_OUTPUTS, *extra)]
            + [f"{prefix}/{n}.prov.json" for n in RUN_OUTPUTS])


def rate_key(rate: float) -> str:
    """Folder name of a training rate: ``25`` for 25.0 Hz, ``12.5`` for 12.5 Hz."""
    return f"{float(rate):g}"


def forward_runs(forward_max: int, n_wpb: int) -> dict[int, str]:
    """Subset size 1..``forward_max`` -> run folder of the forward selection (2.5.3).

    The first ``n_wpb`` MDI-ranked features are all of WPB, the set the ranking comes
    from: that subset is the WPB forest of the classification table itself (same rows, same
    features, same seed), not fitted twice. Only the column order differs, and a seeded
    forest's draws follow the column order: a refit in MDI order is another draw of the
    same forest (default run: 75.44 % instead of 74.96 %, 94.4 % of the predictions
    equal; docs/speed.md, "Forests without waste")."""
    return {n: ("results/hhi/classification/WPB_rf" if n == n_wpb
                else f"results/hhi/forward/{n}") for n in range(1, forward_max + 1)}


def forward_chunks(forward_max: int, chunk: int, n_wpb: int | None = None) -> list[list[int]]:
    """Subset sizes 1..``forward_max`` the forward jobs fit (all but ``n_wpb``, the WPB
    forest itself: :func:`forward_runs`), in consecutive chunks of ``chunk`` (one job each)."""
    ns = [n for n in range(1, forward_max + 1) if n != n_wpb]
    return [ns[i:i + chunk] for i in range(0, len(ns), chunk)]


def hhi_splits(scenario: dict[str, str], repeated: dict) -> dict[str, list[str]]:
    """Split id ``001..`` -> test trials of the K repeated trial splits (none when K = 0)."""
    from hapsal.classification.repeated import repeated_trial_splits

    if not repeated["k"]:
        return {}
    tests = repeated_trial_splits(scenario, EXPECTED_HHI, repeated["k"], repeated["seed"],
                                  repeated["scheme"], repeated["n_test_trials"])
    return {f"{i + 1:03d}": list(t) for i, t in enumerate(tests)}


def split_dirs(splits: dict[str, list[str]], feature_sets: list[str],
               default_test_trials) -> dict[tuple[str, str], str]:
    """(split id, feature set) -> run folder of the repeated trial splits.

    A split whose test trials are the default split's (``classification.hhi.test_trials``
    given as a list) is the classification table's own forest (same rows, same features,
    same seed), not fitted twice: its folder is ``results/hhi/classification/<set>_rf``.
    An integer ``test_trials`` (every k-th trial of the *dataset's* ids) is never mapped:
    the dataset, not the plan, decides which trials that is."""
    default = (sorted(str(t) for t in default_test_trials)
               if isinstance(default_test_trials, list | tuple) else None)
    return {(k, s): (f"results/hhi/classification/{s}_rf" if sorted(test) == default
                     else f"results/hhi/splits/{k}/{s}_rf")
            for k, test in splits.items() for s in feature_sets}


def rate_runs(rates: list[float], default_key: str, study: str = "hhi") -> dict[str, str]:
    """Rate key -> run folder of the rate-sensitivity table; the default rate is the WPB
    forest of the classification table itself (not trained twice)."""
    return {rate_key(r): (f"results/{study}/classification/WPB_rf"
                          if rate_key(r) == default_key
                          else f"results/{study}/rates/{rate_key(r)}/WPB_rf") for r in rates}


@dataclass(frozen=True, eq=False)
class Plan:
    """Everything the rules enumerate, from one config and one subject sheet."""

    sheet: pd.DataFrame
    sheet_path: str
    stages: dict
    hhi_scenario: dict[str, str]
    hhi_subjects: list[str]
    hhi_simulated: list[str]
    hhi_feature_level: list[str]
    hhi_rate: float | None
    hhi_rate_key: str
    forward_n: list[int]
    forward_runs: dict[int, str]
    forward_chunks: list[list[int]]
    hhi_splits: dict[str, list[str]]
    hhi_test_trials: list[str] | int  # classification.hhi.test_trials (the default split)
    rate_runs: dict[str, str]
    ablation_sets: list[str]
    hri_train_plan: list[tuple[str, str]]
    hri_valid_plan: list[tuple[str, str, str]]
    hri_extra_conditions: list[str]
    handover_n: int
    hri_rate_key: str = "125"    # classification.hri.rate_hz (null: the recording rate)
    hri_source_key: str = "125"  # twin_hri.sample_rate_hz, the control rate
    feature_sets: list[str] = field(default_factory=lambda: list(FEATURE_SET_NAMES))

    # ------------------------------------------------------------ subjects and trials
    # The rules' input functions ask these for every job (the torque and segment inputs
    # ~900 times in the default DAG) and a pandas row or column filter costs about 0.3 ms
    # each: answer from plain dicts built once from the (never modified) sheet. Same
    # answers as sheet.subjects / sheet.loc (tests/plan/test_study.py).
    @cached_property
    def _rows(self) -> dict[str, dict[str, str]]:
        return self.sheet.to_dict("index")

    @cached_property
    def _subject_lists(self) -> dict[tuple, list[str]]:
        return {}

    def subjects(self, study: str, experiment: str | None = None,
                 source: str | None = None) -> list[str]:
        key = (study, experiment, source)
        if key not in self._subject_lists:
            self._subject_lists[key] = sh.subjects(self.sheet, study, experiment, source)
        return list(self._subject_lists[key])  # a copy: a caller may extend its list

    def seed_of(self, subject: str) -> int:
        return int(self._rows[subject]["seed"])

    @property
    def hhi_trials(self) -> list[str]:
        return list(self.hhi_scenario)

    @property
    def hhi_raw_subjects(self) -> list[str]:
        """pHHI subjects with raw trials (torque, segments, features); ``source: features``
        subjects join at the dataset stage with their plane-based feature tables."""
        return [s for s in self.hhi_subjects if s not in self.hhi_feature_level]

    @property
    def hri_train_trials(self) -> list[str]:
        return [t for t, _ in self.hri_train_plan]

    @property
    def hri_valid_trials(self) -> list[str]:
        return [t for t, _, _ in self.hri_valid_plan]

    @property
    def hri_train_subjects(self) -> list[str]:
        return self.subjects("hri", "training")

    @property
    def hri_valid_subjects(self) -> list[str]:
        return self.subjects("hri", "validation")

    def hhi_trial_args(self) -> str:
        """``T01:Sc5 T02:Sc6 ...``: the twin's trial plan on its command line."""
        return " ".join(f"{t}:{s}" for t, s in self.hhi_scenario.items())

    def raw_trial(self, study: str, subject: str, trial: str) -> str:
        # a twin's trial is a fixed path (sheet.raw_trial's first branch), no sheet lookup
        row = self._rows.get(subject)
        if row is not None and row["source"] == "simulated":
            return f"raw/{study}/{subject}/{trial}.parquet"
        return sh.raw_trial(self.sheet, self.sheet_path, study, subject, trial)

    def unplanned_trial_files(self) -> list[str]:
        """Trial files of recorded / feature-level subjects outside their trial plan (pHHI:
        ``hhi.trial_order``; pHRI: the training or validation plan), which no rule reads:
        the workflow warns about each (an error would stop a partial data set)."""
        out = []
        for subject, row in self._rows.items():
            trials = (self.hhi_trials if row["study"] == "hhi" else self.hri_valid_trials
                      if row["experiment"] == "validation" else self.hri_train_trials)
            out += sh.unplanned_trial_files(self.sheet, subject, trials)
        return out

    def validation_trial(self, subject: str, trial: str) -> str:
        """One validation trial: the twin's closed-loop output, or the recorded file."""
        if self._rows[subject]["source"] == "simulated":
            return f"{HRI_VALIDATION_DIR}/{subject}/{trial}.parquet"
        return self.raw_trial("hri", subject, trial)

    # ------------------------------------------------------------ per-study tables
    @property
    def study_trials(self) -> dict[str, list[str]]:
        return {"hhi": self.hhi_trials, "hri": self.hri_train_trials}

    @property
    def study_subjects(self) -> dict[str, list[str]]:
        """Subjects with raw trials through torque -> segments -> features."""
        return {"hhi": self.hhi_raw_subjects, "hri": self.hri_train_subjects}

    @property
    def dataset_subjects(self) -> dict[str, list[str]]:
        """Subjects whose feature tables make the study's dataset."""
        return {"hhi": self.hhi_subjects, "hri": self.hri_train_subjects}

    @property
    def truth_subjects(self) -> dict[str, list[str]]:
        """Simulated subjects whose segments are checked against the twin's ground truth."""
        return {"hhi": self.hhi_simulated,
                "hri": self.subjects("hri", "training", "simulated")}

    # ------------------------------------------------------------ per-subject folders
    @cached_property
    def stage_dirs(self) -> frozenset[str]:
        """Folders one job writes as a whole (Snakemake ``directory()`` outputs): each
        simulated subject's raw trials (``raw/<study>/<subject>``) and closed-loop
        validation trials (``results/hri/validation/<subject>``), and each subject's torque
        and segment tables (``results/<study>/{torque,segments}/<subject>``). The files
        inside keep their per-trial paths; the DAG sees one folder instead of about 30
        files per subject and stage (docs/speed.md, "No-op")."""
        dirs = {f"raw/hhi/{s}" for s in self.hhi_simulated}
        dirs |= {f"raw/hri/{s}" for s in self.subjects("hri", "training", "simulated")}
        dirs |= {f"{HRI_VALIDATION_DIR}/{s}"
                 for s in self.subjects("hri", "validation", "simulated")}
        for study, subs in self.study_subjects.items():
            dirs |= {f"results/{study}/{stage}/{s}" for s in subs
                     for stage in ("torque", "segments")}
        dirs |= {f"results/hri/torque/{s}" for s in self.hri_valid_subjects}
        return frozenset(dirs)

    def stage_inputs(self, files: list[str]) -> list[str]:
        """Snakemake inputs for ``files``: a file inside one of :attr:`stage_dirs` stands
        for its folder (listed once, at its first file), any other file (a recorded trial,
        an import spec) for itself. The stage still gets ``files`` on its command line."""
        out: dict[str, None] = {}
        for f in files:
            folder = f.rpartition("/")[0]
            out[folder if folder in self.stage_dirs else f] = None
        return list(out)

    def study_files(self, pattern: str, study: str, subject_list: list[str] | None = None,
                    trials: list[str] | None = None) -> list[str]:
        """``pattern`` (``{study}``, ``{subject}``, ``{trial}``) over the study's subjects x
        trials (subject-major, as Snakemake's ``expand``)."""
        subs = self.study_subjects[study] if subject_list is None else subject_list
        trs = self.study_trials[study] if trials is None else trials
        return [pattern.format(study=study, subject=s, trial=t) for s in subs for t in trs]

    # ------------------------------------------------------------ Chapter 2 runs
    @property
    def hhi_runs(self) -> dict[str, str]:
        """Run name -> folder of every run of the Chapter 2 tables."""
        return ({f"{s}_rf": f"results/hhi/classification/{s}_rf" for s in self.feature_sets}
                | {f"WPB_{m}": f"results/hhi/classification/WPB_{m}" for m in ALT_MODELS}
                | {f"L1O_{s}": f"results/hhi/loso/{s}" for s in self.hhi_subjects}
                | {f"forward_{n}": d for n, d in self.forward_runs.items()})

    @property
    def split_runs(self) -> list[tuple[str, str]]:
        return [(k, s) for k in self.hhi_splits for s in self.feature_sets]

    @cached_property
    def split_dirs(self) -> dict[tuple[str, str], str]:
        return split_dirs(self.hhi_splits, self.feature_sets, self.hhi_test_trials)

    @property
    def ablation_dirs(self) -> list[str]:
        return [d for s in self.ablation_sets
                for d in (f"results/hhi/classification/{s}_rf",
                          f"results/hhi/ablation_truth/{s}_rf")]

    @property
    def hri_rate_runs(self) -> dict[str, str]:
        """Rate key -> WPB run of the pHRI rate table (target ``hri_rate_125``, outside
        `all`): the default rate is the pHRI forest itself, beside the control rate."""
        return rate_runs([float(self.hri_rate_key), float(self.hri_source_key)],
                         self.hri_rate_key, "hri")

    def rate_table_args(self, rates: list[str]) -> tuple[str, str]:
        """(rates, run dirs) of the rate-sensitivity table; the default rate is the WPB run."""
        dirs = [self.rate_runs.get(r, f"results/hhi/rates/{r}/WPB_rf") for r in rates]
        return " ".join(rates), " ".join(dirs)

    @property
    def compare_runs(self) -> dict[str, dict[str, str]]:
        return {"hhi": self.hhi_runs, "hri": {"WPB_rf": "results/hri/classification/WPB_rf"}}

    @property
    def compare_pairs(self) -> dict[str, list[str]]:
        return {"hhi": list(MCNEMAR_PAIRS), "hri": []}

    # ------------------------------------------------------------ Chapter 3
    def hri_online_trials(self) -> list[str]:
        """C3 and C3_oracle trials of the simulated validation subjects (ground truth)."""
        return [self.validation_trial(s, t)
                for s in self.subjects("hri", "validation", "simulated")
                for t, _, c in self.hri_valid_plan if c in ("C3", "C3_oracle")]

    def handover_sensitivity_subjects(self) -> list[str]:
        """The first ``twin_hri.handover_sensitivity.subjects`` simulated validation ones."""
        return self.subjects("hri", "validation", "simulated")[:self.handover_n]

    def deviations_subjects(self) -> list[str]:
        """Subjects of the deviations table: every simulated validation subject (the
        variants re-simulate them, so recorded subjects cannot take part)."""
        return self.subjects("hri", "validation", "simulated")

    @property
    def statistics_hri_tables(self) -> list[str]:
        """Tables of ``hapsal stats-hri``; with extra conditions (C3_oracle, ours) also the
        one-way ANOVA + Tukey over all conditions."""
        return ["anova", "tukey", "rm_anova"] + (
            ["anova_oracle", "tukey_oracle"] if self.hri_extra_conditions else [])

    # ------------------------------------------------------------ figures
    @property
    def fig25_subject(self) -> str | None:
        return self.hhi_raw_subjects[0] if self.hhi_raw_subjects else None

    @property
    def fig25_trials(self) -> list[str]:
        """First Sc4 and first Sc5 trial (Figure 2.5), where the plan has them."""
        return [next(t for t, s in self.hhi_scenario.items() if s == sc)
                for sc in ("Sc4", "Sc5") if sc in self.hhi_scenario.values()]

    def hri_fig39_trials(self) -> list[str]:
        """First C3 trial of ES1, ES2 and ES3 of the first validation subject (Fig. 3.9)."""
        if not self.hri_valid_subjects:
            return []
        s = self.hri_valid_subjects[0]
        return [self.validation_trial(s, t) for es in ("ES1", "ES2", "ES3")
                for t in [next((t for t, sc, c in self.hri_valid_plan
                                if sc == es and c == "C3"), None)] if t is not None]

    def hri_fig39_truth(self) -> list[str]:
        """Ground truth beside the Fig. 3.9 trials (simulated subjects only)."""
        sim = set(self.subjects("hri", "validation", "simulated"))
        return [t.replace(".parquet", ".truth.csv") for t in self.hri_fig39_trials()
                if Path(t).parent.name in sim]

    def stage_on(self, name: str) -> bool:
        return self.stages.get(name, True)


def build_plan(config: dict, sheet: pd.DataFrame) -> Plan:
    """The :class:`Plan` of a validated config and its subject sheet."""
    from hapsal.features.sets import feature_set
    from hapsal.twin.hri.plans import training_order, validation_order

    cls_hhi = config["classification"]["hhi"]
    n_wpb = len(feature_set("WPB"))  # forward selection ranks WPB's features (MDI of WPB_rf)
    scenario = {f"T{i + 1:02d}": sc for i, sc in enumerate(config["hhi"]["trial_order"])}
    rate = cls_hhi["rate_hz"]  # null = full recording rate
    default_key = rate_key(rate if rate else config["hhi"]["sample_rate_hz"])
    simulated = sh.subjects(sheet, "hhi", source="simulated")
    twin_hri = config["twin_hri"]
    # the plans of the pHRI twin from the config mapping (the parse loads no typed model)
    tr, va = twin_hri["training"], twin_hri["validation"]
    return Plan(
        # stages and validation.extra_conditions are optional without a schema default
        sheet=sheet, sheet_path=str(config["subjects"]), stages=config.get("stages", {}),
        hhi_scenario=scenario, hhi_subjects=sh.subjects(sheet, "hhi"),
        hhi_simulated=simulated, hhi_feature_level=sh.subjects(sheet, "hhi", source="features"),
        hhi_rate=rate, hhi_rate_key=default_key,
        forward_n=list(range(1, cls_hhi["forward_max"] + 1)),
        forward_runs=forward_runs(cls_hhi["forward_max"], n_wpb),
        forward_chunks=forward_chunks(cls_hhi["forward_max"], cls_hhi["forward_chunk"], n_wpb),
        hhi_splits=hhi_splits(scenario, cls_hhi["repeated_splits"]),
        hhi_test_trials=cls_hhi["test_trials"],
        rate_runs=rate_runs(cls_hhi["rate_sensitivity_hz"], default_key),
        ablation_sets=list(cls_hhi["label_ablation_feature_sets"]) if simulated else [],
        hri_train_plan=training_order(tr["scenarios"], tr["repetitions"], tr["order_seed"],
                                      tr.get("order")),
        hri_valid_plan=validation_order(va["scenarios"], va["conditions"], va["repetitions"],
                                        va["order_seed"], va.get("order"),
                                        va.get("extra_conditions")),
        hri_extra_conditions=list(twin_hri["validation"].get("extra_conditions") or []),
        handover_n=int(twin_hri["handover_sensitivity"]["subjects"]),  # schema default 2
        hri_rate_key=rate_key(config["classification"]["hri"]["rate_hz"]
                              or twin_hri["sample_rate_hz"]),
        hri_source_key=rate_key(twin_hri["sample_rate_hz"]),
    )
