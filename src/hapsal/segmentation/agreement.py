"""Frame-wise agreement between automatic segments and ground truth / annotation.

Validates the automatic replication of the manual annotation (Section 2.1.5) on the digital
twins' ground truth. Both segmentations are turned into per-sample labels on the same time
base (``label_samples``; ``""`` = pause) and compared sample by sample:

* per class ``c``: ``recall`` = share of truth-``c`` frames labelled ``c`` by the automatic
  segmentation (the class "accuracy"), ``precision`` = share of auto-``c`` frames that are
  truth-``c``;
* ``accuracy``: share of equal labels over the frames where either label is non-pause;
* ``kappa``: Cohen's kappa over all frames with pause as its own class
  (``sklearn.metrics.cohen_kappa_score``).

``agreement_table`` pools the per-trial confusion matrices (sums of frame counts), so pooled
recall/precision/kappa equal those of the concatenated frames; ``agreement_by_group`` pools
them per group of trials (e.g. by how the twin's conflicts ended).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable

import numpy as np
import pandas as pd
from sklearn.metrics import cohen_kappa_score, confusion_matrix

from hapsal.segmentation.auto import label_samples

log = logging.getLogger(__name__)

PAUSE = "pause"


def _kappa_from_confusion(cm: np.ndarray) -> float:
    """Cohen's kappa from a confusion matrix: (p_o - p_e) / (1 - p_e)."""
    n = cm.sum()
    if n == 0:
        return float("nan")
    p_o = np.trace(cm) / n
    p_e = float(cm.sum(0) @ cm.sum(1)) / n**2
    return float((p_o - p_e) / (1.0 - p_e)) if p_e < 1 else float("nan")


def _per_class(cm: np.ndarray, labels: list[str], classes: list[str]) -> dict:
    out = {}
    for c in classes:
        i = labels.index(c)
        n_truth, n_auto, n_both = cm[i, :].sum(), cm[:, i].sum(), cm[i, i]
        out[c] = {
            "n_truth": int(n_truth), "n_auto": int(n_auto), "n_both": int(n_both),
            "recall": float(n_both / n_truth) if n_truth else float("nan"),
            "precision": float(n_both / n_auto) if n_auto else float("nan"),
        }
    return out


def agreement(
    time: np.ndarray, auto_segments: pd.DataFrame, truth_segments: pd.DataFrame,
    classes: list[str],
) -> dict:
    """Frame-wise agreement of one trial.

    Returns ``{"per_class": {c: {n_truth, n_auto, n_both, recall, precision}}, "accuracy",
    "kappa", "n_frames", "confusion" (rows truth, columns auto, order ``labels``), "labels"}``
    with ``labels = classes + ["pause"]``.
    """
    classes = list(classes)
    labels = classes + [PAUSE]
    auto = label_samples(time, auto_segments)
    truth = label_samples(time, truth_segments)
    auto = np.where(auto == "", PAUSE, auto).astype(object)
    truth = np.where(truth == "", PAUSE, truth).astype(object)
    # integer codes in ``labels`` order (-1: not a label): sklearn's metrics then count
    # integers instead of sorting and looking up strings frame by frame (same counts)
    # (Index.get_indexer: -1 for a value not in labels, without pandas' deprecation of
    # Categorical values outside the categories)
    index = pd.Index(labels)
    auto_code = index.get_indexer(auto).astype(np.int64)
    truth_code = index.get_indexer(truth).astype(np.int64)
    unknown = sorted(set(auto[auto_code < 0]) | set(truth[truth_code < 0]))
    if unknown:
        raise ValueError(
            f"agreement: segment behaviour(s) {unknown} are not in classes={classes}; pass the "
            f"study's behaviour classes"
        )
    codes = np.arange(len(labels))
    cm = confusion_matrix(truth_code, auto_code, labels=codes)
    active = (auto_code != codes[-1]) | (truth_code != codes[-1])
    acc = (float(np.mean(auto_code[active] == truth_code[active])) if active.any()
           else float("nan"))
    kappa = float(cohen_kappa_score(truth_code, auto_code, labels=codes))
    return {
        "per_class": _per_class(cm, labels, classes), "accuracy": acc, "kappa": kappa,
        "n_frames": int(len(auto)), "confusion": cm, "labels": labels,
    }


def agreement_table(results: list[dict]) -> pd.DataFrame:
    """Pool per-trial ``agreement`` results by summing their confusion matrices.

    One row per class: ``class, n_truth, n_auto, n_both, recall, precision``, plus the pooled
    non-pause frame ``accuracy`` and pooled Cohen's ``kappa`` (same value on every row).
    """
    if not results:
        raise ValueError("agreement_table: no per-trial results given; segment at least one trial")
    labels = results[0]["labels"]
    if any(r["labels"] != labels for r in results):
        raise ValueError("agreement_table: trials use different class lists; use the same classes")
    cm = np.sum([r["confusion"] for r in results], axis=0)
    classes = labels[:-1]
    per = _per_class(cm, labels, classes)
    pause = labels.index(PAUSE)
    active_total = cm.sum() - cm[pause, pause]
    acc = float(np.trace(cm) - cm[pause, pause]) / active_total if active_total else float("nan")
    kappa = _kappa_from_confusion(cm)
    rows = [{"class": c, **per[c], "accuracy": acc, "kappa": kappa} for c in classes]
    return pd.DataFrame(rows, columns=["class", "n_truth", "n_auto", "n_both", "recall",
                                       "precision", "accuracy", "kappa"])


def agreement_of_trials(
    trials: Iterable[tuple[np.ndarray, pd.DataFrame, pd.DataFrame, str]], classes: list[str],
) -> pd.DataFrame:
    """The agreement stage: pooled agreement of trials [(time, auto, truth, name), ...].

    Each trial is compared frame by frame (:func:`agreement`, ``trial_file`` = ``name``)
    and the confusion matrices are summed (:func:`agreement_table`).
    """
    per_trial = []
    for time, auto, truth, name in trials:
        res = agreement(time, auto, truth, classes)
        res["trial_file"] = str(name)
        per_trial.append(res)
    table = agreement_table(per_trial)
    log.info("agreement: %d trial(s), %d frame(s), pooled accuracy %.4f, kappa %.4f",
             len(per_trial), sum(r["n_frames"] for r in per_trial),
             table["accuracy"].iloc[0], table["kappa"].iloc[0])
    return table


#: Columns of :func:`agreement_by_group` (docs/data_formats.md, "Segmentation agreement by
#: conflict resolution").
GROUP_COLUMNS = ["group", "trials", "class", "n_truth", "n_auto", "n_both", "recall",
                 "precision", "accuracy", "kappa", "share_of_truth", "share_of_misses"]
#: The ``group`` of the pooled rows over every trial.
ALL_TRIALS = "all"


def agreement_by_group(results: list[dict], groups: list[str],
                       order: Iterable[str] = ()) -> pd.DataFrame:
    """Agreement pooled per group of trials, and over all of them (``group`` ``all``, last).

    ``results`` are per-trial :func:`agreement` results, ``groups`` their group labels in
    the same order. Each group's rows are :func:`agreement_table` of its trials plus
    ``trials`` (how many), ``share_of_truth`` (the group's share of the truth frames of the
    class over all trials) and ``share_of_misses`` (its share of the truth frames of the
    class that the automatic segmentation labelled otherwise). Groups: those of ``order``
    that occur, in that order, then the others sorted by name; columns
    :data:`GROUP_COLUMNS`.
    """
    if len(results) != len(groups):
        raise ValueError(f"agreement_by_group: {len(results)} trial result(s) for "
                         f"{len(groups)} group label(s); give one label per trial")
    if ALL_TRIALS in map(str, groups):
        raise ValueError(f"agreement_by_group: a group is named {ALL_TRIALS!r}, the name of "
                         "the pooled rows; rename it")
    total = agreement_table(results)
    truth_all = total.set_index("class")["n_truth"]
    miss_all = truth_all - total.set_index("class")["n_both"]
    parts = []
    present = set(map(str, groups))
    first = [g for g in dict.fromkeys(map(str, order)) if g in present]
    names = first + sorted(present - set(first))
    for name in [*names, ALL_TRIALS]:
        members = (results if name == ALL_TRIALS else
                   [r for r, g in zip(results, groups, strict=True) if str(g) == name])
        t = total.copy() if name == ALL_TRIALS else agreement_table(members)
        by = t["class"]
        miss = t["n_truth"] - t["n_both"]
        # a class with no truth (or no miss) frame over all trials has no share to give
        t["share_of_truth"] = (t["n_truth"] / by.map(truth_all).replace(0, np.nan)).to_numpy()
        t["share_of_misses"] = (miss / by.map(miss_all).replace(0, np.nan)).to_numpy()
        t.insert(0, "trials", len(members))
        t.insert(0, "group", name)
        parts.append(t)
    return pd.concat(parts, ignore_index=True)[GROUP_COLUMNS]
