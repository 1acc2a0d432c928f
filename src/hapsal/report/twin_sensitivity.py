"""``results/sensitivity/summary.md``: the twin sensitivity analysis in words (issue 13;
tables and their columns: :mod:`hapsal.classification.robustness`; design:
:mod:`hapsal.twin.variants`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

from hapsal.classification.robustness import capped_rows
from hapsal.report.summarize import to_markdown

#: Capped trials named per variant in the summary (the table lists all of them).
MAX_NAMED = 5


def summary_markdown(claims: pd.DataFrame, spread: pd.DataFrame, sens: pd.DataFrame,
                     ranges: Mapping[str, Sequence[float]], method: str, seed: int,
                     note: str, kappa: Mapping[str, float] | None = None,
                     endings: Mapping[str, pd.DataFrame] | None = None) -> str:
    """Short Markdown summary: claims "holds in x of M", spreads, strongest parameters and,
    when given, the segmentation's kappa per variant and how many of each variant's trials
    ran into the twin's duration cap, naming them (tables of
    :mod:`hapsal.classification.robustness`; ``endings``: variant ->
    :func:`~hapsal.classification.robustness.twin_trial_endings` table)."""
    m = int(spread["m"].max()) if len(spread) else 0
    lines = ["# Twin sensitivity analysis (pHHI, Chapter 2)", "",
             f"{m} twin variants ({method}, seed {seed}) drawn from these ranges "
             "(config/sections/twin_sensitivity.yaml, with their sources):", ""]
    lines += [f"- `{k}`: [{v[0]:g}, {v[1]:g}]" for k, v in ranges.items()]
    lines += ["", "## Claims: in how many variants each holds", "",
              "Same decision rules as `results/paper_comparison.md` "
              "(`hapsal.classification.claims`).", ""]
    lines += [f"- {r.claim} ({r.criterion}): holds in {r.holds_in} of {r.m} twin variants"
              for r in claims.itertuples()]
    lines += ["", "## Accuracy over the variants (%)", "", to_markdown(spread, ".2f"),
              "## Most influential parameter per accuracy", "",
              "Largest |Spearman rho| over the parameters (with M variants; a rank "
              f"correlation of few variants is weak evidence). Sobol indices: {note}.", ""]
    for run in pd.unique(sens["run"]):
        d = sens[sens["run"] == run].dropna(subset=["spearman_rho"])
        if not len(d):
            lines.append(f"- {run}: no rank correlation (constant accuracy or M < 3)")
            continue
        top = d.loc[d["spearman_rho"].abs().idxmax()]
        extra = ("" if pd.isna(top["sobol_s1"])
                 else f", S1 = {top['sobol_s1']:.2f}")
        lines.append(f"- {run}: `{top['parameter']}` (rho = {top['spearman_rho']:+.2f}{extra})")
    if kappa:
        lines += ["", "## Segmentation agreement per variant", "",
                  "Cohen's kappa of the automatic segmentation against the variant's twin "
                  "ground truth (frames of all its dyads; `hapsal.segmentation.agreement`; "
                  "column `segmentation_kappa` of `variants.csv`).", ""]
        lines += [f"- variant {v}: kappa = {k:.3f}" for v, k in kappa.items()]
    if endings:
        lines += ["", "## Twin trials that ran into the duration cap", "",
                  "A trial that reaches `twin_hhi.max_duration_s` never finished its script "
                  "(a twin stalemate, docs/segmentation_pHHI.md); its samples can dominate a "
                  "variant's conflict time, kappa and accuracies, so such a variant is read "
                  "with care (column `twin_capped_trials` of `variants.csv`; per trial "
                  "`variants/<variant>/twin_trials.csv`).", ""]
        for v, e in endings.items():
            capped = capped_rows(e)
            named = ", ".join(f"{r.subject} {r.trial} {r.scenario}"
                              for r in capped.iloc[:MAX_NAMED].itertuples())
            more = f", and {len(capped) - MAX_NAMED} more" if len(capped) > MAX_NAMED else ""
            lines.append(f"- variant {v}: {len(capped)} of {len(e)} trials"
                         + (f" ({named}{more})" if len(capped) else ""))
    lines += ["", "Columns and units of the tables: `hapsal.classification.robustness` "
              "(module docstring) and docs/twin_phhi.md, *Twin sensitivity analysis*.", ""]
    return "\n".join(lines)
