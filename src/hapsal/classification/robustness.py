"""Twin sensitivity analysis: Chapter 2 results of one twin variant and their summary over
the M variants (issue 13, beyond the paper; the design is :mod:`hapsal.twin.variants`).

Per variant (:func:`variant_tables`): the six feature sets on the trial split and WPB
leave-one-subject-out, and every Chapter 2 claim decided by the rules of
:mod:`hapsal.classification.claims` (through :func:`hapsal.classification.repeated.claim_table`
with the variant as its single "split", so the rule is exactly the one of
``results/paper_comparison.md``).

Across variants:

* :func:`claim_fractions` -- per claim and criterion, in how many of the M variants it holds;
* :func:`accuracy_spread` -- per accuracy, mean, SD, min and max over the variants;
* :func:`rank_correlations` -- per (accuracy, parameter) Spearman's rank correlation;
* :func:`sobol_first_order` -- first-order (and total) Sobol indices from a Saltelli design
  (``scipy.stats.sobol_indices``), when the design is one and its base n is large enough.

Tables (columns and units, also in ``results/sensitivity/summary.md``):

``variants``: one row per variant: ``variant``, ``block``, ``base``, the parameter values (in
their twin_hhi units), ``acc_<run>`` (accuracy, %, per run FSB ... WPB, L1O_WPB) and
``holds:<claim> | <criterion>`` (bool), ``segmentation_kappa`` (Cohen's kappa, -1..1,
of the variant's automatic segmentation against its twin ground truth), ``twin_trials`` and
``twin_capped_trials`` (counts: the variant's simulated trials, and those of them that ran
into ``twin_hhi.max_duration_s`` instead of ending by the script, :func:`twin_trial_endings`).
``twin_trials`` (per variant, ``variants/<v>/twin_trials.csv``): ``subject, trial, scenario,
ended`` (``script`` or ``cap``), ``duration_s`` (s), ``conflict_mode``.
``claims``: ``claim, criterion, holds_in, m, fraction`` (holds_in of m variants, fraction 0-1).
``accuracy``: ``run, m, mean_pct, sd_pct, min_pct, max_pct`` (accuracy %, SD with ddof 1).
``parameter_sensitivity``: ``run, parameter, m, spearman_rho, spearman_pvalue, sobol_s1,
sobol_s1_low, sobol_s1_high, sobol_st, sobol_note`` (rho -1..1; Sobol indices 0..1 of the
accuracy's variance, percentile-bootstrap 95% interval of S1; ``sobol_note`` says why an
index is missing).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from hapsal.classification.claims import LOSO_TOLERANCE_PCT
from hapsal.protocol import FEATURE_SET_NAMES

#: Accuracy runs of one variant: the six feature sets (trial split) and WPB L1O.
RUNS = (*FEATURE_SET_NAMES, "L1O_WPB")


def loso_mean_pct(fold_accuracies: Sequence[float]) -> float:
    """L1O accuracy (%) as the default run reports it: the mean of the folds' accuracies
    (``L1O_mean`` of ``results/tables/loso_hhi.csv``); folds given as fractions."""
    a = np.asarray(fold_accuracies, dtype=float)
    if a.size == 0:
        raise ValueError("loso_mean_pct: no L1O folds.")
    return float(100.0 * a.mean())


def variant_tables(variant: str, runs: pd.DataFrame, pairs: pd.DataFrame,
                   fold_accuracies: Sequence[float], alpha: float
                   ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(accuracy, claims) of one variant.

    ``runs``: one row per feature set as :func:`hapsal.report.summarize.split_runs_table`
    writes it (``split`` = the variant); ``pairs``: McNemar's test of every claim pair on
    the variant's test samples (``split, a, b, accuracy_a, accuracy_b, pvalue``);
    ``fold_accuracies``: the WPB L1O folds' accuracies (fractions); ``alpha``: the
    significance level of the claims (config ``statistics.alpha``).

    Returns ``accuracy`` (``variant, run, accuracy_pct``, runs of :data:`RUNS`) and
    ``claims`` (``variant, claim, criterion, holds``) with one row per rule row of
    :func:`~hapsal.classification.repeated.claim_table`.
    """
    from hapsal.classification.repeated import claim_table

    loso = loso_mean_pct(fold_accuracies)
    acc = runs.set_index("feature_set")["accuracy"]
    missing = [r for r in RUNS[:-1] if r not in acc.index]
    if missing:
        raise ValueError(f"variant {variant}: feature set(s) {missing} missing from the runs.")
    accuracy = pd.DataFrame({"variant": str(variant), "run": list(RUNS),
                             "accuracy_pct": [100.0 * float(acc[r]) for r in RUNS[:-1]] + [loso]})
    table = claim_table(runs, pairs, loso, alpha)
    # claim_table names the L1O value in its criterion; one text for every variant instead
    criterion = table["criterion"].where(
        ~table["claim"].str.startswith("L1O"),
        f"L1O within {LOSO_TOLERANCE_PCT:g} points of the split's WPB")
    claims = pd.DataFrame({"variant": str(variant), "claim": table["claim"],
                           "criterion": criterion,
                           "holds": table["holds_in"].astype(int) == table["k"].astype(int)})
    return accuracy, claims


def claim_fractions(claims: pd.DataFrame) -> pd.DataFrame:
    """Per (claim, criterion), first-seen order: ``holds_in`` of ``m`` variants, ``fraction``.

    ``claims`` has one row per variant and (claim, criterion) with a boolean ``holds``.
    """
    g = claims.groupby(["claim", "criterion"], sort=False)["holds"]
    out = pd.DataFrame({"holds_in": g.sum().astype(int), "m": g.size().astype(int)})
    out["fraction"] = out["holds_in"] / out["m"]
    return out.reset_index()


def accuracy_spread(accuracy: pd.DataFrame) -> pd.DataFrame:
    """Per run (first-seen order): ``m, mean_pct, sd_pct`` (ddof 1; NaN for one variant),
    ``min_pct, max_pct`` of ``accuracy_pct`` over the variants."""
    rows = []
    for run in pd.unique(accuracy["run"]):
        x = accuracy.loc[accuracy["run"] == run, "accuracy_pct"].to_numpy(float)
        rows.append({"run": run, "m": int(x.size), "mean_pct": float(x.mean()),
                     "sd_pct": float(x.std(ddof=1)) if x.size > 1 else float("nan"),
                     "min_pct": float(x.min()), "max_pct": float(x.max())})
    return pd.DataFrame(rows)


def wide_accuracy(accuracy: pd.DataFrame) -> pd.DataFrame:
    """Variant x run table of ``accuracy_pct`` (index ``variant``, runs in first-seen order)."""
    wide = accuracy.pivot(index="variant", columns="run", values="accuracy_pct")
    return wide[list(pd.unique(accuracy["run"]))]


def rank_correlations(design: pd.DataFrame, accuracy: pd.DataFrame,
                      parameters: Sequence[str]) -> pd.DataFrame:
    """Spearman's rho (and its p-value) of each run's accuracy against each parameter.

    ``design``: the variant table (``variant`` + one column per parameter); ``accuracy``:
    long ``variant, run, accuracy_pct``. NaN where either side is constant or fewer than
    three variants exist (a rank correlation of two points is only its sign).
    """
    from scipy.stats import spearmanr

    wide = wide_accuracy(accuracy)
    x = design.set_index(design["variant"].astype(str)).loc[wide.index.astype(str)]
    rows = []
    for run in wide.columns:
        y = wide[run].to_numpy(float)
        for p in parameters:
            v = x[p].to_numpy(float)
            rho = pval = float("nan")
            if len(y) >= 3 and np.ptp(y) > 0 and np.ptp(v) > 0:
                res = spearmanr(v, y)
                rho, pval = float(res.statistic), float(res.pvalue)
            rows.append({"run": run, "parameter": p, "m": int(len(y)),
                         "spearman_rho": rho, "spearman_pvalue": pval})
    return pd.DataFrame(rows)


def sobol_first_order(design: pd.DataFrame, accuracy: pd.DataFrame,
                      parameters: Sequence[str], min_base: int, seed: int,
                      n_resamples: int = 999) -> tuple[pd.DataFrame, str]:
    """First-order and total Sobol indices of every run's accuracy (Saltelli design).

    ``design`` must hold the blocks ``A``, ``B`` and ``AB:<parameter>`` of
    :func:`hapsal.twin.variants.draw_variants` (method ``sobol``); the indices come from
    ``scipy.stats.sobol_indices`` (Saltelli et al. 2010 / Jansen estimators) on the
    precomputed accuracies, the 95% interval of S1 from its percentile bootstrap
    (``n_resamples``, seeded). Returns (``run, parameter, sobol_s1, sobol_s1_low,
    sobol_s1_high, sobol_st``, note); the table is empty and the note says why when the
    design is not a Saltelli one or its base n is below ``min_base``.
    """
    cols = ["run", "parameter", "sobol_s1", "sobol_s1_low", "sobol_s1_high", "sobol_st"]
    blocks = design["block"].astype(str)
    if not (blocks == "A").any():
        return pd.DataFrame(columns=cols), ("not computed: the design is a Latin hypercube "
                                            "(twin_sensitivity.method: lhs); Sobol indices "
                                            "need method: sobol")
    n = int((blocks == "A").sum())
    if n < min_base:
        return pd.DataFrame(columns=cols), (f"not computed: Saltelli base n = {n} < {min_base} "
                                            "(raise twin_sensitivity.m)")
    from scipy.stats import sobol_indices

    wide = wide_accuracy(accuracy)
    d = design.assign(variant=design["variant"].astype(str)).set_index("variant")

    def block(name: str) -> np.ndarray:
        ids = d[d["block"] == name].sort_values("base").index
        return wide.loc[ids].to_numpy(float).T  # (runs, n)

    f_a, f_b = block("A"), block("B")
    f_ab = np.stack([block(f"AB:{p}") for p in parameters])

    def indices(idx):
        res = sobol_indices(func={"f_A": f_a[:, idx], "f_B": f_b[:, idx],
                                  "f_AB": f_ab[..., idx]}, n=n)
        return np.atleast_2d(res.first_order), np.atleast_2d(res.total_order)  # (runs, d)

    s1, st = indices(np.arange(n))
    # Percentile bootstrap over the n base rows, seeded (scipy's own .bootstrap() draws
    # from numpy's global state, which would make the table differ between runs).
    rng = np.random.default_rng(int(seed))
    boot = np.stack([indices(rng.integers(0, n, n))[0] for _ in range(int(n_resamples))])
    lo, hi = np.percentile(boot, [2.5, 97.5], axis=0)
    rows = [{"run": run, "parameter": p, "sobol_s1": float(s1[i, j]),
             "sobol_s1_low": float(lo[i, j]), "sobol_s1_high": float(hi[i, j]),
             "sobol_st": float(st[i, j])}
            for i, run in enumerate(wide.columns) for j, p in enumerate(parameters)]
    return pd.DataFrame(rows, columns=cols), f"computed from a Saltelli design with n = {n}"


def parameter_sensitivity(rho: pd.DataFrame, sobol: pd.DataFrame, note: str) -> pd.DataFrame:
    """The rank-correlation table with the Sobol columns joined (NaN + ``note`` if absent)."""
    out = rho.merge(sobol, on=["run", "parameter"], how="left")
    for c in ("sobol_s1", "sobol_s1_low", "sobol_s1_high", "sobol_st"):
        out[c] = out[c].astype(float)
    out["sobol_note"] = np.where(out["sobol_s1"].isna(), note, "")
    return out


def variants_table(design: pd.DataFrame, accuracy: pd.DataFrame, claims: pd.DataFrame,
                   kappa: Mapping[str, float] | None = None,
                   endings: Mapping[str, pd.DataFrame] | None = None) -> pd.DataFrame:
    """One row per variant: the design row, ``acc_<run>``, ``holds:<claim> | <criterion>``
    and, when ``kappa`` is given (variant -> Cohen's kappa of the automatic segmentation
    against that variant's twin ground truth, :func:`segmentation_kappa`), a column
    ``segmentation_kappa`` (NaN for a variant without one); when ``endings`` is given
    (variant -> :func:`twin_trial_endings` table), the last columns ``twin_trials`` and
    ``twin_capped_trials`` (counts; an error names a variant without a table)."""
    wide = wide_accuracy(accuracy).add_prefix("acc_")
    c = claims.assign(key="holds:" + claims["claim"] + " | " + claims["criterion"])
    holds = c.pivot(index="variant", columns="key", values="holds")[list(pd.unique(c["key"]))]
    out = design.assign(variant=design["variant"].astype(str)).set_index("variant")
    out = out.join(wide).join(holds.astype(bool))
    if kappa is not None:
        k = {str(v): float(x) for v, x in kappa.items()}
        out["segmentation_kappa"] = [k.get(v, float("nan")) for v in out.index]
    if endings is not None:
        e = {str(v): t for v, t in endings.items()}
        missing = [v for v in out.index if v not in e]
        if missing:
            raise ValueError(f"variants table: no twin trial endings for variant(s) {missing}. "
                             "Fix: give each variant's twin_trials.csv.")
        out["twin_trials"] = [len(e[v]) for v in out.index]
        out["twin_capped_trials"] = [capped_trials(e[v]) for v in out.index]
    return out.reset_index()


#: Columns of a variant's ``twin_trials.csv`` (:func:`twin_trial_endings`).
TWIN_TRIAL_COLUMNS = ("subject", "trial", "scenario", "ended", "duration_s", "conflict_mode")
#: How a simulated trial can end (``twin.ended`` of its raw sidecar).
TWIN_ENDINGS = ("script", "cap")


def twin_trial_endings(sidecars: Mapping[str, Mapping]) -> pd.DataFrame:
    """How each simulated pHHI trial of a variant ended, from the ``twin`` block of its raw
    sidecar (written by :func:`hapsal.twin.hhi.simulate.finish_trial`).

    ``ended`` is ``script`` (the trial ended ``settle_after_end_s`` after the experimenter's
    D) or ``cap`` (it ran into ``twin_hhi.max_duration_s``: the dyad never finished its
    script, a twin stalemate whose samples can dominate a variant's conflict time and so
    its segmentation kappa; docs/segmentation_pHHI.md, "A stalemate of the twin").
    ``sidecars`` maps a name for errors (the file) to its parsed JSON. One row per trial,
    sorted by subject and trial; columns :data:`TWIN_TRIAL_COLUMNS`."""
    rows = []
    for name, meta in sidecars.items():
        twin = meta.get("twin") if isinstance(meta, Mapping) else None
        ended = twin.get("ended") if isinstance(twin, Mapping) else None
        if ended not in TWIN_ENDINGS:
            raise ValueError(
                f"{name}: field twin.ended is {ended!r}; expected one of {list(TWIN_ENDINGS)} "
                "as the pHHI twin writes it. Fix: re-simulate the trial (`hapsal "
                "simulate-hhi`); a recorded trial has no twin block and is no variant trial.")
        rows.append({"subject": meta.get("subject"), "trial": meta.get("trial"),
                     "scenario": meta.get("scenario"), "ended": ended,
                     "duration_s": float(twin.get("duration_s", float("nan"))),
                     "conflict_mode": twin.get("conflict_mode")})
    out = pd.DataFrame(rows, columns=list(TWIN_TRIAL_COLUMNS))
    return out.sort_values(["subject", "trial"], kind="stable").reset_index(drop=True)


def capped_rows(endings: pd.DataFrame) -> pd.DataFrame:
    """The rows of a :func:`twin_trial_endings` table whose trial ran into the cap."""
    return endings[endings["ended"] == "cap"]


def capped_trials(endings: pd.DataFrame) -> int:
    """Number of trials of a :func:`twin_trial_endings` table that ran into the cap."""
    return len(capped_rows(endings))


def segmentation_kappa(agreement: pd.DataFrame) -> float:
    """The pooled Cohen's kappa of one agreement table
    (:func:`hapsal.segmentation.agreement.agreement_table`: the same value on every row);
    an error if the rows disagree (the table is not one pooled comparison)."""
    k = pd.unique(agreement["kappa"].astype(float))
    if len(k) != 1:
        raise ValueError(f"segmentation agreement table: {len(k)} different kappa values "
                         f"{list(k)}; expected one pooled kappa on every row. Fix: rebuild "
                         "it with `hapsal agreement`.")
    return float(k[0])
