"""ANOVA with Tukey post-hoc tests for the task-performance metrics (Section 3.2.2.1.1).

"We performed a one-way ANOVA with Tukey corrected post-hoc tests to examine the effects of
the experimental conditions on the performance metrics" (V^AVE, F_H^AVE, P^AVE, TCT under
C1-C3, per scenario ES1-ES3). The primary implementation uses pingouin; ``anova_statsmodels``
and ``tukey_statsmodels`` are independent cross-checks.

Column names follow pingouin 0.7 (``p_unc``, ``p_tukey``, ``mean_A``, ``p_GG_corr``; older
pingouin spelled them ``p-unc``, ``p-tukey``, ``mean(A)``, ``p-GG-corr``).

Tukey confidence intervals (Tukey-Kramer). pingouin's ``se`` is
``sqrt(MS_w / n_A + MS_w / n_B)`` and ``T = diff / se``; the studentized range statistic is
``q = sqrt(2) |T|``. The simultaneous (1 - alpha) interval of ``diff = mean_A - mean_B`` is
therefore ``diff +- q_crit * se / sqrt(2)`` with
``q_crit = scipy.stats.studentized_range.ppf(1 - alpha, k, N - k)``, k groups, N observations.
statsmodels' ``pairwise_tukeyhsd`` uses the same scipy distribution for its critical value and
p-values (statsmodels >= 0.13 with SciPy >= 1.7), so both agree to floating-point precision;
note that statsmodels reports ``meandiff = mean_B - mean_A`` (the opposite sign).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import pingouin as pg
from scipy.stats import studentized_range

from hapsal.io.atomic import write_csv


def percent_reduction(a_mean: float, b_mean: float) -> float:
    """Reduction of ``a`` relative to ``b`` in percent: ``100 * (b - a) / b``.

    E.g. "C3 reduces the average force by 42.65 % compared to C1" is
    ``percent_reduction(F_H_AVE[C3], F_H_AVE[C1])``. Positive when ``a < b``.
    """
    if b_mean == 0:
        raise ValueError(
            "percent_reduction: reference mean b_mean is 0; the reduction is undefined"
        )
    return 100.0 * (float(b_mean) - float(a_mean)) / float(b_mean)


# --------------------------------------------------------------------------- validation
def _check(df: pd.DataFrame, columns: dict[str, str | None], source: str = "input table",
           numeric: tuple[str, ...] = ()) -> pd.DataFrame:
    """Check that the named columns exist, have no missing values and ``numeric`` ones are
    numeric; returns the sub-frame of used columns."""
    used = [c for c in columns.values() if c is not None]
    for role, col in columns.items():
        if col is not None and col not in df.columns:
            raise ValueError(
                f"{source}: {role} column {col!r} not found; available columns: "
                f"{list(df.columns)}"
            )
    sub = df[list(dict.fromkeys(used))].copy()
    for col in numeric:
        if not pd.api.types.is_numeric_dtype(sub[col]):
            raise ValueError(f"{source}: column {col!r} must be numeric (got {sub[col].dtype})")
    bad = sub.isna().any(axis=1).to_numpy()
    if bad.any():
        raise ValueError(
            f"{source}: {int(bad.sum())} row(s) with missing values in {used} (first data row "
            f"{int(np.flatnonzero(bad)[0]) + 1}); drop or fill them before the ANOVA"
        )
    return sub


def _check_groups(sub: pd.DataFrame, between: str, source: str) -> None:
    k = sub[between].nunique()
    if k < 2:
        raise ValueError(
            f"{source}: between column {between!r} has {k} level(s); the ANOVA needs >= 2 groups"
        )


# --------------------------------------------------------------------------- pingouin
def one_way_anova(df: pd.DataFrame, dv: str, between: str) -> pd.DataFrame:
    """One-way between-subject ANOVA (pingouin.anova): Source, ddof1, ddof2, F, p_unc, np2."""
    sub = _check(df, {"dv": dv, "between": between}, numeric=(dv,))
    _check_groups(sub, between, "input table")
    res = pg.anova(data=sub, dv=dv, between=between, detailed=False)
    return res[["Source", "ddof1", "ddof2", "F", "p_unc", "np2"]].reset_index(drop=True)


@lru_cache(maxsize=256)
def tukey_q_crit(alpha: float, k: int, dof: int) -> float:
    """``studentized_range.ppf(1 - alpha, k, dof)``, the Tukey critical value, memoised.

    SciPy finds this quantile by root-finding over a numerically integrated CDF (about
    0.13 CPU-s a call); the report and the statistics recompute it for every metric and
    scenario with the same few (alpha, k, dof), so one process computes each once.
    """
    return float(studentized_range.ppf(1.0 - alpha, k, dof))


def tukey(df: pd.DataFrame, dv: str, between: str, alpha: float = 0.05,
          effsize: str = "hedges") -> pd.DataFrame:
    """Tukey HSD post-hoc tests (pingouin.pairwise_tukey) plus simultaneous CIs.

    Columns: A, B, mean_A, mean_B, diff (= mean_A - mean_B), se, T, p_tukey, <effsize>,
    q_crit, ci_low, ci_high (``diff +- q_crit * se / sqrt(2)``, level ``1 - alpha``).
    """
    sub = _check(df, {"dv": dv, "between": between}, numeric=(dv,))
    _check_groups(sub, between, "input table")
    res = pg.pairwise_tukey(data=sub, dv=dv, between=between, effsize=effsize)
    k = sub[between].nunique()
    dof = len(sub) - k
    q_crit = tukey_q_crit(float(alpha), int(k), int(dof))
    half = q_crit * res["se"].to_numpy(float) / np.sqrt(2.0)
    res = res.assign(q_crit=q_crit, ci_low=res["diff"] - half, ci_high=res["diff"] + half)
    return res.reset_index(drop=True)


def rm_anova(df: pd.DataFrame, dv: str, within: str, subject: str,
             correction: bool = True) -> pd.DataFrame:
    """One-way repeated-measures ANOVA (pingouin.rm_anova).

    Columns: Source, ddof1, ddof2, F, p_unc, [p_GG_corr,] ng2 (generalised eta squared),
    np2 (partial eta squared, SS_effect / (SS_effect + SS_error)), eps (Greenhouse-Geisser).
    Requires a balanced design (every subject measured at every level); several observations
    of a subject in one cell are averaged by pingouin.
    """
    sub = _check(df, {"dv": dv, "within": within, "subject": subject}, numeric=(dv,))
    counts = sub.groupby([subject, within]).size().unstack(fill_value=0)
    if (counts == 0).to_numpy().any():
        s = counts.index[(counts == 0).any(axis=1)][0]
        lev = [str(c) for c in counts.columns[(counts.loc[s] == 0).to_numpy()]]
        raise ValueError(
            f"input table: subject {s} has no observation for level(s) {lev} of {within!r}; "
            f"rm_anova needs every subject at every level (drop the subject or the level)"
        )
    det = pg.rm_anova(data=sub, dv=dv, within=within, subject=subject, detailed=True)
    ss_eff, ss_err = float(det["SS"].iloc[0]), float(det["SS"].iloc[1])
    res = pg.rm_anova(data=sub, dv=dv, within=within, subject=subject, correction=correction,
                      detailed=False)
    # a dv equal at every level within each subject has no within-subject variance at all:
    # F and np2 are undefined (NaN), not a crash
    res = res.assign(np2=ss_eff / (ss_eff + ss_err) if ss_eff + ss_err > 0 else float("nan"))
    # pingouin drops the all-NaN columns of that undefined case; keep the table's shape
    undefined = "F" not in res.columns
    cols = ["Source", "ddof1", "ddof2", "F", "p_unc"]
    cols += ["p_GG_corr"] if "p_GG_corr" in res.columns or (undefined and correction) else []
    cols += ["ng2", "np2", "eps"]
    return res.reindex(columns=cols).reset_index(drop=True)


# --------------------------------------------------------------------------- statsmodels
def anova_statsmodels(df: pd.DataFrame, dv: str, between: str) -> pd.DataFrame:
    """Cross-check of ``one_way_anova``: statsmodels OLS ``y ~ C(group)`` + anova_lm(typ=2).

    Returns one row: Source, ddof1, ddof2, F, p_unc.
    """
    from statsmodels.formula.api import ols
    from statsmodels.stats.anova import anova_lm

    sub = _check(df, {"dv": dv, "between": between}, numeric=(dv,))
    _check_groups(sub, between, "input table")
    data = pd.DataFrame({"y": sub[dv].to_numpy(float), "g": sub[between].astype(str).to_numpy()})
    tab = anova_lm(ols("y ~ C(g)", data=data).fit(), typ=2)
    return pd.DataFrame({
        "Source": [between], "ddof1": [float(tab.loc["C(g)", "df"])],
        "ddof2": [float(tab.loc["Residual", "df"])], "F": [float(tab.loc["C(g)", "F"])],
        "p_unc": [float(tab.loc["C(g)", "PR(>F)"])],
    })


def tukey_statsmodels(df: pd.DataFrame, dv: str, between: str,
                      alpha: float = 0.05) -> pd.DataFrame:
    """Cross-check of ``tukey``: statsmodels ``pairwise_tukeyhsd``, in pingouin's convention.

    Columns: A, B, diff (= mean_A - mean_B, i.e. minus statsmodels' meandiff), p_tukey,
    ci_low, ci_high (statsmodels' interval negated and swapped).
    """
    from statsmodels.stats.multicomp import pairwise_tukeyhsd

    sub = _check(df, {"dv": dv, "between": between}, numeric=(dv,))
    _check_groups(sub, between, "input table")
    res = pairwise_tukeyhsd(sub[dv].to_numpy(float), sub[between].to_numpy(), alpha=alpha)
    g = np.asarray(res.groupsunique)
    i, j = np.triu_indices(len(g), k=1)
    ci = np.asarray(res.confint, float)
    return pd.DataFrame({
        "A": g[i], "B": g[j], "diff": -np.asarray(res.meandiffs, float),
        "p_tukey": np.asarray(res.pvalues, float), "ci_low": -ci[:, 1], "ci_high": -ci[:, 0],
    })


# --------------------------------------------------------------------------- driver
def analyse(df: pd.DataFrame, dv: str, between: str, within: str | None = None,
            subject: str | None = None, alpha: float = 0.05, effsize: str = "hedges",
            correction: bool = True, source: str = "input table") -> dict[str, pd.DataFrame]:
    """One-way ANOVA + Tukey on ``between`` (tables ``anova``, ``tukey``), and a repeated-measures
    ANOVA on ``within`` with ``subject`` (table ``rm_anova``) when both are given.

    ``alpha``, ``effsize`` and ``correction`` are config ``statistics.alpha``,
    ``statistics.effect_size`` and ``statistics.rm_correction``.
    """
    if (within is None) != (subject is None):
        raise ValueError(
            f"{source}: rm_anova needs both within and subject (got within={within!r}, "
            f"subject={subject!r}); pass both or neither"
        )
    sub = _check(df, {"dv": dv, "between": between, "within": within, "subject": subject},
                 source=source, numeric=(dv,))
    _check_groups(sub, between, source)
    out = {"anova": one_way_anova(sub, dv, between),
           "tukey": tukey(sub, dv, between, alpha, effsize)}
    if within is not None:
        out["rm_anova"] = rm_anova(sub, dv, within, subject, correction)
    return out


def analyse_csv(input_csv: str | Path, dv: str, between: str, within: str | None = None,
                subject: str | None = None, out_dir: str | Path = ".",
                alpha: float = 0.05, effsize: str = "hedges",
                correction: bool = True) -> dict[str, Path]:
    """Run ``analyse`` on a CSV file and write ``anova.csv``, ``tukey.csv`` (and
    ``rm_anova.csv``) into ``out_dir``. Returns {table name: written path}.

    Backs ``hapsal anova --input FILE.csv --dv COLUMN --between COLUMN
    [--within COLUMN --subject COLUMN] --out DIR``.
    """
    input_csv = Path(input_csv)
    if not input_csv.is_file():
        raise ValueError(f"{input_csv}: input CSV not found; check the --input path")
    df = pd.read_csv(input_csv)
    tables = analyse(df, dv, between, within, subject, alpha, effsize, correction,
                     source=str(input_csv))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return {name: write_csv(tab, out_dir / f"{name}.csv") for name, tab in tables.items()}
