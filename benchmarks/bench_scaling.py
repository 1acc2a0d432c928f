"""Section 4: scaling with the number of subjects (per-subject stages, L1O fits); see run.py."""


import argparse
import math
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT / "src") not in sys.path:  # run from a checkout without `pip install -e`
    sys.path.insert(0, str(ROOT / "src"))

from hapsal.features.sets import feature_set  # noqa: E402

if str(ROOT / "benchmarks") not in sys.path:  # workflow_bench.py sits next to this file
    sys.path.insert(0, str(ROOT / "benchmarks"))
from bench_online import synthetic_wpb_dataset  # noqa: E402


# ============================================================== 4. scaling
def run_subject_stages(
    cfg: dict, subject: str, seed: int, trials: list[tuple[str, str]], workdir: Path
) -> tuple[dict[str, float], pd.DataFrame]:
    """Run the per-subject pHHI stages in-process on one subject, timing each.

    Stages as in the workflow: ``simulate`` (twin + writing raw Parquet/JSON, like
    ``hapsal simulate-hhi``), ``torque`` (``load_trial`` validation + ``torque_table``),
    ``segment`` (``segment_trial``) and ``features``
    (``hapsal.features.table.build_labelled_table``, what ``hapsal features`` runs).
    Intermediate tables stay in memory (no Parquet between torque, segment and features).
    Returns ``({stage: seconds}, features)`` with the labelled feature rows (``subject,
    trial, scenario, time, label`` + 40 metrics) at the recording rate.
    """
    from hapsal.config_models import typed
    from hapsal.features.table import build_labelled_table
    from hapsal.io.atomic import write_json, write_parquet
    from hapsal.io.readers import load_trial
    from hapsal.segmentation.auto import expected_sequence, segment_trial
    from hapsal.torque.summation import torque_trial
    from hapsal.twin.hhi import simulate_subject

    out = Path(workdir) / subject
    t: dict[str, float] = {}
    t0 = time.perf_counter()
    sims = simulate_subject(typed("twin_hhi", cfg["twin_hhi"]), subject, seed, trials)
    for sim in sims:
        write_parquet(sim.data, out / f"{sim.meta['trial']}.parquet")
        write_json(sim.meta, out / f"{sim.meta['trial']}.json")
    t["simulate"] = time.perf_counter() - t0
    del sims
    t0 = time.perf_counter()
    tables = []
    io_cfg = typed("io", cfg["io"])  # the stages take their sections typed
    for tid, _ in trials:
        raw, meta = load_trial(out / f"{tid}.parquet", "hhi", io_cfg)
        tables.append(torque_trial(raw, meta, ("E", "S")))
    t["torque"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    seg_cfg = typed("segmentation", cfg["segmentation"])
    segs = [segment_trial(tab, expected_sequence("hhi", side["scenario"]), seg_cfg, "hhi")
            for tab, side in tables]
    t["segment"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    feats, _ = build_labelled_table(
        ((tab, seg, side) for (tab, side), seg in zip(tables, segs, strict=True)),
        ("E", "S"), float(cfg["features"]["eps"]), where=f"benchmark subject {subject}")
    t["features"] = time.perf_counter() - t0
    return t, feats


def bench_subject_stages(
    cfg: dict,
    seeds: Sequence[tuple[str, int]],
    n_trials: int | None = None,
    sizes: Sequence[int] = (6, 12, 24),
) -> tuple[dict[str, Any], pd.DataFrame]:
    """Section 4a: per-subject stage cost measured on ``seeds`` [(subject, seed), ...].

    ``n_trials`` (default: all 12 of ``hhi.trial_order``) limits the trials per subject; the
    per-subject cost is then scaled by ``12 / n_trials`` (stated in the result). Per-subject
    stages are independent jobs, so the projected total for N subjects is N x the mean
    measured per-subject cost (sequential, one core). Returns the result and the pooled
    labelled features of the measured subjects (used by :func:`bench_l1o`).
    """
    order = list(cfg["hhi"]["trial_order"])
    all_trials = [(f"T{i + 1:02d}", sc) for i, sc in enumerate(order)]
    trials = all_trials[: n_trials or len(all_trials)]
    scale = len(all_trials) / len(trials)
    per_subject, feats = [], []
    with tempfile.TemporaryDirectory(prefix="hapsal_bench_") as tmp:
        for subject, seed in seeds:
            t, f = run_subject_stages(cfg, subject, int(seed), trials, Path(tmp))
            per_subject.append({"subject": subject, **{k: v * scale for k, v in t.items()},
                                "total": sum(t.values()) * scale,
                                "labelled_rows": int(len(f) * scale)})
            feats.append(f)
    df = pd.DataFrame(per_subject)
    stages = [c for c in df.columns if c not in ("subject", "labelled_rows")]
    mean = {s: float(df[s].mean()) for s in stages}
    cv = float(df["total"].std(ddof=1) / df["total"].mean()) if len(df) > 1 else float("nan")
    res = {
        "subjects": per_subject,
        "trials_measured_per_subject": len(trials),
        "scaled_to_trials": len(all_trials),
        "mean_s_per_subject": mean,
        "cv_total": cv,
        "projected_total_s": {str(n): mean["total"] * n for n in sizes},
        "note": "projection = N x measured mean per-subject cost (independent per-subject "
                "jobs, run one after another on one core)",
    }
    return res, pd.concat(feats, ignore_index=True)


def l1o_pool(
    dataset: Path, measured: pd.DataFrame | None, source_rate_hz: float, rate_hz: float | None,
    partners: tuple[str, str] = ("E", "S"), seed: int = 0,
) -> tuple[pd.DataFrame, float, str]:
    """The WPB pool the L1O fits draw from, and its labelled rows per subject.

    Preference: ``dataset`` (``results/hhi/dataset.parquet``, already decimated), else the
    features of the subjects measured in section 4a decimated to ``rate_hz`` with
    :func:`hapsal.classification.models.decimate`, else synthetic features (3 000 rows per
    subject assumed).
    """
    from hapsal.classification.models import decimate

    names = feature_set("WPB", partners=partners)
    if Path(dataset).is_file():
        df = pd.read_parquet(dataset, columns=["subject", "trial", "label", *names])
        per = float(df.groupby("subject").size().mean())
        return df, per, str(dataset)
    if measured is not None and len(measured):
        df = decimate(measured, source_rate_hz, rate_hz)
        per = float(df.groupby("subject").size().mean())
        return df, per, f"section 4a features decimated to {rate_hz} Hz"
    df = synthetic_wpb_dataset(6000, seed, partners)
    return df, 3000.0, "synthetic"


def resample_rows(pool: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` row indices into ``pool`` (without replacement while the pool suffices)."""
    m = len(pool)
    if n <= m:
        return np.sort(rng.choice(m, n, replace=False))
    return np.concatenate([np.arange(m), rng.choice(m, n - m, replace=True)])


def bench_l1o(
    pool: pd.DataFrame,
    rows_per_subject: float,
    sizes: Sequence[int] = (6, 12, 24),
    n_estimators: int = 100,
    rf_params: dict | None = None,
    seed: int = 20210601,
    partners: tuple[str, str] = ("E", "S"),
) -> dict[str, Any]:
    """Section 4b: RF fit time of one L1O fold for N subjects; total = N folds x fit time.

    The training set of one fold has ``(N - 1) x rows_per_subject`` rows drawn from ``pool``
    (WPB features + label). Rows drawn twice get a tiny jitter (sd 1e-4, clipped to
    [0, 1]) so that a duplicate acts like a new sample instead of collapsing into its
    copy's leaf. With ``n_estimators`` below the configured 100 trees the measured fit
    time is scaled by ``100 / n_estimators`` (tree fits are independent and sequential at
    ``n_jobs=1``); ``scaled_from_trees`` records it.
    """
    from hapsal.classification.models import make_classifier

    names = feature_set("WPB", partners=partners)
    X_pool = pool[names].to_numpy(dtype=float)
    y_pool = pool["label"].astype(str).to_numpy()
    params = dict(rf_params or {})
    full_trees = int(params.get("n_estimators", 100))
    params["n_estimators"] = n_estimators
    rng = np.random.default_rng(seed)
    rows = []
    for n_subj in sizes:
        n_rows = int(round((n_subj - 1) * rows_per_subject))
        idx = resample_rows(X_pool, n_rows, rng)
        X = X_pool[idx].copy()
        dup = np.arange(n_rows) >= len(X_pool)
        X[dup] = np.clip(X[dup] + rng.normal(0.0, 1e-4, (int(dup.sum()), X.shape[1])), 0, 1)
        model = make_classifier("rf", params, seed)
        c0, t0 = time.process_time(), time.perf_counter()
        model.fit(X, y_pool[idx])
        fit = (time.perf_counter() - t0) * full_trees / n_estimators
        # CPU time of this process (all its threads): robust to other load at n_jobs=1
        fit_cpu = (time.process_time() - c0) * full_trees / n_estimators
        rows.append({"subjects": int(n_subj), "folds": int(n_subj), "train_rows": n_rows,
                     "resampled_rows": int(dup.sum()), "fit_s": fit, "fit_cpu_s": fit_cpu,
                     "total_l1o_s": fit * n_subj})
    base = rows[0]
    for r in rows:
        r["total_vs_first"] = r["total_l1o_s"] / base["total_l1o_s"]
        r["subjects_vs_first"] = r["subjects"] / base["subjects"]
    return {"sizes": rows, "rows_per_subject": rows_per_subject,
            "n_estimators_fitted": n_estimators, "scaled_from_trees": n_estimators != full_trees,
            "trees": full_trees}


def print_scaling(stages: dict[str, Any], l1o: dict[str, Any], pool_source: str) -> None:
    """Print section 4."""
    print(f"(a) per-subject pHHI stages, measured in-process on {len(stages['subjects'])} "
          f"subjects x {stages['trials_measured_per_subject']} trials"
          + ("" if stages["trials_measured_per_subject"] == stages["scaled_to_trials"]
             else f" (scaled to {stages['scaled_to_trials']} trials)"))
    keys = [k for k in stages["mean_s_per_subject"]]
    print("  " + f"{'subject':<10s}" + "".join(f"{k:>11s}" for k in keys) + f"{'rows':>9s}")
    for s in stages["subjects"]:
        print("  " + f"{s['subject']:<10s}" + "".join(f"{s[k]:>11.2f}" for k in keys)
              + f"{s['labelled_rows']:>9d}")
    m = stages["mean_s_per_subject"]
    print("  " + f"{'mean':<10s}" + "".join(f"{m[k]:>11.2f}" for k in keys))
    print(f"  per-subject total varies by CV {stages['cv_total']:.1%} across subjects")
    print("  projected sequential total (N x measured per-subject cost; a projection, not "
          "a run):")
    for n, v in stages["projected_total_s"].items():
        print(f"    {n:>3s} subjects: {v:8.1f} s  ({v / 60:.1f} min on one core)")
    print(f"(b) leave-one-subject-out RF fits (pool: {pool_source}, "
          f"{l1o['rows_per_subject']:.0f} labelled rows per subject)")
    if l1o["scaled_from_trees"]:
        print(f"  fitted {l1o['n_estimators_fitted']} trees, times scaled to {l1o['trees']}")
    print(f"  {'subjects':>8s} {'folds':>6s} {'train rows':>11s} {'resampled':>10s} "
          f"{'fit s/fold':>11s} {'fit CPU s':>10s} {'L1O total s':>12s} {'x first':>8s}")
    for r in l1o["sizes"]:
        print(f"  {r['subjects']:>8d} {r['folds']:>6d} {r['train_rows']:>11d} "
              f"{r['resampled_rows']:>10d} {r['fit_s']:>11.2f} {r['fit_cpu_s']:>10.2f} "
              f"{r['total_l1o_s']:>12.1f} {r['total_vs_first']:>8.1f}")
    r0, r1 = l1o["sizes"][0], l1o["sizes"][-1]
    if r1["subjects"] != r0["subjects"]:
        k = math.log(r1["total_vs_first"]) / math.log(r1["subjects_vs_first"])
        k_cpu = (math.log(r1["subjects"] * r1["fit_cpu_s"] / (r0["subjects"] * r0["fit_cpu_s"]))
                 / math.log(r1["subjects_vs_first"]))
        print(f"  measured growth: L1O total ~ N^{k:.2f} between {r0['subjects']} and "
              f"{r1['subjects']} subjects (N^{k_cpu:.2f} in CPU time; folds ~ N; the fit time "
              "grows with the training rows)")
        l1o["growth_exponent"] = k
        l1o["growth_exponent_cpu"] = k_cpu



def run_l1o(args: argparse.Namespace, cfg: dict, feats: pd.DataFrame | None,
            trees: int) -> dict[str, Any]:
    """Section 4b on the pool of ``results/hhi/dataset.parquet`` (or ``feats``)."""
    rate = cfg["classification"]["hhi"].get("rate_hz")
    pool, per, psrc = l1o_pool(args.results / "hhi" / "dataset.parquet", feats,
                               float(cfg["hhi"]["sample_rate_hz"]), rate, seed=args.seed)
    l1o = bench_l1o(pool, per, n_estimators=trees,
                    rf_params=cfg["classification"]["models"]["rf"],
                    seed=int(cfg["classification"]["seed"]))
    l1o["pool"] = psrc
    r0, r1 = l1o["sizes"][0], l1o["sizes"][-1]
    l1o["growth_exponent"] = (math.log(r1["total_vs_first"]) / math.log(r1["subjects_vs_first"])
                              if r1["subjects"] != r0["subjects"] else float("nan"))
    return l1o
