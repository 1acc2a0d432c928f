"""Section 3: per-rule time and peak memory from Snakemake's benchmark files; see run.py."""


import re
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT / "src") not in sys.path:  # run from a checkout without `pip install -e`
    sys.path.insert(0, str(ROOT / "src"))


if str(ROOT / "benchmarks") not in sys.path:  # workflow_bench.py sits next to this file
    sys.path.insert(0, str(ROOT / "benchmarks"))
from bench_common import RSS_LIMIT_MB  # noqa: E402

# ============================================== 3. Snakemake benchmark files
BENCH_COLUMNS = ("s", "h:m:s", "max_rss", "max_vms", "max_uss", "max_pss", "io_in",
                 "io_out", "mean_load", "cpu_time")


def read_stage_benchmarks(bench_dir: Path) -> pd.DataFrame:
    """All Snakemake benchmark files ``bench_dir/<rule>/<job>.tsv`` as one table.

    One row per job: ``rule, job, s, max_rss, cpu_time`` (a file with ``repeat`` rows gives
    the mean ``s``/``cpu_time`` and the max ``max_rss``). Non-numeric entries (``NA`` of
    very short jobs) become NaN. Empty table if the directory does not exist.
    """
    rows = []
    bench_dir = Path(bench_dir)
    files = sorted(bench_dir.glob("*/*.tsv")) if bench_dir.is_dir() else []
    for f in files:
        try:
            df = pd.read_csv(f, sep="\t")
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError):
            continue  # a file Snakemake is still writing
        if "s" not in df.columns or len(df) == 0:
            raise ValueError(f"{f}: not a Snakemake benchmark file (needs a column 's' and "
                             "one row per repeat); remove it from results/benchmarks/.")
        num = {c: pd.to_numeric(df[c], errors="coerce") if c in df.columns
               else pd.Series([np.nan]) for c in ("s", "max_rss", "cpu_time")}
        rows.append({
            "rule": f.parent.name,
            "job": f.stem,
            "s": float(num["s"].mean()),
            "max_rss": float(num["max_rss"].max()),
            "cpu_time": float(num["cpu_time"].mean()),
        })
    return pd.DataFrame(rows, columns=["rule", "job", "s", "max_rss", "cpu_time"])


#: The line ``hapsal`` ends each job's log with (:func:`hapsal.cli.resources_line`).
RESOURCES_LINE = re.compile(
    r"hapsal: info: (?P<command>[\w-]+): resources: (?P<cpu>[\d.]+) CPU-s, "
    r"(?P<start_up>[\d.]+) of them before the stage started; peak RSS (?P<rss>[\d.]+) MB")


def read_job_resources(log_dir: Path) -> pd.DataFrame:
    """Exact CPU seconds per job from the rules' logs ``<rule>.log`` / ``<rule>/<job>.log``.

    One row per log with at least one resource line: ``rule, job`` (``all`` for a rule
    with one job, as its benchmark file is named), ``exact_cpu_s`` and ``start_up_cpu_s``
    (summed over the ``hapsal`` commands of the job), ``commands``. Snakemake's own
    ``cpu_time`` samples the job for its first 15 s and then every 30 s, so it misses the
    end of every long job; these are ``getrusage`` at each command's exit.
    """
    rows = []
    log_dir = Path(log_dir)
    files = ([(f, f.stem, "all") for f in sorted(log_dir.glob("*.log"))]
             + [(f, f.parent.name, f.stem) for f in sorted(log_dir.glob("*/*.log"))]
             if log_dir.is_dir() else [])
    for f, rule, job in files:
        hits = [m for m in map(RESOURCES_LINE.search, f.read_text(errors="replace")
                               .splitlines()) if m]
        if hits:
            rows.append({"rule": rule, "job": job,
                         "exact_cpu_s": sum(float(m["cpu"]) for m in hits),
                         "start_up_cpu_s": sum(float(m["start_up"]) for m in hits),
                         "commands": len(hits)})
    return pd.DataFrame(rows, columns=["rule", "job", "exact_cpu_s", "start_up_cpu_s",
                                       "commands"])


def with_job_resources(jobs: pd.DataFrame, resources: pd.DataFrame) -> pd.DataFrame:
    """``jobs`` (benchmark rows) with the exact CPU columns of ``resources`` (NaN if none)."""
    out = jobs.merge(resources.drop(columns="commands"), on=["rule", "job"], how="left")
    cols = ["exact_cpu_s", "start_up_cpu_s"]
    out[cols] = out[cols].astype(float)  # an empty ``resources`` merges as object None
    return out


def summarise_stages(jobs: pd.DataFrame, rss_limit_mb: float = RSS_LIMIT_MB) -> dict[str, Any]:
    """Per rule: jobs, total s, mean s, max max_rss MB, total cpu s; 3 slowest; RSS flags.

    Rules are sorted by total wall time (descending); ``slowest`` are the first three;
    ``flagged`` lists the jobs with ``max_rss > rss_limit_mb``.
    """
    if len(jobs) == 0:
        return {"rules": [], "slowest": [], "flagged": [], "n_jobs": 0,
                "total_s": 0.0, "cpu_s": 0.0, "rss_limit_mb": rss_limit_mb}
    g = jobs.groupby("rule", sort=True)
    exact = "exact_cpu_s" in jobs.columns
    per = pd.DataFrame({
        "jobs": g.size(),
        "total_s": g["s"].sum(),
        "mean_s": g["s"].mean(),
        "max_s": g["s"].max(),
        "max_rss_mb": g["max_rss"].max(),
        "cpu_s": g["cpu_time"].sum(),
        **({"exact_cpu_s": g["exact_cpu_s"].sum(min_count=1),
            "start_up_cpu_s": g["start_up_cpu_s"].sum(min_count=1)} if exact else {}),
    }).sort_values(["total_s", "jobs"], ascending=[False, False], kind="mergesort")
    rules = [{"rule": str(r), **{k: (int(v) if k == "jobs" else float(v))
                                 for k, v in row.items()}}
             for r, row in per.iterrows()]
    flagged = jobs[jobs["max_rss"] > rss_limit_mb]
    return {
        "rules": rules,
        "slowest": [r["rule"] for r in rules[:3]],
        "flagged": flagged[["rule", "job", "max_rss"]].to_dict("records"),
        "n_jobs": int(len(jobs)),
        "total_s": float(jobs["s"].sum()),
        "cpu_s": float(jobs["cpu_time"].sum()),
        **({"exact_cpu_s": float(jobs["exact_cpu_s"].sum()),
            "start_up_cpu_s": float(jobs["start_up_cpu_s"].sum()),
            "jobs_without_resource_line": int(jobs["exact_cpu_s"].isna().sum())}
           if exact else {}),
        "rss_limit_mb": rss_limit_mb,
    }


def print_stages(res: dict[str, Any], bench_dir: Path) -> None:
    """Print section 3."""
    if not res["rules"]:
        print(f"no Snakemake benchmark files under {bench_dir} (run the workflow first)")
        return
    print(f"{res['n_jobs']} jobs in {bench_dir}; sum of job wall times {res['total_s']:.1f} s")
    exact = "exact_cpu_s" in res
    # "cpu s" is Snakemake's sampled cpu_time; "exact cpu s" the jobs' own getrusage line
    print(f"  {'rule':<26s} {'jobs':>5s} {'total s':>9s} {'mean s':>8s} {'max s':>8s} "
          f"{'max RSS MB':>11s} {'cpu s':>8s}"
          + (f" {'exact cpu s':>12s} {'start-up':>9s}" if exact else ""))
    for r in res["rules"]:
        print(f"  {r['rule']:<26s} {r['jobs']:>5d} {r['total_s']:>9.1f} {r['mean_s']:>8.1f} "
              f"{r['max_s']:>8.1f} {r['max_rss_mb']:>11.1f} {r['cpu_s']:>8.1f}"
              + (f" {r['exact_cpu_s']:>12.1f} {r['start_up_cpu_s']:>9.1f}" if exact else ""))
    if exact:
        print(f"  jobs' exact CPU {res['exact_cpu_s']:.1f} s, {res['start_up_cpu_s']:.1f} s of "
              f"it before the stages started; {res['jobs_without_resource_line']} job(s) "
              "without a resource line (a log from before it existed)")
    print(f"  slowest stages (total wall time): {', '.join(res['slowest'])}")
    if res["flagged"]:
        for f in res["flagged"]:
            print(f"  FLAG: {f['rule']}/{f['job']} max_rss {f['max_rss']:.0f} MB "
                  f"> {res['rss_limit_mb']:.0f} MB")
    else:
        print(f"  no job above {res['rss_limit_mb']:.0f} MB max_rss")
