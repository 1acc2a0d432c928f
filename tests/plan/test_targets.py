"""Tests of ``hapsal.plan.targets`` (src/hapsal/plan/targets.py), by behaviour."""

from __future__ import annotations

import re
from pathlib import Path

import yaml
from plan.test_study import PHRI, TWO_DYADS, plan_of, tiny_config

from hapsal.plan.targets import (
    all_targets,
    declared_outputs,
    factor_names,
    fig,
    glance_inputs,
    paper_comparison_inputs,
    role_args,
)

ROOT = Path(__file__).resolve().parents[2]
CH2 = ["results/tables/segmentation_agreement_hhi.csv",
       "results/tables/segmentation_readings_hhi.csv",  # simulated dyads: the twin's truth
       "results/tables/segmentation_by_resolution_hhi.csv",  # ... and its conflict endings
       "results/tables/twin_trials_hhi.csv",
       "results/tables/classification_hhi.csv",
       *fig("fig2_7_force_sets"), *fig("fig2_13_selected_subsets"),
       *fig("fig2_5_wrench_patterns"), "results/tables/repeated_splits_summary_hhi.csv",
       "results/tables/rate_sensitivity_hhi.csv", *fig("fig2_repeated_splits"),
       *fig("fig2_rate_sensitivity"), "results/tables/label_ablation_hhi.csv"]
REPORT = ["results/paper_comparison.md", "results/at_a_glance.md", "results/MANIFEST.tsv",
          "results/provenance/config_used.yaml"]


def test_two_dyads_give_exactly_these_targets(tmp_path):
    plan = plan_of(tmp_path, TWO_DYADS)
    torque = ["results/hhi/torque/S01", "results/hhi/torque/S02"]  # per-subject folders
    assert all_targets(plan) == torque + CH2 + REPORT
    assert all_targets(plan, report=False) == torque + CH2


def test_phri_subjects_add_the_chapter3_targets(tmp_path):
    plan = plan_of(tmp_path, TWO_DYADS + PHRI)
    ch3 = ["results/tables/segmentation_agreement_hri.csv", "results/hri/compare/ci.csv",
           "results/tables/anova_hri.csv", "results/tables/online_quality_hri.csv",
           "results/tables/handover_sensitivity_hri.csv", *fig("fig3_7_confusion")]
    assert all_targets(plan, report=False)[-len(ch3):] == ch3
    # the deviations table (rule deviations_hri) is outside `all`: the budget, docs/speed.md
    assert "results/tables/deviations_hri.csv" not in all_targets(plan)


def test_stages_switch_chapters_off(tmp_path):
    cfg = tiny_config()
    cfg["stages"] = {"chapter2": False, "report": False}
    plan = plan_of(tmp_path, TWO_DYADS, cfg)
    assert all_targets(plan) == ["results/hhi/torque/S01", "results/hhi/torque/S02"]


def test_paper_comparison_roles_follow_the_chapters(tmp_path):
    files = yaml.safe_load((ROOT / "workflow/paper_comparison_inputs.yaml").read_text())
    hhi_only = paper_comparison_inputs(plan_of(tmp_path, TWO_DYADS), files)
    assert "classification_hhi" in hhi_only and "repeated_splits_claims_hhi" in hhi_only
    # simulated dyads: the agreement per conflict resolution and the twin's trial endings
    assert {"segmentation_by_resolution_hhi", "twin_trials_hhi"} <= set(hhi_only)
    assert not any(r.endswith("_hri") for r in hhi_only)
    both = paper_comparison_inputs(plan_of(tmp_path, TWO_DYADS + PHRI), files)
    assert {"ci_hri", "tukey_hri", "online_quality_hri"} <= set(both)
    assert all(both[r] == files[r] for r in both)
    # the targets outside `all` are read only when a run left them
    assert "deviations_hri" not in both
    assert "rate_sensitivity_hri" not in both and "dataset_prov_hri" in both
    ran = paper_comparison_inputs(plan_of(tmp_path, TWO_DYADS + PHRI), files,
                                  deviations_run=True, hri_rate_run=True)
    assert set(ran) - set(both) == {"deviations_hri", "rate_sensitivity_hri"}
    assert "deviations_hri" not in paper_comparison_inputs(plan_of(tmp_path, TWO_DYADS), files,
                                                           deviations_run=True)


def test_glance_inputs_take_the_reference_and_the_provenance(tmp_path):
    files = yaml.safe_load((ROOT / "workflow/glance_inputs.yaml").read_text())
    got = glance_inputs(plan_of(tmp_path, PHRI), files, "ref.yaml")
    assert got["reference"] == "ref.yaml" and got["provenance"] == files["provenance"]
    cfg = tiny_config()
    cfg["stages"] = {"chapter2": False}
    got = glance_inputs(plan_of(tmp_path, PHRI, cfg), files, "ref.yaml")
    assert got["provenance"] == "results/hri/compare/ci.csv.prov.json"  # no Chapter 2
    assert "classification_hhi" not in got and "tukey_hri" in got


def test_role_args():
    assert role_args({"a": "x.csv", "reference": "r.yaml"}, "reference") == "--input a=x.csv"
    assert role_args({}) == ""


def test_declared_outputs_share_one_regex_per_folder():
    names = ["a\\.csv", "a\\.md", "b\\.csv", "b\\.md"]
    assert factor_names(names) == "(?:a|b)(?:\\.csv|\\.md)"
    assert factor_names(["a\\.csv", "b\\.md"]) == "(?:a\\.csv|b\\.md)"
    table = declared_outputs([("r", ["results/t/a\\.csv$", "results/t/b\\.csv$"]),
                              ("s", ["results/u/x\\.md$"])])
    assert table == [["results/t/(?:a|b)(?:\\.csv)$", "r"], ["results/u/x\\.md$", "s"]]
    assert re.fullmatch(table[0][0], "results/t/b.csv")


def test_a_directory_output_declares_every_file_below_it():
    table = declared_outputs([("r", ["results/t/a\\.csv$"])],
                             [("torque", ["results/hhi/torque/(?P<subject>S01|S02)$"])])
    assert table[0] == ["results/hhi/torque/(?P<subject>S01|S02)/.+$", "torque"]
    rule_of = [next((rule for rx, rule in table if re.fullmatch(rx, f)), None) for f in (
        "results/hhi/torque/S01/T01.parquet", "results/hhi/torque/S02/T12.parquet.prov.json",
        "results/hhi/torque/S03/T01.parquet", "results/hhi/torque/S01", "results/t/a.csv")]
    assert rule_of == ["torque", "torque", None, None, "r"]
