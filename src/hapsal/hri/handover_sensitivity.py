"""Hand-over sensitivity of the Chapter 3 effect (ours, twin-only; issue 21 point 5).

How much of C3's reduction of the human's effort against C1 depends on *when* the robot
turns proactive?  For a few validation subjects of the twin, every scenario is simulated

* under C1 (follower), the baseline;
* under C3 (forest, when a classifier is given) and C3_oracle with the first hand-over
  *forced* at each time of ``times`` toward the human's initial target (a perfect target:
  the estimator's speed and accuracy are taken out; later hand-overs after a CD use the
  estimator as usual);
* under C3 / C3_oracle as in the pipeline (``forced_handover_s`` empty: the measured
  hand-over), whose hand-over times give the distribution beside the forced ones.

Each row of :func:`handover_sensitivity` is a condition x hand-over time with the mean
F_H_AVE and P_AVE (Section 3.2.2.1.1 metrics, window ``twin_hri.task_window``) and the
reductions against C1 over the same subjects, scenarios and repetitions.  Trial seeds are
``trial_seed(subject_seed, 5000 + i)``, outside the validation plan's indices, so these
trials never coincide with the pipeline's.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.hri.task_metrics import trial_task_metrics
from hapsal.twin.hri.loop import simulate_validation_trial
from hapsal.twin.hri.subject import draw_subject
from hapsal.twin.seeding import trial_seed

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["handover_sensitivity", "SEED_OFFSET"]

log = logging.getLogger(__name__)

#: trial index offset of the sensitivity trials in :func:`trial_seed`
SEED_OFFSET = 5000


def handover_sensitivity(cfg: TwinHri, subjects: Sequence[tuple[str, int]],
                         times: Sequence[float], repetitions: int = 1,
                         online_classifier=None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``(table, trials)``: the summary table (module docstring) and one row per trial.

    ``subjects``: (name, seed) pairs; ``times``: forced hand-over times [s];
    ``online_classifier``: the forest for the C3 rows (None: C3_oracle only).
    """
    # strict: the schema gives all three defaults, so the passed section holds them
    window = cfg.task_window
    filt = float(cfg.task_speed_filter_s)
    frac = float(cfg.task_threshold_frac)
    scenarios = sorted(cfg.validation.scenarios)
    conds = ["C3_oracle"] + (["C3"] if online_classifier is not None else [])
    runs = [("C1", None)] + [(c, t) for c in conds for t in [None, *map(float, times)]]
    rows = []
    for name, seed in subjects:
        subj = draw_subject(cfg, int(seed))
        i = 0
        for sc in scenarios:
            for rep in range(int(repetitions)):
                for cond, t in runs:
                    s = trial_seed(int(seed), SEED_OFFSET + i)
                    i += 1
                    sim = simulate_validation_trial(
                        cfg, subj, sc, cond, f"H{i:03d}", name, s,
                        online_classifier=online_classifier if cond == "C3" else None,
                        forced_handover_s=t)
                    m = trial_task_metrics(sim.data, sim.meta, frac, window, filt)
                    pro = sim.meta["events"]["robot_proactive_s"]
                    rows.append({"subject": name, "scenario": sc, "repetition": rep + 1,
                                 "condition": cond, "forced_handover_s": t,
                                 "handover_s": pro[0] if pro else np.nan,
                                 "parked": sim.meta["parked"],
                                 **{k: m[k] for k in ("F_H_AVE", "P_AVE", "V_AVE", "TCT")}})
    trials = pd.DataFrame(rows)
    log.info("handover-sensitivity: %d trial(s), %d subject(s)", len(trials), len(subjects))
    return _summary(trials), trials


def _summary(trials: pd.DataFrame) -> pd.DataFrame:
    base = trials[trials["condition"] == "C1"][["F_H_AVE", "P_AVE"]].mean()
    out = []
    key = trials["forced_handover_s"].fillna(-1.0)
    for (cond, t), g in trials[trials["condition"] != "C1"].groupby(
            [trials["condition"], key], sort=True):
        ho = g["handover_s"]
        out.append({
            "condition": cond,
            "handover": "measured" if t < 0 else "forced",
            "forced_handover_s": np.nan if t < 0 else float(t),
            "trials": len(g),
            "handover_median_s": float(ho.median()),
            "handover_q25_s": float(ho.quantile(0.25)),
            "handover_q75_s": float(ho.quantile(0.75)),
            "F_H_AVE": float(g["F_H_AVE"].mean()), "P_AVE": float(g["P_AVE"].mean()),
            "F_H_AVE_C1": float(base["F_H_AVE"]), "P_AVE_C1": float(base["P_AVE"]),
            "F_H_AVE_reduction_vs_C1_pct":
                float(100 * (base["F_H_AVE"] - g["F_H_AVE"].mean()) / base["F_H_AVE"]),
            "P_AVE_reduction_vs_C1_pct":
                float(100 * (base["P_AVE"] - g["P_AVE"].mean()) / base["P_AVE"]),
        })
    return pd.DataFrame(out)
