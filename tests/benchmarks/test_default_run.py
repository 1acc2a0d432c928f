"""Tests of benchmarks/default_run.py (the default run in calibration forests)."""

from __future__ import annotations

import pandas as pd
import pytest
from benchmark_scripts import load_script

default_run = load_script("default_run.py")


def test_fit_seconds_sum_every_train_eval_fit_line_and_nothing_else(tmp_path):
    (tmp_path / "train_split_hhi").mkdir()
    (tmp_path / "train_split_hhi" / "001.log").write_text(
        "hapsal: info: train-eval: rf on 5 feature(s): 15788 train / 7129 test row(s), "
        "fit 2.96 CPU-s, accuracy 0.4365\n"
        "hapsal: info: train-eval: rf on 30 feature(s): 15788 train / 7129 test row(s), "
        "fit 5.04 CPU-s, accuracy 0.7728\n"
        "hapsal: info: train-eval: resources: 25.22 CPU-s, 0.30 of them before the stage "
        "started; peak RSS 398.9 MB\n")
    (tmp_path / "simulate_hhi.log").write_text("hapsal: info: simulate-hhi: fit 9.0 CPU-s\n")
    got = default_run.fit_cpu_seconds(tmp_path)
    assert got["fits"] == 2
    assert abs(got["fit_cpu_s"] - 8.00) < 1e-12


def test_summary_gives_cpu_in_calibration_forests_and_what_snakemake_spent():
    run = {"s": 500.0, "cpu_time": 800.0, "max_rss": 1300.0}
    before = {"forest_cpu_s": 9.0, "loadavg": [0.5, 0.5, 0.5]}
    after = {"forest_cpu_s": 11.0, "loadavg": [1.0, 1.0, 1.0]}
    jobs = pd.DataFrame({"rule": ["a", "a", "b"], "job": ["1", "2", "all"],
                         "exact_cpu_s": [300.0, 200.0, 200.0],
                         "start_up_cpu_s": [1.0, 1.0, 0.5]})
    res = default_run.summarise(run, before, after, jobs, {"fits": 3, "fit_cpu_s": 450.0})
    assert res["calibration_forest_cpu_s"]["mean"] == 10.0
    assert res["in_forests"] == 80.0                      # 800 / mean(9, 11)
    assert res["in_forests_range"] == [800 / 11, 800 / 9]
    assert res["within_budget"] is False                   # 80 > 55
    assert res["job_cpu_s"] == 700.0 and res["snakemake_own_cpu_s"] == 100.0
    assert res["start_up_cpu_s"] == 2.5
    assert res["fit_in_forests"] == 45.0
    assert list(res["per_rule_cpu_s"]) == ["a", "b"]       # most expensive first
    assert res["per_rule_cpu_s"]["a"] == {"jobs": 2, "cpu_s": 500.0}
    cheap = default_run.summarise({**run, "cpu_time": 540.0}, before, after, jobs,
                                  {"fits": 0, "fit_cpu_s": 0.0})
    assert cheap["within_budget"] is True                  # 54 <= 55


def test_summary_gives_the_noop_against_its_three_second_target_in_forests():
    run = {"s": 500.0, "cpu_time": 800.0, "max_rss": 1300.0}
    before = {"forest_cpu_s": 9.0, "loadavg": None}
    after = {"forest_cpu_s": 11.0, "loadavg": None}
    jobs = pd.DataFrame(columns=["rule", "job", "exact_cpu_s", "start_up_cpu_s"])
    noop = {"s": 3.5, "all_s": [4.0, 3.5, 3.8], "best_cpu": 2.5}
    res = default_run.summarise(run, before, after, jobs, {"fits": 0, "fit_cpu_s": 0.0}, noop)
    assert res["noop_wall_s_best"] == 3.5 and res["noop_wall_s_all"] == [4.0, 3.5, 3.8]
    assert res["noop_in_forests"] == 0.25                  # 2.5 CPU-s / mean(9, 11)
    assert res["noop_within_target"] is False              # 3.5 s > 3 s
    fast = default_run.summarise(run, before, after, jobs, {"fits": 0, "fit_cpu_s": 0.0},
                                 {**noop, "s": 2.9})
    assert fast["noop_within_target"] is True
    assert "noop_wall_s_best" not in default_run.summarise(run, before, after, jobs,
                                                           {"fits": 0, "fit_cpu_s": 0.0})


def test_a_file_system_without_room_for_a_run_is_refused_before_cloning(tmp_path, monkeypatch):
    from collections import namedtuple

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(default_run.shutil, "disk_usage",
                        lambda path: usage(10 * 1024**3, 9 * 1024**3, 1024**3))
    msg = default_run.free_space_problem(tmp_path)
    assert msg == (f"{tmp_path}: 1.0 GB free on its file system, a default run needs about "
                   "3 GB. Fix: free some space there or give --dir on another file system.")
    assert default_run.free_space_problem(tmp_path, need=1024**3) is None  # exactly enough
    cloned = []
    monkeypatch.setattr(default_run, "clone_head", lambda dest: cloned.append(dest))
    with pytest.raises(SystemExit) as exc:
        default_run.main(["--dir", str(tmp_path / "run")])
    assert exc.value.code == 2 and cloned == []
