"""Tests of the workflow (Snakefile, workflow/rules): every config key reaches a stage.

Each rule passes its stage exactly the keys it reads through ``stage_params``
(hapsal.plan.params), which records them; the Snakefile's last line makes a key of the
validated config that no rule passes (and the Snakefile does not read itself) a load-time
error. ``snakemake --list-rules`` parses the whole Snakefile (so runs that check) without
building the DAG.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from workflow_copy import copy_repo

ROOT = Path(__file__).resolve().parents[2]


def _list_rules(cwd: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", "--list-rules", *extra],
                          cwd=cwd, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("extra", [(), ("--configfile", "config/test/config.yaml")],
                         ids=["default", "tiny"])
def test_every_key_of_the_shipped_configs_is_passed_to_a_stage(extra, tmp_path):
    # in a copy with an empty raw/: the checkout's raw/ may hold a finished default run's
    # subjects, which the tiny config's sheet does not list (an orphan-folder error)
    proc = _list_rules(copy_repo(tmp_path / "wf"), *extra)
    assert proc.returncode == 0, proc.stderr
    assert "read by no rule" not in proc.stdout + proc.stderr
    assert "train_rf_hhi" in proc.stdout


def test_a_key_whose_only_passing_site_is_removed_stops_the_load(tmp_path):
    work = copy_repo(tmp_path / "wf")
    rules = work / "workflow/rules/statistics.smk"
    text = rules.read_text()
    assert text.count('stage_params("statistics")') == 1
    rules.write_text(text.replace('stage_params("statistics")',
                                  'stage_params("statistics", "alpha", "rm_correction")'))
    proc = _list_rules(work, "--configfile", "config/test/config.yaml")
    assert proc.returncode != 0
    # the key left out is named (with any other statistics key the narrowed call drops)
    assert re.search(r"config: (statistics\.\w+, )*statistics\.effect_size(, statistics\.\w+)*"
                     r": read by no rule \(no stage_params\(\.\.\.\) passes (it|them)\)\. Fix: "
                     r"pass each to the stage that reads it", proc.stderr), proc.stderr
