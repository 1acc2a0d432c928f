"""Tests of the workflow (Snakefile, workflow/rules): profile."""

from __future__ import annotations

import re
from pathlib import Path

import yaml
from workflow_copy import workflow_rules

# ------------------------------------------------------------------------------------------
# The SLURM profiles name the workflow's real rules.

ROOT = Path(__file__).resolve().parents[2]


def test_slurm_profiles_name_real_rules_only():
    import yaml

    main = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    rules = workflow_rules()
    assert set(main["groups"]) <= rules
    # the manifest hashes the files of every other job: it runs last, on its own
    assert "manifest" not in main["groups"]
    assert set(main["set-resources"]) <= rules
    for name, res in main["set-resources"].items():
        assert set(res) == {"mem_mb", "runtime"}, name
        for v in res.values():
            assert re.fullmatch(r"\d+\*attempt", v), (name, v)
    local = yaml.safe_load((ROOT / "profiles" / "slurm-local" / "config.yaml").read_text())
    # the test cluster's override: partition, account and status queries only
    assert set(local) == {"default-resources", "slurm-status-command",
                          "slurm-init-seconds-before-status-checks"}
    assert set(local["default-resources"]) == {"slurm_partition", "slurm_account"}
    assert local["slurm-status-command"] == "squeue"



# ------------------------------------------------------------------------------------------
# The workflow profile (profiles/default/config.yaml) that every `snakemake` run of this
# workflow reads: scheduling settings only, so it can change the order of jobs but no result.

PROFILE = ROOT / "profiles" / "default" / "config.yaml"


# Settings that change when and in which order jobs run, never what a job computes.
# (Not `prioritize`: Snakemake adds a prioritised rule's output to the targets of every run.)
SCHEDULING_KEYS = {"scheduler", "max-jobs-per-timespan"}


def _rule_names() -> set[str]:
    text = "\n".join(p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk"))
    return set(re.findall(r"^rule (\w+):", text, flags=re.M))


def test_default_profile_holds_scheduling_settings_only():
    prof = yaml.safe_load(PROFILE.read_text())
    assert set(prof) <= SCHEDULING_KEYS, set(prof) - SCHEDULING_KEYS
    assert prof["scheduler"] in ("greedy", "ilp")


def test_a_targeted_run_plans_only_the_jobs_its_target_needs(tmp_path):
    """One pHHI torque table needs its subject's twin and torque jobs, not the pHRI chain
    (a profile `prioritize: [train_rf_hri]` pulled the pHRI forest into every run)."""
    from workflow_copy import copy_repo, planned_jobs

    work = copy_repo(tmp_path / "wf")
    assert planned_jobs(work, "results/hhi/torque/S01") == {
        "simulate_hhi": 1, "torque_hhi": 1}


def test_the_phri_chain_goes_first_by_rule_priority_only():
    text = {p.name: p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk")}
    assert "HRI_CHAIN_PRIORITY = 1" in text["common.smk"]
    for rule in ("simulate_hri_training", "train_rf_hri"):
        body = next(t.split(f"rule {rule}:", 1)[1].split("\nrule ", 1)[0]
                    for t in text.values() if f"rule {rule}:" in t)
        assert "priority: HRI_CHAIN_PRIORITY" in body, rule


def test_rate_limit_window_keeps_snakemakes_default_rate():
    # Snakemake's default is 100 jobs per 1 s; the longer window must not throttle more.
    n, span = re.fullmatch(r"(\d+)/(\d+)s", yaml.safe_load(PROFILE.read_text())[
        "max-jobs-per-timespan"]).groups()
    assert int(n) / int(span) >= 100 and int(span) > 1


def test_pending_scheduler_timers_are_cancelled_when_the_run_ends():
    # Without the hooks the process would wait for the last rate-limit window before exiting.
    snakefile = (ROOT / "Snakefile").read_text()
    for hook in ("onsuccess", "onerror"):
        assert re.search(rf"^{hook}:\n\s+cancel_scheduler_timers\(\)", snakefile, flags=re.M)
    assert "def cancel_scheduler_timers" in (ROOT / "workflow/rules/common.smk").read_text()
