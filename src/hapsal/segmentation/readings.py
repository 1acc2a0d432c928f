"""The pHHI conflict segmentation under each reading of Section 2.1.5, against the twin's
ground truth (ours; docs/segmentation_pHHI.md, "Two readings of the conflict direction").

The paper segments translation conflicts by "the changes in forces applied in the direction
of conflict", describing them as "high forces values in opposite directions to each other
along z-axis" (Section 2.1.5). :data:`READINGS` names the ways the project reads this
(``segmentation.hhi`` keys); :func:`readings_agreement` segments the same trials under each
and pools the frame-wise agreement per reading, so the default run reports both readings,
whichever one the config chooses.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

import pandas as pd

from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.segmentation.auto import expected_sequence, segment_trial

if TYPE_CHECKING:
    from hapsal.config_models import Segmentation

__all__ = ["READINGS", "readings_agreement"]

log = logging.getLogger(__name__)

#: reading -> the ``segmentation.hhi`` keys it sets (the rest stay as configured)
READINGS: dict[str, dict[str, str]] = {
    # the paper's sentence: opposition along the grasp axis z; a lateral one shows in torques
    "grasp": {"conflict_reference": "held_state", "conflict_axes": "grasp"},
    # "the direction of conflict" in the horizontal plane; rotation less the handle couple
    "horizontal": {"conflict_reference": "held_state", "conflict_axes": "horizontal"},
}


def readings_agreement(trials: Iterable[tuple[pd.DataFrame, str, pd.DataFrame, str]],
                       cfg: Segmentation, classes: list[str],
                       readings: Mapping[str, Mapping[str, str]] = READINGS) -> pd.DataFrame:
    """Pooled agreement (:func:`hapsal.segmentation.agreement.agreement_table`) per reading.

    ``trials``: (torque table, scenario, truth segments, name) of pHHI trials, read one at a
    time (each is segmented under every reading before the next is read); ``cfg``: the
    typed ``segmentation`` section (its ``hhi`` part is read). Returns the agreement rows
    of every reading with the columns ``reading`` (first) and ``configured`` (the reading
    equals the config's own choice).
    """
    per: dict[str, list[dict]] = {name: [] for name in readings}
    for table, scenario, truth, name in trials:
        try:  # a bad trial: one error naming its file (nothing is written before the end)
            expected = expected_sequence("hhi", scenario)
            # each reading: the configured hhi part with the reading's keys set
            segs = {reading: segment_trial(table, expected,
                                           cfg.hhi.model_copy(update=dict(keys)), "hhi")
                    for reading, keys in readings.items()}
        except (KeyError, ValueError) as exc:
            raise ValueError(f"{name}: {exc}") from None
        time = table["time"].to_numpy()
        for reading, seg in segs.items():
            res = agreement(time, seg, truth, classes)
            res["trial_file"] = str(name)
            per[reading].append(res)
    out = []
    for reading, keys in readings.items():
        t = agreement_table(per[reading])
        t.insert(0, "reading", reading)
        t.insert(1, "configured", all(getattr(cfg.hhi, k) == v
                                            for k, v in keys.items()))
        out.append(t)
        log.info("segmentation-readings: %s: %d trial(s), kappa %.4f", reading,
                 len(per[reading]), t["kappa"].iloc[0])
    return pd.concat(out, ignore_index=True)
