"""Figures of Chapter 2: wrench patterns (Fig. 2.5), confusion matrices (Figs. 2.7-2.11,
2.13) and the forward-selection curve (Fig. 2.12)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from hapsal.figures.style import BEHAVIOUR_COLOURS, plt, save
from hapsal.protocol import FEATURE_SET_NAMES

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


BEHAVIOUR_NAMES = {"HT": "harmonious translation", "CT": "conflicting translation",
                   "HR": "harmonious rotation", "CR": "conflicting rotation"}
PARTNER_NAMES = {"E": "experimenter", "S": "subject"}


def _shade(ax, segments: pd.DataFrame) -> None:
    for row in segments.itertuples():
        ax.axvspan(row.t_start, row.t_end, color=BEHAVIOUR_COLOURS.get(row.behaviour, "0.9"),
                   alpha=0.5, lw=0)


def _wrench_legend(fig, partners: Sequence[str], styles: Sequence[str]) -> None:
    """One legend for the whole figure: behaviour shading, axis colours, partner styles."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(color=BEHAVIOUR_COLOURS[b], alpha=0.5, label=f"{b}: {name}")
               for b, name in BEHAVIOUR_NAMES.items()]
    handles += [Line2D([], [], color="k", ls=st, lw=0.9, label=f"{K}: {PARTNER_NAMES.get(K, K)}")
                for K, st in zip(partners, styles, strict=False)]
    handles += [Line2D([], [], color=AXIS_COLOURS[a], lw=1.2, label=f"{a} axis") for a in AXES]
    fig.legend(handles=handles, loc="upper center", ncol=5, fontsize=7, frameon=False)


def figure_wrench_patterns(
    tables: Sequence[str | Path], segments: Sequence[str | Path], titles: Sequence[str],
    stem: str | Path, partners: Sequence[str] = ("E", "S"),
) -> None:
    """Figure 2.5: F, tau^c, tau^m, tau per partner and tau_SUM, behaviour-shaded.

    Axis labels use the paper's notation (F, τ^c, τ^m, τ = τ^c + τ^m of eq. 2.1, τ_SUM =
    τ_E + τ_S; object frame); one legend names the shading (HT, CT, HR, CR), the axis
    colours and the partners' line styles.
    """
    rows = [("F", r"$F$ (N)"), ("tau_c", r"$\tau^c$ (N$\cdot$m)"),
            ("tau_m", r"$\tau^m$ (N$\cdot$m)"), ("tau", r"$\tau = \tau^c + \tau^m$ (N$\cdot$m)"),
            ("tau_SUM", r"$\tau_{SUM} = \tau_E + \tau_S$ (N$\cdot$m)")]
    styles = ("-", "--")
    fig, axes = plt.subplots(len(rows), len(tables), figsize=(5.0 * len(tables), 9.6),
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
                    ax.plot(time, t[f"tau_SUM_{a}"], color=AXIS_COLOURS[a], lw=0.7)
            else:
                for K, style in zip(partners, styles, strict=False):
                    for a in AXES:
                        ax.plot(time, t[f"{name}_{K}_{a}"], style, color=AXIS_COLOURS[a],
                                lw=0.7)
            ax.set_ylabel(ylabel)
            if r == 0:
                ax.set_title(title)
        axes[-1, col].set_xlabel("time $t$ (s)")
    _wrench_legend(fig, partners, styles)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, stem)


FEATURE_SET_ORDER = FEATURE_SET_NAMES  # the six sets, in the paper's order


def figure_repeated_splits(table: pd.DataFrame, stem: str | Path,
                           default_runs: pd.DataFrame | None = None) -> None:
    """Accuracy and BER of every feature set over the K repeated trial splits.

    One grey line per split joins its feature sets (the claims compare sets within a split);
    boxes show the spread; the default split of the paper table is marked in red.
    """
    sets = [s for s in FEATURE_SET_ORDER if s in set(table["feature_set"])]
    x = np.arange(len(sets))
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.4))
    k = table["split"].nunique()
    for ax, (col, scale, label) in zip(
            axes, (("accuracy", 100.0, "accuracy (%)"), ("ber", 1.0, "BER")), strict=True):
        wide = table.pivot(index="split", columns="feature_set", values=col)[sets] * scale
        for _, row in wide.iterrows():
            ax.plot(x, row.to_numpy(), "-", color="0.75", lw=0.6, zorder=1)
        ax.boxplot([wide[s].to_numpy() for s in sets], positions=x, widths=0.45,
                   showfliers=False, zorder=2)
        ax.scatter(np.repeat(x, len(wide)), wide.to_numpy().T.ravel(), s=8, color="tab:blue",
                   zorder=3, label=f"one of K = {k} splits")
        if default_runs is not None:
            d = default_runs.set_index("run")
            vals = [d.loc[f"{s}_rf", "accuracy_pct" if col == "accuracy" else "ber"]
                    for s in sets]
            ax.scatter(x, vals, marker="D", s=18, color="tab:red", zorder=4,
                       label="default split (paper table)")
        ax.set_xticks(x, sets)
        ax.set_ylabel(label)
        ax.set_xlabel("feature set (random forest)")
    axes[0].legend(fontsize=7, loc="lower right")
    fig.suptitle(f"Chapter 2 feature sets over {k} repeated trial splits")
    fig.tight_layout()
    save(fig, stem)


def figure_rate_sensitivity(table: pd.DataFrame, stem: str | Path,
                            default_rate_hz: float | None = None) -> None:
    """WPB accuracy (95% subject-clustered bootstrap CI) and BER vs training rate."""
    fig, ax = plt.subplots(figsize=(5.0, 3.2))
    r = table["rate_hz"].to_numpy(float)
    acc = table["accuracy_pct"].to_numpy(float)
    err = np.vstack([acc - table["accuracy_pct_low"], table["accuracy_pct_high"] - acc])
    ax.errorbar(r, acc, yerr=err, fmt="o-", ms=4, capsize=3, label="accuracy (95% CI)")
    ax.set_xscale("log")
    ax.set_xticks(r, [f"{v:g}" for v in r])
    ax.minorticks_off()
    ax.set_xlabel("training / test rate (Hz; features computed at 1 kHz)")
    ax.set_ylabel("WPB accuracy (%)")
    ax2 = ax.twinx()
    ber = table["ber"].to_numpy(float)
    ax2.plot(r, ber, "s--", ms=3, color="tab:red", label="BER")
    ax2.set_ylabel("BER")
    # Same span on both axes (10 accuracy points = 0.10 BER, or more if the data need it)
    # so that a flat curve looks flat.
    lo, hi = float((acc - err[0]).min()), float((acc + err[1]).max())
    span = max(10.0, hi - lo + 2.0, 100.0 * (ber.max() - ber.min()) + 2.0)
    mid = 0.5 * (lo + hi)
    ax.set_ylim(mid - span / 2, mid + span / 2)
    bmid = 0.5 * (ber.min() + ber.max())
    ax2.set_ylim(bmid - span / 200.0, bmid + span / 200.0)
    if default_rate_hz:
        ax.axvline(default_rate_hz, color="0.8", lw=0.8, zorder=0, label="default rate")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="lower left")
    ax.set_title("Training-rate sensitivity (WPB, default split)")
    fig.tight_layout()
    save(fig, stem)


def chapter2_figures(results: str | Path, out_dir: str | Path, marks: Sequence[int]) -> None:
    """Figures 2.7-2.13 from the classification outputs under ``results`` (the workflow's
    layout; the rule passes its declared inputs to :func:`chapter2_figures_from`)."""
    r = Path(results)
    c = r / "hhi" / "classification"
    forward = r / "tables/forward_selection_hhi.csv"
    runs = {f"{s}_rf": c / f"{s}_rf/confusion.csv"
            for s in FEATURE_SET_NAMES}
    runs |= {f"WPB_{m}": c / f"WPB_{m}/confusion.csv" for m in ("svm", "mlp")}
    # all ranked features = WPB itself, whose forest the workflow does not fit twice
    n_wpb = len(pd.read_csv(r / "tables/mdi_ranking_hhi.csv"))
    runs |= {f"forward_{int(k)}": (c / "WPB_rf" if int(k) == n_wpb
                                   else r / f"hhi/forward/{int(k)}") / "confusion.csv"
             for k in pd.read_csv(forward)["n_features"]}
    chapter2_figures_from(runs, r / "tables/loso_confusion_hhi.csv", forward, out_dir, marks)


def chapter2_figures_from(confusion: Mapping[str, str | Path], loso_confusion: str | Path,
                          forward_table: str | Path, out_dir: str | Path,
                          marks: Sequence[int]) -> None:
    """Figures 2.7-2.13 from explicit files: ``confusion`` maps run names (``FSB_rf`` ...,
    ``WPB_svm``, ``WPB_mlp``, ``forward_<n>``) to their ``confusion.csv``; the L1O mean
    confusion and the forward-selection table (``results/tables/*_hhi.csv``)."""
    def conf(run: str) -> Path:
        if run not in confusion:
            raise ValueError(f"run '{run}': no confusion matrix given. Fix: pass its "
                             "confusion.csv (hapsal figure chapter2 --names/--confusions).")
        return Path(confusion[run])

    out = Path(out_dir)
    figure_confusions([(conf("FSB_rf"), "FSB"), (conf("FPB_rf"), "FPB")],
                      out / "fig2_7_force_sets")
    figure_confusions([(conf("TSB_rf"), "TSB"), (conf("TPB_rf"), "TPB")],
                      out / "fig2_8_torque_sets")
    figure_confusions([(conf("WSB_rf"), "WSB"), (conf("WPB_rf"), "WPB")],
                      out / "fig2_9_wrench_sets")
    figure_confusions([(conf("WPB_svm"), "SVM (WPB)"),
                       (conf("WPB_mlp"), "MLP (WPB)")], out / "fig2_10_svm_mlp")
    figure_confusions([(Path(loso_confusion), "L1O mean (WPB)")], out / "fig2_11_loso")
    fwd = pd.read_csv(forward_table)
    figure_forward_selection(fwd, out / "fig2_12_forward_selection", marks)
    best = int(fwd.loc[fwd["accuracy"].idxmax(), "n_features"])
    picks = [k for k in marks if k in set(fwd["n_features"])]
    picks = sorted(set(picks + [best]), reverse=True)
    figure_confusions(
        [(conf(f"forward_{k}"), f"{k} features" + (" (optimum)" if k == best else ""))
         for k in picks],
        out / "fig2_13_selected_subsets",
    )
