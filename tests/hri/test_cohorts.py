"""Cohort re-draws (ours, issue 21 point 7) on a tiny run: 2 subjects, R = 2."""

from __future__ import annotations

import copy

import pandas as pd
from twin_data import hri_config

from hapsal.config import load_workflow_config
from hapsal.hri.cohorts import SEED_STEP, cohort_redraws, summarise_cohorts
from hapsal.hri.online import OnlineClassifier
from hapsal.report.comparison import HRI_STATEMENTS


class _Const:
    def predict_one(self, x):
        return "WH"


def test_each_cohort_gives_every_statement_and_the_four_reductions():
    cfg = copy.deepcopy(load_workflow_config()["twin_hri"])
    cfg["validation"]["scenarios"] = {"ES1": cfg["validation"]["scenarios"]["ES1"],
                                      "ES2": cfg["validation"]["scenarios"]["ES2"]}
    cfg["validation"]["repetitions"] = 1
    cfg["validation"]["extra_conditions"] = []
    per = cohort_redraws(hri_config(cfg), [("RV01", 3001), ("RV02", 3002)], 2,
                         OnlineClassifier(_Const()))
    st = per[per["kind"] == "statement"]
    assert len(st) == 2 * len(HRI_STATEMENTS)
    # ES3 was left out: its statements have no test and hold in no cohort
    assert st.loc[st["scenario"] == "ES3", "holds"].isna().all()
    assert st.loc[st["scenario"] != "ES3", "holds"].notna().all()
    red = per[per["kind"] == "reduction"]
    assert len(red) == 8 and red["value"].notna().all()
    # two cohorts are two different draws (seeds + SEED_STEP * r)
    a, b = (red[red["cohort"] == r]["value"].to_numpy() for r in (1, 2))
    assert (a != b).all() and SEED_STEP > 10_000
    summ = summarise_cohorts(per)
    s = summ[summ["kind"] == "statement"]
    assert (s["cohorts"] == 2).all() and s["holds_in"].between(0, 2).all()
    assert s.loc[s["scenario"] == "ES3", "holds_in"].eq(0).all()
    r = summ[summ["kind"] == "reduction"].set_index(["metric", "B"])
    m = red.groupby(["metric", "B"])["value"]
    pd.testing.assert_series_equal(r["mean"], m.mean(), check_names=False)
    assert (r["min"] <= r["mean"]).all() and (r["mean"] <= r["max"]).all()


# ------------------------------------------------------------------------------------------
# The per-cohort table by hand: the twin, the task metrics and the Tukey tests replaced by
# fixed values (each is tested in its own module), so every reduction is worked by hand.

_METRICS = {"C1": {"F_H_AVE": 10.0, "P_AVE": 2.0}, "C2": {"F_H_AVE": 8.0, "P_AVE": 4.0},
            "C3": {"F_H_AVE": 6.0, "P_AVE": 1.0}}


class _Sim:
    def __init__(self, subject, condition):
        self.data = None
        self.meta = {"subject": subject, "scenario": "ES1", "condition": condition}


def test_cohort_reductions_and_verdicts_from_the_condition_means_by_hand(monkeypatch):
    import hapsal.hri.cohorts as cohorts

    calls = {"sim": [], "metrics": set(), "alpha": []}

    def simulate_subject(cfg, name, seed, plan, clf):
        calls["sim"].append((name, seed, plan))
        return [_Sim(name, c) for c in ("C1", "C2", "C3")]

    def trial_task_metrics(data, meta, frac, window, filt):
        calls["metrics"].add((frac, window, filt))
        return {"V_AVE": 0.1, "TCT": 5.0, **_METRICS[meta["condition"]]}

    def task_statistics(tm, metrics, alpha):
        calls["alpha"].append(alpha)
        assert len(tm) == 3 and set(metrics) >= {"F_H_AVE", "P_AVE"}
        return {"tukey": pd.DataFrame([{"metric": "F_H_AVE", "scenario": "ES1", "A": "C1",
                                        "B": "C3", "diff": 4.0, "p_tukey": 0.01}])}

    monkeypatch.setattr(cohorts, "simulate_subject", simulate_subject)
    monkeypatch.setattr(cohorts, "trial_task_metrics", trial_task_metrics)
    monkeypatch.setattr(cohorts, "task_statistics", task_statistics)
    cfg = copy.deepcopy(load_workflow_config()["twin_hri"])
    cfg.update(task_window="target_reached", task_speed_filter_s=0.3, task_threshold_frac=0.05)
    per = cohort_redraws(hri_config(cfg), [("RV01", 3001)], 2, OnlineClassifier(_Const()))
    assert calls["sim"] == [("RV01_r1", 3001 + SEED_STEP, "validation"),
                            ("RV01_r2", 3001 + 2 * SEED_STEP, "validation")]
    assert calls["metrics"] == {(0.05, "target_reached", 0.3)}
    assert calls["alpha"] == [0.05, 0.05]  # the default significance level
    assert list(per.columns) == ["cohort", "kind", "metric", "scenario", "A", "B", "relation",
                                 "holds", "value"]
    red = per[per["kind"] == "reduction"]
    # 100 (B - A) / B: F_H_AVE (10 - 6) / 10, (8 - 6) / 8; P_AVE (2 - 1) / 2, (4 - 1) / 4
    assert red[["cohort", "metric", "scenario", "A", "B", "relation", "value"]].values.tolist() \
        == [[r, m, "all", "C3", b, "", v] for r in (1, 2) for m, b, v in (
            ("F_H_AVE", "C1", 40.0), ("F_H_AVE", "C2", 25.0), ("P_AVE", "C1", 50.0),
            ("P_AVE", "C2", 75.0))]
    assert red["holds"].isna().all()
    st = per[per["kind"] == "statement"].set_index(["cohort", "metric", "scenario", "A", "B"])
    assert st["value"].isna().all()
    # C3 - C1 = -4 (the table has C1 - C3), p = 0.01 < 0.05: "C3 lower than C1" holds
    assert st.loc[(1, "F_H_AVE", "ES1", "C3", "C1"), "holds"] is True
    assert st.loc[(1, "F_H_AVE", "ES1", "C3", "C1"), "relation"] == "<"
    assert st.loc[(2, "F_H_AVE", "ES2", "C3", "C1"), "holds"] is None  # no such test
    # the summary keeps the table's order (statements first), not a sorted one
    summ = summarise_cohorts(per)
    assert summ["kind"].iloc[0] == "statement" and summ["kind"].iloc[-1] == "reduction"
    assert summ.loc[summ["kind"] == "reduction", "mean"].tolist() == [40.0, 25.0, 50.0, 75.0]
