"""Performance benchmarks of the hapsal pipeline (issue "Performance").

Run from the repository root::

    .venv/bin/python benchmarks/run.py [--quick] [--scaling] [--noop DIR]
        [--plan 12 24 100 --jobs 2 50] [--skip-basic] [--json benchmarks/last_run.json]
    .venv/bin/python benchmarks/run.py --all DIR --json benchmarks/last_run.json  # all of it

This file is the runner; each section lives in a module of its own next to it
(``calibrate.py``, ``bench_features.py``, ``bench_online.py``, ``bench_stages.py``,
``bench_scaling.py``; sections 5-6 in ``workflow_bench.py``; shared helpers in
``bench_common.py``). Sections (see benchmarks/README.md for what each number means):

0. ``--calibrate``: the host-speed calibration (a pipeline forest on a fixed table and a
   pure-Python 1 kHz loop, CPU seconds); the summary then gives the default run's job time
   and the no-op as multiples of the calibration forest.

1. Feature extraction throughput: ``metrics_from_torque_table`` (40 metrics, Section 2.3 /
   2.4.1, vectorised) on one realistic torque table, in samples/s, against a memory-bound
   numpy baseline that reads the same input columns and writes an output of the same size,
   in the same process and run (target: metrics >= 30 % of the baseline).
2. Online classification step latency in the 125 Hz loop (Section 3.2.2.1.1): one-sample
   plane-based features + prediction with ``FastForest`` (ONNX Runtime) and with plain
   scikit-learn ``predict`` on a 100-tree entropy forest trained on WPB features; p50/p99
   (target: FastForest p99 <= 0.5 ms) and an exact-agreement check on the whole test set.
3. Per-stage wall time and peak memory from Snakemake's ``results/benchmarks/<rule>/*.tsv``.
4. ``--scaling``: measured per-subject cost of the per-subject pHHI stages (twin, torque,
   segmentation, features) projected to 6/12/24 subjects, and measured random-forest fit
   times for leave-one-subject-out (L1O) training sets of 6/12/24 subjects.
5. ``--noop DIR``: a no-op rerun of the finished run in DIR (``snakemake -n`` and
   ``snakemake --cores 2``), split into interpreter start, Snakemake imports, workflow
   parse and DAG/metadata checks; ``snakemake -n`` after editing one subject's sheet row.
6. ``--plan N [N ...] [--jobs J ...]``: cluster time of the default analyses for N pHHI
   subjects at J parallel jobs, from the finished run's per-job times and the DAG of
   ``snakemake --dag``, with the per-job fixed costs (``hapsal train-eval`` start, Snakemake
   start-up) measured and the scheduler latency a parameter (``--latency``).

Every timing is best-of-N (throughput) or a per-call distribution (latency) with
``time.perf_counter``; every random draw comes from ``numpy.random.default_rng(seed)``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT / "src") not in sys.path:  # run from a checkout without `pip install -e`
    sys.path.insert(0, str(ROOT / "src"))

from hapsal.config import load_config  # noqa: E402

if str(ROOT / "benchmarks") not in sys.path:  # workflow_bench.py sits next to this file
    sys.path.insert(0, str(ROOT / "benchmarks"))
import workflow_bench as wb  # noqa: E402
from bench_common import (  # noqa: E402, F401  (re-exported: tests and callers use run.X)
    AXES,
    FEATURE_RATIO_TARGET,
    ONLINE_P99_TARGET_MS,
    RSS_LIMIT_MB,
    _header,
    _json_default,
    _loadavg,
    best_of,
    latency_stats,
)
from bench_features import (  # noqa: E402, F401
    bench_features,
    load_torque_table,
    memory_baseline,
    print_features,
    synthetic_torque_table,
    wrench_columns,
)
from bench_online import (  # noqa: E402, F401
    bench_online,
    load_wpb_split,
    load_wrench_samples,
    print_online,
    synthetic_wpb_dataset,
    time_online_steps,
)
from bench_scaling import (  # noqa: E402, F401
    bench_l1o,
    bench_subject_stages,
    l1o_pool,
    print_scaling,
    resample_rows,
    run_l1o,
    run_subject_stages,
)
from bench_stages import (  # noqa: E402, F401
    BENCH_COLUMNS,
    RESOURCES_LINE,
    print_stages,
    read_job_resources,
    read_stage_benchmarks,
    summarise_stages,
    with_job_resources,
)
from calibrate import calibrate, in_forests, print_calibration  # noqa: E402


# ================================================================ main
def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    """Command line (see module docstring)."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true",
                   help="smaller sizes / fewer repeats (a smoke run, not for reporting)")
    p.add_argument("--scaling", action="store_true", help="also run section 4 (minutes)")
    p.add_argument("--json", type=Path, default=None, metavar="PATH",
                   help="also write every number as JSON to PATH")
    p.add_argument("--results", type=Path, default=ROOT / "results",
                   help="results directory to read (default: the repository's results/)")
    p.add_argument("--config", type=Path, default=ROOT / "config" / "config.yaml")
    p.add_argument("--samples", type=int, default=None,
                   help="section 1 torque-table samples (default 300000; --quick 50000)")
    p.add_argument("--train-rows", type=int, default=None,
                   help="section 2 training rows, 0 = all (default 30000; --quick 5000)")
    p.add_argument("--scaling-subjects", type=int, default=2,
                   help="section 4 subjects measured (>= 2 to show a stable per-subject cost)")
    p.add_argument("--l1o-trees", type=int, default=None,
                   help="section 4b trees actually fitted (default 100; --quick 10, scaled)")
    p.add_argument("--seed", type=int, default=20210601)
    p.add_argument("--skip-basic", action="store_true",
                   help="skip sections 1-3 (run only the sections asked for)")
    p.add_argument("--noop", type=Path, default=None, metavar="DIR",
                   help="section 5: time a no-op rerun of the finished run in DIR")
    p.add_argument("--repeat", type=int, default=3,
                   help="sections 5/6: timed runs per command, best kept (default 3)")
    p.add_argument("--plan", type=int, nargs="+", default=None, metavar="N",
                   help="section 6: cluster time for N pHHI subjects (e.g. 12 24 100)")
    p.add_argument("--jobs", type=int, nargs="+", default=[2, 50], metavar="J",
                   help="section 6: parallel jobs (default 2 50)")
    p.add_argument("--latency", type=float, default=10.0, metavar="S",
                   help="section 6: scheduler latency per SLURM job in s (default 10, the "
                        "order measured on the test cluster, docs/cluster.md)")
    p.add_argument("--run-dir", type=Path, default=None, metavar="DIR",
                   help="section 6: finished run whose per-job times are used (its "
                        ".snakemake/metadata; default: the parent of --results)")
    p.add_argument("--calibrate", action="store_true",
                   help="section 0: the host-speed calibration (benchmarks/calibrate.py); every "
                        "CPU time of the summary is then also given in calibration forests")
    p.add_argument("--all", type=Path, default=None, metavar="DIR",
                   help="everything on the finished default run in DIR in one command: "
                        "--calibrate, sections 1-3 on DIR/results, --noop DIR, "
                        "--plan 12 24 100 --run-dir DIR (add --scaling for section 4)")
    args = p.parse_args(argv)
    if args.all is not None:
        args.calibrate = True
        args.results = args.all / "results"
        args.noop = args.noop or args.all
        args.plan = args.plan or [12, 24, 100]
        args.run_dir = args.run_dir or args.all
    return args


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    """Run the benchmark sections, print them and a summary; return all numbers."""
    args = parse_args(argv)
    q = args.quick
    n_samples = args.samples or (50_000 if q else 300_000)
    train_rows = args.train_rows if args.train_rows is not None else (5000 if q else 30000)
    report: dict[str, Any] = {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "argv": list(sys.argv[1:] if argv is None else argv),
        "quick": q,
        "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
        "load_average_start": _loadavg(),
    }
    print(f"load average at start (1/5/15 min): {report['load_average_start']} on "
          f"{report['cpus']} CPUs -- timings on a busy machine are pessimistic")
    t_start = time.perf_counter()

    if args.calibrate:
        _header("0. Host-speed calibration (CPU seconds, benchmarks/calibrate.py)")
        report["calibration"] = calibrate(repeat=1 if q else args.repeat,
                                          rows=2000 if q else 20_000,
                                          steps=20_000 if q else 2_000_000)
        print_calibration(report["calibration"])

    if not args.skip_basic:
        report.update(run_basic_sections(args, n_samples, train_rows))

    if args.scaling:
        _header("4. Scaling with the number of subjects (6, 12, 24)")
        cfg = load_config([args.config])
        n_subj = max(2, args.scaling_subjects)
        seeds = [(f"B{i + 1:02d}", 9001 + i) for i in range(n_subj)]
        st, feats = bench_subject_stages(cfg, seeds, n_trials=4 if q else None)
        trees = args.l1o_trees or (10 if q else 100)
        l1o = run_l1o(args, cfg, feats, trees)
        print_scaling(st, l1o, l1o["pool"])
        report["scaling"] = {"stages": st, "l1o": l1o}

    if args.noop is not None:
        _header(f"5. No-op rerun of a finished run ({args.noop})")
        noop = wb.bench_noop(args.noop, repeat=args.repeat)
        wb.print_noop(noop)
        report["noop"] = noop

    if args.plan:
        _header("6. Cluster time for N subjects at J parallel jobs (a projection)")
        overhead = wb.bench_job_overhead(synthetic_wpb_dataset, repeat=args.repeat)
        print("per-job fixed costs (best of "
              f"{args.repeat}; load {_loadavg()}):")
        wb.print_job_overhead(overhead)
        if "scaling" in report:
            l1o = report["scaling"]["l1o"]
        else:  # the fit exponent only: fewer trees, scaled (section 4b)
            cfg = load_config([args.config])
            l1o = run_l1o(args, cfg, None, args.l1o_trees or 20)
        b = wb.fit_exponent_from_l1o(l1o)
        run_dir = args.run_dir or args.results.resolve().parent
        plan = wb.bench_plan(args.plan, args.jobs, run_dir, fit_exponent=b,
                             latency_s=args.latency,
                             snakemake_start_s=overhead["snakemake_start"]["s"])
        plan["job_overhead"] = overhead
        wb.print_plan(plan)
        report["plan"] = plan

    report["elapsed_s"] = time.perf_counter() - t_start
    report["load_average_end"] = _loadavg()
    _header("Summary")
    report["summary"] = print_summary(report)
    print(f"  benchmark wall time {report['elapsed_s']:.1f} s; load average "
          f"{report['load_average_start']} -> {report['load_average_end']}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2, sort_keys=True, default=_json_default)
                             + "\n", encoding="utf-8")
        print(f"  wrote {args.json}")
    return report


def run_basic_sections(args: argparse.Namespace, n_samples: int, train_rows: int
                       ) -> dict[str, Any]:
    """Sections 1-3 (features, online step, per-stage benchmark files)."""
    q = args.quick
    _header("1. Feature extraction throughput (40 metrics, Section 2.3 / 2.4.1)")
    table, source = load_torque_table(n_samples, args.results / "hhi" / "torque", args.seed)
    feat = bench_features(table, ("E", "S"), repeat=3 if q else 7)
    feat["source"] = source
    print_features(feat, source)
    del table

    _header("2. Online classification step latency (125 Hz loop, Section 3.2.2.1.1)")
    onl = bench_online(args.results / "hri" / "dataset.parquet", args.results / "hri" / "torque",
                       n_fast=2000 if q else 5000, n_sklearn=100 if q else 300,
                       max_train=train_rows or None, n_estimators=100, seed=args.seed)
    print_online(onl)

    _header("3. Per-stage wall time and peak memory (Snakemake benchmark files)")
    bench_dir = args.results / "benchmarks"
    stages = summarise_stages(with_job_resources(read_stage_benchmarks(bench_dir),
                                                 read_job_resources(args.results / "logs")))
    print_stages(stages, bench_dir)
    return {"features": feat, "online": onl, "stages": stages}



def print_summary(report: dict[str, Any]) -> dict[str, Any]:
    """Print the summary lines of every section that ran; return them as a dict."""
    summary: dict[str, Any] = {}
    if "features" in report:
        feat, onl, stages = report["features"], report["online"], report["stages"]
        summary.update({
            "feature_throughput_M_samples_per_s": feat["metrics_samples_per_s"] / 1e6,
            "feature_ratio_vs_memory_baseline": feat["ratio"],
            "feature_ratio_ok": feat["meets_target"],
            "online_fast_p50_ms": onl["fast"]["total"]["p50_ms"],
            "online_fast_p99_ms": onl["fast"]["total"]["p99_ms"],
            "online_sklearn_p50_ms": onl["sklearn"]["total"]["p50_ms"],
            "online_sklearn_p99_ms": onl["sklearn"]["total"]["p99_ms"],
            "online_p99_ok": onl["meets_target"],
            "fast_equals_sklearn_on_test_set": onl["test_equal"],
            "slowest_stages": stages["slowest"],
            "jobs_over_rss_limit": len(stages["flagged"]),
        })
        print(f"  features: {summary['feature_throughput_M_samples_per_s']:.2f} M samples/s = "
              f"{feat['ratio']:.1%} of the memory-bound baseline (target >= "
              f"{FEATURE_RATIO_TARGET:.0%}: {'OK' if feat['meets_target'] else 'MISSED'})")
        print(f"  online step: FastForest p50 {summary['online_fast_p50_ms']:.3f} ms, p99 "
              f"{summary['online_fast_p99_ms']:.3f} ms (target <= {ONLINE_P99_TARGET_MS} ms: "
              f"{'OK' if onl['meets_target'] else 'MISSED'}); sklearn p50 "
              f"{summary['online_sklearn_p50_ms']:.3f} ms, p99 "
              f"{summary['online_sklearn_p99_ms']:.3f} ms; predictions equal on the test set: "
              f"{onl['test_equal']}")
        if stages["rules"]:
            print(f"  stages: slowest {', '.join(stages['slowest'])}; "
                  f"{len(stages['flagged'])} job(s) above {RSS_LIMIT_MB:.0f} MB")
        else:
            print("  stages: no Snakemake benchmark files yet")
    if "calibration" in report:
        cal = report["calibration"]
        summary["calibration_forest_cpu_s"] = cal["forest_cpu_s"]
        summary["calibration_loop_cpu_s"] = cal["loop_cpu_s"]
        txt = f"  calibration forest {cal['forest_cpu_s']:.2f} CPU-s"
        stages = report.get("stages")
        if stages and stages["rules"]:
            # Snakemake's cpu_time samples the job's process tree (every 0.5 s for 15 s,
            # then every 30 s), so it misses the end of long jobs; the jobs' own resource
            # lines (getrusage at exit) are exact. All three are given.
            summary["jobs_wall_s_in_forests"] = in_forests(stages["total_s"], cal)
            summary["jobs_cpu_time_s_in_forests"] = in_forests(stages["cpu_s"], cal)
            txt += (f"; default run: sum of job wall s {stages['total_s']:.0f} = "
                    f"{summary['jobs_wall_s_in_forests']:.1f} x forest, Snakemake cpu_time "
                    f"{stages['cpu_s']:.0f} = {summary['jobs_cpu_time_s_in_forests']:.1f} x "
                    "forest (cpu_time undercounts)")
            if stages.get("exact_cpu_s"):
                summary["jobs_exact_cpu_s_in_forests"] = in_forests(stages["exact_cpu_s"], cal)
                txt += (f", jobs' exact CPU {stages['exact_cpu_s']:.0f} = "
                        f"{summary['jobs_exact_cpu_s_in_forests']:.1f} x forest")
        if "noop" in report:
            dr = report["noop"]["dry_run"]
            # CPU seconds, like the forest's: both hold on a loaded host, wall does not
            summary["noop_dry_run_in_forests"] = in_forests(dr["best_cpu"], cal)
            txt += f"; snakemake -n {summary['noop_dry_run_in_forests']:.3f} x forest"
        print(txt)
    if "scaling" in report:
        sc = report["scaling"]
        summary["per_subject_s"] = sc["stages"]["mean_s_per_subject"]["total"]
        summary["projected_total_s"] = sc["stages"]["projected_total_s"]
        summary["l1o_total_s"] = {str(r["subjects"]): r["total_l1o_s"]
                                  for r in sc["l1o"]["sizes"]}
        summary["l1o_growth_exponent"] = sc["l1o"]["growth_exponent"]
        summary["l1o_growth_exponent_cpu"] = sc["l1o"].get("growth_exponent_cpu")
        proj = ", ".join(f"{n}: {v / 60:.1f} min" for n, v in summary["projected_total_s"].items())
        l1o_s = ", ".join(f"{n}: {v / 60:.1f} min" for n, v in summary["l1o_total_s"].items())
        print(f"  per-subject stages {summary['per_subject_s']:.1f} s/subject -> projected "
              f"{proj}; L1O total (measured fit x folds) {l1o_s}; L1O total ~ "
              f"N^{summary['l1o_growth_exponent']:.2f}")
    if "noop" in report:
        nr, dr = report["noop"]["noop_run"], report["noop"]["dry_run"]
        summary["noop_dry_run_s"] = dr["s"]
        summary["noop_dry_run_cpu_s_best"] = dr["best_cpu"]
        summary["noop_dry_run_cpu_s_median"] = dr["median_cpu"]
        summary["noop_run_s"] = None if nr is None else nr["s"]
        summary["noop_run_cpu_s"] = None if nr is None else nr["cpu_time"]
        ed = report["noop"].get("dry_run_after_edit")
        noop_txt = ("not a no-op (jobs to run)" if nr is None
                    else f"{nr['s']:.2f} s wall / {nr['cpu_time']:.2f} CPU s")
        print(f"  no-op rerun: {noop_txt}; snakemake -n {dr['s']:.2f} s wall, CPU s best "
              f"{dr['best_cpu']:.2f} / median {dr['median_cpu']:.2f}"
              + (f", after editing one sheet row {ed['s']:.2f} s ({ed['jobs']} jobs)"
                 if ed else "") + f"; load {report['noop']['load_average_end']}")
    if "plan" in report:
        summary["plan_makespan_min"] = {
            f"N={r['subjects']},J={r['slots']}": {"local": r["local"]["makespan_s"] / 60,
                                                  "slurm": r["slurm"]["makespan_s"] / 60}
            for r in report["plan"]["rows"]}
        txt = "; ".join(f"{k}: {v['local']:.0f} / {v['slurm']:.0f}"
                        for k, v in summary["plan_makespan_min"].items())
        print(f"  plan (min, local / SLURM): {txt}")
    return summary



if __name__ == "__main__":
    main()
