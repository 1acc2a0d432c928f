"""The one way a rule passes config to its stage, and the record of what was passed.

A rule's ``params: cfg=stage_params(section, *dotted_keys)`` is the canonical JSON of exactly
those keys of ``config[section]`` (nested as in the section; no keys: the whole section), so
changing any other key re-runs none of its jobs (Snakemake's params rerun trigger), and the
stage sees only those keys (:class:`hapsal.config.PassedSection`). A scalar the command line
takes as a flag (``--alpha``) is ``stage_params.value("statistics.alpha")``. Every leaf key
passed is recorded; after the Snakefile has parsed all rules, :meth:`StageParams.check`
makes a key of the validated config that no rule passes and the Snakefile does not read
itself a load-time error naming the key and the fix (issue 24).
"""

from __future__ import annotations

import copy
import json
import shlex
from typing import Any

from hapsal.config import ConfigError

#: Keys the Snakefile itself reads to build the DAG (the trial plans, run enumerations and
#: stage switches of :func:`hapsal.plan.study.build_plan`), not passed to a stage as such.
#: A dotted prefix covers every key below it.
WORKFLOW_KEYS = (
    "subjects",
    "paper_reference",
    "stages",
    "hhi.trial_order",
    "classification.hhi.forward_max",
    "classification.hhi.forward_chunk",
    "classification.hhi.rate_sensitivity_hz",
    "classification.hhi.label_ablation_feature_sets",
)


def canonical(obj: Any) -> str:
    """Compact JSON in the config's own key order: the same config gives the same bytes
    (equal params). Keys are not sorted because a mapping's order can carry meaning: the
    training plan permutes ``twin_hri.training.scenarios`` by position, so a stage handed
    the scenarios sorted as strings (TS1, TS10, TS11, ...) would simulate another plan than
    the one the Snakefile lists (`tests/plan/test_params.py`)."""
    return json.dumps(obj, separators=(",", ":"))


def leaf_keys(node: Any, prefix: str = "") -> list[str]:
    """Dotted paths of every leaf below ``node`` (a list or scalar is a leaf; so is an
    empty mapping)."""
    if not isinstance(node, dict) or not node:
        return [prefix] if prefix else []
    return [k for key, v in node.items()
            for k in leaf_keys(v, f"{prefix}.{key}" if prefix else str(key))]


def _covered(key: str, prefixes: set[str] | tuple[str, ...]) -> bool:
    """``key`` is one of ``prefixes`` or below one (``a.b`` covers ``a.b.c``, not ``a.bc``).

    Looks up each dotted prefix of ``key`` in a set (a few look-ups per key) instead of
    scanning every prefix: the load-time check runs it for ~500 keys against ~300 passed
    keys on every Snakemake start.
    """
    known = prefixes if isinstance(prefixes, (set, frozenset)) else set(prefixes)
    parts = key.split(".")
    return any(".".join(parts[:i]) in known for i in range(1, len(parts) + 1))


class StageParams:
    """Builds each rule's config param from ``config`` and records every leaf it passes.

    ``extra`` holds sections read outside the default config (``twin_sensitivity``);
    ``per_subject`` maps a section to subject -> that subject's own version (``io`` merged
    with the subject's import.yaml).
    """

    def __init__(self, config: dict, extra: dict | None = None,
                 per_subject: dict[str, dict[str, dict]] | None = None) -> None:
        self.config, self.extra = config, dict(extra or {})
        self.per_subject = per_subject or {}
        self.passed: set[str] = set()
        self.idle: set[str] = set()

    def _section(self, name: str) -> dict:
        if name in self.extra:
            return self.extra[name]
        if name not in self.config:
            raise ConfigError(f"config: {name}: no such section. Fix: name a section of the "
                              "config (config/config.yaml, config/sections/).")
        return self.config[name]

    def part(self, section: str, *keys: str, drop: tuple[str, ...] = ()) -> dict:
        """``config[section]`` restricted to ``keys`` (dotted; none: all) minus ``drop``
        (dotted), nested as in the section; records the leaves passed."""
        node = self._section(section)
        if keys:
            out: dict = {}
            for path in keys:
                *parents, leaf = path.split(".")
                value, dst = node, out
                for key in parents:
                    value, dst = _get(value, key, section, path), dst.setdefault(key, {})
                dst[leaf] = copy.deepcopy(_get(value, leaf, section, path))
        else:
            out = copy.deepcopy(node)
        for path in drop:
            *parents, leaf = path.split(".")
            dst = out
            for key in parents:
                dst = dst.get(key, {})
            dst.pop(leaf, None)
        self.passed.update(f"{section}.{k}" for k in leaf_keys(out))
        return out

    def __call__(self, section: str, *keys: str, drop: tuple[str, ...] = ()) -> str:
        """Canonical JSON of :meth:`part`: a rule's ``--params-json``."""
        return canonical(self.part(section, *keys, drop=drop))

    def subjects(self, section: str) -> dict[str, str]:
        """Subject -> canonical JSON of its own version of ``section`` (``per_subject``),
        recording the section's keys as passed (to every subject's job)."""
        self.part(section)
        return {s: canonical(v) for s, v in self.per_subject[section].items()}

    def set_idle(self, section: str, *keys: str) -> None:
        """Mark keys no stage reads under the chosen settings (e.g. the pHRI force-method
        thresholds while ``segmentation.hri.method`` is ``events``): not an error."""
        self.idle.update(f"{section}.{k}" for k in keys)

    def value(self, dotted: str) -> Any:
        """One config value ``"section.key..."`` (a command-line flag of the stage),
        recorded as passed."""
        section, _, rest = dotted.partition(".")
        if not rest:
            raise ConfigError(f"config: {dotted}: a whole section is not one value. Fix: "
                              f"pass it with stage_params({dotted!r}).")
        node: Any = self.part(section, rest)
        for key in rest.split("."):
            node = node[key]
        return node

    def unpassed(self, consumed: tuple[str, ...] = WORKFLOW_KEYS) -> list[str]:
        """Leaf keys of the config that no rule passed and ``consumed`` does not cover."""
        done, consumed_set = self.passed | self.idle, set(consumed)
        return sorted(k for k in leaf_keys(self.config)
                      if not _covered(k, done) and not _covered(k, consumed_set))

    def check(self, consumed: tuple[str, ...] = WORKFLOW_KEYS) -> None:
        """Raise :class:`ConfigError` when a config key reaches no stage."""
        left = self.unpassed(consumed)
        if left:
            raise ConfigError(
                f"config: {', '.join(left)}: read by no rule (no stage_params(...) passes "
                f"{'it' if len(left) == 1 else 'them'}). Fix: pass each to the stage that "
                "reads it (one key in the rule's stage_params call, workflow/rules/), or "
                "remove it from the config and its schema; a key the Snakefile reads "
                "itself goes in hapsal.plan.params.WORKFLOW_KEYS.")


def _get(node: Any, key: str, section: str, path: str) -> Any:
    if not isinstance(node, dict) or key not in node:
        raise ConfigError(f"config: {section}.{path}: missing (a rule passes it to its "
                          f"stage). Fix: add it to config/sections/{section}.yaml or drop it "
                          "from the rule's stage_params.")
    return node[key]


# ----------------------------------------------------------------- what each stage reads
#: twin_hri keys neither twin reads (the task metrics, the hand-over sensitivity and the
#: cohort re-draws have rules of their own).
TWIN_HRI_NOT_SIMULATED = ("task_threshold_frac", "task_window", "task_speed_filter_s",
                          "handover_sensitivity", "cohort_redraws", "deviations")


def segmentation_keys(config: dict, study: str) -> tuple[tuple[str, ...], tuple[str, ...],
                                                          tuple[str, ...]]:
    """(keys, drop, idle) of one study's segmentation: ``stage_params("segmentation", *keys,
    drop=drop)`` passes what its method reads (hapsal.segmentation.auto reads the whole
    ``hhi`` block; pHRI ``method: events`` reads only ``events``, the force method all but
    ``events``); ``idle`` are the keys of the method not chosen (:meth:`StageParams.set_idle`)."""
    if study != "hri":
        return (study,), (), ()
    seg = config["segmentation"]["hri"]
    if seg["method"] == "events":  # required by the schema
        return (("hri.method", "hri.events"), (),
                tuple(f"hri.{k}" for k in seg if k not in ("method", "events")))
    return ("hri",), ("hri.events",), ("hri.events",)


def train_keys(study: str, model: str, default_split: bool = True) -> tuple[str, ...]:
    """The classification keys ``hapsal train-eval`` reads for one model;
    ``default_split=False`` (L1O folds, repeated splits: the command line names the test
    side) leaves out ``<study>.test_trials``, which such a run never reads."""
    keys = ("seed", f"models.{model}", f"{study}.classes")
    return (*keys, f"{study}.test_trials") if default_split else keys


def handover_drops(config: dict) -> tuple[str, ...]:
    """twin_hri keys the hand-over sensitivity never reads: the validation plan's order,
    repetitions, conditions and C2 target (it reads only ``validation.scenarios``) and the
    cohort re-draws and the deviations table."""
    return (*(f"validation.{k}" for k in config["twin_hri"]["validation"]
              if k != "scenarios"), "cohort_redraws", "deviations")


def q_start_flag(config: dict, value: Any, study: str) -> str:
    """``--q-start`` of the pHRI event segmentation: ``twin_hri.controller.q_start``, so the
    segmentation's Q_START (eq. 3.2) is the one of the controller that produced the
    recording (hapsal.segmentation.hri_events.apf_q_start); empty otherwise."""
    if study != "hri" or config["segmentation"]["hri"]["method"] != "events":
        return ""
    return f"--q-start {value}"


def raw_io_flag(config: dict, io_json: str, study: str, subject: str) -> str:
    """``--subject`` and ``--io-json`` of the pHRI event segmentation: the subject's own io
    (the global section merged with its import.yaml, the torque job's parameter), so the
    raw sidecars and tables are read as the torque stage reads them; empty otherwise."""
    if study != "hri" or config["segmentation"]["hri"]["method"] != "events":
        return ""
    return io_args(io_json, subject)


def recorded_io_flag(io_json: str, subject: str, spec: Any) -> str:
    """``--subject`` and ``--io-json`` of a stage that reads a recorded subject's trial
    sidecars (the task metrics): the subject's own io, so a sidecar's missing keys come from
    its import.yaml as in the torque stage; empty for a subject without an import spec
    (``spec`` None: the twin's sidecars are complete)."""
    if spec is None:
        return ""
    return io_args(io_json, subject)


def io_args(io_json: str, subject: str) -> str:
    """``--subject S --io-json JSON``, shell-quoted: how a stage gets a subject's own io."""
    return f"--subject {shlex.quote(subject)} --io-json {shlex.quote(io_json)}"


def rate_flag(rate: Any) -> str:
    """``--rate-hz`` of the dataset stage; empty for null (the recording rate)."""
    return f"--rate-hz {rate}" if rate else ""


def trials_flag(test_trials: Any) -> str:
    """``classification.<study>.test_trials`` on a command line: names joined by commas, or
    the count."""
    return ",".join(test_trials) if isinstance(test_trials, list) else str(test_trials)
