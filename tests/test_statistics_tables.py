"""Column layout of the ANOVA tables (what ``hapsal anova`` writes to anova.csv).

A stray ``index`` column (``reset_index`` keeping the old index) would shift every column of
the written CSV; the hand table is the one of ``test_statistics_dof.py`` (F = 183/13).
"""

from __future__ import annotations

import pandas as pd
import pytest

from hapsal.statistics.anova import analyse, one_way_anova

MEANS = {"S1": (10, 8, 6), "S2": (12, 9, 6), "S3": (11, 10, 9), "S4": (13, 9, 7)}


def _cells() -> pd.DataFrame:
    return pd.DataFrame([{"subject": s, "condition": c, "TCT": float(m)}
                         for s, means in MEANS.items()
                         for c, m in zip(("C1", "C2", "C3"), means, strict=True)])


def test_one_way_anova_columns_and_index():
    a = one_way_anova(_cells(), "TCT", "condition")
    assert list(a.columns) == ["Source", "ddof1", "ddof2", "F", "p_unc", "np2"]
    assert list(a.index) == [0] and a["Source"].iloc[0] == "condition"
    assert a["F"].iloc[0] == pytest.approx(183 / 13, rel=1e-12)
    out = analyse(_cells(), "TCT", "condition", within="condition", subject="subject")
    assert list(out["anova"].columns) == list(a.columns)
    assert list(out["tukey"].columns[:4]) == ["A", "B", "mean_A", "mean_B"]
    assert list(out["tukey"].index) == [0, 1, 2]
    assert list(out["rm_anova"].columns) == ["Source", "ddof1", "ddof2", "F", "p_unc",
                                             "p_GG_corr", "ng2", "np2", "eps"]


def test_tukey_default_effect_size_and_errors():
    from hapsal.statistics.anova import tukey

    cell = _cells()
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

    two = _cells()[lambda d: d["condition"] != "C2"]
    a = one_way_anova(two, "TCT", "condition").iloc[0]
    assert (a["ddof1"], a["ddof2"]) == (1, 6)
    assert a["F"] == pytest.approx(243 / 11, rel=1e-12)
    tk = tukey(two, "TCT", "condition")
    assert len(tk) == 1 and tk["diff"].iloc[0] == pytest.approx(4.5)
    assert set(analyse(two, "TCT", "condition")) == {"anova", "tukey"}


def test_missing_value_message_counts_rows_and_names_the_first():
    cell = _cells()
    cell.loc[[3, 7], "TCT"] = float("nan")
    with pytest.raises(ValueError, match=r"^input table: 2 row\(s\) with missing values in "
                                         r"\['TCT', 'condition'\] \(first data row 4\); drop "
                                         r"or fill them before the ANOVA$"):
        one_way_anova(cell, "TCT", "condition")
