"""The Chapter 3 deviations table, measured in the default run (ours; issue 21 point 1).

Every place where the project's pHRI controller, estimator, metrics or simulated human
read the dissertation's text in a way of their own is a config key of ``twin_hri``
(docs/chapter3_reading.md quotes the sentence of each). This module re-runs the validation
twin under *variants* of the config, one reading changed at a time, and reports what each
does to the headline result, the reduction of the human's average xy force F_H_AVE and
power P_AVE under C3 against C1 (Section 3.2.2.1.1; paper 42.65 % and 46.27 %):

* ``old``: every earlier reading of the project (:data:`OLD_READINGS`);
* ``fix_*``: ``old`` with one cause fixed (the key(s) of :data:`FIXES` back at the default);
* ``new``: the configured default, every fix;
* ``alt_*``: the default with one of the project's other additions changed
  (:data:`ALTERNATIVES`: the F_ATT ramp, the motion lag, CP terminal, the C2 target).

C3_oracle (the ground truth through the same voting buffer) stands in for C3, so the
table needs no trained forest and separates control from classification. Every variant
runs the same subjects, scenarios and repetitions with the pipeline's trial seeds
(``trial_seed(seed, i)``, ``i`` the validation plan index), so the ``new`` trials are the
pipeline's own validation trials. Metrics: :func:`hapsal.hri.task_metrics.trial_task_metrics`
for the three windows: ``trial_end`` and ``target_reached`` (the two readings of t_f, with
``task_speed_filter_s``) and ``speed`` (the earlier accidental reading: the last raw sample
above 2 % of the peak speed, unfiltered).
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from hapsal.config_models import typed
from hapsal.hri.task_metrics import METRICS, trial_task_metrics
from hapsal.twin.hri.loop import simulate_validation_trial
from hapsal.twin.hri.plans import target_xy, validation_plan
from hapsal.twin.hri.subject import draw_subject
from hapsal.twin.seeding import trial_seed

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["OLD_READINGS", "FIXES", "ALTERNATIVES", "VARIANT_LABELS", "WINDOWS",
           "deviation_variants", "deviation_trials", "deviation_summary"]

log = logging.getLogger(__name__)

#: The project's earlier readings (issue 21's five causes and the arm-mass citation), each a
#: ``twin_hri`` key and the value the code had before the fix.
OLD_READINGS: dict[str, object] = {
    "controller.estimator_min_force_N": 5.0,       # 1. a 5-N floor the text does not have
    "controller.estimator_ray": "last_sample",     # 2. ray along the last sample's force
    "controller.q_start": "estimate",              # 3. Q_START = position at the estimate
    "human.adaptation_lag": "accepted_plan",       # 5. feed-forward decays at 1/3 its growth
    "human.integral_zone_reference": "plan",       # 5. integral over the whole movement
    "human.arm_mass_kg": {"mean": 1.5, "sd": 0.3, "min": 0.8, "max": 2.5},  # unsupported
}

#: ``fix_*`` variant -> the keys of :data:`OLD_READINGS` it puts back to the default
#: (cause 4, the metric window, needs no variant: every row reports the three windows).
FIXES: dict[str, tuple[str, ...]] = {
    "fix_floor": ("controller.estimator_min_force_N",),
    "fix_ray": ("controller.estimator_ray",),
    "fix_q_start": ("controller.q_start",),
    "fix_human": ("human.adaptation_lag", "human.integral_zone_reference"),
    "fix_arm_mass": ("human.arm_mass_kg",),
}

#: ``alt_*`` variant -> (key, value) changed alone on the default: the project's additions
#: the text leaves open (half and double the assumed 0.5-s ramp, one control period of lag
#: instead of 30 ms, CP not terminal, the other C2 target).
ALTERNATIVES: dict[str, tuple[str, object]] = {
    "alt_ramp_0.25s": ("controller.fatt_ramp_s", 0.25),
    "alt_ramp_1.0s": ("controller.fatt_ramp_s", 1.0),
    "alt_motion_lag_8ms": ("controller.motion_tau_s", 0.008),
    "alt_cp_reestimate": ("controller.after_cp", "reestimate"),
    "alt_c2_target_E": ("validation.c2_robot_target", "E"),
}

#: what each variant changes, for the report (docs/chapter3_reading.md quotes the text)
VARIANT_LABELS: dict[str, str] = {
    "old": "every earlier reading (5-N floor, last-sample ray, Q_START at the estimate, "
           "earlier human, arm mass 1.5 kg)",
    "fix_floor": "old + no force floor (cause 1)",
    "fix_ray": "old + ray along the settled (mean) direction (cause 2)",
    "fix_q_start": "old + Q_START at the trial start (cause 3)",
    "fix_human": "old + human: own-pace adaptation lag, integral only near the target "
                 "(cause 5)",
    "fix_arm_mass": "old + arm mass 0.55 kg (citation fix)",
    "new": "the default: every fix",
    "alt_ramp_0.25s": "default + F_ATT ramp 0.25 s (instead of 0.5 s)",
    "alt_ramp_1.0s": "default + F_ATT ramp 1.0 s",
    "alt_motion_lag_8ms": "default + motion lag 8 ms (instead of 30 ms)",
    "alt_cp_reestimate": "default + re-estimate after a CP (CP not terminal)",
    "alt_c2_target_E": "default + C2's fixed target E (instead of B)",
}

#: metric windows of every row: the default reading, the other reading, the earlier one
WINDOWS = ("trial_end", "target_reached", "speed")


def _set(cfg: dict, dotted: str, value) -> None:
    """Set the dotted key of a variant's ``twin_hri`` mapping (built before it is typed)."""
    *parents, leaf = dotted.split(".")
    node = cfg
    for k in parents:
        node = node[k]
    node[leaf] = copy.deepcopy(value)


def _read(cfg: TwinHri, dotted: str) -> Any:
    """The value of a dotted key of the model, as configured (a sub-model as its mapping);
    a key the rule did not pass is the :class:`hapsal.config.ConfigError` naming it."""
    node: Any = cfg
    for k in dotted.split("."):
        node = getattr(node, k)
    return node.as_dict() if hasattr(node, "as_dict") else node


def deviation_variants(cfg: TwinHri) -> dict[str, TwinHri]:
    """Variant name -> its full ``twin_hri`` model, in table order (module docstring).

    Each variant is ``cfg``'s mapping with its reading(s) changed, typed again
    (:func:`hapsal.config_models.typed`); every section a variant changes must have been passed."""
    for key in (*OLD_READINGS, *(k for k, _ in ALTERNATIVES.values())):
        _read(cfg, key.rpartition(".")[0])  # the sub-section a variant edits was passed
    base = cfg.as_dict()
    old = copy.deepcopy(base)
    for key, value in OLD_READINGS.items():
        _set(old, key, value)
    out = {"old": old}
    for name, keys in FIXES.items():
        variant = copy.deepcopy(old)
        for key in keys:
            _set(variant, key, _read(cfg, key))
        out[name] = variant
    out["new"] = copy.deepcopy(base)
    for name, (key, value) in ALTERNATIVES.items():
        variant = copy.deepcopy(base)
        _set(variant, key, value)
        out[name] = variant
    return {name: typed("twin_hri", variant, cfg.origin()) for name, variant in out.items()}


def deviation_trials(cfg: TwinHri, subjects: Sequence[tuple[str, int]], repetitions: int,
                     conditions: Sequence[str],
                     variants: Sequence[str] | None = None) -> pd.DataFrame:
    """One row per variant x trial: ``variant, subject, scenario, condition, handover_s``
    (first turn proactive), ``target_error_m`` (C3_oracle: first estimate to the human's
    initial target), ``parked`` and ``<metric>_<window>`` for :data:`WINDOWS`.

    The first ``repetitions`` trials of each scenario x condition of the validation plan
    run for each subject, with their plan seeds. ``variants``: a subset (default all).
    """
    frac, filt = float(cfg.task_threshold_frac), float(cfg.task_speed_filter_s)
    every = deviation_variants(cfg)
    unknown = sorted(set(variants or ()) - set(every))
    if unknown:
        raise ValueError(f"deviations: unknown variant(s) {', '.join(unknown)}; use any of "
                         f"{', '.join(every)}")
    rows = []
    for name in variants or list(every):
        var = every[name]
        plan = validation_plan(var)
        for subject, seed in subjects:
            subj = draw_subject(var, int(seed))
            seen: dict[tuple[str, str], int] = {}
            for i, (trial, scenario, condition) in enumerate(plan):
                seen[scenario, condition] = seen.get((scenario, condition), 0) + 1
                if condition not in conditions or seen[scenario, condition] > repetitions:
                    continue
                sim = simulate_validation_trial(var, subj, scenario, condition, trial,
                                                subject, trial_seed(int(seed), i))
                rows.append({"variant": name, "subject": subject, "scenario": scenario,
                             "condition": condition, **_trial_row(var, sim, frac, filt)})
    log.info("deviations: %d trial(s) of %d variant(s), %d subject(s)", len(rows),
             len(variants or every), len(subjects))
    return pd.DataFrame(rows)


def _trial_row(cfg: TwinHri, sim, frac: float, filt: float) -> dict:
    proactive = sim.meta["events"]["robot_proactive_s"]
    row = {"handover_s": proactive[0] if proactive else np.nan, "target_error_m": np.nan,
           "parked": bool(sim.meta["parked"])}
    valid = sim.data["ctrl_target_valid"].to_numpy() == 1
    if valid.any():
        first = sim.data.loc[valid].iloc[0]
        human0 = target_xy(cfg, sim.meta["human_targets"][0])
        row["target_error_m"] = float(np.hypot(first["ctrl_target_x"] - human0[0],
                                               first["ctrl_target_y"] - human0[1]))
    both = trial_task_metrics(sim.data, sim.meta, frac, "trial_end", filt)
    earlier = trial_task_metrics(sim.data, sim.meta, frac, "speed", 0.0)
    for m in METRICS:
        row[f"{m}_trial_end"] = both[f"{m}_trial_end"]
        row[f"{m}_target_reached"] = both[f"{m}_target_reached"]
        row[f"{m}_speed"] = earlier[m]
    return row


def deviation_summary(trials: pd.DataFrame) -> pd.DataFrame:
    """One row per variant x window (variants in the order of ``trials``).

    Columns: ``variant, label`` (:data:`VARIANT_LABELS`), ``window, trials``;
    ``<metric>_<condition>`` means;
    ``<metric>_reduction_<A>_vs_C1_pct`` = 100 (mean_C1 - mean_A) / mean_C1 for A in C3_oracle,
    C2 (when both ran); ``handover_mean_s``, ``handover_median_s``, ``target_error_mean_m``
    of the C3_oracle trials; ``<metric>_effect_vs_old_pp`` for F_H_AVE and P_AVE: the
    variant's C3_oracle reduction minus ``old``'s, in percentage points (``fix_*`` rows: the
    effect of that fix alone), and ``..._effect_vs_new_pp`` likewise against ``new``.
    """
    out = []
    for name, g in trials.groupby("variant", sort=False):
        means = g.groupby("condition").mean(numeric_only=True)
        oracle = g[g["condition"] == "C3_oracle"]
        for w in WINDOWS:
            r: dict = {"variant": name, "label": VARIANT_LABELS.get(str(name), ""),
                       "window": w, "trials": len(g)}
            for m in METRICS:
                for cond in means.index:
                    r[f"{m}_{cond}"] = float(means.loc[cond, f"{m}_{w}"])
                for a in ("C3_oracle", "C2"):
                    if {a, "C1"} <= set(means.index):
                        c1 = means.loc["C1", f"{m}_{w}"]
                        r[f"{m}_reduction_{a}_vs_C1_pct"] = float(
                            100 * (c1 - means.loc[a, f"{m}_{w}"]) / c1)
            r["handover_mean_s"] = float(oracle["handover_s"].mean())
            r["handover_median_s"] = float(oracle["handover_s"].median())
            r["target_error_mean_m"] = float(oracle["target_error_m"].mean())
            out.append(r)
    table = pd.DataFrame(out)
    for ref in ("old", "new"):
        for m in ("F_H_AVE", "P_AVE"):
            col = f"{m}_reduction_C3_oracle_vs_C1_pct"
            if col not in table or ref not in set(table["variant"]):
                continue
            base = table[table["variant"] == ref].set_index("window")[col]
            table[f"{m}_effect_vs_{ref}_pp"] = table[col] - table["window"].map(base)
    return table
