"""The paper comparison knows roles, not a results layout (hapsal.report.comparison.INPUTS);
the workflow's layout is workflow/paper_comparison_inputs.yaml."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
import yaml

from hapsal.classification import claims
from hapsal.cli import main
from hapsal.report.comparison import (
    INPUTS,
    analysis_choice,
    analysis_readings_lines,
    hri_section,
    inputs_from_layout,
    metric_window_lines,
    paper_comparison,
    statement_holds,
)

ROOT = Path(__file__).resolve().parents[2]
LAYOUT = yaml.safe_load((ROOT / "workflow/paper_comparison_inputs.yaml").read_text())


def test_workflow_layout_places_every_role_once_under_results() -> None:
    assert list(LAYOUT) == list(INPUTS)  # same roles, same order
    assert all(p.startswith("results/") for p in LAYOUT.values())
    assert len(set(LAYOUT.values())) == len(LAYOUT)


def test_inputs_roles_carry_descriptions_not_paths() -> None:
    assert all(isinstance(v, str) and "results/" not in v and not v.endswith((".csv", ".json"))
               for v in INPUTS.values())


def test_inputs_from_layout_takes_the_files_present(tmp_path: Path) -> None:
    (tmp_path / "tables").mkdir()
    (tmp_path / "tables/loso_hhi.csv").write_text("x\n")
    layout = {"loso_hhi": "results/tables/loso_hhi.csv", "ci_hri": "results/hri/compare/ci.csv"}
    assert inputs_from_layout(tmp_path, layout) == {"loso_hhi": tmp_path / "tables/loso_hhi.csv"}


def test_inputs_from_layout_rejects_an_unknown_role(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="role tukey: unknown. Fix: use one of"):
        inputs_from_layout(tmp_path, {"tukey": "results/tables/tukey_hri.csv"})



def test_both_window_readings_give_their_own_reductions():
    rows = []
    # trial_end F_H_AVE: C1 10, C2 8, C3 6; target_reached: C1 12, C2 6, C3 9
    for cond, fe, fr in (("C1", 10.0, 12.0), ("C2", 8.0, 6.0), ("C3", 6.0, 9.0)):
        row = {"condition": cond}
        for m in ("P_AVE", "V_AVE", "TCT"):
            row[f"{m}_trial_end"] = row[f"{m}_target_reached"] = 1.0
        row["F_H_AVE_trial_end"], row["F_H_AVE_target_reached"] = fe, fr
        rows.append(row)
    lines = metric_window_lines(pd.DataFrame(rows),
                                {"reductions_pct": {"F_H_AVE": {"C3_vs_C1": 42.65}}})
    te = next(x for x in lines if x.startswith("| trial_end | F_H_AVE |"))
    tr = next(x for x in lines if x.startswith("| target_reached | F_H_AVE |"))
    # C3 vs C1, C3 vs C2, C2 vs C1: 100 (B - A) / B
    assert te == "| trial_end | F_H_AVE | 10 | 8 | 6 | 40.00 | 25.00 | 20.00 | 42.65 |"
    assert tr == "| target_reached | F_H_AVE | 12 | 6 | 9 | 25.00 | -50.00 | 50.00 | 42.65 |"
    assert any(x.startswith("| trial_end | TCT | 1 | 1 | 1 | 0.00 |") for x in lines)


def test_table_left_out_without_the_reading_columns():
    lines = metric_window_lines(pd.DataFrame({"condition": ["C1"], "F_H_AVE": [1.0]}), {})
    assert not any(x.startswith("| trial_end") for x in lines)
    assert "ending time of the trial" in lines[1]


def _readings_table() -> pd.DataFrame:
    """ES1 only, 4 subjects x C1-C3 x 2 repetitions. Subject offsets (-0.3..0.3) and
    repetitions (+-0.05) cancel in every condition mean. V_AVE and TCT equal in every
    condition (the 6 ES1 'ns' statements hold), P_AVE C1 10 > C2 = C3 = 5 (2 hold), xy
    F_H_AVE C1 10, C2 4, C3 7 (the 3 ES1 force statements hold: 11 of 30 in all), xyz
    F_H_AVE 20 everywhere (the 3 force statements fail: 8 of 30)."""
    rows = []
    for s, d in zip(("S1", "S2", "S3", "S4"), (-0.3, -0.1, 0.1, 0.3), strict=True):
        for cond, f, p in (("C1", 10.0, 10.0), ("C2", 4.0, 5.0), ("C3", 7.0, 5.0)):
            for e in (0.05, -0.05):
                rows.append({"subject": s, "scenario": "ES1", "condition": cond,
                             "V_AVE": 0.1 + d / 10 + e / 10, "TCT": 5.0 + d + e,
                             "F_H_AVE": f + d + e, "F_H_AVE_xyz": 20.0 + d + e,
                             "P_AVE": p + d + e})
    return pd.DataFrame(rows)


def test_each_analysis_reading_gives_its_reductions_and_statements():
    lines = analysis_readings_lines(_readings_table(), 0.05)
    rows = [x for x in lines if x.startswith("| ") and not x.startswith("| reading")]
    # C3 vs C1 = 100 (10 - 7) / 10, C3 vs C2 = 100 (4 - 7) / 4
    assert rows == [
        "| default: \\|F_H\\| in the xy plane, subject means | 30.00 | -75.00 | 11 of 30 |",
        "| \\|F_H\\| over x, y, z (`F_H_AVE_xyz`) | 0.00 | 0.00 | 8 of 30 |",
        "| trials as the unit (no subject means) | 30.00 | -75.00 | 11 of 30 |",
    ]
    # without the xyz column (a task-metrics table of an earlier run) there is no section
    assert analysis_readings_lines(_readings_table().drop(columns="F_H_AVE_xyz"), 0.05) == []


def _handover_table() -> pd.DataFrame:
    rows = []
    for cond in ("C3_oracle", "C3"):
        for t, f, p in ((0.8, 30.0, 35.0), (0.3, 40.0, 45.0)):  # unsorted on purpose
            rows.append({"condition": cond, "handover": "forced", "forced_handover_s": t,
                         "trials": 12, "handover_median_s": t, "handover_q25_s": t,
                         "handover_q75_s": t, "F_H_AVE_reduction_vs_C1_pct": f,
                         "P_AVE_reduction_vs_C1_pct": p})
        rows.insert(len(rows) - 2, {"condition": cond, "handover": "measured",
                                    "forced_handover_s": float("nan"), "trials": 6,
                                    "handover_median_s": 1.05, "handover_q25_s": 0.9,
                                    "handover_q75_s": 1.234, "F_H_AVE_reduction_vs_C1_pct": 20.0,
                                    "P_AVE_reduction_vs_C1_pct": -5.5})
    return pd.DataFrame(rows)


def test_handover_sensitivity_rows_are_forced_times_ascending_then_measured(tmp_path):
    from hapsal.report.comparison import handover_sensitivity_lines

    path = tmp_path / "hs.csv"
    _handover_table().to_csv(path, index=False)
    lines = handover_sensitivity_lines({"handover_sensitivity_hri": path})
    rows = [x for x in lines if x.startswith("| C3")]
    assert rows == [
        "| C3 | forced | 12 | 0.30 (forced) | 40.00 | 45.00 |",
        "| C3 | forced | 12 | 0.80 (forced) | 30.00 | 35.00 |",
        "| C3 | measured | 6 | 1.05 [0.90, 1.23] | 20.00 | -5.50 |",
        "| C3_oracle | forced | 12 | 0.30 (forced) | 40.00 | 45.00 |",
        "| C3_oracle | forced | 12 | 0.80 (forced) | 30.00 | 35.00 |",
        "| C3_oracle | measured | 6 | 1.05 [0.90, 1.23] | 20.00 | -5.50 |",
    ]
    assert handover_sensitivity_lines({}) == []  # optional role: no section without it


def test_cohort_report_counts_holds_and_ranges_reductions():
    from hapsal.hri.cohorts import summarise_cohorts
    from hapsal.report.comparison import cohort_redraws_report

    per = pd.DataFrame([
        {"cohort": r, "kind": "statement", "metric": "V_AVE", "scenario": "ES1", "A": "C3",
         "B": "C1", "relation": ">", "holds": h, "value": float("nan")}
        for r, h in ((1, True), (2, False), (3, True))
    ] + [
        {"cohort": r, "kind": "statement", "metric": "TCT", "scenario": "ES2", "A": "C3",
         "B": "C2", "relation": "ns", "holds": True, "value": float("nan")}
        for r in (1, 2, 3)
    ] + [
        {"cohort": r, "kind": "reduction", "metric": "F_H_AVE", "scenario": "all", "A": "C3",
         "B": "C1", "relation": "", "holds": None, "value": v}
        for r, v in ((1, 30.0), (2, 36.0), (3, 42.0))
    ])
    text = cohort_redraws_report(summarise_cohorts(per))
    assert "R = 3 times" in text
    assert "| V_AVE | ES1 | C3 vs C1: higher | 2 of 3 |" in text
    assert "| TCT | ES2 | C3 vs C2: not significant | 3 of 3 |" in text
    assert "1 of 2 statements hold in every cohort." in text
    assert "| F_H_AVE | C3 vs C1 | 36.00 | 30.00 | 42.00 |" in text


def test_without_a_cohort_run_the_comparison_says_none_exists_and_adds_no_column(tmp_path):
    from hapsal.report.comparison import COHORT_REPORT

    res = _hri_results(tmp_path)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hri"]
    text = "\n".join(hri_section(ref, inputs_from_results(res), alpha=0.05))
    assert COHORT_REPORT == "results/cohort_redraws_hri.md"
    assert "no `snakemake cohort_redraws_hri` run yet" in text
    assert "| F_H_AVE | ES2 | C3 vs C1: lower | -5, 0.03 | holds |\n" in text + "\n"
    assert "re-drawn cohorts |" not in text


def test_a_cohort_run_adds_holds_in_x_of_R_and_the_reductions_range(tmp_path):
    """The summary of a `snakemake cohort_redraws_hri` run (3 cohorts) beside the default
    cohort's verdicts: 2 of 3 for the one testable statement, 36.00 [30.00, 42.00] for the
    F_H_AVE reduction C3 vs C1 (the cohorts' 30, 36, 42 %), '—' where the run has no row."""
    from hapsal.hri.cohorts import summarise_cohorts

    res = _hri_results(tmp_path)
    per = pd.DataFrame([
        {"cohort": r, "kind": "statement", "metric": "F_H_AVE", "scenario": "ES2", "A": "C3",
         "B": "C1", "relation": "<", "holds": h, "value": float("nan")}
        for r, h in ((1, True), (2, False), (3, True))
    ] + [
        {"cohort": r, "kind": "reduction", "metric": "F_H_AVE", "scenario": "all", "A": "C3",
         "B": "C1", "relation": "", "holds": None, "value": v}
        for r, v in ((1, 30.0), (2, 36.0), (3, 42.0))
    ])
    summarise_cohorts(per).to_csv(res / "tables/cohort_redraws_hri_summary.csv", index=False)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hri"]
    inputs = inputs_from_results(res)
    assert "cohort_redraws_summary_hri" in inputs
    text = "\n".join(hri_section(ref, inputs, alpha=0.05))
    assert "| F_H_AVE | ES2 | C3 vs C1: lower | -5, 0.03 | holds | 2 of 3 |" in text
    paper = ref["reductions_pct"]["F_H_AVE"]["C3_vs_C1"]
    # ours: C1 10 N, C3 5 N -> 100 (10 - 5) / 10 = 50 %
    assert f"| F_H_AVE | C1 | {paper:.2f} | 50.00 | 36.00 [30.00, 42.00] |" in text
    assert "| F_H_AVE | C2 |" in text and text.count(" — |") >= 1  # C3 vs C2: not in the run
    assert "drawn R = 3 times with new subject seeds" in text


# ------------------------------------------------------------------------------------------
# Config keys that used to be validated but ignored now change what the pipeline does
# (issue 14): ``statistics.alpha`` decides significance in the paper comparison and sets the
# Tukey intervals, ``classification.bootstrap.level`` sets the bootstrap intervals, and
# ``figures.forward_marks`` picks the summary rows. Hand-made tables, values worked by hand.

def inputs_from_results(results):
    """Role -> file of a results folder laid out as the workflow writes it."""
    return inputs_from_layout(results, LAYOUT)


def _hri_results(tmp: Path) -> Path:
    """Smallest results tree hri_section reads: one Tukey pair (F_H_AVE, ES2, C3 vs C1, p =
    0.03), its ANOVA (p = 0.03) and an RM-ANOVA of p = 0.2 for the same cell."""
    (tmp / "hri/compare").mkdir(parents=True)
    (tmp / "hri/classification/WPB_rf").mkdir(parents=True)
    (tmp / "tables").mkdir()
    pd.DataFrame([{"run": "WPB_rf", "accuracy": 0.9, "accuracy_low": 0.8, "accuracy_high": 0.95,
                   "ber": 0.1, "ber_low": 0.05, "ber_high": 0.2, "level": 0.95}]).to_csv(
        tmp / "hri/compare/ci.csv", index=False)
    (tmp / "hri/classification/WPB_rf/metrics.json").write_text(
        json.dumps({"accuracy": 0.9, "ber": 0.1}))
    pd.DataFrame({"subject": ["a", "a", "a"], "scenario": ["ES2"] * 3,
                  "condition": ["C1", "C2", "C3"], "F_H_AVE": [10.0, 8.0, 5.0],
                  "P_AVE": [1.0, 1.0, 1.0]}).to_csv(tmp / "tables/task_metrics_hri.csv",
                                                      index=False)
    pd.DataFrame([{"scenario": "ES2", "metric": "F_H_AVE", "A": "C1", "B": "C3",
                   "diff": 5.0, "p_tukey": 0.03}]).to_csv(tmp / "tables/tukey_hri.csv",
                                                          index=False)
    pd.DataFrame([{"scenario": "ES2", "metric": "F_H_AVE", "p_unc": 0.03}]).to_csv(
        tmp / "tables/anova_hri.csv", index=False)
    pd.DataFrame([{"scenario": "ES2", "metric": "F_H_AVE", "p_unc": 0.01,
                   "p_GG_corr": 0.2}]).to_csv(tmp / "tables/rm_anova_hri.csv", index=False)
    return tmp


@pytest.mark.parametrize(("p", "alpha", "rel", "holds"), [
    (0.03, 0.05, "<", True),     # significant and C3 < C1
    (0.03, 0.01, "<", False),    # the same p is no longer significant at 1 %
    (0.03, 0.05, "ns", False),
    (0.03, 0.01, "ns", True),
    (0.03, 0.05, ">", False),    # significant, but the sign says lower, not higher
])
def test_statement_verdict_follows_alpha(p, alpha, rel, holds):
    assert statement_holds(-2.0, p, rel, alpha) is holds


def test_alpha_changes_the_chapter3_verdicts(tmp_path):
    res = _hri_results(tmp_path)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hri"]
    at5 = "\n".join(hri_section(ref, inputs_from_results(res), alpha=0.05))
    at1 = "\n".join(hri_section(ref, inputs_from_results(res), alpha=0.01))
    # Tukey gives A=C1, B=C3, diff 5: C3 - C1 = -5 with p 0.03 -> "C3 vs C1: lower" holds
    # at 5 %, not at 1 %; all other statements have no row (not testable).
    assert "| F_H_AVE | ES2 | C3 vs C1: lower | -5, 0.03 | holds |" in at5
    assert "| F_H_AVE | ES2 | C3 vs C1: lower | -5, 0.03 | does not hold |" in at1
    assert "1 of 30 statements hold" in at5 and "0 of 30 statements hold" in at1
    assert "p < 0.05):" in at5 and "p < 0.01):" in at1


def test_alpha_changes_the_anova_agreement(tmp_path):
    tables = inputs_from_results(_hri_results(tmp_path))
    # one-way p 0.03 vs RM p_GG 0.2: significant vs not at 5 %; both not at 1 %.
    assert "agrees in 0 of 1 scenario × metric cells; it differs in: ES2/F_H_AVE." in \
        analysis_choice(tables, 0.05)[-1]
    assert "Significance at p < 0.01 agrees in 1 of 1 scenario × metric cells." in \
        analysis_choice(tables, 0.01)[-1]


def test_comparison_labels_the_intervals_with_their_level(tmp_path):
    from hapsal.report.comparison import paper_comparison

    res = _hri_results(tmp_path)
    ci = pd.read_csv(res / "hri/compare/ci.csv").assign(level=0.9)
    ci.to_csv(res / "hri/compare/ci.csv", index=False)
    text = paper_comparison(ROOT / "config/paper_reference.yaml", inputs_from_results(res),
                            alpha=0.05)
    assert "CIs are 90% subject-clustered bootstrap intervals" in text
    assert ("| run | paper acc. (%) | ours acc. (%) | 90% CI | paper BER | ours BER "
            "| 90% CI |") in text
    assert "| WH/CD/CP RF, WPB, 24/8 split | " in text and "[80.00, 95.00]" in text
    assert "95%" not in text



# ------------------------------------------------------------------------------------------
# Stages read exactly the files they are given (issue 14): the paper comparison by role,
# the Chapter 3 figure and the online-quality table with their ground truth on the command
# line. A file lying where the workflow would put it, but not given, is not read.

REF = ROOT / "config/paper_reference.yaml"


LINE = "| F_H_AVE | ES2 | C3 vs C1: lower |"


def _tukey(path: Path, p: float) -> Path:
    pd.DataFrame([{"scenario": "ES2", "metric": "F_H_AVE", "A": "C1", "B": "C3",
                   "diff": 5.0, "p_tukey": p}]).to_csv(path, index=False)
    return path


def test_comparison_reads_the_given_file_not_the_one_in_the_results_folder(tmp_path):
    res = _hri_results(tmp_path / "results")
    _tukey(res / "tables/tukey_hri.csv", 0.5)  # where the workflow puts it: p = 0.5
    mine = _tukey(tmp_path / "my_tukey.csv", 0.03)  # the reviewer's file: p = 0.03
    # a file no role was given for: reading it would fail (not a table of online quality)
    (res / "tables/online_quality_hri.csv").write_text("not,the\ntable,\n")
    inputs = {k: v for k, v in inputs_from_results(res).items() if k != "online_quality_hri"}
    text = paper_comparison(REF, {**inputs, "tukey_hri": mine}, alpha=0.05)
    assert f"{LINE} -5, 0.03 | holds |" in text
    assert "Online classification in the loop" not in text
    # the same folder with its own Tukey table: p = 0.5, the statement does not hold
    text = paper_comparison(REF, {**inputs}, alpha=0.05)
    assert f"{LINE} -5, 0.5 | does not hold |" in text
    assert "## Chapter 2" not in text  # no classification_hhi given: no Chapter 2


def test_comparison_cli_by_role_and_by_results_folder(tmp_path):
    res = _hri_results(tmp_path / "results")
    mine = _tukey(tmp_path / "my_tukey.csv", 0.03)
    roles = ["--input", *[f"{k}={v}" for k, v in inputs_from_results(res).items()
                          if k != "tukey_hri"], f"tukey_hri={mine}"]
    main(["paper-comparison", "--reference", str(REF), *roles, "--alpha", "0.05",
          "--out", str(tmp_path / "by_role.md")])
    # by hand: the whole folder, one role pointed elsewhere (--input wins; flags repeat)
    main(["paper-comparison", "--reference", str(REF), "--results", str(res),
          "--layout", str(ROOT / "workflow/paper_comparison_inputs.yaml"),
          "--input", f"tukey_hri={mine}", "--input", f"ci_hri={res / 'hri/compare/ci.csv'}",
          "--alpha", "0.05", "--out", str(tmp_path / "by_hand.md")])
    a, b = ((tmp_path / n).read_text() for n in ("by_role.md", "by_hand.md"))
    assert a == b and f"{LINE} -5, 0.03 | holds |" in a


def test_comparison_names_a_needed_role_that_was_not_given(tmp_path):
    res = _hri_results(tmp_path)
    inputs = inputs_from_results(res)
    del inputs["metrics_hri"]
    with pytest.raises(ValueError, match=r"^paper-comparison: input metrics_hri \(.*\) is needed "
                                         r"but was not given\. Fix: pass --input metrics_hri="
                                         r"<that file>\.$"):
        paper_comparison(REF, inputs, alpha=0.05)


# ------------------------------------------------------- Chapter 2: claims over twin variants
SETS = ("FSB", "FPB", "TSB", "TPB", "WSB", "WPB")


def _hhi_inputs(tmp: Path) -> dict[str, Path]:
    """Minimal Chapter 2 tables: accuracies rising FSB < ... < WPB, every McNemar p 0.001,
    HT<->HR confusion FSB 0.30, FPB 0.25, WPB 0.05, L1O 2 points below WPB, torque top 4."""
    acc = dict(zip(SETS, (50.0, 60.0, 40.0, 70.0, 65.0, 90.0), strict=True))
    files = {
        "classification_hhi": pd.DataFrame({"run": [f"{s}_rf" for s in SETS],
                                            "accuracy_pct": list(acc.values()), "ber": 0.2}),
        "loso_hhi": pd.DataFrame({"run": ["L1O_mean"], "accuracy_pct": [88.0],
                                  "accuracy_pct_sd": [3.0], "ber": [0.1], "ber_sd": [0.02]}),
        "mdi_ranking_hhi": pd.DataFrame({"rank": [1, 2, 3, 4, 5], "feature": [
            "M_ES_tau_y", "M_ES_tau_x", "M_EE_tau_y", "M_TE_tau_x", "M_EE_F"]}),
        "mcnemar_hhi": pd.DataFrame([{"a": f"{a}_rf", "b": f"{b}_rf", "pvalue": 0.001}
                                     for pairs in claims.PAIRS.values() for a, b in pairs]),
    }
    for s, c in (("FSB", 0.30), ("FPB", 0.25), ("WPB", 0.05)):
        m = pd.DataFrame(0.0, index=["HT", "CT", "HR", "CR"], columns=["HT", "CT", "HR", "CR"])
        m.loc["HT", "HR"] = m.loc["HR", "HT"] = c
        files[f"confusion_{s}_hhi"] = m.rename_axis("true").reset_index()
    out = {}
    for role, df in files.items():
        out[role] = tmp / f"{role}.csv"
        df.to_csv(out[role], index=False)
    return out


#: claims summary of a hand-made twin sensitivity run (claim_fractions' layout), M = 4
VARIANT_CLAIMS = [
    ("plane > space", "FPB > FSB", 3), ("plane > space", "TPB > TSB", 4),
    ("plane > space", "WPB > WSB", 2), ("plane > space", "all pairs", 2),
    ("wrench > single modality", "WSB > FSB", 4), ("wrench > single modality", "WSB > TSB", 4),
    ("wrench > single modality", "WPB > FPB", 4), ("wrench > single modality", "WPB > TPB", 4),
    ("wrench > single modality", "all pairs", 4),
    ("force-only sets confuse HT and HR", "FSB vs WPB HT<->HR confusion", 1),
    ("force-only sets confuse HT and HR", "FPB vs WPB HT<->HR confusion", 0),
    ("force-only sets confuse HT and HR", ">= 10% and >= 2 x WPB (both sets)", 0),
    ("L1O is close to the trial split (WPB)", "L1O within 5 points of the split's WPB", 3),
    ("Top four MDI features are torque features", "WPB forest of the split", 1),
]


def _claim_rows(lines: list[str]) -> dict[str, list[str]]:
    start = lines.index("## Chapter 2: qualitative claims")
    rows = [x for x in lines[start:] if x.startswith("| ") and not x.startswith("| claim")]
    return {r.split(" | ")[0][2:]: [c.strip() for c in r.strip("|").split(" | ")[1:]]
            for r in rows[:5]}


def test_claims_table_gains_the_twin_variant_verdicts_of_the_sensitivity_summary(tmp_path):
    from hapsal.report.comparison import hhi_section

    inputs = _hhi_inputs(tmp_path)
    sens = tmp_path / "claims.csv"
    pd.DataFrame([{"claim": c, "criterion": k, "holds_in": h, "m": 4, "fraction": h / 4}
                  for c, k, h in VARIANT_CLAIMS]).to_csv(sens, index=False)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hhi"]
    lines = hhi_section(ref, {**inputs, "twin_sensitivity_claims_hhi": sens}, 0.05)
    head = lines.index("## Chapter 2: qualitative claims")
    assert lines[head + 4] == ("| claim | default split | evidence | repeated splits | "
                               "twin variants |")
    assert "4 variants of the pHHI twin" in lines[head + 2]
    rows = _claim_rows(lines)
    # the default-split verdicts of the hand-made tables, then the variants' counts
    assert rows["Plane-based beats space-based (FPB>FSB, TPB>TSB, WPB>WSB)"][0] == "holds"
    assert rows["Plane-based beats space-based (FPB>FSB, TPB>TSB, WPB>WSB)"][-1] == (
        "holds in 2 of 4 variants (FPB > FSB: 3, TPB > TSB: 4, WPB > WSB: 2)")
    assert rows["Wrench beats force-only and torque-only (WSB>FSB,TSB; WPB>FPB,TPB)"][-1] == (
        "holds in 4 of 4 variants (WSB > FSB: 4, WSB > TSB: 4, WPB > FPB: 4, WPB > TPB: 4)")
    assert rows["Force-only sets confuse HT and HR"][:1] == ["holds"]  # 30%, 25% vs WPB 5%
    assert rows["Force-only sets confuse HT and HR"][-1] == (
        "holds in 0 of 4 variants (FSB vs WPB HT<->HR confusion: 1, FPB vs WPB HT<->HR "
        "confusion: 0)")
    assert rows["L1O is close to the trial split (WPB)"][-1] == "holds in 3 of 4 variants"
    assert rows["Top four MDI features are torque features"] == [
        "holds", "our top four: M_ES_tau_y, M_ES_tau_x, M_EE_tau_y, M_TE_tau_x; paper: "
        "M_ES_tau_y, M_ES_tau_x, M_EE_tau_y, M_TE_tau_x", "—", "holds in 1 of 4 variants"]
    assert not any("No `twin_sensitivity` run" in x for x in lines)


def test_without_a_sensitivity_summary_the_claims_table_says_no_run_exists(tmp_path):
    from hapsal.report.comparison import NO_SENSITIVITY_RUN, hhi_section

    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hhi"]
    lines = hhi_section(ref, _hhi_inputs(tmp_path), 0.05)
    head = lines.index("## Chapter 2: qualitative claims")
    assert lines[head + 4] == "| claim | default split | evidence | repeated splits |"
    assert all(len(r) == 3 for r in _claim_rows(lines).values())  # no fourth verdict
    assert NO_SENSITIVITY_RUN in lines
    assert NO_SENSITIVITY_RUN.startswith("No `twin_sensitivity` run")


def test_a_sensitivity_summary_without_its_columns_names_file_and_fix(tmp_path):
    from hapsal.report.comparison import hhi_section

    sens = tmp_path / "claims.csv"
    pd.DataFrame({"claim": ["plane > space"], "holds": [True]}).to_csv(sens, index=False)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hhi"]
    with pytest.raises(ValueError, match=r"claims\.csv: columns \['criterion', 'holds_in', "
                       r"'m'\]: missing .*Fix: rebuild it with `snakemake twin_sensitivity`"):
        hhi_section(ref, {**_hhi_inputs(tmp_path), "twin_sensitivity_claims_hhi": sens}, 0.05)


def test_segmentation_section_counts_the_trials_per_matched_sequence(tmp_path):
    from hapsal.report.comparison import hhi_section

    table = pd.DataFrame({
        "subject": ["S01"] * 4 + ["R01"], "trial": ["T01", "T02", "T03", "T04", "T01"],
        "scenario": ["Sc1", "Sc4", "Sc4", "Sc1", "Sc2"],
        "method": ["auto"] * 4 + ["annotation"],
        "matched_sequence": ["table", "gave_way", "displaced+gave_way", "table", "annotation"],
        "matched_behaviours": ["HR CT", "CR HR CR HT CT", "CR CT HT CT", "HR", ""],
        "missing": [0, 0, 0, 1, 0]})
    path = tmp_path / "matched_sequences.csv"
    table.to_csv(path, index=False)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hhi"]
    lines = hhi_section(ref, {**_hhi_inputs(tmp_path), "matched_sequences_hhi": path}, 0.05)
    head = lines.index("## Chapter 2: sequences matched by the segmentation")
    assert lines[head + 4:head + 10] == [
        "| matched sequence | trials | share (%) | trials per scenario |", "|---|---|---|---|",
        "| table | 2 | 40.0 | Sc1:2 |", "| annotation | 1 | 20.0 | Sc2:1 |",
        "| displaced+gave_way | 1 | 20.0 | Sc4:1 |", "| gave_way | 1 | 20.0 | Sc4:1 |"]
    assert lines[head + 11].startswith("1 of 4 automatically segmented trials leave a "
                                       "Table 2.1 behaviour without an episode.")
    assert "`gave_way`: conflict X of the table" in lines[head + 11]
    # below the agreement section it is a subsection of it; without the role, nothing
    from hapsal.report.comparison import matched_sequence_lines

    sub = matched_sequence_lines({"matched_sequences_hhi": path}, under_agreement=True)
    assert sub[1] == "### Sequences matched by the segmentation"
    assert sub[2:] == lines[head + 1:head + 12]
    assert matched_sequence_lines({}, under_agreement=True) == []


def test_deviations_rows_give_both_windows_the_effect_against_old_and_the_handover(tmp_path):
    from hapsal.report.comparison import deviations_lines

    rows = []
    for variant, label, f, p, c2 in (("old", "earlier readings", 15.0, 33.0, -33.0),
                                     ("fix_q_start", "old + Q_START", 21.5, 40.0, float("nan")),
                                     ("new", "default", 24.0, 41.0, -50.0),
                                     ("alt_ramp_1.0s", "ramp 1 s", 18.0, 40.0, -50.0)):
        for window, shift in (("trial_end", 0.0), ("target_reached", 10.0), ("speed", 0.5)):
            rows.append({"variant": variant, "label": label, "window": window, "trials": 108,
                         "F_H_AVE_reduction_C3_oracle_vs_C1_pct": f + shift,
                         "P_AVE_reduction_C3_oracle_vs_C1_pct": p + shift,
                         "F_H_AVE_reduction_C2_vs_C1_pct": c2 + shift,
                         "F_H_AVE_effect_vs_old_pp": f - 15.0, "P_AVE_effect_vs_old_pp": p - 33.0,
                         "F_H_AVE_effect_vs_new_pp": f - 24.0, "P_AVE_effect_vs_new_pp": p - 41.0,
                         "handover_mean_s": 1.04})
    path = tmp_path / "deviations_hri.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    lines = deviations_lines({"deviations_hri": path})
    assert "| old | earlier readings | 15.00 [25.00] | 33.00 [43.00] | +0.00 / +0.00 | 1.04 " \
           "| -33.00 [-23.00] |" in lines
    assert "| fix_q_start | old + Q_START | 21.50 [31.50] | 40.00 [50.00] | +6.50 / +7.00 | " \
           "1.04 | — |" in lines
    # an alt_* row changes one addition on the default: its effect is against new
    assert "| alt_ramp_1.0s | ramp 1 s | 18.00 [28.00] | 40.00 [50.00] | -6.00 / -1.00 | 1.04 " \
           "| -50.00 [-40.00] |" in lines
    assert any("Trials per variant: 108." in x for x in lines)
    # optional role (rule deviations_hri is outside `all`): without it, how to add it
    missing = deviations_lines({})
    assert len(missing) == 2 and "`snakemake --cores 2 deviations_hri` measures it" in missing[1]
    assert not any(x.startswith("|") for x in missing)


def test_segmentation_readings_rows_give_each_reading_its_recalls_and_kappa(tmp_path):
    from hapsal.report.comparison import segmentation_readings_lines

    rows = [{"reading": r, "configured": r == "grasp", "class": c, "recall": rec,
             "precision": 0.5 if c == "CT" else 0.9, "kappa": k}
            for r, k, recs in (("grasp", 0.79, (0.75, 0.61, 0.82, 0.80)),
                               ("horizontal", 0.80, (0.75, 0.77, 0.83, 0.82)))
            for c, rec in zip(("HT", "CT", "HR", "CR"), recs, strict=True)]
    path = tmp_path / "readings.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    lines = segmentation_readings_lines({"segmentation_readings_hhi": path})
    assert "| grasp | yes | 0.750 | 0.610 | 0.820 | 0.800 | 0.500 | 0.790 |" in lines
    assert "| horizontal | no | 0.750 | 0.770 | 0.830 | 0.820 | 0.500 | 0.800 |" in lines
    assert segmentation_readings_lines({}) == []


def test_segmentation_by_resolution_rows_give_each_group_and_the_capped_count(tmp_path):
    from hapsal.report.comparison import segmentation_by_resolution_lines

    rows = [{"group": g, "trials": n, "class": c, "recall": rec, "kappa": k,
             "share_of_truth": 0.5, "share_of_misses": miss if c == "CT" else 0.2}
            for g, n, k, miss, recs in (("subject_yields", 3, 0.88, 0.1, (0.92, 0.90)),
                                        ("compromise", 1, 0.58, 0.9, (0.29, 0.54)),
                                        ("all", 4, 0.80, 1.0, (0.62, 0.80)))
            for c, rec in zip(("CT", "CR"), recs, strict=True)]
    path = tmp_path / "by_resolution.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    trials = tmp_path / "twin_trials.csv"
    pd.DataFrame({"subject": ["S01"] * 4, "trial": ["T01", "T02", "T03", "T04"],
                  "ended": ["script", "cap", "script", "script"]}).to_csv(trials, index=False)
    lines = segmentation_by_resolution_lines({"segmentation_by_resolution_hhi": path,
                                              "twin_trials_hhi": trials})
    assert "| subject_yields | 3 | 0.920 | 0.900 | 0.880 | 0.500 | 0.100 |" in lines
    assert "| compromise | 1 | 0.290 | 0.540 | 0.580 | 0.500 | 0.900 |" in lines
    assert "| all | 4 | 0.620 | 0.800 | 0.800 | 0.500 | 1.000 |" in lines
    assert lines[-1].startswith("1 of 4 simulated trials ran into the duration cap")
    # without the endings table: no count; without the table: no section
    assert not any("duration cap" in x for x in segmentation_by_resolution_lines(
        {"segmentation_by_resolution_hhi": path})[-2:])
    assert segmentation_by_resolution_lines({}) == []


def test_the_phri_section_states_the_training_rate_beside_the_control_rate(tmp_path):
    res = _hri_results(tmp_path)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hri"]
    prov = res / "hri/dataset.parquet.prov.json"
    prov.write_text(json.dumps({"config": {"rate_hz": 25.0, "source_rate_hz": 125.0}}))
    inputs = inputs_from_results(res)
    assert inputs["dataset_prov_hri"] == prov
    text = "\n".join(hri_section(ref, inputs, alpha=0.05))
    assert "trains and tests on features decimated to 25 Hz and classifies online at the " \
           "125 Hz control rate" in text
    prov.write_text(json.dumps({"config": {"rate_hz": None, "source_rate_hz": 125.0}}))
    text = "\n".join(hri_section(ref, inputs, alpha=0.05))
    assert "trains and tests on every sample of the control rate" in text
    prov.unlink()
    assert "decimated" not in "\n".join(hri_section(ref, inputs_from_results(res), alpha=0.05))


def test_a_phri_rate_run_adds_its_table_to_the_phri_section(tmp_path):
    res = _hri_results(tmp_path)
    ref = yaml.safe_load((ROOT / "config/paper_reference.yaml").read_text())["hri"]
    assert "Training rate of the pHRI forest" not in "\n".join(
        hri_section(ref, inputs_from_results(res), alpha=0.05))  # no hri_rate_125 run
    pd.DataFrame([{"rate_hz": r, "feature_set": "WPB", "n_train": n, "n_test": n // 3,
                   "accuracy_pct": a, "ber": b, "accuracy_pct_low": a - 1,
                   "accuracy_pct_high": a + 1, "ber_low": b - 0.01, "ber_high": b + 0.01}
                  for r, n, a, b in ((25.0, 300, 96.15, 0.045), (125.0, 1500, 96.36, 0.042))]
                 ).to_csv(res / "tables/rate_sensitivity_hri.csv", index=False)
    text = "\n".join(hri_section(ref, inputs_from_results(res), alpha=0.05))
    assert "| 25 | 300 / 100 | 96.15 | [95.15, 97.15] | 0.045 |" in text
    assert "| 125 | 1500 / 500 | 96.36 | [95.36, 97.36] | 0.042 |" in text
