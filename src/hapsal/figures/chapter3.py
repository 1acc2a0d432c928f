"""Figures of Chapter 3: confusion matrix (Fig. 3.7), online C3 trials (Fig. 3.9) and task
metrics with significance brackets (Fig. 3.10)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.figures.chapter2 import figure_confusions
from hapsal.figures.style import plt, save
from hapsal.torque.summation import sensor_to_object

if TYPE_CHECKING:
    from hapsal.config_models import Io

PRED_NAMES = {0: "None", 1: "WH", 2: "CD", 3: "CP"}
METRICS = (("V_AVE", "V_AVE (m/s)"), ("TCT", "TCT (s)"), ("F_H_AVE", "F_H_AVE (N)"),
           ("P_AVE", "P_AVE (W)"))


#: ground-truth shading as in Fig. 3.9 (WH yellow, CD grey, CP pink)
SHADE = {"WH": "#fff3b0", "CD": "#d9d9d9", "CP": "#f7c6d9"}
#: our extra condition, drawn hatched and labelled as ours
OURS = {"C3_oracle": "C3_oracle (ours)"}


TRUTH_SUFFIX = ".truth.csv"


def _trial_key(path: Path) -> tuple[str, str]:
    """(subject, trial) of a trial file ``<subject>/<trial>.<ext>`` or of its ground truth
    ``<subject>/<trial>.truth.csv`` (the twins' layout)."""
    name = path.name[: -len(TRUTH_SUFFIX)] if path.name.endswith(TRUTH_SUFFIX) else path.stem
    return path.parent.name, name


def match_truth(trials: Sequence[str | Path],
                truth: Sequence[str | Path] = ()) -> list[Path | None]:
    """The ground-truth file of each trial (or None), matched by subject folder and trial
    name: ``<subject>/<trial>.truth.csv`` belongs to ``<subject>/<trial>.parquet``. A truth
    file that matches no trial, or two for one trial, is a one-line error."""
    by_key: dict[tuple[str, str], Path] = {}
    fix = "Fix: give one <subject>/<trial>.truth.csv per drawn trial, or none."
    for f in map(Path, truth):
        key = _trial_key(f)
        if not f.name.endswith(TRUTH_SUFFIX):
            raise ValueError(f"{f}: --truth: not a <trial>{TRUTH_SUFFIX} file. {fix}")
        if key in by_key:
            raise ValueError(f"{f}: --truth: a second ground truth of {'/'.join(key)}. {fix}")
        by_key[key] = f
    keys = [_trial_key(Path(t)) for t in trials]
    for key, f in by_key.items():
        if key not in keys:
            raise ValueError(f"{f}: --truth: no trial {'/'.join(key)} among --trials. {fix}")
    return [by_key.get(k) for k in keys]


def read_online_trial(path: str | Path, io_cfg: Io | None = None,
                      subject: str | None = None) -> tuple[pd.DataFrame, dict]:
    """A Fig. 3.9 trial as (table, sidecar): the twin's Parquet and JSON as written, or,
    with the subject's io (``io_cfg``: a recorded subject), read through
    :func:`hapsal.io.readers.load_trial` like its torque job, so a trial in any documented
    format (CSV, units, a sidecar completed from import.yaml) draws the same figure."""
    path = Path(path)
    if io_cfg is None:
        return pd.read_parquet(path), json.loads(path.with_suffix(".json").read_text())
    from hapsal.io.readers import load_trial

    return load_trial(path, "hri", io_cfg, subject)


def figure_online_trials(trials: Sequence[str | Path], stem: str | Path,
                         truth: Sequence[str | Path] = (), io_cfg: Io | None = None,
                         subject: str | None = None) -> None:
    """Figure 3.9: human and robot xy forces (object frame) with raw and voted predictions.

    The ground-truth behaviour of a trial, if ``truth`` holds its ``<trial>.truth.csv``
    (:func:`match_truth`; simulated trials), is shaded as in the paper; a trial without one
    is drawn unshaded. Vertical lines mark the logged events (robot proactive: green, back
    to follower: red, new target on the screen: black dotted). ``io_cfg``/``subject``: read
    a recorded subject's trials through its io (:func:`read_online_trial`).
    """
    truths = match_truth(trials, truth)
    fig, axes = plt.subplots(2, len(trials), figsize=(4.0 * len(trials), 4.8), squeeze=False,
                             sharex="col")
    for col, path in enumerate(trials):
        t, meta = read_online_trial(path, io_cfg, subject)
        time = t["time"].to_numpy()
        segs = [] if truths[col] is None else list(pd.read_csv(truths[col]).itertuples())
        ev = meta.get("events", {})
        for ax in axes[:, col]:
            for seg in segs:
                ax.axvspan(seg.t_start, seg.t_end, color=SHADE.get(seg.behaviour, "w"),
                               lw=0, zorder=0)
            for x in ev.get("robot_proactive_s") or []:
                ax.axvline(x, color="tab:green", lw=0.8)
            for x in ev.get("robot_follower_s") or []:
                ax.axvline(x, color="tab:red", lw=0.8)
            if ev.get("target_switch_s") is not None:
                ax.axvline(ev["target_switch_s"], color="k", ls=":", lw=0.8)
        ax = axes[0, col]
        for K, colour in (("H", "tab:blue"), ("R", "tab:red")):
            F, _, _ = sensor_to_object(
                t[[f"{K}_Fx", f"{K}_Fy", f"{K}_Fz"]].to_numpy(),
                t[[f"{K}_Tx", f"{K}_Ty", f"{K}_Tz"]].to_numpy(),
                meta["sensors"][K]["position_m"], meta["sensors"][K]["rotation_sensor_to_object"],
            )
            ax.plot(time, F[:, 0], "-", color=colour, lw=0.8, label=f"F_{K}x")
            ax.plot(time, F[:, 1], "--", color=colour, lw=0.8, label=f"F_{K}y")
        ax.set_title(f"{meta.get('scenario')} / {meta.get('condition')}")
        ax.set_ylabel("force (N)")
        ax = axes[1, col]
        if "ctrl_raw_pred" in t:
            ax.vlines(time, 0, t["ctrl_raw_pred"].to_numpy(), color="tab:green", lw=0.3,
                      label="RP")
            ax.step(time, t["ctrl_proc_pred"].to_numpy(), where="post", color="tab:orange",
                    lw=1.2, label="PP")
        ax.set_yticks(list(PRED_NAMES), list(PRED_NAMES.values()))
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=6, ncol=2)
    axes[1, 0].legend(fontsize=6)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in SHADE.values()]
    fig.legend(handles, [f"truth {b}" for b in SHADE], loc="lower center", ncol=3, fontsize=6,
               frameon=False)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    save(fig, stem)


def _order(conditions) -> list[str]:
    paper = [c for c in ("C1", "C2", "C3") if c in conditions]
    return paper + sorted(c for c in conditions if c not in paper)


def figure_task_metrics(metrics: pd.DataFrame, tukey: pd.DataFrame, stem: str | Path,
                        alpha: float = 0.05, tukey_oracle: pd.DataFrame | None = None) -> None:
    """Figure 3.10: mean ± SEM per scenario and condition, brackets where Tukey p < alpha.

    Solid brackets: the paper's family (C1-C3, ``tukey``); dashed brackets: pairs with one of
    our conditions from the all-conditions family (``tukey_oracle``).  Our conditions are
    hatched and labelled "(ours)".
    """
    scenarios = sorted(metrics["scenario"].unique())
    conditions = _order(metrics["condition"].unique())
    fig, axes = plt.subplots(1, len(METRICS), figsize=(3.2 * len(METRICS), 3.0))
    width = 0.8 / max(len(conditions), 1)
    sig = [(tukey, "-")]
    if tukey_oracle is not None and len(tukey_oracle):
        ours = tukey_oracle["A"].isin(OURS) | tukey_oracle["B"].isin(OURS)
        sig.append((tukey_oracle[ours], "--"))
    for ax, (m, label) in zip(axes, METRICS, strict=True):
        # Subject means first: the unit of analysis is the subject.
        g = metrics.groupby(["scenario", "condition", "subject"])[m].mean().reset_index()
        stats = g.groupby(["scenario", "condition"])[m].agg(["mean", "sem"]).reset_index()
        top = float(np.nanmax(stats["mean"] + stats["sem"].fillna(0))) if len(stats) else 1.0
        for j, c in enumerate(conditions):
            s = stats[stats["condition"] == c].set_index("scenario").reindex(scenarios)
            x = np.arange(len(scenarios)) + (j - (len(conditions) - 1) / 2) * width
            ax.bar(x, s["mean"], width, yerr=s["sem"], capsize=2, label=OURS.get(c, c),
                   hatch="//" if c in OURS else None, edgecolor="k" if c in OURS else None,
                   lw=0.3)
        level = 0
        for i, sc in enumerate(scenarios):
            for tk, ls in sig:
                hit = tk[(tk["scenario"] == sc) & (tk["metric"] == m) & (tk["p_tukey"] < alpha)]
                for row in hit.itertuples():
                    a, b = conditions.index(row.A), conditions.index(row.B)
                    xa = i + (a - (len(conditions) - 1) / 2) * width
                    xb = i + (b - (len(conditions) - 1) / 2) * width
                    y = top * (1.05 + 0.08 * (level % 5))
                    ax.plot([xa, xa, xb, xb], [y * 0.98, y, y, y * 0.98], color="k", lw=0.7,
                            ls=ls)
                    ax.text((xa + xb) / 2, y, "*", ha="center", va="bottom")
                    level += 1
        ax.set_xticks(range(len(scenarios)), scenarios)
        ax.set_ylabel(label)
    axes[0].legend(fontsize=6)
    fig.tight_layout()
    save(fig, stem)


def chapter3_figures(confusion: str | Path, trials: Sequence[str | Path], metrics: str | Path,
                     tukey: str | Path, out_dir: str | Path,
                     tukey_oracle: str | Path | None = None,
                     truth: Sequence[str | Path] = (), io_cfg: Io | None = None,
                     subject: str | None = None) -> None:
    """Figures 3.7, 3.9 and 3.10 from exactly these files (``truth``: the ground truth of
    some of ``trials``, shaded in Fig. 3.9; ``io_cfg``/``subject``: the trials' subject is
    recorded, read through its io)."""
    out = Path(out_dir)
    figure_confusions([(confusion, "RF, WPB (WH/CD/CP)")], out / "fig3_7_confusion")
    figure_online_trials(trials, out / "fig3_9_online_c3", truth, io_cfg, subject)
    figure_task_metrics(pd.read_csv(metrics), pd.read_csv(tukey), out / "fig3_10_task_metrics",
                        tukey_oracle=None if tukey_oracle is None else pd.read_csv(tukey_oracle))


def figure_handover_sensitivity(table: pd.DataFrame, trials: pd.DataFrame,
                                stem: str | Path) -> None:
    """Ours: F_H_AVE and P_AVE reduction vs C1 against the forced hand-over time (lines, one
    per condition; the measured hand-over's median as an open marker), beside the measured
    hand-over times (strip, hapsal.hri.handover_sensitivity)."""
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True)
    colours = {"C3": "tab:blue", "C3_oracle": "tab:orange"}
    for ax, metric in zip(axes[:2], ("F_H_AVE", "P_AVE"), strict=True):
        col = f"{metric}_reduction_vs_C1_pct"
        for cond, g in table.groupby("condition", sort=True):
            f = g[g["handover"] == "forced"].sort_values("forced_handover_s")
            c = colours.get(cond, "k")
            ax.plot(f["forced_handover_s"], f[col], "o-", color=c,
                    label=f"{OURS.get(cond, cond)} forced")
            m = g[g["handover"] == "measured"]
            if len(m):
                ax.plot(m["handover_median_s"], m[col], "s", mfc="none", color=c, ms=9,
                        label=f"{OURS.get(cond, cond)} measured (median)")
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel("first hand-over (s after the start)")
        ax.set_ylabel(f"{metric} reduction vs C1 (%)")
        ax.set_title(metric)
    axes[0].legend(fontsize=7)
    meas = trials[trials["forced_handover_s"].isna() & (trials["condition"] != "C1")]
    conds = sorted(meas["condition"].unique())
    for i, cond in enumerate(conds):
        h = meas.loc[meas["condition"] == cond, "handover_s"].dropna().to_numpy()
        axes[2].plot(h, np.full(h.size, i) + np.linspace(-0.15, 0.15, h.size), "o",
                     color=colours.get(cond, "k"), alpha=0.7)
    axes[2].set_yticks(range(len(conds)), [OURS.get(c, c) for c in conds])
    axes[2].set_ylim(-0.5, max(len(conds), 1) - 0.5)
    axes[2].set_xlabel("measured first hand-over (s)")
    axes[2].set_title("hand-over times (ours, twin)")
    save(fig, stem)
