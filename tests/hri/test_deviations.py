"""Tests of ``hapsal.hri.deviations`` (src/hapsal/hri/deviations.py), by behaviour: the
variants' configs, the summary worked by hand, and one tiny twin run (1 subject, 1 scenario)."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
from twin_data import hri_config

from hapsal.config import load_workflow_config
from hapsal.hri.deviations import (
    ALTERNATIVES,
    FIXES,
    OLD_READINGS,
    VARIANT_LABELS,
    deviation_summary,
    deviation_trials,
    deviation_variants,
)
from hapsal.twin.hri.loop import simulate_validation_trial
from hapsal.twin.hri.plans import validation_plan
from hapsal.twin.hri.subject import draw_subject
from hapsal.twin.seeding import trial_seed

NAN = float("nan")


@pytest.fixture(scope="module")
def base():
    return hri_config(load_workflow_config()["twin_hri"])


def _changed(a: dict, b: dict, prefix: str = "") -> set[str]:
    """Dotted keys (leaves, or a dict replaced whole) where two sections differ."""
    out = set()
    for k in set(a) | set(b):
        key = f"{prefix}{k}"
        if isinstance(a.get(k), dict) and isinstance(b.get(k), dict) and (
                key not in OLD_READINGS):
            out |= _changed(a[k], b[k], key + ".")
        elif a.get(k) != b.get(k):
            out.add(key)
    return out


def test_each_variant_changes_exactly_its_own_keys(base):
    v = deviation_variants(base)
    assert list(v) == ["old", *FIXES, "new", *ALTERNATIVES] == list(VARIANT_LABELS)
    raw = {name: var.as_dict() for name, var in v.items()}  # each variant as configured
    assert raw["new"] == base.as_dict() and raw["new"] is not base.as_dict()
    assert _changed(raw["old"], base.as_dict()) == set(OLD_READINGS)
    assert v["old"].controller.estimator_min_force_N == 5.0
    assert v["old"].controller.q_start == "estimate"
    assert v["old"].human.arm_mass_kg.mean == 1.5 and v["new"].human.arm_mass_kg.mean == 0.55
    for name, keys in FIXES.items():  # old with just these keys back at the default
        assert _changed(raw[name], raw["old"]) == set(keys), name
        assert _changed(raw[name], base.as_dict()) == set(OLD_READINGS) - set(keys), name
    for name, (key, value) in ALTERNATIVES.items():  # the default with one key changed
        section, leaf = key.split(".")
        assert _changed(raw[name], base.as_dict()) == {key}, name
        assert getattr(getattr(v[name], section), leaf) == value, name
    assert base.controller.q_start == "trial_start"  # the variants copy, never edit


def test_a_sub_section_the_rule_did_not_pass_is_a_config_error_naming_it(base):
    from hapsal.config import ConfigError

    raw = {k: v for k, v in base.as_dict().items() if k != "controller"}
    with pytest.raises(ConfigError, match=r"^--params-json: twin_hri\.controller: not passed "
                       r"by the rule\. Fix: add 'controller'"):
        deviation_variants(hri_config(raw, "--params-json"))


def _trials():
    rows = [  # variant, condition, F_H_AVE (every window), P_AVE, hand-over
        ("old", "C1", 10.0, 4.0, NAN), ("old", "C1", 14.0, 4.0, NAN),
        ("old", "C3_oracle", 9.0, 3.0, 1.0), ("old", "C3_oracle", 9.0, 3.0, 2.0),
        ("old", "C2", 15.0, 5.0, NAN),
        ("new", "C1", 10.0, 5.0, NAN), ("new", "C3_oracle", 6.0, 2.0, 0.5),
    ]
    df = pd.DataFrame(rows, columns=["variant", "condition", "F", "P", "handover_s"])
    out = df[["variant", "condition", "handover_s"]].copy()
    out["target_error_m"] = np.where(df["condition"] == "C3_oracle", 0.02, NAN)
    for w, scale in (("trial_end", 1.0), ("target_reached", 0.5), ("speed", 1.0)):
        for m in ("V_AVE", "F_H_AVE", "P_AVE", "TCT", "t_i", "t_f"):
            src = {"F_H_AVE": df["F"], "P_AVE": df["P"]}.get(m, pd.Series(1.0, df.index))
            # target_reached halves C3_oracle's force only: its reduction changes
            out[f"{m}_{w}"] = np.where((df["condition"] == "C3_oracle") & (m == "F_H_AVE"),
                                       src * scale, src)
    return out


def test_summary_reductions_and_effects_against_old_by_hand():
    t = deviation_summary(_trials()).set_index(["variant", "window"])
    assert list(dict.fromkeys(t.index.get_level_values(0))) == ["old", "new"]
    old, new = t.loc["old", "trial_end"], t.loc["new", "trial_end"]
    # old: C1 F (10 + 14) / 2 = 12, C3_oracle 9 -> 25 %; C2 15 -> -25 %; P 4 vs 3 -> 25 %
    assert old["F_H_AVE_reduction_C3_oracle_vs_C1_pct"] == 25.0
    assert old["F_H_AVE_reduction_C2_vs_C1_pct"] == -25.0
    assert old["P_AVE_reduction_C3_oracle_vs_C1_pct"] == 25.0
    # new: F 10 -> 6 = 40 %, P 5 -> 2 = 60 %; no C2 trials, no C2 reduction
    assert new["F_H_AVE_reduction_C3_oracle_vs_C1_pct"] == 40.0
    assert np.isnan(new["F_H_AVE_reduction_C2_vs_C1_pct"])
    assert new["F_H_AVE_effect_vs_old_pp"] == 15.0 and new["P_AVE_effect_vs_old_pp"] == 35.0
    assert new["F_H_AVE_effect_vs_new_pp"] == 0.0 and old["P_AVE_effect_vs_new_pp"] == -35.0
    # target_reached: C3_oracle F halved -> old 12 vs 4.5 = 62.5 %, new 10 vs 3 = 70 %
    assert t.loc[("old", "target_reached"), "F_H_AVE_reduction_C3_oracle_vs_C1_pct"] == 62.5
    assert t.loc[("new", "target_reached"), "F_H_AVE_effect_vs_old_pp"] == 7.5
    assert old["handover_mean_s"] == 1.5 and old["handover_median_s"] == 1.5
    assert old["target_error_mean_m"] == 0.02 and old["trials"] == 5
    assert old["label"] == VARIANT_LABELS["old"]


@pytest.fixture(scope="module")
def tiny(base):
    raw = copy.deepcopy(base.as_dict())
    raw["validation"]["scenarios"] = {"ES1": raw["validation"]["scenarios"]["ES1"]}
    cfg = hri_config(raw)
    return cfg, deviation_trials(cfg, [("RV01", 3001)], 1, ("C1", "C3_oracle"),
                                 ["old", "fix_floor"])


def test_trials_are_the_pipeline_validation_trials_of_each_variant(tiny):
    cfg, trials = tiny
    # 2 variants x 1 scenario x 2 conditions x 1 repetition, variants in the order asked
    assert trials["variant"].tolist()[::2] == ["old", "fix_floor"] and len(trials) == 4
    assert trials.groupby("variant")["condition"].apply(sorted).tolist() == [
        ["C1", "C3_oracle"]] * 2
    c1 = trials[trials["condition"] == "C1"]
    assert c1["handover_s"].isna().all() and c1["target_error_m"].isna().all()
    oracle = trials[trials["condition"] == "C3_oracle"]
    assert (oracle["handover_s"] > 0).all() and (oracle["target_error_m"] >= 0).all()
    # each variant's trial is the validation plan's own: same plan index, same seed
    var = deviation_variants(cfg)["fix_floor"]
    i, (trial, sc, cond) = next((i, p) for i, p in enumerate(validation_plan(var))
                                if p[2] == "C3_oracle")
    sim = simulate_validation_trial(var, draw_subject(var, 3001), sc, cond, trial, "RV01",
                                    trial_seed(3001, i))
    row = oracle[oracle["variant"] == "fix_floor"].iloc[0]
    assert row["handover_s"] == sim.meta["events"]["robot_proactive_s"][0]


def test_the_force_floor_delays_the_first_estimate(tiny):
    # the 5-N floor keeps the first samples of a small, rising force out of the buffer
    _, trials = tiny
    oracle = trials[trials["condition"] == "C3_oracle"].set_index("variant")
    assert oracle.loc["fix_floor", "handover_s"] < oracle.loc["old", "handover_s"]


def test_unknown_variant_is_an_error_naming_the_choices(base):
    with pytest.raises(ValueError, match="unknown variant.*fix_flor.*use any of old"):
        deviation_trials(base, [("RV01", 3001)], 1, ("C1",), ["fix_flor"])
