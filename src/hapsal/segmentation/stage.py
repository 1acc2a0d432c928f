"""The segmentation stage on one trial's files: annotation, pHRI events or force patterns.

An annotation file (``<trial>.annotation.csv``) takes precedence; otherwise pHRI trials use
the logged events (``segmentation.hri.method: events``, :mod:`hapsal.segmentation.hri_events`) and
everything else the automatic force-pattern segmentation (Section 2.1.5,
:mod:`hapsal.segmentation.auto`). :func:`segment_diagnostics` is what the stage records
about each trial in the segments' provenance (dropped candidates, missing behaviours).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from hapsal.segmentation.auto import (
    expected_sequence,
    fit_annotation,
    load_annotation,
    segment_trial,
)
from hapsal.segmentation.hri_events import (
    Q_START_DEFAULT,
    describe_events,
    hri_method,
    load_event_inputs,
    segment_trial_events,
)

if TYPE_CHECKING:
    from hapsal.config_models import Io, Segmentation

__all__ = ["segment_trial_files", "segment_diagnostics", "uses_events"]

log = logging.getLogger(__name__)


def uses_events(study: str, cfg: Segmentation) -> bool:
    """True if ``study``'s trials are segmented from their logged events (pHRI default);
    ``cfg``: the typed ``segmentation`` section (only pHRI reads ``hri.method``)."""
    return study == "hri" and hri_method(cfg) == "events"


def segment_trial_files(study: str, cfg: Segmentation, torque_path: str | Path, meta: dict,
                        annotation: str | Path | None = None,
                        raw_path: str | Path | None = None,
                        q_start: str = Q_START_DEFAULT, io_cfg: Io | None = None,
                        subject: str | None = None) -> tuple[pd.DataFrame, list]:
    """Segments of one trial and the files they were made from.

    ``torque_path``: the trial's torque table; ``meta``: its sidecar; ``annotation``: an
    annotation CSV (wins if given); ``raw_path``: the raw trial whose sidecar holds the
    events (event-based pHRI segmentation only). ``cfg``: the typed ``segmentation``
    section (the keys its rule passes).
    ``q_start``: the recording controller's ``Q_START`` reading (event-based pHRI only;
    :func:`hapsal.segmentation.hri_events.apf_q_start`). ``io_cfg``/``subject``: the
    subject's typed io (with its import spec) through which the raw trial is read (event-based
    pHRI only; :func:`hapsal.segmentation.hri_events.load_event_inputs`).
    Returns ``(segments, inputs)``; ``segments.attrs`` holds ``missing`` (and, for the
    force-pattern method, ``dropped``) as :func:`segment_diagnostics` reads them.
    """
    try:
        expected = expected_sequence(study, meta["scenario"])
    except (KeyError, ValueError) as exc:
        raise ValueError(
            f"{torque_path}: scenario '{meta['scenario']}' is not a {study} scenario "
            f"({exc}). Fix: correct 'scenario' in the trial's sidecar."
        ) from None
    if annotation is not None:
        # the study's own behaviours, within the recording's time range (clipped)
        seg = fit_annotation(load_annotation(annotation, study=study),
                             pd.read_parquet(torque_path, columns=["time"])["time"].to_numpy(),
                             annotation)
        seg["method"] = "annotation"
        inputs = [torque_path, annotation]
    elif uses_events(study, cfg):
        seg, inputs = _segment_hri_events(torque_path, raw_path, cfg, q_start, io_cfg,
                                          subject)
    else:
        seg = segment_trial(pd.read_parquet(torque_path), expected, cfg, study=study)
        inputs = [torque_path]
    d = segment_diagnostics(seg)
    log.info("segment: trial %s (%s, %s): %d segment(s) found for %d expected, %d candidate(s) "
             "dropped, %d expected behaviour(s) missing", meta.get("trial"), meta["scenario"],
             d["method"], d["segments_found"], len(expected), len(d.get("dropped", [])),
             len(d.get("missing", [])))
    return seg, inputs


def _segment_hri_events(torque_path, raw_path, cfg: Segmentation,
                        q_start: str = Q_START_DEFAULT, io_cfg: Io | None = None,
                        subject: str | None = None
                        ) -> tuple[pd.DataFrame, list]:
    """Event-based pHRI segmentation of one trial (hapsal.segmentation.hri_events)."""
    meta, spath, ctrl, used = load_event_inputs(raw_path, io_cfg, subject)
    seg = segment_trial_events(pd.read_parquet(torque_path), meta, cfg, ctrl, where=spath,
                               q_start=q_start)
    log.info("segment: events of %s", describe_events(
        str(meta.get("trial", Path(raw_path).stem)), seg.attrs["events"]))
    if seg.attrs["missing"]:
        log.info("segment: expected behaviour(s) not placed: %s", seg.attrs["missing"])
    return seg, [torque_path, *map(str, used)]


def segment_diagnostics(seg: pd.DataFrame) -> dict:
    """What was found, dropped and not placed in one trial's segmentation (JSON-ready)."""
    out = {"method": str(seg["method"].iloc[0]) if len(seg) else None,
           "segments_found": int(len(seg))}
    if "dropped" in seg.attrs:
        out["dropped"] = [{k: _plain(v) for k, v in d.items()} for d in seg.attrs["dropped"]]
    if "missing" in seg.attrs:
        out["missing"] = [[int(i), str(b)] for i, b in seg.attrs["missing"]]
    if "sequence" in seg.attrs:  # which sequence the matcher used: table or alternative(s)
        out["sequence"] = str(seg.attrs["sequence"])
        out["matched_behaviours"] = str(seg.attrs.get("matched_behaviours", ""))
    return out


def _plain(v):
    """numpy scalars -> Python (for JSON)."""
    return v.item() if hasattr(v, "item") else v
