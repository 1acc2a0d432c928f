"""The labelled feature table of a subject: wrench metrics at every labelled sample.

One row per sample inside a behaviour segment (Section 2.4.1: pauses carry no label and are
left out), with the 40 space- and plane-based metrics of Section 2.3 (``metrics.py``).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd

from hapsal.features.metrics import metrics_from_torque_table
from hapsal.io.feature_tables import class_counts
from hapsal.segmentation.auto import label_samples

__all__ = ["labelled_block", "build_labelled_table"]

log = logging.getLogger(__name__)


def labelled_block(table: pd.DataFrame, segments: pd.DataFrame, meta: dict,
                   partners: Sequence[str], eps: float) -> pd.DataFrame:
    """Metrics of one trial at its labelled samples.

    ``table``: the trial's torque table; ``segments``: its behaviour segments (``t_start,
    t_end, behaviour``); ``meta``: its sidecar (``subject``, ``trial``, ``scenario`` and, for
    pHRI validation trials, ``condition``). Columns: ``subject, trial, scenario[, condition],
    time, label`` and the metrics, in sample order.
    """
    feats = metrics_from_torque_table(table, partners=partners, eps=eps)
    labels = label_samples(table["time"].to_numpy(), segments)
    keep = labels != ""
    block = feats.loc[keep].reset_index(drop=True)
    block.insert(0, "label", labels[keep])
    block.insert(0, "time", table["time"].to_numpy()[keep])
    block.insert(0, "scenario", meta["scenario"])
    block.insert(0, "trial", meta["trial"])
    block.insert(0, "subject", meta["subject"])
    if "condition" in meta:
        block.insert(3, "condition", meta["condition"])
    return block


def build_labelled_table(trials: Iterable[tuple[pd.DataFrame, pd.DataFrame, dict]],
                         partners: Sequence[str], eps: float, where: str = "features"
                         ) -> tuple[pd.DataFrame, dict[str, float]]:
    """Pool the labelled samples of ``trials`` [(torque table, segments, sidecar), ...].

    Returns the table (trials in the given order) and each trial's recording rate
    ``{trial: sample_rate_hz}`` (the dataset stage decimates each trial from its own rate).
    A non-finite metric raises ``ValueError`` naming ``where``: the metrics define every
    zero-denominator case, so one is a bug upstream.
    """
    frames, rates = [], {}
    n_samples = 0
    for table, segments, meta in trials:
        rates[str(meta["trial"])] = float(meta["sample_rate_hz"])
        frames.append(labelled_block(table, segments, meta, partners, eps))
        n_samples += len(table)
    out = pd.concat(frames, ignore_index=True)
    if not np.isfinite(out.select_dtypes("number").to_numpy()).all():
        raise ValueError(f"{where}: non-finite feature values. Fix: report this as a bug "
                         "(hapsal.features.metrics must never emit NaN/inf).")
    log.info("features: %d trial(s), %d sample(s) read, %d labelled sample(s) kept; rows per "
             "class: %s", len(frames), n_samples, len(out), class_counts(out["label"]))
    return out, rates


