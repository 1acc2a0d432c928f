"""The default run's cost in calibration forests, in one command (issue 23, points 1, 4, 6).

Clones the repository's committed ``HEAD`` into a fresh folder, times
``snakemake --cores 2`` there as one child process tree (wall clock, and user + sys CPU
seconds of every process of the tree from ``os.wait4``, via :func:`workflow_bench.run_timed`),
and runs the host-speed calibration (``calibrate.py``) right before and right after, so
the ratio is taken against the host as it was during the run. The no-op ``snakemake -n``
on the finished run (best of 3) is timed between the run and the second calibration. The
budget of the default run is stated in these units (docs/speed.md): its CPU seconds
divided by the calibration forest.

    python benchmarks/default_run.py                          # prints; writes nothing else
    python benchmarks/default_run.py --json benchmarks/default_run.json
    python benchmarks/default_run.py --dir /tmp/run1 --keep   # keep the finished run

The clone runs this interpreter's environment with its own ``src/`` first on
``PYTHONPATH`` (the code of the commit, not of an editable install elsewhere). Per rule,
the exact CPU seconds come from the resource line each job's log ends with
(:func:`bench_stages.read_job_resources`); what the tree spent beyond their sum is
Snakemake's own work (DAG, scheduling, file checks, its benchmark sampling).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT / "benchmarks") not in sys.path:
    sys.path.insert(0, str(ROOT / "benchmarks"))
import calibrate as calib_mod  # noqa: E402
from bench_stages import read_job_resources  # noqa: E402
from workflow_bench import best_run, run_timed  # noqa: E402

#: The budget of issue 23, point 4: CPU seconds of the default run / calibration forest.
BUDGET_FORESTS = 55.0
#: Issue 23, point 6: a no-op ``snakemake -n`` on the finished run, best of 3 (wall s).
NOOP_TARGET_S = 3.0


#: Free space the run needs where it is cloned: a finished default run holds about 1.3 GB
#: (results/, raw/, .snakemake/); twice that leaves room for the run's temporary files.
NEED_FREE_BYTES = 3 * 1024**3


def free_space_problem(folder: Path, need: int = NEED_FREE_BYTES) -> str | None:
    """Why ``folder``'s file system cannot hold a default run, or None if it can. A run
    that fills the disk fails half-way (ENOSPC in some job) after minutes of work."""
    free = shutil.disk_usage(folder).free
    if free >= need:
        return None
    return (f"{folder}: {free / 1024**3:.1f} GB free on its file system, a default run "
            f"needs about {need / 1024**3:.0f} GB. Fix: free some space there or give "
            "--dir on another file system.")


def clone_head(dest: Path, source: Path = ROOT) -> str:
    """Clone the committed ``HEAD`` of ``source`` into ``dest``; its commit id."""
    subprocess.run(["git", "clone", "-q", str(source), str(dest)], check=True)
    return subprocess.run(["git", "-C", str(dest), "rev-parse", "HEAD"], check=True,
                          capture_output=True, text=True).stdout.strip()


#: The fit line ``hapsal train-eval`` logs for every classifier it fits.
FIT_LINE = re.compile(r"train-eval: \w+ on \d+ feature\(s\): \d+ train / \d+ test row\(s\), "
                      r"fit (?P<cpu>[\d.]+) CPU-s")


def fit_cpu_seconds(log_dir: Path) -> dict[str, Any]:
    """CPU seconds of the classifier fits alone (and how many), summed over the job logs.

    The part of the run the paper's model fixes (100 trees, entropy, unconstrained depth,
    on the configured rows): what is left of a budget after it is what the rest may cost.
    """
    fits = [float(m["cpu"]) for f in sorted(Path(log_dir).rglob("*.log"))
            for m in FIT_LINE.finditer(f.read_text(errors="replace"))]
    return {"fits": len(fits), "fit_cpu_s": sum(fits)}


def manifest_sha256(run_dir: Path) -> str | None:
    """sha256 of the run's ``results/MANIFEST.tsv`` (two clean runs must agree)."""
    path = run_dir / "results" / "MANIFEST.tsv"
    return hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else None


def summarise(run: dict[str, Any], before: dict[str, Any], after: dict[str, Any],
              jobs: Any, fits: dict[str, Any],
              noop: dict[str, Any] | None = None) -> dict[str, Any]:
    """Ratios and the per-rule table of one timed run (pure; no file access).

    ``run``: :func:`workflow_bench.run_timed` of the run; ``before``/``after``: the
    calibrations around it; ``jobs``: :func:`bench_stages.read_job_resources` of its logs;
    ``fits``: :func:`fit_cpu_seconds`; ``noop``: :func:`workflow_bench.best_run` of
    ``snakemake -n`` on the finished run (between the run and the second calibration).
    The ratio is against the mean of the two calibration forests, with the range over
    either.
    """
    forest = (before["forest_cpu_s"] + after["forest_cpu_s"]) / 2
    per_rule = (jobs.groupby("rule")["exact_cpu_s"].agg(["size", "sum"])
                .sort_values("sum", ascending=False) if len(jobs) else None)
    job_cpu = float(jobs["exact_cpu_s"].sum()) if len(jobs) else 0.0
    return {
        "wall_s": run["s"],
        "cpu_s": run["cpu_time"],
        "max_rss_mb": run["max_rss"],
        "calibration_forest_cpu_s": {"before": before["forest_cpu_s"],
                                     "after": after["forest_cpu_s"], "mean": forest},
        "in_forests": run["cpu_time"] / forest,
        "in_forests_range": sorted([run["cpu_time"] / before["forest_cpu_s"],
                                    run["cpu_time"] / after["forest_cpu_s"]]),
        "budget_forests": BUDGET_FORESTS,
        "within_budget": run["cpu_time"] / forest <= BUDGET_FORESTS,
        "jobs": int(len(jobs)),
        "job_cpu_s": job_cpu,
        "start_up_cpu_s": float(jobs["start_up_cpu_s"].sum()) if len(jobs) else 0.0,
        "snakemake_own_cpu_s": run["cpu_time"] - job_cpu,
        "fits": fits["fits"],
        "fit_cpu_s": fits["fit_cpu_s"],
        "fit_in_forests": fits["fit_cpu_s"] / forest,
        "per_rule_cpu_s": ({str(r): {"jobs": int(row["size"]), "cpu_s": float(row["sum"])}
                            for r, row in per_rule.iterrows()} if per_rule is not None
                           else {}),
        "loadavg_before": before["loadavg"],
        "loadavg_after": after["loadavg"],
        **({"noop_wall_s_best": noop["s"], "noop_wall_s_all": noop["all_s"],
            "noop_cpu_s_best": noop["best_cpu"], "noop_in_forests": noop["best_cpu"] / forest,
            "noop_target_s": NOOP_TARGET_S, "noop_within_target": noop["s"] <= NOOP_TARGET_S}
           if noop is not None else {}),
    }


def print_summary(res: dict[str, Any]) -> None:
    cal = res["calibration_forest_cpu_s"]
    lo, hi = res["in_forests_range"]
    print(f"default run (commit {res['commit'][:12]}): {res['wall_s']:.0f} s wall, "
          f"{res['cpu_s']:.0f} CPU-s (process tree), peak RSS {res['max_rss_mb']:.0f} MB")
    print(f"calibration forest: {cal['before']:.2f} CPU-s before, {cal['after']:.2f} after")
    print(f"cost: {res['in_forests']:.1f} x the calibration forest ({lo:.1f}-{hi:.1f}); "
          f"budget {res['budget_forests']:.0f} x: "
          f"{'within' if res['within_budget'] else 'OVER'}")
    print(f"{res['jobs']} jobs: {res['job_cpu_s']:.0f} CPU-s in the jobs "
          f"({res['start_up_cpu_s']:.0f} before their stages started), "
          f"{res['snakemake_own_cpu_s']:.0f} in Snakemake itself")
    print(f"classifier fits alone: {res['fits']} fits, {res['fit_cpu_s']:.0f} CPU-s = "
          f"{res['fit_in_forests']:.1f} x the calibration forest")
    for rule, row in list(res["per_rule_cpu_s"].items())[:12]:
        print(f"  {rule:32s} {row['jobs']:4d} jobs {row['cpu_s']:8.1f} CPU-s")
    if "noop_wall_s_best" in res:
        print(f"no-op snakemake -n, best of {len(res['noop_wall_s_all'])}: "
              f"{res['noop_wall_s_best']:.2f} s wall, {res['noop_cpu_s_best']:.2f} CPU-s = "
              f"{res['noop_in_forests']:.2f} x the calibration forest; target "
              f"{res['noop_target_s']:.0f} s: "
              f"{'within' if res['noop_within_target'] else 'OVER'}")
    print(f"MANIFEST.tsv sha256 {res['manifest_sha256']}")


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--dir", type=Path, default=None,
                   help="folder to clone into (must not exist; default: a temporary one)")
    p.add_argument("--keep", action="store_true", help="keep the finished run")
    p.add_argument("--cores", type=int, default=2)
    p.add_argument("--repeat", type=int, default=3, help="calibration repeats (best kept)")
    p.add_argument("--json", type=Path, default=None, metavar="PATH")
    args = p.parse_args(argv)
    if args.dir is not None and args.dir.exists():
        p.error(f"--dir {args.dir}: already exists. Fix: give a new folder (the run must "
                "start from a fresh clone).")
    parent = (args.dir.parent if args.dir is not None else Path(tempfile.gettempdir()))
    problem = free_space_problem(parent.resolve())
    if problem:
        p.error(problem)
    run_dir = args.dir or Path(tempfile.mkdtemp(prefix="hapsal-default-run-")) / "repo"
    try:
        commit = clone_head(run_dir)
        before = calib_mod.calibrate(args.repeat)
        env = {**os.environ, "PYTHONPATH": str(run_dir / "src"),
               "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
        run = run_timed([sys.executable, "-m", "snakemake", "--cores", str(args.cores)],
                        cwd=run_dir, env=env)
        noop = best_run([sys.executable, "-m", "snakemake", "-n", "--cores",
                         str(args.cores), "-q"], cwd=run_dir, repeat=3, env=env)
        after = calib_mod.calibrate(args.repeat)
        res = {"commit": commit,
               **summarise(run, before, after, read_job_resources(run_dir / "results/logs"),
                          fit_cpu_seconds(run_dir / "results/logs"), noop),
               "manifest_sha256": manifest_sha256(run_dir), "cores": args.cores}
    finally:
        if not args.keep:
            shutil.rmtree(run_dir.parent if args.dir is None else run_dir, ignore_errors=True)
    print_summary(res)
    if args.json:
        args.json.write_text(json.dumps(res, indent=2) + "\n")
    return res


if __name__ == "__main__":
    main(sys.argv[1:])
