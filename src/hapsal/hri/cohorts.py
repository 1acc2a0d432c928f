"""Statements over cohorts, not one draw (ours; issue 21 point 7).

With 6 validation subjects several Section 3.2.2.1.1 verdicts flip with the twin's noise
seed.  :func:`cohort_redraws` re-draws the validation cohort ``R`` times (new subject seeds
``seed + SEED_STEP * r``, r = 1..R, so no cohort repeats the pipeline's), runs the whole
validation of each (18 trials + the extra conditions, the trained forest online in C3),
computes the task metrics (window ``twin_hri.task_window``) and the paper family's Tukey
tests, and reports for every statement of :data:`hapsal.report.comparison.HRI_STATEMENTS`
whether it holds, and the four reductions (F_H_AVE, P_AVE of C3 vs C1 and vs C2).

:func:`summarise_cohorts` turns the per-cohort table into "holds in x of R" and mean / min /
max of each reduction.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING

import pandas as pd

from hapsal.hri.task_metrics import trial_task_metrics
from hapsal.statistics.task_performance import TASK_METRICS, task_statistics
from hapsal.twin.hri.subject import simulate_subject

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["cohort_redraws", "summarise_cohorts", "SEED_STEP", "REDUCTIONS"]

log = logging.getLogger(__name__)

#: seed step between cohorts (larger than any subject-seed range of config/subjects.tsv)
SEED_STEP = 100_000
#: the four reductions of Section 3.2.2.1.1: (metric, A, B)
REDUCTIONS = (("F_H_AVE", "C3", "C1"), ("F_H_AVE", "C3", "C2"), ("P_AVE", "C3", "C1"),
              ("P_AVE", "C3", "C2"))


def cohort_redraws(cfg: TwinHri, subjects: Sequence[tuple[str, int]], R: int, online_classifier,
                   alpha: float = 0.05) -> pd.DataFrame:
    """One row per cohort r = 1..R x statement (``kind="statement"``, ``holds``) or
    reduction (``kind="reduction"``, ``value`` in %)."""
    from hapsal.report.comparison import HRI_STATEMENTS, _pair, statement_holds

    # strict: the schema gives all three defaults, so the passed section holds them
    window = cfg.task_window
    filt = float(cfg.task_speed_filter_s)
    frac = float(cfg.task_threshold_frac)
    rows = []
    for r in range(1, int(R) + 1):
        tm = []
        for name, seed in subjects:
            s = int(seed) + SEED_STEP * r
            for sim in simulate_subject(cfg, f"{name}_r{r}", s, "validation", online_classifier):
                m = trial_task_metrics(sim.data, sim.meta, frac, window, filt)
                tm.append({"subject": sim.meta["subject"], "scenario": sim.meta["scenario"],
                           "condition": sim.meta["condition"],
                           **{k: m[k] for k in TASK_METRICS}})
        tm = pd.DataFrame(tm)
        tukey = task_statistics(tm, list(TASK_METRICS), alpha)["tukey"]
        for metric, sc, a, b, rel in HRI_STATEMENTS:
            res = _pair(tukey, metric, sc, a, b)
            rows.append({"cohort": r, "kind": "statement", "metric": metric, "scenario": sc,
                         "A": a, "B": b, "relation": rel,
                         "holds": None if res is None else statement_holds(*res, rel, alpha),
                         "value": float("nan")})
        means = tm.groupby("condition")[["F_H_AVE", "P_AVE"]].mean()
        for metric, a, b in REDUCTIONS:
            red = 100 * (means.loc[b, metric] - means.loc[a, metric]) / means.loc[b, metric]
            rows.append({"cohort": r, "kind": "reduction", "metric": metric, "scenario": "all",
                         "A": a, "B": b, "relation": "", "holds": None, "value": float(red)})
        log.info("cohort-redraws: cohort %d of %d, %d trial(s)", r, R, len(tm))
    return pd.DataFrame(rows)


def summarise_cohorts(per_cohort: pd.DataFrame) -> pd.DataFrame:
    """Statements: ``holds`` x of R; reductions: mean, min, max over the cohorts."""
    out = []
    keys = ["kind", "metric", "scenario", "A", "B", "relation"]
    for key, g in per_cohort.groupby(keys, sort=False):
        row = dict(zip(keys, key, strict=True))
        row["cohorts"] = len(g)
        if row["kind"] == "statement":
            row["holds_in"] = int(g["holds"].fillna(False).astype(bool).sum())
        else:
            row.update(mean=float(g["value"].mean()), min=float(g["value"].min()),
                       max=float(g["value"].max()))
        out.append(row)
    return pd.DataFrame(out)
