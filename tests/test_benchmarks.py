"""Smoke tests of benchmarks/run.py on tiny sizes: structure and invariants, no timings."""

from __future__ import annotations

import importlib.util
import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hapsal.features.metrics import metrics_from_torque_table
from hapsal.features.sets import feature_set

ROOT = Path(__file__).resolve().parents[1]


def _load(name: str, script: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / script)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


run = _load("hapsal_benchmarks_run", "run.py")


def test_best_of_and_latency_stats():
    calls = []
    t = run.best_of(lambda: calls.append(1), repeat=3, number=2)
    assert len(calls) == 1 + 3 * 2  # one warm-up, then repeat x number
    assert 0.0 <= t < 1.0
    st = run.latency_stats([0.001, 0.002, 0.003])
    assert st["n"] == 3
    assert st["p50_ms"] == pytest.approx(2.0)
    assert st["max_ms"] == pytest.approx(3.0)
    assert st["mean_ms"] == pytest.approx(2.0)
    with pytest.raises(ValueError, match="repeat"):
        run.best_of(lambda: None, repeat=0)
    with pytest.raises(ValueError, match="no samples"):
        run.latency_stats([])


def test_synthetic_torque_table_is_consistent_and_deterministic():
    df = run.synthetic_torque_table(500, seed=3)
    assert len(df) == 500
    for K in ("E", "S"):
        for ax in "xyz":
            np.testing.assert_allclose(
                df[f"tau_{K}_{ax}"], df[f"tau_c_{K}_{ax}"] + df[f"tau_m_{K}_{ax}"])
    np.testing.assert_allclose(df["F_SUM_y"], df["F_E_y"] + df["F_S_y"])
    assert df[[c for c in df if c.startswith("F_E")]].abs().to_numpy().max() == pytest.approx(20)
    pd.testing.assert_frame_equal(df, run.synthetic_torque_table(500, seed=3))
    assert metrics_from_torque_table(df).shape == (500, 40)


def test_load_torque_table_tiles_real_tables_and_falls_back(tmp_path):
    missing, source = run.load_torque_table(100, tmp_path / "none", seed=1)
    assert source == "synthetic" and len(missing) == 100
    small = run.synthetic_torque_table(30, seed=2)
    (tmp_path / "S01").mkdir()
    small.to_parquet(tmp_path / "S01" / "T01.parquet")
    df, source = run.load_torque_table(70, tmp_path, seed=1)
    assert "1 torque tables" in source
    assert len(df) == 70
    # 30-sample table tiled: sample 65 is sample 5 of the file
    assert df["F_E_x"].iloc[65] == small["F_E_x"].iloc[5]
    assert list(df.columns) == ["time", *run.wrench_columns(("E", "S"))]


def test_memory_baseline_values():
    cols = [np.full(4, float(i)) for i in range(12)]
    out = run.memory_baseline(cols, np.empty((40, 4)))
    assert out[0, 0] == 0 + 1
    assert out[11, 2] == 11 + 0  # wraps around the 12 input columns
    assert out[39, 3] == 3 + 4   # 39 % 12 = 3


def test_bench_features_structure():
    res = run.bench_features(run.synthetic_torque_table(2000, seed=0), repeat=1)
    assert res["n_samples"] == 2000 and res["n_features"] == 40
    for key in ("metrics_s", "space_based_s", "plane_based_s", "baseline_s", "copy_s"):
        assert res[key] > 0
    assert res["ratio"] == pytest.approx(res["baseline_s"] / res["metrics_s"])
    assert res["metrics_samples_per_s"] == pytest.approx(2000 / res["metrics_s"])
    assert res["meets_target"] == (res["ratio"] >= run.FEATURE_RATIO_TARGET)


def test_wpb_split_uses_every_fourth_trial(tmp_path):
    X_tr, y_tr, X_te, y_te, source = run.load_wpb_split(tmp_path / "none.parquet", 500, 1)
    assert source == "synthetic"
    assert X_tr.shape == (500, 30) and X_te.shape[1] == 30
    assert len(y_te) == 40000 // 4  # trials T04, T08, ... of 32 -> a quarter of the rows
    assert set(np.unique(y_tr)) <= {"WH", "CD", "CP"}
    df = run.synthetic_wpb_dataset(64, seed=0)
    assert list(df.columns[3:]) == feature_set("WPB", partners=("H", "R"))
    assert df[feature_set("WPB", ("H", "R"))].to_numpy().min() >= 0.0


def test_bench_online_tiny(tmp_path):
    res = run.bench_online(tmp_path / "none.parquet", tmp_path / "none", n_fast=30,
                           n_sklearn=5, max_train=300, n_estimators=5, seed=0)
    assert res["test_equal"] is True and res["test_disagreements"] == 0
    assert res["one_sample_equal"] == "5/5"
    assert res["fast"]["total"]["n"] == 30 and res["sklearn"]["total"]["n"] == 5
    for side in ("fast", "sklearn"):
        t = res[side]
        assert t["total"]["p50_ms"] <= t["total"]["p99_ms"] <= t["total"]["max_ms"]
        assert t["features"]["p50_ms"] <= t["total"]["max_ms"]
        assert t["total_cpu"]["n"] == t["total"]["n"]
    assert res["n_train"] == 300 and res["n_estimators"] == 5
    json.dumps(res)  # numbers only, JSON-serialisable


def _write_bench(path: Path, rows: list[str]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    header = "\t".join(run.BENCH_COLUMNS)
    path.write_text(header + "\n" + "\n".join(rows) + "\n")


def test_stage_summary(tmp_path):
    _write_bench(tmp_path / "sim" / "S01.tsv", ["10.0\t0:00:10\t300.0\t1\t1\t1\t0\t0\t90\t9.0"])
    _write_bench(tmp_path / "sim" / "S02.tsv", ["20.0\t0:00:20\t5000.5\t1\t1\t1\t0\t0\t90\t18"])
    # a repeated benchmark: mean s, max max_rss; NA max_rss of a short job is ignored
    _write_bench(tmp_path / "fit" / "WPB.tsv", ["4.0\t0:00:04\tNA\t1\t1\t1\t0\t0\t90\t4",
                                                "6.0\t0:00:06\t100\t1\t1\t1\t0\t0\t90\t6"])
    _write_bench(tmp_path / "tiny" / "a.tsv", ["0.5\t0:00:00\t50\t1\t1\t1\t0\t0\t90\t0.4"])
    _write_bench(tmp_path / "mid" / "a.tsv", ["2.0\t0:00:02\t60\t1\t1\t1\t0\t0\t90\t1.0"])
    jobs = run.read_stage_benchmarks(tmp_path)
    assert len(jobs) == 5
    fit = jobs[jobs["rule"] == "fit"].iloc[0]
    assert fit["s"] == pytest.approx(5.0) and fit["max_rss"] == pytest.approx(100.0)
    res = run.summarise_stages(jobs)
    sim = res["rules"][0]
    assert sim["rule"] == "sim" and sim["jobs"] == 2
    assert sim["total_s"] == pytest.approx(30.0) and sim["mean_s"] == pytest.approx(15.0)
    assert sim["max_rss_mb"] == pytest.approx(5000.5) and sim["cpu_s"] == pytest.approx(27.0)
    assert res["slowest"] == ["sim", "fit", "mid"]
    assert res["flagged"] == [{"rule": "sim", "job": "S02", "max_rss": 5000.5}]
    assert res["total_s"] == pytest.approx(37.5) and res["n_jobs"] == 5
    empty = run.summarise_stages(run.read_stage_benchmarks(tmp_path / "absent"))
    assert empty["rules"] == [] and empty["n_jobs"] == 0


def test_stage_summary_rejects_foreign_tsv(tmp_path):
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "x.tsv").write_text("a\tb\n1\t2\n")
    with pytest.raises(ValueError, match="not a Snakemake benchmark file"):
        run.read_stage_benchmarks(tmp_path)


def test_resample_rows():
    rng = np.random.default_rng(0)
    idx = run.resample_rows(np.zeros((10, 2)), 6, rng)
    assert len(idx) == 6 and len(set(idx)) == 6
    idx = run.resample_rows(np.zeros((10, 2)), 25, rng)
    assert len(idx) == 25 and list(idx[:10]) == list(range(10)) and idx.max() < 10


def test_bench_l1o_tiny():
    pool = run.synthetic_wpb_dataset(400, seed=1, partners=("E", "S"))
    res = run.bench_l1o(pool, rows_per_subject=50.0, sizes=(2, 4, 8), n_estimators=2,
                        rf_params={"n_estimators": 100, "criterion": "entropy"}, seed=0)
    rows = res["sizes"]
    assert [r["subjects"] for r in rows] == [2, 4, 8]
    assert [r["folds"] for r in rows] == [2, 4, 8]
    assert [r["train_rows"] for r in rows] == [50, 150, 350]
    assert [r["resampled_rows"] for r in rows] == [0, 0, 0]
    assert res["scaled_from_trees"] is True and res["trees"] == 100
    for r in rows:
        assert r["total_l1o_s"] == pytest.approx(r["fit_s"] * r["subjects"])
        assert r["fit_cpu_s"] > 0
    assert rows[0]["total_vs_first"] == pytest.approx(1.0)
    big = run.bench_l1o(pool, rows_per_subject=300.0, sizes=(3,), n_estimators=1, seed=0)
    assert big["sizes"][0]["resampled_rows"] == 600 - 400


def test_subject_stages_one_trial(tmp_path):
    cfg = run.load_config([ROOT / "config" / "config.yaml"])  # hapsal.config.load_config
    cfg["hhi"]["trial_order"] = ["Sc4", "Sc1"]  # 2 trials in total, 1 measured -> scale 2
    res, feats = run.bench_subject_stages(cfg, [("B01", 9001), ("B02", 9002)], n_trials=1,
                                          sizes=(6, 12))
    assert res["trials_measured_per_subject"] == 1 and res["scaled_to_trials"] == 2
    assert [s["subject"] for s in res["subjects"]] == ["B01", "B02"]
    mean = res["mean_s_per_subject"]
    assert set(mean) == {"simulate", "torque", "segment", "features", "total"}
    assert mean["total"] == pytest.approx(
        sum(mean[k] for k in ("simulate", "torque", "segment", "features")))
    assert res["projected_total_s"]["12"] == pytest.approx(2 * res["projected_total_s"]["6"])
    assert set(feats["subject"]) == {"B01", "B02"} and set(feats["trial"]) == {"T01"}
    assert set(feats["label"]) <= {"HT", "CT", "HR", "CR"} and len(feats) > 0
    assert res["subjects"][0]["labelled_rows"] == 2 * int((feats["subject"] == "B01").sum())
    pool, per, source = run.l1o_pool(tmp_path / "none.parquet", feats, 1000.0, 50.0)
    assert "decimated" in source
    assert per == pytest.approx(len(pool) / 2)
    assert len(pool) == pytest.approx(len(feats) / 20, rel=0.05)


def test_main_quick_writes_json(tmp_path, monkeypatch):
    results = tmp_path / "results"
    _write_bench(results / "benchmarks" / "sim" / "S01.tsv",
                 ["1.0\t0:00:01\t10\t1\t1\t1\t0\t0\t90\t1"])
    out = tmp_path / "last_run.json"
    monkeypatch.setattr(run, "bench_online", _tiny_online)
    report = run.main(["--quick", "--samples", "3000", "--results", str(results),
                       "--json", str(out)])
    data = json.loads(out.read_text())
    assert set(data) >= {"features", "online", "stages", "summary", "elapsed_s"}
    assert data["features"]["n_samples"] == 3000
    assert data["features"]["source"] == "synthetic"
    assert data["stages"]["slowest"] == ["sim"]
    assert data["summary"]["feature_ratio_vs_memory_baseline"] == pytest.approx(
        report["features"]["ratio"])
    assert "scaling" not in data


_real_bench_online = run.bench_online


def _tiny_online(dataset, torque_dir, **kw):
    return _real_bench_online(dataset, torque_dir, n_fast=10, n_sklearn=3, max_train=200,
                              n_estimators=3, seed=0)


# ------------------------------------------------ sections 5/6 and the SLURM resources
wb = sys.modules["workflow_bench"]  # imported by run.py from benchmarks/


res_mod = _load("hapsal_slurm_resources", "slurm_resources.py")

DOT = """digraph snakemake_dag {
    graph[bgcolor=white, margin=0];
	0[label = "all", color = "0.1 0.6 0.85", style="rounded"];
	1[label = "simulate_hhi\\nsubject: S01", color = "0.2 0.6 0.85", style="rounded"];
	2[label = "torque_hhi\\nsubject: S01", color = "0.3 0.6 0.85", style="rounded"];
	3[label = "simulate_hhi\\nsubject: S02", color = "0.2 0.6 0.85", style="rounded"];
	4[label = "torque_hhi\\nsubject: S02", color = "0.3 0.6 0.85", style="rounded"];
	5[label = "dataset_hhi", color = "0.4 0.6 0.85", style="rounded"];
	1 -> 2
	3 -> 4
	2 -> 5
	4 -> 5
	5 -> 0
}"""


def test_parse_dot_and_group_contraction():
    nodes, edges = wb.parse_dot(DOT)
    assert nodes == {0: "all", 1: "simulate_hhi", 2: "torque_hhi", 3: "simulate_hhi",
                     4: "torque_hhi", 5: "dataset_hhi"}
    assert sorted(edges) == [(1, 2), (2, 5), (3, 4), (4, 5), (5, 0)]
    comp, cedges = wb.contract_groups(nodes, edges, {"simulate_hhi": "g", "torque_hhi": "g"})
    assert comp[1] == comp[2] and comp[3] == comp[4] and comp[1] != comp[3]
    assert len(set(comp.values())) == 4
    assert sorted(cedges) == sorted([(comp[1], 5), (comp[3], 5), (5, 0)])
    # without groups every job is its own cluster job
    comp0, cedges0 = wb.contract_groups(nodes, edges, {})
    assert len(set(comp0.values())) == 6 and sorted(cedges0) == sorted(edges)
    with pytest.raises(ValueError, match="no jobs"):
        wb.parse_dot("digraph {}")


def test_schedule_hand_worked():
    # chain a(2) -> b(3) and a lone c(4)
    costs, edges = {1: 2.0, 2: 3.0, 3: 4.0}, [(1, 2)]
    one = wb.schedule(costs, edges, 1)
    assert one == {"work_s": 9.0, "critical_path_s": 5.0, "lower_bound_s": 9.0,
                   "makespan_s": 9.0}
    two = wb.schedule(costs, edges, 2)  # a and c at 0; b at 2 -> ends at 5
    assert two["makespan_s"] == 5.0 and two["lower_bound_s"] == 5.0
    # critical-path-first: with one slot free the longer chain goes first
    three = wb.schedule({1: 1.0, 2: 5.0, 3: 2.0, 4: 2.0}, [(1, 2)], 2)
    assert three["makespan_s"] == 6.0  # 1 then 2 on one slot, 3 and 4 on the other
    with pytest.raises(ValueError, match="cycle"):
        wb.schedule({1: 1.0, 2: 1.0}, [(1, 2), (2, 1)], 1)
    with pytest.raises(ValueError, match="slots"):
        wb.schedule(costs, edges, 0)


def test_job_costs_growth():
    nodes = {0: "all", 1: "loso_fold_hhi", 2: "train_rf_hhi", 3: "dataset",
             4: "simulate_hhi"}
    rule_s = {"loso_fold_hhi": 10.0, "train_rf_hhi": 5.0, "dataset": 2.0,
              "simulate_hhi": 7.0}
    c = wb.job_costs(nodes, rule_s, n=24, n0=12, fit_exponent=1.5)
    assert c[0] == 0.0
    assert c[1] == pytest.approx(10.0 * (23 / 11) ** 1.5)
    assert c[2] == pytest.approx(5.0 * 2 ** 1.5)
    assert c[3] == pytest.approx(4.0)
    assert c[4] == 7.0  # per-subject jobs keep their cost
    same = wb.job_costs(nodes, rule_s, n=12, n0=12, fit_exponent=1.5)
    assert same == {0: 0.0, 1: 10.0, 2: 5.0, 3: 2.0, 4: 7.0}


def test_fit_exponent_from_l1o():
    l1o = {"sizes": [{"fit_s": 1.0, "train_rows": 100}, {"fit_s": 8.0, "train_rows": 400}]}
    assert wb.fit_exponent_from_l1o(l1o) == pytest.approx(1.5)  # 8 = 4^1.5


def test_plan_sheet_replaces_hhi_rows_only():
    sheet = ROOT / "config" / "subjects.tsv"
    base = pd.read_csv(sheet, sep="\t", dtype=str, keep_default_na=False)
    three = wb.plan_sheet(sheet, 3)
    assert list(three.columns) == list(base.columns)
    hhi = three[three["study"] == "hhi"]
    assert list(hhi["subject"]) == ["S01", "S02", "S03"]
    assert list(hhi["seed"]) == ["1001", "1002", "1003"]
    pd.testing.assert_frame_equal(three[three["study"] != "hhi"].reset_index(drop=True),
                                  base[base["study"] != "hhi"].reset_index(drop=True))
    big = wb.plan_sheet(sheet, 100)
    assert (big["study"] == "hhi").sum() == 100 and big["subject"].iloc[99] == "S100"
    assert big["subject"].is_unique


def test_jobs_to_run():
    assert wb.jobs_to_run("Building DAG of jobs...\nNothing to be done (all requested ...") == 0
    table = "Job stats:\njob      count\n-----  -------\nall          1\ntotal       49\n"
    assert wb.jobs_to_run(table) == 49
    with pytest.raises(ValueError, match="job table"):
        wb.jobs_to_run("something else")


def test_edit_one_subject_row(tmp_path):
    sheet = tmp_path / "subjects.tsv"
    sheet.write_text((ROOT / "config" / "test" / "subjects.tsv").read_text())
    before = pd.read_csv(sheet, sep="\t", dtype=str, keep_default_na=False)
    assert wb.edit_one_subject_row(sheet) == "S02"
    after = pd.read_csv(sheet, sep="\t", dtype=str, keep_default_na=False)
    changed = (before != after).any(axis=1)
    assert list(after.loc[changed, "subject"]) == ["S02"]
    assert after.loc[changed, "seed"].iloc[0] == str(int(before.loc[changed, "seed"].iloc[0])
                                                     + 100000)


def _write_metadata(md: Path, records: list[dict]) -> None:
    md.mkdir(parents=True)
    for i, rec in enumerate(records):
        (md / f"rec{i}").write_text(json.dumps(rec))


def test_metadata_jobs_one_row_per_job(tmp_path):
    log = "results/logs/simulate_hhi/S01.log"
    _write_metadata(tmp_path / ".snakemake" / "metadata", [
        {"rule": "simulate_hhi", "log": [log], "shellcmd": "echo a", "starttime": 100.0,
         "endtime": 110.0},
        {"rule": "simulate_hhi", "log": [log], "shellcmd": "echo a", "starttime": 100.0,
         "endtime": 112.5},
        {"rule": "dataset_hhi", "log": ["results/logs/dataset_hhi.log"], "shellcmd": "echo b",
         "starttime": 5.0, "endtime": 6.0},
        {"rule": "all_outputs_no_log", "log": [], "starttime": 0.0, "endtime": 1.0},
    ])
    jobs = wb.metadata_jobs(tmp_path).sort_values("rule").reset_index(drop=True)
    assert list(jobs["rule"]) == ["dataset_hhi", "simulate_hhi"]
    assert list(jobs["job"]) == ["dataset_hhi", "S01"]
    assert list(jobs["s"]) == [1.0, 12.5]  # a job's outputs: the latest end counts
    with pytest.raises(ValueError, match="finished Snakemake run"):
        wb.metadata_jobs(tmp_path / "none")
    st = wb.metadata_stats(tmp_path)
    assert st["files"] == 4 and st["mb"] > 0


def test_run_timed(tmp_path):
    r = wb.run_timed([sys.executable, "-c", "print('hello'); import sys; sys.exit(0)"], tmp_path)
    assert r["returncode"] == 0 and "hello" in r["stdout"] and r["s"] > 0
    assert r["cpu_time"] >= 0 and r["max_rss"] > 1  # a Python interpreter uses > 1 MB
    assert wb.run_timed("exit 3", tmp_path, check=False)["returncode"] == 3
    with pytest.raises(RuntimeError, match="exit 3"):
        wb.run_timed("exit 3", tmp_path)
    best = wb.best_run("true", tmp_path, repeat=2)
    assert len(best["all_s"]) == 2 and best["s"] == min(best["all_s"])


def test_rule_resources_hand_worked():
    per_job = pd.DataFrame({"rule": ["a", "a", "b"], "s": [10.0, 50.0, 600.0],
                            "max_rss": [100.0, 300.0, 2000.0]})
    sm = {"s": 2.0, "max_rss": 200.0}
    res = res_mod.rule_resources(per_job, per_job, sm).set_index("rule")
    # a: ceil100(1.5 * 300 + 2 * 200) = 900 MB; 3 * (50 + 4) / 60 = 2.7 -> floor 5 min
    assert res.loc["a", "mem_mb"] == 900 and res.loc["a", "runtime"] == 5
    assert res.loc["a", "jobs"] == 2 and res.loc["a", "max_s"] == 50.0
    # b: ceil100(3000 + 400) = 3400 MB; ceil(3 * 604 / 60) = ceil(30.2) = 31 min
    assert res.loc["b", "mem_mb"] == 3400 and res.loc["b", "runtime"] == 31
    tiny = pd.DataFrame({"rule": ["c"], "s": [0.1], "max_rss": [10.0]})
    assert res_mod.rule_resources(tiny, tiny, {"s": 0.0, "max_rss": 0.0})["mem_mb"].iloc[0] \
        == 500
    # memory measured for one of two rules only: refused, not guessed
    with pytest.raises(ValueError, match="no peak memory measured for rule.s. b"):
        res_mod.rule_resources(per_job, per_job[per_job["rule"] == "a"], sm)


def test_profile_block_round_trip():
    import yaml

    res = pd.DataFrame({"rule": ["a"], "jobs": [2], "max_s": [50.0], "max_rss_mb": [300.0],
                        "mem_mb": [900], "runtime": [5]})
    block = res_mod.profile_block(res, {"s": 2.0, "max_rss": 200.0}, "somewhere")
    assert yaml.safe_load(block) == {"set-resources": {"a": {"mem_mb": "900*attempt",
                                                             "runtime": "5*attempt"}}}
    text = "executor: slurm\n"
    once = res_mod.replace_block(text, block)
    assert once == text + block
    assert res_mod.replace_block(once, block) == once  # replaced in place, not appended
    other = res_mod.replace_block(once, block.replace("900", "1000"))
    assert "1000*attempt" in other and "900*attempt" not in other
    assert other.startswith(text)


def test_benchmark_tsv_round_trip(tmp_path):
    res_mod.write_benchmark_tsv(tmp_path / "r" / "j.tsv",
                                {"s": 3.25, "cpu_time": 2.5, "max_rss": 123.4})
    jobs = run.read_stage_benchmarks(tmp_path)
    row = jobs.iloc[0]
    assert (row["rule"], row["job"]) == ("r", "j")
    assert row["s"] == pytest.approx(3.25) and row["max_rss"] == pytest.approx(123.4)
    assert row["cpu_time"] == pytest.approx(2.5)


def _workflow_rules() -> set[str]:
    """The workflow's rule names as Snakemake sees them (also rules named in a loop)."""
    import subprocess

    out = subprocess.run([sys.executable, "-m", "snakemake", "--list-rules"], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    rules = set(out.split())
    assert {"all", "loso_fold_hhi"} <= rules, out
    return rules


def test_slurm_profiles_name_real_rules_only():
    import yaml

    main = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    rules = _workflow_rules()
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


def test_bench_plan_on_fabricated_run(tmp_path):
    """The DAG of the default config for 12 subjects, with every job costing 1 s."""
    rules = sorted(_workflow_rules() - {"all"})
    recs = [{"rule": r, "log": [f"results/logs/{r}/x{i}.log"], "starttime": 0.0,
             "endtime": 1.0} for r in rules for i in range(2 if r != "loso_fold_hhi" else 12)]
    _write_metadata(tmp_path / ".snakemake" / "metadata", recs)
    plan = wb.bench_plan([12], [2, 50], tmp_path, fit_exponent=1.0, latency_s=10.0,
                         snakemake_start_s=1.0)
    assert plan["n0"] == 12 and plan["per_job_overhead_s"] == 12.0
    two, fifty = plan["rows"]
    assert (two["slots"], fifty["slots"]) == (2, 50)
    assert two["local"]["work_s"] == pytest.approx(two["jobs"])  # 1 s per job
    assert 0 < two["cluster_jobs"] < two["jobs"]  # the profile's groups merge jobs
    for r in (two, fifty):
        for side in ("local", "slurm"):
            t = r[side]
            assert t["makespan_s"] >= t["lower_bound_s"] - 1e-9
            assert t["lower_bound_s"] == pytest.approx(max(t["critical_path_s"],
                                                           t["work_s"] / r["slots"]))
    assert fifty["local"]["makespan_s"] <= two["local"]["makespan_s"]
    # every cluster job pays the overhead once
    assert two["slurm"]["work_s"] == pytest.approx(two["jobs"] + 12.0 * two["cluster_jobs"])


def test_job_overhead_runs_a_real_train_eval():
    res = wb.bench_job_overhead(run.synthetic_wpb_dataset, repeat=1, rows=60)
    assert set(res) == {"train_eval", "cli_help", "python_start", "snakemake_start", "rows"}
    for key in ("train_eval", "cli_help", "python_start", "snakemake_start"):
        assert res[key]["s"] > 0 and res[key]["cpu_time"] >= 0
    # the CLI imports more than a bare interpreter, a whole job more than the CLI
    assert res["python_start"]["max_rss"] < res["cli_help"]["max_rss"]
    assert res["cli_help"]["max_rss"] < res["train_eval"]["max_rss"]
