"""Tests written against surviving mutants of ``hapsal.features`` (issue 14, point 6).

Hand-worked values of the labelled feature table (Section 2.4.1: only labelled samples, the
40 metrics of Section 2.3), the zero rule exactly at the threshold ``den == eps`` (Table 2.2
metrics keep the ratio there, in the vectorised and in the online path alike), and the
complete text of every input error, so that the field it names cannot drift.
"""

from __future__ import annotations

import logging
import re

import numpy as np
import pandas as pd
import pytest

import hapsal.features as features_pkg
from hapsal.features import table as table_mod
from hapsal.features.metrics import (
    in_plane_torque,
    metrics_from_torque_table,
    online_plane_features,
    plane_based_metrics,
    space_based_metrics,
)
from hapsal.features.sets import all_feature_names, check_partners, feature_set
from hapsal.features.table import build_labelled_table, labelled_block
from hapsal.io.feature_tables import class_counts

Z = [0.0, 0.0, 0.0]


def _exact(msg: str) -> str:
    """``pytest.raises(match=...)`` pattern matching exactly ``msg``."""
    return "^" + re.escape(msg) + "$"


# ------------------------------------------------------------------ labelled table
def _trial(n: int, rate_hz: float) -> pd.DataFrame:
    """Torque table of ``n`` samples: E pushes (2, 0, 0) N, S pushes (1, 0, 0) N (aligned,
    M_TE_F = |F_SUM| / (|F_E| + |F_S|) = 3 / 3 = 1, M_EE_F = 2/2 = 1 ... ), torques zero."""
    data = {"time": np.arange(n) / rate_hz}
    for k, fx in (("E", 2.0), ("S", 1.0)):
        for c in "xyz":
            data[f"F_{k}_{c}"] = np.full(n, fx if c == "x" else 0.0)
            data[f"tau_{k}_{c}"] = np.zeros(n)
    return pd.DataFrame(data)


SEG = pd.DataFrame({"t_start": [0.01, 0.04], "t_end": [0.03, 0.05], "behaviour": ["HT", "CT"]})
META = {"subject": "S07", "trial": "T03", "scenario": "ts2", "sample_rate_hz": 100}


def test_labelled_block_keeps_labelled_samples_with_metadata_columns():
    tab = _trial(6, 100.0)  # t = 0.00 .. 0.05; labels '', HT, HT, '', CT, ''
    block = labelled_block(tab, SEG, META, ("E", "S"), 1e-9)
    assert list(block.columns) == ["subject", "trial", "scenario", "time", "label",
                                   *all_feature_names(("E", "S"))]
    assert list(block.index) == [0, 1, 2]
    np.testing.assert_allclose(block["time"], [0.01, 0.02, 0.04])
    assert block["label"].tolist() == ["HT", "HT", "CT"]
    assert block["subject"].tolist() == ["S07"] * 3
    assert block["trial"].tolist() == ["T03"] * 3
    assert block["scenario"].tolist() == ["ts2"] * 3
    # aligned forces 2 N and 1 N along x: F_SUM = 3, alpha = 2/3, beta = 1/3
    np.testing.assert_allclose(block["M_TE_F"], 1.0)
    np.testing.assert_allclose(block["M_S_F"], 2 / 3)  # 2 min(alpha, beta)
    np.testing.assert_allclose(block["M_TE_tau"], 0.0)  # no torque: zero rule
    ref = metrics_from_torque_table(tab).iloc[[1, 2, 4]].reset_index(drop=True)
    pd.testing.assert_frame_equal(block[ref.columns], ref)


def test_labelled_block_puts_condition_after_scenario():
    meta = dict(META, condition="adaptive")
    block = labelled_block(_trial(6, 100.0), SEG, meta, ("E", "S"), 1e-9)
    assert list(block.columns[:6]) == ["subject", "trial", "scenario", "condition", "time",
                                       "label"]
    assert block["condition"].tolist() == ["adaptive"] * 3


def test_labelled_block_names_features_after_the_partners():
    tab = _trial(6, 100.0).rename(columns=lambda c: c.replace("_E_", "_H_").replace("_S_", "_R_"))
    block = labelled_block(tab, SEG, META, ("H", "R"), 1e-9)
    assert list(block.columns[5:]) == all_feature_names(("H", "R"))
    np.testing.assert_allclose(block["M_EH_F"], 1.0)


def test_labelled_block_eps_is_passed_to_the_metrics():
    # |F_S| = 1 < eps = 1.5: M_ES_F falls to 0 by the zero rule; |F_E| = 2 >= eps keeps 1
    block = labelled_block(_trial(6, 100.0), SEG, META, ("E", "S"), 1.5)
    np.testing.assert_allclose(block["M_ES_F"], 0.0)
    np.testing.assert_allclose(block["M_EE_F"], 1.0)


def test_build_labelled_table_pools_trials_in_order_with_rates(caplog):
    t2 = _trial(4, 50.0)  # t = 0, 0.02, 0.04, 0.06: labels '', HT, CT, ''
    meta2 = {"subject": "S07", "trial": "T04", "scenario": "ts1", "sample_rate_hz": 50.0}
    trials = [(_trial(6, 100.0), SEG, META), (t2, SEG, meta2)]
    with caplog.at_level(logging.INFO, logger="hapsal.features.table"):
        out, rates = build_labelled_table(trials, ("E", "S"), 1e-9)
    assert rates == {"T03": 100.0, "T04": 50.0}
    assert all(isinstance(v, float) for v in rates.values())
    assert list(out.index) == list(range(5))
    assert out["trial"].tolist() == ["T03"] * 3 + ["T04"] * 2
    assert out["label"].tolist() == ["HT", "HT", "CT", "HT", "CT"]
    np.testing.assert_allclose(out["time"], [0.01, 0.02, 0.04, 0.02, 0.04])
    msgs = [r.getMessage() for r in caplog.records if r.name == "hapsal.features.table"]
    assert msgs == ["features: 2 trial(s), 10 sample(s) read, 5 labelled sample(s) kept; "
                    "rows per class: CT=2, HT=3"]


def test_build_labelled_table_rejects_non_finite_metrics(monkeypatch):
    def nan_metrics(table, partners, eps):
        return pd.DataFrame({"M_TE_F": np.full(len(table), np.nan)}, index=table.index)

    monkeypatch.setattr(table_mod, "metrics_from_torque_table", nan_metrics)
    with pytest.raises(ValueError, match=_exact(
            "dataset S07: non-finite feature values. Fix: report this as a bug "
            "(hapsal.features.metrics must never emit NaN/inf).")):
        build_labelled_table([(_trial(6, 100.0), SEG, META)], ("E", "S"), 1e-9,
                             where="dataset S07")
    with pytest.raises(ValueError, match="^features: non-finite"):
        build_labelled_table([(_trial(6, 100.0), SEG, META)], ("E", "S"), 1e-9)


def test_class_counts_sorted_and_empty():
    assert class_counts(pd.Series(["HT", "CR", "HT"])) == "CR=1, HT=2"
    assert class_counts(pd.Series([], dtype=object)) == "none"


def test_package_exposes_table_functions_lazily():
    assert features_pkg.build_labelled_table is build_labelled_table
    assert features_pkg.labelled_block is labelled_block
    with pytest.raises(AttributeError,
                       match=_exact("module 'hapsal.features' has no attribute 'nope'")):
        features_pkg.nope  # noqa: B018


# ------------------------------------------------------------------ zero rule at den == eps
def test_online_and_vectorised_keep_ratio_at_den_equal_eps():
    # F_E = (1, 0, 0), F_S = 0, eps = 1: in xy and xz |F_SUM_A| = 1 = eps and |F_E| = 1 = eps
    # are kept (zero rule only for den < eps): EE = 1, ES = 0 (|F_S| = 0), TE = 1/1,
    # NE = 1/max(1, |alpha - beta|) = 1, S = 2 min(1, 0) = 0; in yz F_SUM_A = 0 < eps.
    want = [1.0, 0.0, 1.0, 1.0, 0.0] * 2 + [0.0] * 5 + [0.0] * 15
    online = online_plane_features([1.0, 0, 0], Z, Z, Z, eps=1.0)
    np.testing.assert_array_equal(online, want)
    vec = plane_based_metrics([1.0, 0, 0], Z, Z, Z, eps=1.0)
    np.testing.assert_array_equal([v[0] for v in vec.values()], want)
    # torques: tau_E = (0, 0, 2), tau_S = 0, eps = 2: |tau_E| = 2 = eps kept
    t = online_plane_features(Z, [0, 0, 2.0], Z, Z, eps=2.0)
    np.testing.assert_array_equal(t[25:30], [1.0, 0.0, 1.0, 1.0, 0.0])


# ------------------------------------------------------------------ input errors, full text
def test_in_plane_torque_errors_name_the_field():
    good = np.zeros((2, 3))
    bad = np.zeros((2, 2))
    shape = "{}: expected shape (n, 3) (x, y, z in the object frame), got (2, 2); pass one " \
            "row per sample."
    with pytest.raises(ValueError, match=_exact(shape.format("r"))):
        in_plane_torque(bad, good, good, "xy")
    with pytest.raises(ValueError, match=_exact(shape.format("F"))):
        in_plane_torque(good, bad, good, "xy")
    with pytest.raises(ValueError, match=_exact(shape.format("tau_m"))):
        in_plane_torque(good, good, bad, "xy")
    nan = np.array([[0.0, 0, 0], [0, np.nan, 0]])
    finite = ("{}: non-finite value at sample 1; remove or interpolate NaN/inf samples before "
              "computing the wrench metrics.")
    for i, name in enumerate(("r", "F", "tau_m")):
        args = [good, good, good]
        args[i] = nan
        with pytest.raises(ValueError, match=_exact(finite.format(name))):
            in_plane_torque(*args, "xz")
    with pytest.raises(ValueError, match=_exact("plane='zx': use one of xy, xz, yz.")):
        in_plane_torque(good, good, good, "zx")


def test_in_plane_torque_returns_float_for_integer_input():
    # r = (0, 1, 0) m, F = (2, 0, 0) N: (r x F)_z = -2; tau_m_z = 1 -> -1 N m about z
    out = in_plane_torque(np.array([[0, 1, 0]]), np.array([[2, 0, 0]]),
                          np.array([[0, 0, 1]]), "xy")
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, [-1.0])


def test_metric_input_errors_full_text():
    with pytest.raises(ValueError, match=_exact(
            "F_a, tau_a, F_b, tau_b: sample counts differ ([2, 3, 2, 2]); all four must hold "
            "the same time steps.")):
        space_based_metrics(np.zeros((2, 3)), np.zeros((3, 3)), np.zeros((2, 3)),
                            np.zeros((2, 3)))
    with pytest.raises(ValueError, match=_exact(
            "tau_b: non-finite value at sample 0; remove or interpolate NaN/inf samples "
            "before computing the wrench metrics.")):
        plane_based_metrics(Z, Z, Z, [0.0, np.inf, 0.0])


def test_online_plane_features_errors_full_text():
    three = "online_plane_features: F_a, tau_a, F_b, tau_b must have 3 values."
    # any one of the four with 4 values is rejected (not only F_a or tau_b)
    for i in range(4):
        args = [Z, Z, Z, Z]
        args[i] = [0.0, 0.0, 0.0, 0.0]
        with pytest.raises(ValueError, match=_exact(three)):
            online_plane_features(*args)
    with pytest.raises(ValueError, match=_exact(
            "online_plane_features: non-finite wrench sample; skip or hold the last sample.")):
        online_plane_features(Z, Z, Z, [0.0, np.nan, 0.0])


def test_partner_and_set_errors_full_text():
    with pytest.raises(ValueError, match=_exact(
            "partners='ES': expected two partner letters such as ('E', 'S') or ('H', 'R').")):
        check_partners("ES")
    with pytest.raises(ValueError, match=_exact(
            "partners=('E', 'E'): partner letters must be two distinct non-empty "
            "alphanumeric strings, e.g. ('E', 'S').")):
        check_partners(("E", "E"))
    with pytest.raises(ValueError, match=_exact(
            "feature set 'XYZ' is unknown: use one of FSB, FPB, TSB, TPB, WSB, WPB.")):
        feature_set("XYZ")


# ------------------------------------------------------------------ upper bound 1 (round-off)
# Pairs of nearly parallel vectors found by a random search, for which the unclipped ratio
# rounds to 1 + 2**-52: |alpha| |v_SUM| / |v_a| (3-D and xy), |v_SUM| / (|v_a| + |v_b|)
# (3-D and xy) and 2 min(alpha, beta) (3-D, xy, xz, yz). Every metric of Table 2.2 lies in
# [0, 1], so each one must come out as exactly 1.0 here, not above.
ROUND_OFF_PAIRS = [
    ([0.00010490011715303971, -0.000535669373161111, 0.00036159505490948477],
     [0.0001439255797038296, -0.0007349517536698564, 0.000496117443033548]),
    ([-0.7322673547034516, -0.5442589828573099, -0.31630015636915454],
     [-0.9647987691341351, -0.7170883603893284, -0.41674123471676366]),
    ([0.0001093244324836011, -0.0020300157054668113, 0.0],
     [8.441830180224929e-05, -0.0015675405267995262, 0.0]),
    ([-424.60102667931966, -344.4675413965068, -445.568133552186],
     [-424.6010266779263, -344.46754139710276, -445.56813354989436]),
    ([-293.91599420813816, -80.2243279380901, -1355.7405714518309],
     [-293.9159942099025, -80.22432793626139, -1355.7405714514987]),
    ([1005.4510393911406, -206.31442478579842, -1066.210996502813],
     [1005.4510393905879, -206.31442478638456, -1066.2109965032207]),
    ([1322.987740307365, 43.35372622159403, -658.9384092244835],
     [1322.9877403073717, 43.35372622138776, -658.9384092257243]),
    ([-646.9100373533905, 343.00723956146476, -1367.6091163602005],
     [-646.9100373542806, 343.0072395608002, -1367.6091163597794]),
    ([-1247.5261784209351, -190.22156140218402, -1743.3346880243935],
     [-1247.526178421122, -190.2215614005455, -1743.3346880245722]),
]


@pytest.mark.parametrize("a,b", ROUND_OFF_PAIRS)
def test_metrics_never_exceed_one_under_round_off(a, b):
    for te, (F_a, tau_a, F_b, tau_b) in ((2, (a, Z, b, Z)), (7, (Z, a, Z, b))):
        # as forces (M_TE_F is column 2) and as torques (M_TE_tau is column 7)
        space = np.array([v[0] for v in space_based_metrics(F_a, tau_a, F_b, tau_b).values()])
        plane = np.array([v[0] for v in plane_based_metrics(F_a, tau_a, F_b, tau_b).values()])
        online = online_plane_features(F_a, tau_a, F_b, tau_b)
        for vals in (space, plane, online):
            assert vals.max() <= 1.0 and vals.min() >= 0.0
        np.testing.assert_allclose(online, plane, rtol=0, atol=1e-12)
        # aligned partners: the team efficiency is 1 up to round-off, never above
        assert 1.0 - 1e-12 <= space[te] <= 1.0


def test_round_off_pairs_do_hit_the_bound():
    # the clamps above are exercised: the raw ratios of the first three pairs exceed 1
    hit = 0
    for a, b in ROUND_OFF_PAIRS[:3]:
        a, b = np.array(a), np.array(b)
        s = a + b
        n_a = np.sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2])
        n_b = np.sqrt((b[0] * b[0] + b[1] * b[1]) + b[2] * b[2])
        s2 = (s[0] * s[0] + s[1] * s[1]) + s[2] * s[2]
        alpha = ((a[0] * s[0] + a[1] * s[1]) + a[2] * s[2]) / s2
        hit += (abs(alpha) * np.sqrt(s2) / n_a > 1.0) + (np.sqrt(s2) / (n_a + n_b) > 1.0)
    assert hit >= 3
