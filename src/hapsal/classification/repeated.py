"""Repeated trial splits: how much the Chapter 2 numbers depend on which trials are held out.

The paper trains on 8 of every subject's 12 trials and tests on the other 4 (Section 2.4.2)
without saying which 4. One split cannot support a difference of a few points between feature
sets, so we repeat the protocol over K splits drawn from a documented scheme and report the
spread (beyond the paper).

* :func:`admissible_splits` / :func:`repeated_trial_splits` — the split scheme.
* :func:`split_summary` — mean, SD and percentiles of accuracy and BER per feature set.
* :func:`corrected_paired_ttest` — paired test of two feature sets across the K splits.
* :func:`claim_table` — each qualitative claim as "holds in x of K splits" plus that test
  (decision rules: :mod:`hapsal.classification.claims`).

Schemes (``classification.hhi.repeated_splits.scheme``), both holding out ``n_test_trials``
trials of every subject:

* ``one_repetition`` — ``n_test_trials`` distinct scenarios, one repetition of each: the
  other repetition stays in training, so every scenario (and with it every behaviour of
  Table 2.1) is trained on. The default split T04/T08/T10/T11 is one of these.
* ``trials`` — any ``n_test_trials`` trials.

A split is admissible when every behaviour that occurs in at least two trials (by Table
2.1's expected behaviours) occurs both in its training and in its test trials; with the
paper's 12 trials this is every behaviour, in train and test. The admissible splits are
enumerated in a fixed order and K of them are drawn without replacement with
``numpy.random.default_rng(seed)``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import combinations, product

import numpy as np
import pandas as pd

from hapsal.classification import claims
from hapsal.classification.splits import assert_disjoint

SCHEMES = ("one_repetition", "trials")


def _behaviours(trials: Sequence[str], scenario_of: Mapping[str, str],
                expected: Mapping[str, Sequence[str]]) -> set[str]:
    return {b for t in trials for b in expected[scenario_of[t]]}


def admissible_splits(
    scenario_of: Mapping[str, str],
    expected: Mapping[str, Sequence[str]],
    n_test_trials: int,
    scheme: str,
) -> list[list[str]]:
    """All admissible test-trial sets of ``scheme`` (sorted ids), in a fixed order.

    ``scenario_of`` maps trial id -> scenario (the trial order of ``hhi.trial_order``),
    ``expected`` maps scenario -> expected behaviours (Table 2.1).
    """
    trials = sorted(scenario_of)
    n = int(n_test_trials)
    if not 1 <= n < len(trials):
        raise ValueError(
            f"classification.hhi.repeated_splits.n_test_trials={n_test_trials}: must be at "
            f"least 1 and below the number of trials ({len(trials)})."
        )
    unknown = sorted({scenario_of[t] for t in trials} - set(expected))
    if unknown:
        raise ValueError(f"repeated splits: scenario(s) {unknown} have no expected behaviours.")
    if scheme == "one_repetition":
        reps: dict[str, list[str]] = {}
        for t in trials:
            reps.setdefault(scenario_of[t], []).append(t)
        repeated = sorted(s for s, ts in reps.items() if len(ts) >= 2)
        if len(repeated) < n:
            raise ValueError(
                f"classification.hhi.repeated_splits: scheme 'one_repetition' needs "
                f"{n} scenarios performed at least twice; the trial order has "
                f"{len(repeated)} ({repeated}). Fix: use scheme 'trials' or fewer test trials."
            )
        candidates = [
            sorted(pick)
            for scen in combinations(repeated, n)
            for pick in product(*(reps[s] for s in scen))
        ]
    elif scheme == "trials":
        candidates = [list(c) for c in combinations(trials, n)]
    else:
        raise ValueError(
            f"classification.hhi.repeated_splits.scheme={scheme!r}: unknown; use one of "
            f"{', '.join(SCHEMES)}."
        )
    count: dict[str, int] = {}
    for t in trials:
        for b in set(expected[scenario_of[t]]):
            count[b] = count.get(b, 0) + 1
    need = {b for b, c in count.items() if c >= 2}
    out = []
    for test in candidates:
        train = [t for t in trials if t not in test]
        if need <= _behaviours(test, scenario_of, expected) and need <= _behaviours(
                train, scenario_of, expected):
            out.append(test)
    return sorted(out)


def repeated_trial_splits(
    scenario_of: Mapping[str, str],
    expected: Mapping[str, Sequence[str]],
    k: int,
    seed: int,
    scheme: str = "one_repetition",
    n_test_trials: int = 4,
) -> list[list[str]]:
    """K distinct admissible test-trial sets, drawn without replacement (deterministic).

    Raises ``ValueError`` when fewer than ``k`` admissible splits exist.
    """
    pool = admissible_splits(scenario_of, expected, n_test_trials, scheme)
    if int(k) < 1 or int(k) > len(pool):
        raise ValueError(
            f"classification.hhi.repeated_splits.k={k}: scheme {scheme!r} with "
            f"{n_test_trials} test trials has {len(pool)} admissible splits; choose "
            f"1 <= k <= {len(pool)}."
        )
    pick = np.random.default_rng(int(seed)).choice(len(pool), size=int(k), replace=False)
    out = [pool[i] for i in pick]
    trials = sorted(scenario_of)
    for j, test in enumerate(out):
        train = [t for t in trials if t not in test]
        assert_disjoint(train, test, len(trials), f"repeated split {j}")
    return out


def split_summary(table: pd.DataFrame, level: float = 0.95) -> pd.DataFrame:
    """Per feature set: mean, SD (ddof 1) and central ``level`` percentile range over splits.

    ``table`` has one row per split and feature set with columns ``split, feature_set,
    accuracy, ber`` (fractions). Returns ``feature_set, k, accuracy_mean, accuracy_sd,
    accuracy_p_low, accuracy_p_high, ber_mean, ber_sd, ber_p_low, ber_p_high, level``;
    percentiles are numpy's linear interpolation, so with 95% they are the 2.5th and
    97.5th. Feature sets keep their first-seen order.
    """
    missing = [c for c in ("split", "feature_set", "accuracy", "ber") if c not in table]
    if missing:
        raise ValueError(f"split_summary: table lacks column(s) {missing}.")
    q = [(1.0 - level) / 2.0 * 100.0, (1.0 + level) / 2.0 * 100.0]
    rows = []
    for fset in pd.unique(table["feature_set"]):
        d = table[table["feature_set"] == fset]
        row: dict = {"feature_set": fset, "k": int(d["split"].nunique())}
        for m in ("accuracy", "ber"):
            x = d[m].to_numpy(float)
            lo, hi = np.percentile(x, q)
            row |= {f"{m}_mean": float(x.mean()),
                    f"{m}_sd": float(x.std(ddof=1)) if x.size > 1 else float("nan"),
                    f"{m}_p_low": float(lo), f"{m}_p_high": float(hi)}
        rows.append(row | {"level": float(level)})
    return pd.DataFrame(rows)


def corrected_paired_ttest(diff: Sequence[float], test_train_ratio: float) -> dict:
    """Corrected resampled paired t-test over K train/test splits (Nadeau & Bengio 2003).

    The splits share training and test trials, so the plain paired t-test underestimates
    the variance of the mean difference. Nadeau and Bengio's correction replaces the
    ``1/K`` factor by ``1/K + n_test/n_train``:
    ``t = mean(d) / sqrt((1/K + n_test/n_train) * var(d))`` with K - 1 degrees of freedom.
    Returns ``mean_diff, t, df, pvalue`` (two-sided); ``t``/``pvalue`` are NaN when K < 2
    or all differences are equal (no variance to test against).
    """
    d = np.asarray(diff, dtype=float)
    k = d.size
    mean = float(d.mean()) if k else float("nan")
    # equal differences test on np.ptp, not on the variance: the rounded mean of ten equal
    # values leaves a variance of ~1e-33, which would give t ~ 1e16 and "holds"
    var = float(d.var(ddof=1)) if k > 1 and np.ptp(d) > 0 else 0.0
    if k < 2 or var <= 0.0:
        return {"mean_diff": mean, "t": float("nan"), "df": max(k - 1, 0),
                "pvalue": float("nan")}
    from scipy import stats  # here: common.smk imports this module at DAG-parse time

    t = mean / np.sqrt((1.0 / k + float(test_train_ratio)) * var)
    p = 2.0 * float(stats.t.sf(abs(t), k - 1))
    return {"mean_diff": mean, "t": float(t), "df": k - 1, "pvalue": p}


def _test_row(claim: str, criterion: str, holds: np.ndarray, diff: np.ndarray | None,
              ratio: float, alpha: float) -> dict:
    row = {"claim": claim, "criterion": criterion, "holds_in": int(holds.sum()),
           "k": int(holds.size), "mean_diff_pct": float("nan"), "t": float("nan"),
           "df": int(holds.size) - 1, "pvalue": float("nan"), "verdict": "no test"}
    if diff is not None:
        res = corrected_paired_ttest(diff, ratio)
        ok = res["mean_diff"] > 0 and res["pvalue"] < alpha
        row |= {"mean_diff_pct": 100.0 * res["mean_diff"], "t": res["t"], "df": res["df"],
                "pvalue": res["pvalue"],
                "verdict": ("not testable" if np.isnan(res["pvalue"])
                            else "holds" if ok else "does not hold")}
    return row


def _pair_rows(pairs: pd.DataFrame, a: str, b: str, splits: list) -> pd.DataFrame:
    """The rows of pair ``a > b``, one per split in ``splits`` order; a one-line error
    naming the pair and the split(s) when one is missing or repeated."""
    d = pairs[(pairs["a"] == a) & (pairs["b"] == b)].set_index("split")
    missing = [str(k) for k in splits if k not in d.index]
    repeated = sorted(str(k) for k in d.index[d.index.duplicated()].unique())
    if missing or repeated:
        what = (f"missing for split(s) {', '.join(missing)}" if missing
                else f"repeated for split(s) {', '.join(repeated)}")
        raise ValueError(f"claim_table: pairs table: pair {a} > {b} {what}; give exactly one "
                         "row (split, a, b, accuracy_a, accuracy_b, pvalue) per split and "
                         "pair (re-run the classification of those splits).")
    return d.loc[splits]


def claim_table(runs: pd.DataFrame, pairs: pd.DataFrame, loso_pct: float | None,
                alpha: float) -> pd.DataFrame:
    """Each Chapter 2 claim: in how many of the K splits it holds, by the rule of
    :mod:`hapsal.classification.claims`, plus a paired test across the splits.

    ``runs``: one row per split and feature set (``split, feature_set, accuracy, n_train,
    n_test, ht_hr_confusion, mdi_top4`` — ``mdi_top4`` ";"-joined, needed for WPB);
    ``pairs``: one row per split and pair (``split, a, b, accuracy_a, accuracy_b,
    pvalue`` = McNemar on that split's test samples); ``loso_pct``: the L1O mean accuracy
    (%), or None to skip that claim; ``alpha``: the significance level of the pair rule and
    the paired test (config ``statistics.alpha``).

    Rows ``claim, criterion, holds_in, k, mean_diff_pct, t, df, pvalue, verdict``: one per
    pair (holds in a split when A beats B there; tested with the corrected resampled t-test
    of the accuracy differences, :func:`corrected_paired_ttest`, ``n_test/n_train`` the mean
    over the runs), one per claim for all its pairs at once (no test), and the rule rows of
    the other claims (HT<->HR confusion tested as FSB - WPB and FPB - WPB differences).
    """
    ratio = float((runs["n_test"] / runs["n_train"]).mean())
    splits = sorted(runs["split"].unique())
    acc = runs.pivot(index="split", columns="feature_set", values="accuracy").loc[splits]
    rows = []
    for claim, members in claims.PAIRS.items():
        every = np.ones(len(splits), bool)
        for a, b in members:
            d = _pair_rows(pairs, a, b, splits)
            holds = np.array([claims.beats(r.accuracy_a, r.accuracy_b, r.pvalue, alpha)
                              for r in d.itertuples()])
            every &= holds
            rows.append(_test_row(claim, f"{a} > {b}", holds,
                                  (acc[a] - acc[b]).to_numpy(float), ratio, alpha))
        rows.append(_test_row(claim, "all pairs", every, None, ratio, alpha))
    conf = runs.pivot(index="split", columns="feature_set",
                      values="ht_hr_confusion").loc[splits]
    claim = "force-only sets confuse HT and HR"
    for s in ("FSB", "FPB"):
        diff = (conf[s] - conf["WPB"]).to_numpy(float)
        rows.append(_test_row(claim, f"{s} vs WPB HT<->HR confusion", diff > 0, diff, ratio,
                              alpha))
    rule = np.array([claims.force_sets_confuse(conf.loc[k]) for k in splits])
    rows.append(_test_row(claim, ">= 10% and >= 2 x WPB (both sets)", rule, None, ratio, alpha))
    if loso_pct is not None:
        close = np.array([claims.loso_close(loso_pct, 100.0 * acc.loc[k, "WPB"]) for k in splits])
        rows.append(_test_row("L1O is close to the trial split (WPB)",
                              f"L1O {loso_pct:.2f}% within {claims.LOSO_TOLERANCE_PCT:g} "
                              "points of the split's WPB",
                              close, None, ratio, alpha))
    top = runs[runs["feature_set"] == "WPB"].set_index("split").loc[splits, "mdi_top4"]
    torque = np.array([claims.top4_torque(str(v).split(";")) for v in top])
    rows.append(_test_row("Top four MDI features are torque features", "WPB forest of the split",
                          torque, None, ratio, alpha))
    return pd.DataFrame(rows)
