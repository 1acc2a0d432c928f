"""benchmarks/run.py as the one command: --all expands to every section; job CPU summed."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from benchmark_scripts import load_script

from hapsal.features.metrics import metrics_from_torque_table
from hapsal.features.sets import feature_set

ROOT = Path(__file__).resolve().parents[2]


run = load_script("run.py")


def test_all_expands_to_calibration_noop_and_plan_on_that_run(tmp_path):
    args = run.parse_args(["--all", str(tmp_path)])
    assert args.calibrate is True
    assert args.results == tmp_path / "results"
    assert args.noop == tmp_path and args.run_dir == tmp_path
    assert args.plan == [12, 24, 100]
    assert not args.skip_basic  # sections 1-3 (per-rule time and RSS) run too
    # explicit choices win over the --all defaults
    args = run.parse_args(["--all", str(tmp_path), "--plan", "6"])
    assert args.plan == [6]
    assert run.parse_args([]).calibrate is False


def test_stage_summary_sums_cpu_time_beside_wall_time():
    jobs = pd.DataFrame({"rule": ["a", "a", "b"], "job": ["1", "2", "1"],
                         "s": [10.0, 20.0, 5.0], "max_rss": [100.0, 300.0, 50.0],
                         "cpu_time": [8.0, 15.0, 1.5]})
    res = run.summarise_stages(jobs)
    assert res["total_s"] == pytest.approx(35.0)
    assert res["cpu_s"] == pytest.approx(24.5)
    a = next(r for r in res["rules"] if r["rule"] == "a")
    assert a["cpu_s"] == pytest.approx(23.0) and a["max_rss_mb"] == 300.0
    assert run.summarise_stages(jobs.iloc[:0])["cpu_s"] == 0.0


def test_run_exposes_every_section_module():
    # the runner re-exports the section functions (callers and tests use run.X)
    for name in ("best_of", "bench_features", "bench_online", "summarise_stages",
                 "bench_l1o", "run_l1o", "calibrate", "in_forests"):
        assert callable(getattr(run, name)), name



# ------------------------------------------------------------------------------------------
# Smoke tests of benchmarks/run.py on tiny sizes: structure and invariants, no timings.



def _write_bench(path: Path, rows: list[str]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    header = "\t".join(run.BENCH_COLUMNS)
    path.write_text(header + "\n" + "\n".join(rows) + "\n")


_real_bench_online = run.bench_online


def _tiny_online(dataset, torque_dir, **kw):
    return _real_bench_online(dataset, torque_dir, n_fast=10, n_sklearn=3, max_train=200,
                              n_estimators=3, seed=0)


# ------------------------------------------------ sections 5/6 and the SLURM resources
wb = sys.modules["workflow_bench"]  # imported by run.py from benchmarks/


res_mod = load_script("slurm_resources.py")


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


def test_bench_features_ratio_is_baseline_time_over_metrics_time():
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


def test_bench_online_fast_and_sklearn_forests_agree_on_every_test_row(tmp_path):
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


def test_stage_summary_means_repeated_benchmarks_and_takes_their_max_rss(tmp_path):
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


def test_resample_rows_draws_distinct_rows_then_all_rows_first():
    rng = np.random.default_rng(0)
    idx = run.resample_rows(np.zeros((10, 2)), 6, rng)
    assert len(idx) == 6 and len(set(idx)) == 6
    idx = run.resample_rows(np.zeros((10, 2)), 25, rng)
    assert len(idx) == 25 and list(idx[:10]) == list(range(10)) and idx.max() < 10


def test_bench_l1o_fits_once_per_fold_and_scales_the_time_from_the_trees():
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


def test_benchmark_tsv_round_trip(tmp_path):
    res_mod.write_benchmark_tsv(tmp_path / "r" / "j.tsv",
                                {"s": 3.25, "cpu_time": 2.5, "max_rss": 123.4})
    jobs = run.read_stage_benchmarks(tmp_path)
    row = jobs.iloc[0]
    assert (row["rule"], row["job"]) == ("r", "j")
    assert row["s"] == pytest.approx(3.25) and row["max_rss"] == pytest.approx(123.4)
    assert row["cpu_time"] == pytest.approx(2.5)


def test_job_overhead_runs_a_real_train_eval():
    res = wb.bench_job_overhead(run.synthetic_wpb_dataset, repeat=1, rows=60)
    assert set(res) == {"train_eval", "cli_help", "python_start", "snakemake_start", "rows"}
    for key in ("train_eval", "cli_help", "python_start", "snakemake_start"):
        assert res[key]["s"] > 0 and res[key]["cpu_time"] >= 0
    # the CLI imports more than a bare interpreter, a whole job more than the CLI
    assert res["python_start"]["max_rss"] < res["cli_help"]["max_rss"]
    assert res["cli_help"]["max_rss"] < res["train_eval"]["max_rss"]


def test_job_resources_are_read_from_rule_logs_and_summed_per_job(tmp_path):
    from hapsal.cli import resources_line

    # the line as the CLI writes it parses (the format is the contract between the two)
    own = run.RESOURCES_LINE.search("hapsal: info: " + resources_line("segment", 0.5))
    assert own is not None and own["start_up"] == "0.50" and float(own["cpu"]) > 0.0
    line = ("hapsal: info: {c}: resources: {cpu} CPU-s, {su} of them before the stage "
            "started; peak RSS 200.0 MB\n")
    (tmp_path / "fit").mkdir()
    # a job running two commands sums them; other log lines are ignored
    (tmp_path / "fit" / "WPB.log").write_text(
        "hapsal: info: train-eval: 4 rows\n" + line.format(c="train-eval", cpu="30.50", su="2.25")
        + line.format(c="export-onnx", cpu="1.50", su="0.75"))
    (tmp_path / "fit" / "FSB.log").write_text("a log from before the resource line\n")
    (tmp_path / "manifest.log").write_text(line.format(c="manifest", cpu="0.90", su="0.60"))
    res = run.read_job_resources(tmp_path)
    assert sorted(map(tuple, res[["rule", "job"]].values)) == [("fit", "WPB"),
                                                               ("manifest", "all")]
    wpb = res.set_index("job").loc["WPB"]
    assert wpb["exact_cpu_s"] == pytest.approx(32.0) and wpb["start_up_cpu_s"] == 3.0
    assert wpb["commands"] == 2
    jobs = pd.DataFrame({"rule": ["fit", "fit", "manifest"], "job": ["WPB", "FSB", "all"],
                         "s": [40.0, 9.0, 1.0], "max_rss": [1.0, 1.0, 1.0],
                         "cpu_time": [15.0, 8.0, 0.5]})
    summ = run.summarise_stages(run.with_job_resources(jobs, res))
    assert summ["exact_cpu_s"] == pytest.approx(32.9) and summ["cpu_s"] == pytest.approx(23.5)
    assert summ["start_up_cpu_s"] == pytest.approx(3.6)
    assert summ["jobs_without_resource_line"] == 1
    fit = next(r for r in summ["rules"] if r["rule"] == "fit")
    assert fit["exact_cpu_s"] == pytest.approx(32.0)  # the job without a line adds nothing
    assert run.read_job_resources(tmp_path / "absent").empty
