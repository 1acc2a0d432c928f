"""Decision rules for Chapter 2's qualitative claims (Section 2.5), shared by the paper
comparison (default split) and the repeated trial splits, so both apply the same rule.

* plane > space, wrench > single modality: per pair "A beats B" = A's accuracy is higher and
  McNemar's test on the same test samples gives p < ``alpha``, the config's
  ``statistics.alpha`` (:data:`PAIRS`, :func:`beats`);
* force-only sets confuse HT and HR: the mean HT<->HR confusion of FSB and of FPB is at least
  10% and at least twice WPB's (:func:`force_sets_confuse`);
* L1O is close to the trial split: within 5 accuracy points (:func:`loso_close`);
* the top four MDI features are torque features (:func:`top4_torque`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

LOSO_TOLERANCE_PCT = 5.0
HT_HR_MIN_CONFUSION = 0.10

#: Chapter 2's feature-set claims as pairs "A beats B" (Sections 2.5.1, 2.5.2).
PAIRS: dict[str, list[tuple[str, str]]] = {
    "plane > space": [("FPB", "FSB"), ("TPB", "TSB"), ("WPB", "WSB")],
    "wrench > single modality": [("WSB", "FSB"), ("WSB", "TSB"), ("WPB", "FPB"),
                                 ("WPB", "TPB")],
}


def beats(acc_a: float, acc_b: float, pvalue: float, alpha: float) -> bool:
    """A beats B: higher accuracy and McNemar p < ``alpha`` (``statistics.alpha``)."""
    return bool(acc_a > acc_b and pvalue < alpha)


def ht_hr_confusion(counts: Sequence[Sequence[float]], classes: Sequence[str]) -> float:
    """Mean of the HT->HR and HR->HT rates of a confusion-count matrix (rows true)."""
    c = np.asarray(counts, dtype=float)
    rows = c.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = c / rows
    i, j = list(classes).index("HT"), list(classes).index("HR")
    return float(0.5 * (rate[i, j] + rate[j, i]))


def force_sets_confuse(confusion: Mapping[str, float]) -> bool:
    """FSB and FPB confuse HT and HR (>= 10% and >= twice WPB's mean HT<->HR confusion)."""
    floor = max(HT_HR_MIN_CONFUSION, 2.0 * confusion["WPB"])
    return bool(all(confusion[s] >= floor for s in ("FSB", "FPB")))


def loso_close(loso_pct: float, split_pct: float) -> bool:
    """Leave-one-subject-out accuracy within 5 points of the trial-split accuracy."""
    return bool(abs(loso_pct - split_pct) <= LOSO_TOLERANCE_PCT)


def top4_torque(ranked_features: Sequence[str]) -> bool:
    """The four highest-ranked MDI features are all torque metrics (``M_*_tau_*``)."""
    return bool(all("_tau" in f for f in list(ranked_features)[:4]))
