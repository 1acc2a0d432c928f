"""Figures of Chapter 2: wrench patterns (Fig. 2.5), confusion matrices (Figs. 2.7-2.11,
2.13) and the forward-selection curve (Fig. 2.12)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from hapsal.figures.style import BEHAVIOUR_COLOURS, plt, save

AXES = ("x", "y", "z")
AXIS_COLOURS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}


def read_confusion(path: str | Path) -> tuple[np.ndarray, list[str]]:
    """Read a normalised confusion matrix written by ``hapsal train-eval``."""
    df = pd.read_csv(path).set_index("true")
    return df.to_numpy(dtype=float), list(df.columns)


def plot_confusion(ax, matrix: np.ndarray, classes: Sequence[str], title: str) -> None:
    """Row-normalised confusion matrix (rows true, columns predicted) in percent."""
    m = np.nan_to_num(np.asarray(matrix, dtype=float)) * 100.0
    ax.imshow(m, vmin=0, vmax=100, cmap="Blues")
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            ax.text(j, i, f"{m[i, j]:.1f}", ha="center", va="center",
                    color="white" if m[i, j] > 60 else "black", fontsize=7)
    ax.set_xticks(range(len(classes)), classes)
    ax.set_yticks(range(len(classes)), classes)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title(title)


def figure_confusions(panels: Sequence[tuple[str | Path, str]], stem: str | Path) -> None:
    """One row of confusion matrices, one per (confusion.csv, title) panel."""
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.0), squeeze=False)
    for ax, (path, title) in zip(axes[0], panels, strict=True):
        m, classes = read_confusion(path)
        plot_confusion(ax, m, classes, title)
    fig.tight_layout()
    save(fig, stem)


def figure_forward_selection(table: pd.DataFrame, stem: str | Path, marks: Sequence[int]) -> None:
    """Accuracy and BER vs number of MDI-ranked features (Fig. 2.12)."""
    fig, ax = plt.subplots(figsize=(6.0, 3.2))
    n = table["n_features"].to_numpy()
    ax.plot(n, table["accuracy"] * 100, "o-", ms=3, label="accuracy (%)")
    if {"acc_lo", "acc_hi"} <= set(table.columns):
        ax.fill_between(n, table["acc_lo"] * 100, table["acc_hi"] * 100, alpha=0.2)
    ax.set_xlabel("number of features (MDI order)")
    ax.set_ylabel("accuracy (%)")
    ax2 = ax.twinx()
    ax2.plot(n, table["ber"], "s--", ms=3, color="tab:red", label="BER")
    ax2.set_ylabel("BER")
    for k in marks:
        if k in set(n):
            ax.axvline(k, color="0.8", lw=0.8, zorder=0)
    ax.set_title("Forward selection by MDI rank (WPB)")
    fig.tight_layout()
    save(fig, stem)


def _shade(ax, segments: pd.DataFrame) -> None:
    for row in segments.itertuples():
        ax.axvspan(row.t_start, row.t_end, color=BEHAVIOUR_COLOURS.get(row.behaviour, "0.9"),
                   alpha=0.5, lw=0)


def figure_wrench_patterns(
    tables: Sequence[str | Path], segments: Sequence[str | Path], titles: Sequence[str],
    stem: str | Path, partners: Sequence[str] = ("E", "S"),
) -> None:
    """Figure 2.5: F, tau^c, tau^m, tau per partner and tau_SUM, behaviour-shaded."""
    rows = [("F", "F (N)"), ("tau_c", "τ^c (N·m)"), ("tau_m", "τ^m (N·m)"),
            ("tau", "τ (N·m)"), ("tau_SUM", "τ_SUM (N·m)")]
    fig, axes = plt.subplots(len(rows), len(tables), figsize=(5.0 * len(tables), 9.0),
                             sharex="col", squeeze=False)
    for col, (tpath, spath, title) in enumerate(zip(tables, segments, titles, strict=True)):
        t = pd.read_parquet(tpath)
        seg = pd.read_csv(spath)
        time = t["time"].to_numpy()
        for r, (name, ylabel) in enumerate(rows):
            ax = axes[r, col]
            _shade(ax, seg)
            if name == "tau_SUM":
                for a in AXES:
                    ax.plot(time, t[f"tau_SUM_{a}"], color=AXIS_COLOURS[a], lw=0.7, label=a)
            else:
                for K, style in zip(partners, ("-", "--"), strict=False):
                    for a in AXES:
                        ax.plot(time, t[f"{name}_{K}_{a}"], style, color=AXIS_COLOURS[a],
                                lw=0.7, label=f"{K} {a}")
            ax.set_ylabel(ylabel)
            if r == 0:
                ax.set_title(title)
        axes[-1, col].set_xlabel("time (s)")
    axes[0, 0].legend(ncol=2, fontsize=6, loc="upper left")
    axes[-1, 0].legend(ncol=3, fontsize=6, loc="upper left")
    fig.tight_layout()
    save(fig, stem)


def chapter2_figures(results: str | Path, out_dir: str | Path, marks: Sequence[int]) -> None:
    """Figures 2.7-2.13 from the classification outputs under ``results``."""
    r = Path(results)
    out = Path(out_dir)
    c = r / "hhi" / "classification"
    figure_confusions([(c / "FSB_rf/confusion.csv", "FSB"), (c / "FPB_rf/confusion.csv", "FPB")],
                      out / "fig2_7_force_sets")
    figure_confusions([(c / "TSB_rf/confusion.csv", "TSB"), (c / "TPB_rf/confusion.csv", "TPB")],
                      out / "fig2_8_torque_sets")
    figure_confusions([(c / "WSB_rf/confusion.csv", "WSB"), (c / "WPB_rf/confusion.csv", "WPB")],
                      out / "fig2_9_wrench_sets")
    figure_confusions([(c / "WPB_svm/confusion.csv", "SVM (WPB)"),
                       (c / "WPB_mlp/confusion.csv", "MLP (WPB)")], out / "fig2_10_svm_mlp")
    figure_confusions([(r / "tables/loso_confusion_hhi.csv", "L1O mean (WPB)")],
                      out / "fig2_11_loso")
    fwd = pd.read_csv(r / "tables/forward_selection_hhi.csv")
    figure_forward_selection(fwd, out / "fig2_12_forward_selection", marks)
    best = int(fwd.loc[fwd["accuracy"].idxmax(), "n_features"])
    picks = [k for k in marks if k in set(fwd["n_features"])]
    picks = sorted(set(picks + [best]), reverse=True)
    figure_confusions(
        [(r / f"hhi/forward/{k}/confusion.csv", f"{k} features" + (" (optimum)" if k == best
                                                                    else "")) for k in picks],
        out / "fig2_13_selected_subsets",
    )
