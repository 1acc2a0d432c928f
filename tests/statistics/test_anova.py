"""Tests of ``hapsal.statistics.anova`` (src/hapsal/statistics/anova.py), by behaviour."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.stats import f as f_dist
from scipy.stats import studentized_range
from statistics_data import subject_means, task_table
from statsmodels.stats.anova import AnovaRM

from hapsal.statistics.anova import (
    analyse,
    analyse_csv,
    anova_statsmodels,
    one_way_anova,
    percent_reduction,
    rm_anova,
    tukey,
    tukey_q_crit,
    tukey_statsmodels,
)
from hapsal.statistics.task_performance import subject_cells

# ------------------------------------------------------------------------------------------
# Tests for hapsal.statistics.anova (Section 3.2.2.1.1).

def _hand() -> pd.DataFrame:
    # means 2.5, 3.5, 6.75; grand 4.25; SS_between 39.5, SS_within 5 + 5 + 8.75 = 18.75
    return pd.DataFrame({"cond": np.repeat(["C1", "C2", "C3"], 4),
                         "F_H_AVE": [1, 2, 3, 4, 2, 3, 4, 5, 5, 6, 7, 9.0]})


def _random(seed: int = 3, unbalanced: bool = True) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    sizes = [5, 7, 6, 4] if unbalanced else [6, 6, 6, 6]
    g = np.repeat(["a", "b", "c", "d"], sizes)
    y = rng.normal(0, 1, g.size) + np.repeat([0.0, 0.4, 1.5, -0.3], sizes)
    return pd.DataFrame({"g": g, "y": y})


def _rm_data() -> pd.DataFrame:
    rng = np.random.default_rng(11)
    subj = np.repeat(np.arange(6), 3)
    cond = np.tile(["C1", "C2", "C3"], 6)
    y = rng.normal(0, 1, 18) + np.tile([0.0, 0.8, 0.3], 6) + np.repeat(rng.normal(0, 2, 6), 3)
    return pd.DataFrame({"subject": subj, "cond": cond, "TCT": y})


def test_one_way_anova_hand_values():
    res = one_way_anova(_hand(), "F_H_AVE", "cond").iloc[0]
    assert res["F"] == pytest.approx((39.5 / 2) / (18.75 / 9), rel=1e-12)  # = 9.48
    assert res["F"] == pytest.approx(9.48, rel=1e-12)
    assert (res["ddof1"], res["ddof2"]) == (2, 9)
    assert res["p_unc"] == pytest.approx(f_dist.sf(9.48, 2, 9), rel=1e-10)
    assert res["np2"] == pytest.approx(39.5 / (39.5 + 18.75), rel=1e-12)


def test_tukey_hand_values_and_ci():
    res = tukey(_hand(), "F_H_AVE", "cond").set_index(["A", "B"])
    ms_w = 18.75 / 9
    se = np.sqrt(2 * ms_w / 4)
    q = studentized_range.ppf(0.95, 3, 9)
    r = res.loc[("C1", "C3")]
    assert r["diff"] == pytest.approx(2.5 - 6.75)
    assert r["se"] == pytest.approx(se)
    assert r["p_tukey"] == pytest.approx(studentized_range.sf(4.25 / np.sqrt(ms_w / 4), 3, 9))
    assert r["ci_low"] == pytest.approx(-4.25 - q * np.sqrt(ms_w / 4))
    assert r["ci_high"] == pytest.approx(-4.25 + q * np.sqrt(ms_w / 4))
    # C1-C2 not significant: CI contains 0 and p > 0.05; C1-C3 significant
    assert res.loc[("C1", "C2"), "ci_low"] < 0 < res.loc[("C1", "C2"), "ci_high"]
    assert res.loc[("C1", "C2"), "p_tukey"] > 0.05 and r["p_tukey"] < 0.05 and r["ci_high"] < 0


@pytest.mark.parametrize("unbalanced", [False, True])
def test_pingouin_equals_statsmodels(unbalanced):
    df = _random(unbalanced=unbalanced)
    a, b = one_way_anova(df, "y", "g").iloc[0], anova_statsmodels(df, "y", "g").iloc[0]
    for k in ("F", "p_unc", "ddof1", "ddof2"):
        assert abs(a[k] - b[k]) < 1e-8, k
    tp = tukey(df, "y", "g").set_index(["A", "B"]).sort_index()
    ts = tukey_statsmodels(df, "y", "g").set_index(["A", "B"]).sort_index()
    assert list(tp.index) == list(ts.index) and len(tp) == 6
    for k in ("diff", "p_tukey", "ci_low", "ci_high"):
        np.testing.assert_allclose(tp[k].to_numpy(), ts[k].to_numpy(), rtol=0, atol=1e-8)


def test_rm_anova_against_statsmodels_and_hand():
    df = _rm_data()
    res = rm_anova(df, "TCT", "cond", "subject").iloc[0]
    sm = AnovaRM(df, "TCT", "subject", within=["cond"]).fit().anova_table.iloc[0]
    assert abs(res["F"] - sm["F Value"]) < 1e-8
    assert abs(res["p_unc"] - sm["Pr > F"]) < 1e-8
    assert (res["ddof1"], res["ddof2"]) == (sm["Num DF"], sm["Den DF"])
    # hand: partial eta squared and Greenhouse-Geisser epsilon / corrected p
    y = df.pivot(index="subject", columns="cond", values="TCT").to_numpy()
    n, k = y.shape
    ss_eff = n * ((y.mean(0) - y.mean()) ** 2).sum()
    ss_subj = k * ((y.mean(1) - y.mean()) ** 2).sum()
    ss_err = ((y - y.mean()) ** 2).sum() - ss_eff - ss_subj
    assert res["np2"] == pytest.approx(ss_eff / (ss_eff + ss_err), rel=1e-10)
    c = np.eye(k) - 1.0 / k
    s = c @ np.cov(y, rowvar=False) @ c
    eps = np.trace(s) ** 2 / ((k - 1) * np.trace(s @ s))
    assert res["eps"] == pytest.approx(eps, rel=1e-10)
    assert res["p_GG_corr"] == pytest.approx(
        f_dist.sf(res["F"], eps * (k - 1), eps * (k - 1) * (n - 1)), rel=1e-8)


def test_rm_anova_of_a_dv_equal_at_every_level_is_undefined_not_a_crash():
    df = _rm_data()
    df["TCT"] = df["subject"] * 1.5  # differs between subjects, never within one
    res = rm_anova(df, "TCT", "cond", "subject").iloc[0]
    assert np.isnan(res["F"]) and np.isnan(res["p_unc"]) and np.isnan(res["np2"])
    assert np.isnan(res["p_GG_corr"])
    assert (res["ddof1"], res["ddof2"]) == (2, 10)


def test_rm_anova_unbalanced_error():
    df = _rm_data()
    df = df[~((df["subject"] == 2) & (df["cond"] == "C3"))]
    with pytest.raises(ValueError, match="subject 2"):
        rm_anova(df, "TCT", "cond", "subject")


def test_analyse_tables():
    df = _rm_data()
    out = analyse(df, "TCT", "cond", within="cond", subject="subject")
    assert set(out) == {"anova", "tukey", "rm_anova"}
    assert len(out["tukey"]) == 3
    assert set(analyse(df, "TCT", "cond")) == {"anova", "tukey"}
    with pytest.raises(ValueError, match="both"):
        analyse(df, "TCT", "cond", within="cond")


def test_analyse_csv_writes_and_errors(tmp_path):
    df = _rm_data()
    p = tmp_path / "metrics.csv"
    df.to_csv(p, index=False)
    paths = analyse_csv(p, "TCT", "cond", "cond", "subject", tmp_path / "out")
    assert sorted(x.name for x in paths.values()) == ["anova.csv", "rm_anova.csv", "tukey.csv"]
    anova = pd.read_csv(tmp_path / "out" / "anova.csv")
    assert anova["F"].iloc[0] == pytest.approx(one_way_anova(df, "TCT", "cond")["F"].iloc[0])
    tk = pd.read_csv(tmp_path / "out" / "tukey.csv")
    assert {"A", "B", "diff", "p_tukey", "ci_low", "ci_high"} <= set(tk.columns)
    # deterministic bytes
    first = (tmp_path / "out" / "tukey.csv").read_bytes()
    analyse_csv(p, "TCT", "cond", "cond", "subject", tmp_path / "out")
    assert (tmp_path / "out" / "tukey.csv").read_bytes() == first
    with pytest.raises(ValueError, match=r"metrics\.csv.*'V_AVE' not found.*TCT"):
        analyse_csv(p, "V_AVE", "cond", out_dir=tmp_path / "o2")
    with pytest.raises(ValueError, match=r"metrics\.csv.*subject column 'subj'"):
        analyse_csv(p, "TCT", "cond", "cond", "subj", tmp_path / "o2")
    with pytest.raises(ValueError, match="not found"):
        analyse_csv(tmp_path / "nope.csv", "TCT", "cond", out_dir=tmp_path / "o2")


def test_missing_values_and_single_group_errors():
    df = _hand()
    df.loc[3, "F_H_AVE"] = np.nan
    with pytest.raises(ValueError, match="missing values"):
        one_way_anova(df, "F_H_AVE", "cond")
    with pytest.raises(ValueError, match="1 level"):
        one_way_anova(_hand().assign(cond="C1"), "F_H_AVE", "cond")


def test_percent_reduction():
    assert percent_reduction(57.35, 100.0) == pytest.approx(42.65)
    assert percent_reduction(12.0, 10.0) == pytest.approx(-20.0)
    with pytest.raises(ValueError):
        percent_reduction(1.0, 0.0)


def test_config_section_matches_schema():
    from pathlib import Path

    import jsonschema
    import yaml

    root = Path(__file__).resolve().parents[2]
    for name in ("statistics", "segmentation"):
        cfg = yaml.safe_load((root / f"config/sections/{name}.yaml").read_text())
        schema = yaml.safe_load((root / f"workflow/schemas/sections/{name}.schema.yaml")
                                .read_text())
        jsonschema.validate(cfg, schema)
        bad = {name: {**cfg[name], "unexpected_key": 1}}
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, schema)
    st = yaml.safe_load((root / "config/sections/statistics.yaml").read_text())["statistics"]
    out = analyse(_hand(), "F_H_AVE", "cond", alpha=st["alpha"], effsize=st["effect_size"])
    assert st["effect_size"] in out["tukey"].columns



# ------------------------------------------------------------------------------------------
# pHRI task statistics on a hand-made task-metric table (Section 3.2.2.1.1).
#
# The unit of analysis is the subject: each subject's two repetitions of a cell are averaged
# before both ANOVAs. The degrees of freedom pin that down (pseudo-replication, i.e. feeding
# the 2 repetitions as independent observations, doubles N and changes ddof2), and F, p are
# checked against a hand computation on the cell means.
#
# The hand-worked table (cell means, F = 183/13, RM F = 61/3) is tests/statistics_data.py.

# ---------------------------------------------------------------- inputs and cross-checks
def _cells() -> pd.DataFrame:
    return subject_cells(task_table(), ["TCT"])


def test_pseudo_replication_would_change_the_degrees_of_freedom():
    """The same table fed trial-wise (no per-subject averaging) gives df (2, 21): the pinned
    (2, 9) above can only come from the subject means."""
    from hapsal.statistics.anova import one_way_anova

    trialwise = one_way_anova(task_table(), "TCT", "condition").iloc[0]
    assert (trialwise["ddof1"], trialwise["ddof2"]) == (2, 21)
    assert trialwise["F"] != pytest.approx(183 / 13, rel=1e-3)


def test_rm_anova_input_errors_name_the_role_and_the_levels():
    from hapsal.statistics.anova import rm_anova

    cell = _cells()
    with pytest.raises(ValueError, match=r"within column 'cond' not found"):
        rm_anova(cell, "TCT", "cond", "subject")
    with pytest.raises(ValueError, match=r"subject column 'subj' not found"):
        rm_anova(cell, "TCT", "condition", "subj")
    with pytest.raises(ValueError, match=r"dv column 'V' not found"):
        rm_anova(cell, "V", "condition", "subject")
    with pytest.raises(ValueError, match=r"column 'TCT' must be numeric"):
        rm_anova(cell.assign(TCT=cell["TCT"].astype(str)), "TCT", "condition", "subject")
    gap = cell[~((cell["subject"] == "S2") & (cell["condition"] == "C3"))]
    with pytest.raises(ValueError, match=r"subject S2 has no observation for level\(s\) \['C3'\]"):
        rm_anova(gap, "TCT", "condition", "subject")


def test_rm_anova_columns_with_and_without_correction():
    from hapsal.statistics.anova import rm_anova

    with_gg = rm_anova(_cells(), "TCT", "condition", "subject", correction=True)
    assert list(with_gg.columns) == ["Source", "ddof1", "ddof2", "F", "p_unc", "p_GG_corr",
                                     "ng2", "np2", "eps"]
    plain = rm_anova(_cells(), "TCT", "condition", "subject", correction=False)
    assert "p_GG_corr" not in plain.columns
    assert plain["F"].iloc[0] == pytest.approx(61 / 3, rel=1e-12)
    assert 0.5 <= with_gg["eps"].iloc[0] <= 1.0  # GG epsilon for k = 3 lies in [1/(k-1), 1]
    assert with_gg["p_GG_corr"].iloc[0] >= with_gg["p_unc"].iloc[0]


def test_statsmodels_cross_checks_on_the_hand_table():
    from hapsal.statistics.anova import anova_statsmodels, tukey, tukey_statsmodels

    cell = _cells()
    a = anova_statsmodels(cell, "TCT", "condition")
    assert list(a.columns) == ["Source", "ddof1", "ddof2", "F", "p_unc"]
    assert a["Source"].iloc[0] == "condition"
    assert (a["ddof1"].iloc[0], a["ddof2"].iloc[0]) == (2.0, 9.0)
    assert a["F"].iloc[0] == pytest.approx(183 / 13, rel=1e-10)
    for alpha in (0.05, 0.01):
        sm = tukey_statsmodels(cell, "TCT", "condition", alpha=alpha)
        pg_ = tukey(cell, "TCT", "condition", alpha=alpha)
        np.testing.assert_allclose(sm["diff"], pg_["diff"], rtol=1e-12)
        np.testing.assert_allclose(sm["ci_low"], pg_["ci_low"], rtol=1e-6)
        np.testing.assert_allclose(sm["ci_high"], pg_["ci_high"], rtol=1e-6)
        np.testing.assert_allclose(sm["p_tukey"], pg_["p_tukey"], atol=1e-4)
    wide = tukey_statsmodels(cell, "TCT", "condition", alpha=0.01)
    narrow = tukey_statsmodels(cell, "TCT", "condition", alpha=0.05)
    assert (wide["ci_high"] - wide["ci_low"] > narrow["ci_high"] - narrow["ci_low"]).all()
    assert list(wide["A"] + wide["B"]) == ["C1C2", "C1C3", "C2C3"]
    for f in (anova_statsmodels, tukey_statsmodels):
        with pytest.raises(ValueError, match=r"input table: between column 'condition' has 1"):
            f(cell[cell["condition"] == "C1"], "TCT", "condition")
        with pytest.raises(ValueError, match=r"column 'TCT' must be numeric"):
            f(cell.assign(TCT="x"), "TCT", "condition")
        with pytest.raises(ValueError, match=r"dv column 'V' not found"):
            f(cell, "V", "condition")
        with pytest.raises(ValueError, match=r"between column 'g' not found"):
            f(cell, "TCT", "g")


def test_analyse_csv_defaults(tmp_path, monkeypatch):
    from hapsal.statistics.anova import analyse_csv

    p = tmp_path / "cells.csv"
    _cells().to_csv(p, index=False)
    monkeypatch.chdir(tmp_path)
    paths = analyse_csv(p, "TCT", "condition")  # out_dir defaults to the working folder
    assert sorted(paths) == ["anova", "tukey"] and (tmp_path / "tukey.csv").exists()
    tk = pd.read_csv(tmp_path / "tukey.csv")
    assert tk["q_crit"].iloc[0] == pytest.approx(studentized_range.ppf(0.95, 3, 9))
    assert "hedges" in tk.columns
    rm = analyse_csv(p, "TCT", "condition", "condition", "subject", tmp_path / "rm")
    assert pd.read_csv(rm["rm_anova"])["p_GG_corr"].notna().all()


def test_percent_reduction_zero_reference_message():
    from hapsal.statistics.anova import percent_reduction

    with pytest.raises(ValueError, match=r"^percent_reduction: reference mean b_mean is 0"):
        percent_reduction(1.0, 0.0)



# ------------------------------------------------------------------------------------------
# Statistics tests written against surviving mutants (issue 14, point 6).
#
# Each test pins a behaviour a mutant changed without any other test noticing: the defaults of
# ``analyse`` / ``task_statistics`` (alpha 0.05, Hedges' g, Greenhouse-Geisser correction on,
# config ``statistics.*``), that ``correction`` reaches the RM-ANOVA through every layer, the
# error texts, the index of the stacked tables and nested output folders. Values are the
# hand-worked table of tests/statistics_data.py (4 subjects x C1-C3, F = 183/13, RM F = 61/3).

# ------------------------------------------------------------------ analyse() defaults
def test_analyse_defaults_are_alpha_005_hedges_and_gg_correction():
    out = analyse(subject_means(), "TCT", "condition", within="condition", subject="subject")
    tk = out["tukey"]
    # alpha = 0.05: the 95 % studentized-range quantile for k = 3 groups, N - k = 9
    assert tk["q_crit"].iloc[0] == pytest.approx(studentized_range.ppf(0.95, 3, 9), rel=1e-12)
    assert "hedges" in tk.columns
    rm = out["rm_anova"].iloc[0]
    assert rm["F"] == pytest.approx(61 / 3, rel=1e-12)
    # correction on by default: the Greenhouse-Geisser p exists and is >= the plain p
    assert "p_GG_corr" in out["rm_anova"].columns
    assert rm["p_GG_corr"] >= rm["p_unc"] == pytest.approx(f_dist.sf(61 / 3, 2, 6), rel=1e-9)


def test_analyse_passes_correction_off_to_the_rm_anova():
    out = analyse(subject_means(), "TCT", "condition", within="condition", subject="subject",
                  correction=False)
    assert "p_GG_corr" not in out["rm_anova"].columns
    assert out["rm_anova"]["F"].iloc[0] == pytest.approx(61 / 3, rel=1e-12)


def test_analyse_error_names_the_default_source():
    with pytest.raises(ValueError, match=r"^input table: dv column 'V' not found"):
        analyse(subject_means(), "V", "condition")
    with pytest.raises(ValueError, match=r"^input table: between column 'condition' has 1 "):
        analyse(subject_means()[subject_means()["condition"] == "C1"], "TCT", "condition")
    with pytest.raises(ValueError, match=r"^my\.csv: rm_anova needs both within and subject"):
        analyse(subject_means(), "TCT", "condition", subject="subject", source="my.csv")


# ------------------------------------------------------------------ analyse_csv()
def test_analyse_csv_passes_correction_and_makes_nested_folders(tmp_path):
    p = tmp_path / "cells.csv"
    subject_means().to_csv(p, index=False)
    out = tmp_path / "a" / "b" / "c"  # three missing levels: mkdir(parents=True)
    paths = analyse_csv(p, "TCT", "condition", "condition", "subject", out, correction=False)
    rm = pd.read_csv(paths["rm_anova"])
    assert "p_GG_corr" not in rm.columns
    assert rm["F"].iloc[0] == pytest.approx(61 / 3, rel=1e-12)
    assert paths["anova"] == out / "anova.csv" and paths["anova"].is_file()
    paths = analyse_csv(p, "TCT", "condition", "condition", "subject", out)
    assert "p_GG_corr" in pd.read_csv(paths["rm_anova"]).columns


# ------------------------------------------------------------------ input errors per layer
def test_one_way_anova_errors_name_the_role_and_the_default_source():
    from hapsal.statistics.anova import one_way_anova

    cell = subject_means()
    with pytest.raises(ValueError, match=r"^input table: dv column 'V' not found"):
        one_way_anova(cell, "V", "condition")
    with pytest.raises(ValueError, match=r"^input table: between column 'g' not found"):
        one_way_anova(cell, "TCT", "g")
    with pytest.raises(ValueError, match=r"^input table: column 'TCT' must be numeric"):
        one_way_anova(cell.assign(TCT=cell["TCT"].astype(str)), "TCT", "condition")
    with pytest.raises(ValueError, match=r"^input table: between column 'condition' has 1 "
                                         r"level\(s\); the ANOVA needs >= 2 groups$"):
        one_way_anova(cell[cell["condition"] == "C2"], "TCT", "condition")


def test_analyse_errors_name_the_role_and_the_given_source():
    cell = subject_means()
    src = "results/hri/task_metrics.csv"
    cases = [
        (dict(dv="V", between="condition"), r"dv column 'V' not found"),
        (dict(dv="TCT", between="g"), r"between column 'g' not found"),
        (dict(dv="TCT", between="condition", within="cond", subject="subject"),
         r"within column 'cond' not found"),
        (dict(dv="TCT", between="condition", within="condition", subject="subj"),
         r"subject column 'subj' not found"),
    ]
    for kw, msg in cases:
        with pytest.raises(ValueError, match=rf"^{src}: {msg}"):
            analyse(cell, source=src, **kw)
    with pytest.raises(ValueError, match=rf"^{src}: column 'TCT' must be numeric"):
        analyse(cell.assign(TCT="slow"), "TCT", "condition", source=src)
    with pytest.raises(ValueError, match=rf"^{src}: between column 'condition' has 1 level"):
        analyse(cell[cell["condition"] == "C1"], "TCT", "condition", source=src)



# ------------------------------------------------------------------------------------------
# Column layout of the ANOVA tables (what ``hapsal anova`` writes to anova.csv).
#
# A stray ``index`` column (``reset_index`` keeping the old index) would shift every column of
# the written CSV; the hand table is the one of tests/statistics_data.py (F = 183/13).

def test_one_way_anova_columns_and_index():
    a = one_way_anova(subject_means(), "TCT", "condition")
    assert list(a.columns) == ["Source", "ddof1", "ddof2", "F", "p_unc", "np2"]
    assert list(a.index) == [0] and a["Source"].iloc[0] == "condition"
    assert a["F"].iloc[0] == pytest.approx(183 / 13, rel=1e-12)
    out = analyse(subject_means(), "TCT", "condition", within="condition", subject="subject")
    assert list(out["anova"].columns) == list(a.columns)
    assert list(out["tukey"].columns[:4]) == ["A", "B", "mean_A", "mean_B"]
    assert list(out["tukey"].index) == [0, 1, 2]
    assert list(out["rm_anova"].columns) == ["Source", "ddof1", "ddof2", "F", "p_unc",
                                             "p_GG_corr", "ng2", "np2", "eps"]


def test_tukey_default_effect_size_and_errors():
    from hapsal.statistics.anova import tukey

    cell = subject_means()
    tk = tukey(cell, "TCT", "condition")
    assert "hedges" in tk.columns and len(tk) == 3
    with pytest.raises(ValueError, match=r"^input table: dv column 'V' not found"):
        tukey(cell, "V", "condition")
    with pytest.raises(ValueError, match=r"^input table: between column 'g' not found"):
        tukey(cell, "TCT", "g")
    with pytest.raises(ValueError, match=r"^input table: column 'TCT' must be numeric"):
        tukey(cell.assign(TCT="x"), "TCT", "condition")
    with pytest.raises(ValueError, match=r"^input table: between column 'condition' has 1 "
                                         r"level\(s\); the ANOVA needs >= 2 groups$"):
        tukey(cell[cell["condition"] == "C3"], "TCT", "condition")


def test_two_groups_are_enough_hand_worked():
    """C1 vs C3 only: means 11.5 and 7, SS_between = 4 (2.25^2 + 2.25^2) = 40.5,
    SS_within = 5 + 6 = 11, df (1, 6), F = 40.5 / (11 / 6) = 243/11."""
    from hapsal.statistics.anova import tukey

    two = subject_means()[lambda d: d["condition"] != "C2"]
    a = one_way_anova(two, "TCT", "condition").iloc[0]
    assert (a["ddof1"], a["ddof2"]) == (1, 6)
    assert a["F"] == pytest.approx(243 / 11, rel=1e-12)
    tk = tukey(two, "TCT", "condition")
    assert len(tk) == 1 and tk["diff"].iloc[0] == pytest.approx(4.5)
    assert set(analyse(two, "TCT", "condition")) == {"anova", "tukey"}


def test_missing_value_message_counts_rows_and_names_the_first():
    cell = subject_means()
    cell.loc[[3, 7], "TCT"] = float("nan")
    with pytest.raises(ValueError, match=r"^input table: 2 row\(s\) with missing values in "
                                         r"\['TCT', 'condition'\] \(first data row 4\); drop "
                                         r"or fill them before the ANOVA$"):
        one_way_anova(cell, "TCT", "condition")


def test_tukey_critical_value_matches_the_table_and_is_computed_once_per_design():
    # printed studentized-range tables: q_0.95(3, 12) = 3.77, q_0.95(4, 20) = 3.96,
    # q_0.99(3, 12) = 5.05
    tukey_q_crit.cache_clear()
    assert tukey_q_crit(0.05, 3, 12) == pytest.approx(3.7729, abs=1e-4)
    assert tukey_q_crit(0.05, 4, 20) == pytest.approx(3.9583, abs=1e-4)
    assert tukey_q_crit(0.01, 3, 12) == pytest.approx(5.0459, abs=1e-4)
    assert tukey_q_crit(0.05, 3, 12) == float(studentized_range.ppf(0.95, 3, 12))
    info = tukey_q_crit.cache_info()
    assert (info.hits, info.misses) == (1, 3)
