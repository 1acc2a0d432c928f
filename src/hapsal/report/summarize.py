"""Summary tables of the classification runs (Tables of Sections 2.5 and 3.2.1.3)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd


def _metrics(run_dir: str | Path) -> dict:
    return json.loads((Path(run_dir) / "metrics.json").read_text())


def run_table(names: Sequence[str], dirs: Sequence[str | Path], ci: pd.DataFrame) -> pd.DataFrame:
    """One row per run: accuracy (%), BER and their subject-clustered bootstrap CIs."""
    rows = []
    for name, d in zip(names, dirs, strict=True):
        m = _metrics(d)
        rows.append({
            "run": name, "model": m["model"], "feature_set": m.get("feature_set"),
            "n_features": len(m["features"]), "held_out": m.get("held_out"),
            "n_train": m["n_train"], "n_test": m["n_test"],
            "accuracy_pct": 100.0 * m["accuracy"], "ber": m["ber"],
        })
    table = pd.DataFrame(rows)
    ci = ci.rename(columns={c: f"ci_{c}" for c in ci.columns if c != "run"})
    return table.merge(ci, on="run", how="left")


def loso_tables(table: pd.DataFrame, names: Sequence[str], dirs: Sequence[str | Path]
                ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per-fold L1O results plus their mean, and the mean confusion matrix (Fig. 2.11)."""
    folds = table[table["run"].str.startswith("L1O_")].copy()
    mean = {"run": "L1O_mean", "accuracy_pct": folds["accuracy_pct"].mean(),
            "ber": folds["ber"].mean(), "accuracy_pct_sd": folds["accuracy_pct"].std(ddof=1),
            "ber_sd": folds["ber"].std(ddof=1)}
    loso = pd.concat([folds, pd.DataFrame([mean])], ignore_index=True)
    mats = []
    for name, d in zip(names, dirs, strict=True):
        if name.startswith("L1O_"):
            c = pd.read_csv(Path(d) / "confusion.csv").set_index("true")
            mats.append(c)
    avg = pd.DataFrame(np.nanmean(np.stack([m.to_numpy() for m in mats]), axis=0),
                       index=mats[0].index, columns=mats[0].columns)
    return loso, avg.reset_index()


def forward_table(table: pd.DataFrame, ranking: pd.DataFrame) -> pd.DataFrame:
    """Accuracy and BER vs number of MDI-ranked features (Fig. 2.12)."""
    fwd = table[table["run"].str.startswith("forward_")].copy()
    fwd = fwd.sort_values("n_features").reset_index(drop=True)
    ranked = list(ranking.sort_values("rank")["feature"])
    fwd.insert(1, "feature_added", [ranked[n - 1] for n in fwd["n_features"]])
    out = fwd
    out["accuracy"] = out["accuracy_pct"] / 100.0
    for src, dst in (("ci_accuracy_low", "acc_lo"), ("ci_accuracy_high", "acc_hi")):
        if src in out:
            out[dst] = out[src]
    return out


def to_markdown(df: pd.DataFrame, floatfmt: str = ".4g") -> str:
    """GitHub-flavoured Markdown table (no extra dependency)."""

    def cell(v) -> str:
        if isinstance(v, float):
            return "" if pd.isna(v) else format(v, floatfmt)
        return str(v)

    head = "| " + " | ".join(map(str, df.columns)) + " |"
    sep = "|" + "---|" * len(df.columns)
    body = ["| " + " | ".join(cell(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, sep, *body]) + "\n"


# ------------------------------------------------------------------ Chapter 2 robustness
def split_runs_table(splits: Sequence[str], feature_sets: Sequence[str],
                     dirs: Sequence[str | Path], test_trials: Sequence[str]) -> pd.DataFrame:
    """One row per repeated split and feature set: ``split, test_trials, feature_set,
    n_train, n_test, accuracy, ber`` (fractions), the per-class recalls ``recall_<c>``,
    ``ht_hr_confusion`` (mean HT<->HR rate) and ``mdi_top4`` (";"-joined top four MDI
    features when the run wrote ``mdi.csv``, else "").

    ``splits``, ``feature_sets``, ``dirs`` and ``test_trials`` (comma-joined ids) are parallel
    lists, one entry per run directory written by ``hapsal train-eval``.
    """
    from hapsal.classification.claims import ht_hr_confusion

    rows = []
    for split, fset, d, test in zip(splits, feature_sets, dirs, test_trials, strict=True):
        m = _metrics(d)
        mdi = Path(d) / "mdi.csv"
        top4 = ";".join(pd.read_csv(mdi).sort_values("rank")["feature"][:4]) if mdi.exists() else ""
        rows.append({"split": str(split), "test_trials": test, "feature_set": fset,
                     "n_train": m["n_train"], "n_test": m["n_test"],
                     "accuracy": m["accuracy"], "ber": m["ber"],
                     **{f"recall_{c}": _nan(m["recall"][c]) for c in m["classes"]},
                     "ht_hr_confusion": ht_hr_confusion(m["counts"], m["classes"]),
                     "mdi_top4": top4})
    return pd.DataFrame(rows)


def _nan(x):
    return float("nan") if x is None else x


def rate_table(rates: Sequence[float], dirs: Sequence[str | Path],
               ci: Sequence[dict]) -> pd.DataFrame:
    """Training-rate sensitivity: one row per rate (Hz), sorted, with accuracy (%), BER, the
    sample counts and the subject-clustered bootstrap CI of each run (``ci``, one dict per
    run as returned by ``bootstrap_ci``)."""
    rows = []
    for rate, d, c in zip(rates, dirs, ci, strict=True):
        m = _metrics(d)
        rows.append({"rate_hz": float(rate), "feature_set": m["feature_set"],
                     "n_train": m["n_train"], "n_test": m["n_test"],
                     "accuracy_pct": 100.0 * m["accuracy"], "ber": m["ber"],
                     "accuracy_pct_low": 100.0 * c["accuracy_low"],
                     "accuracy_pct_high": 100.0 * c["accuracy_high"],
                     "ber_low": c["ber_low"], "ber_high": c["ber_high"]})
    return pd.DataFrame(rows).sort_values("rate_hz", kind="stable").reset_index(drop=True)


def ablation_table(labels: Sequence[str], dirs: Sequence[str | Path],
                   ci: Sequence[dict]) -> pd.DataFrame:
    """Label-source ablation: one row per (feature set, label source) run with accuracy (%),
    BER, their bootstrap CIs, per-class recall and sample counts; sorted by feature set."""
    rows = []
    for label, d, c in zip(labels, dirs, ci, strict=True):
        m = _metrics(d)
        rows.append({"feature_set": m["feature_set"], "labels": label,
                     "n_train": m["n_train"], "n_test": m["n_test"],
                     "n_subjects": c["n_subjects"],
                     "accuracy_pct": 100.0 * m["accuracy"], "ber": m["ber"],
                     "accuracy_pct_low": 100.0 * c["accuracy_low"],
                     "accuracy_pct_high": 100.0 * c["accuracy_high"],
                     "ber_low": c["ber_low"], "ber_high": c["ber_high"],
                     **{f"recall_{k}": _nan(m["recall"][k]) for k in m["classes"]}})
    return pd.DataFrame(rows).sort_values(["feature_set", "labels"], kind="stable",
                                          ignore_index=True)
