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
