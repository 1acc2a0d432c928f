"""Scratch copies of the workflow for end-to-end and fault tests, one way to run Snakemake
in them (:func:`snakemake`, :func:`planned_jobs`), and the workflow's rule names."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
TEST_CONFIG = "config/test/config.yaml"
# A guard against a hung run, not a speed limit: niced under a loaded host's un-niced jobs,
# one torque job of the tiny config has taken over 300 s (a CI clone beside a default run).
HANG_S = 1800


def snakemake(cwd: Path, *args: str, configfiles: tuple[str, ...] = (TEST_CONFIG,),
              check: bool = True, nice: bool = False, timeout: float = HANG_S
              ) -> subprocess.CompletedProcess:
    """``snakemake *args --configfile *configfiles`` in ``cwd``; with ``check`` a non-zero
    exit fails the test with Snakemake's output. The config files go last because
    ``--configfile`` takes several values: a target after it would be read as a file."""
    cmd = [*(["nice", "-n", "10"] if nice else []), *SNAKEMAKE, *args,
           "--configfile", *configfiles]
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def planned_jobs(cwd: Path, *args: str, configfiles: tuple[str, ...] = (TEST_CONFIG,)
                 ) -> dict[str, int]:
    """Rule -> job count that ``snakemake -n`` plans (its job-stats table); ``{}`` when
    nothing is to be done."""
    proc = snakemake(cwd, "-n", *args, "--quiet", "rules", configfiles=configfiles)
    jobs = {}
    for line in proc.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] != "total":
            jobs[parts[0]] = int(parts[1])
    return jobs


def copy_repo(dst: Path) -> Path:
    """Copy the Snakefile, workflow, config, docs and profiles into ``dst`` (with an empty
    raw/); the workflow profile profiles/default applies there as in the checkout."""
    dst.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "workflow", "config", "docs", "profiles"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name)
        else:
            shutil.copy2(src, dst / name)
    (dst / "raw").mkdir()
    return dst


#: targets outside `all` whose rules read the same config (docs/speed.md section 7)
OUTSIDE_ALL = ("deviations_hri", "hri_rate_125")


def planned_shells(cwd: Path, override: dict | None = None,
                   targets: tuple[str, ...] = ("all", *OUTSIDE_ALL)
                   ) -> list[tuple[str, str, str]]:
    """``(rule, outputs, shell command)`` of every job of the tiny DAG of ``targets`` (the
    default run and the targets outside it) but ``all``, from ``snakemake -n -p
    --forceall`` (no run needed); ``override`` is written to ``cwd/override.yaml`` and read
    after the tiny config."""
    import yaml

    configfiles: tuple[str, ...] = (TEST_CONFIG,)
    if override is not None:
        (cwd / "override.yaml").write_text(yaml.safe_dump(override))
        configfiles = (TEST_CONFIG, str(cwd / "override.yaml"))
    proc = snakemake(cwd, "-n", "-p", "--forceall", *targets, configfiles=configfiles)
    jobs = []
    for block in re.split(r"\n(?=\[[A-Z][a-z]{2} [A-Z][a-z]{2} )", proc.stdout):
        rule = re.search(r"^(?:local)?rule (\w+):", block, re.M)
        if rule is None or rule.group(1) == "all":
            continue
        output = re.search(r"^\s+output: (.*)$", block, re.M).group(1)
        shell = re.search(r"^Shell command: (.*)$", block, re.M)
        jobs.append((rule.group(1), output, shell.group(1) if shell else ""))
    return jobs


def workflow_rules() -> set[str]:
    """The workflow's rule names as Snakemake sees them (also rules named in a loop)."""
    out = subprocess.run([sys.executable, "-m", "snakemake", "--list-rules"], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    rules = set(out.split())
    assert {"all", "loso_fold_hhi"} <= rules, out
    return rules
