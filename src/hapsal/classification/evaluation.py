"""Classifier evaluation (Section 2.4.2: accuracy, normalised confusion matrix, BER).

* :func:`evaluate` — accuracy, balanced error rate, per-class recall and the row-normalised
  confusion matrix of one set of predictions.
* :func:`bootstrap_ci` — subject-clustered bootstrap confidence intervals of accuracy and
  BER (samples of one subject are correlated, so subjects are the resampling unit).
* :func:`mcnemar_paired` — McNemar's test comparing two classifiers on the same samples.

BER (balanced error rate) is the mean over classes of the per-class error rate,
``BER = 1/K sum_k (1 - recall_k) = 1 - balanced accuracy``, taken over the classes that
have at least one true sample (classes absent from ``y_true`` have no error rate).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd


def _codes(name: str, y: Sequence, classes: Sequence[str]) -> np.ndarray:
    """Integer codes of labels ``y`` in ``classes`` order; unknown labels raise."""
    lookup = {str(c): i for i, c in enumerate(classes)}
    uniq, inv = np.unique(np.asarray(y).astype(str), return_inverse=True)
    bad = [str(u) for u in uniq if u not in lookup]  # plain str: numpy 2 reprs np.str_
    if bad:
        raise ValueError(
            f"{name}: label(s) {bad} are not among classes {list(lookup)}; fix "
            "classification.classes or the labels."
        )
    return np.array([lookup[u] for u in uniq], dtype=int)[inv].reshape(-1)


def confusion_counts(y_true: Sequence, y_pred: Sequence, classes: Sequence[str]) -> np.ndarray:
    """Raw confusion counts (K, K): rows = true class, columns = predicted, in ``classes``
    order."""
    t = _codes("y_true", y_true, classes)
    p = _codes("y_pred", y_pred, classes)
    if t.shape != p.shape:
        raise ValueError(f"y_true ({t.size}) and y_pred ({p.size}) differ in length.")
    k = len(classes)
    return np.bincount(t * k + p, minlength=k * k).reshape(k, k)


def _acc_ber(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Accuracy and BER from (..., K, K) counts (vectorised over leading axes).

    BER averages the per-class error over the classes with true samples.
    """
    total = counts.sum(axis=(-2, -1))
    diag = np.diagonal(counts, axis1=-2, axis2=-1)
    rows = counts.sum(axis=-1)
    present = rows > 0
    recall = np.divide(diag, rows, out=np.zeros(rows.shape), where=present)
    with np.errstate(invalid="ignore", divide="ignore"):
        acc = diag.sum(axis=-1) / total
        ber = 1.0 - recall.sum(axis=-1) / present.sum(axis=-1)
    return acc, ber


def evaluate(y_true: Sequence, y_pred: Sequence, classes: Sequence[str]) -> dict:
    """Accuracy, BER, per-class recall and normalised confusion matrix (Section 2.4.2).

    Returns a dict with

    * ``accuracy`` — correct classification rate;
    * ``ber`` — balanced error rate = mean per-class error = 1 - balanced accuracy (over the
      classes present in ``y_true``);
    * ``recall`` — ``{class: recall}``; ``None`` for a class with no true samples;
    * ``confusion`` — (K, K) float array, rows = true class normalised to sum 1, columns =
      predicted class; a class with no true samples has a NaN row (0/0, not "never
      confused");
    * ``counts`` — (K, K) integer counts (nested list); ``support`` — ``{class: n_true}``;
    * ``classes`` — the class order; ``n`` — number of samples.

    Everything except ``confusion`` is JSON-ready (no NaN).
    """
    classes = [str(c) for c in classes]
    counts = confusion_counts(y_true, y_pred, classes)
    n = int(counts.sum())
    if n == 0:
        raise ValueError("evaluate: no samples (y_true is empty).")
    rows = counts.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        confusion = counts / rows[:, None]
    confusion[rows == 0] = np.nan
    acc, ber = _acc_ber(counts)
    return {
        "accuracy": float(acc),
        "ber": float(ber),
        "recall": {
            c: (float(confusion[i, i]) if rows[i] > 0 else None) for i, c in enumerate(classes)
        },
        "confusion": confusion,
        "counts": counts.tolist(),
        "support": {c: int(rows[i]) for i, c in enumerate(classes)},
        "classes": classes,
        "n": n,
    }


def bootstrap_ci(
    pred_df: pd.DataFrame,
    n_boot: int,
    seed: int,
    level: float = 0.95,
    classes: Sequence[str] | None = None,
) -> dict:
    """Subject-clustered percentile bootstrap CIs of accuracy and BER.

    Each replicate draws as many subjects as there are, with replacement, pools the
    predictions of the drawn subjects (a subject drawn twice counts twice) and recomputes
    accuracy and BER. ``pred_df`` has columns ``subject, y_true, y_pred``; ``classes``
    defaults to the sorted labels seen. Draws come from ``numpy.random.default_rng(seed)``.
    Returns a flat (CSV-row ready) dict: ``accuracy, accuracy_low, accuracy_high, ber,
    ber_low, ber_high, n_boot, level, seed, n_subjects``; the point estimates use all data,
    the bounds are the ``(1 -+ level) / 2`` percentiles of the replicates. With one
    subject the bounds are NaN: every replicate would redraw that subject, so its
    "interval" would be the point estimate, not a measure of between-subject spread
    (e.g. one L1O fold; its folds' spread is the L1O CI, ``L1O_pooled``).
    """
    missing = [c for c in ("subject", "y_true", "y_pred") if c not in pred_df.columns]
    if missing:
        raise ValueError(f"bootstrap_ci: pred_df lacks column(s) {missing}.")
    if int(n_boot) < 1 or not 0.0 < float(level) < 1.0:
        raise ValueError(
            f"bootstrap_ci: need n_boot >= 1 and 0 < level < 1 (got {n_boot}, {level})."
        )
    if classes is None:
        classes = sorted(set(pred_df["y_true"].astype(str)) | set(pred_df["y_pred"].astype(str)))
    classes = [str(c) for c in classes]
    subjects = sorted(pred_df["subject"].astype(str).unique())
    if not subjects:
        raise ValueError("bootstrap_ci: pred_df is empty.")
    subj = pred_df["subject"].astype(str).to_numpy()
    # Per-subject confusion counts: a replicate's pooled counts are a weighted sum of them.
    per_subject = np.stack(
        [
            confusion_counts(
                pred_df["y_true"].to_numpy()[subj == s],
                pred_df["y_pred"].to_numpy()[subj == s],
                classes,
            )
            for s in subjects
        ]
    )
    m = len(subjects)
    acc, ber = _acc_ber(per_subject.sum(axis=0))
    if m < 2:
        lo_a = hi_a = lo_b = hi_b = float("nan")
    else:
        rng = np.random.default_rng(seed)
        draws = rng.integers(0, m, size=(int(n_boot), m))
        weights = np.stack([np.bincount(d, minlength=m) for d in draws])
        pooled = np.einsum("bs,sij->bij", weights, per_subject)
        acc_b, ber_b = _acc_ber(pooled)
        q = [(1.0 - level) / 2.0 * 100.0, (1.0 + level) / 2.0 * 100.0]
        lo_a, hi_a = np.nanpercentile(acc_b, q)
        lo_b, hi_b = np.nanpercentile(ber_b, q)
    return {
        "accuracy": float(acc),
        "accuracy_low": float(lo_a),
        "accuracy_high": float(hi_a),
        "ber": float(ber),
        "ber_low": float(lo_b),
        "ber_high": float(hi_b),
        "n_boot": int(n_boot),
        "level": float(level),
        "seed": int(seed),
        "n_subjects": m,
    }


def mcnemar_paired(y_true: Sequence, pred_a: Sequence, pred_b: Sequence) -> dict:
    """McNemar's test of two classifiers on the same test samples.

    ``b10`` = samples A classifies correctly and B wrongly, ``b01`` = A wrong and B right.
    Uses ``statsmodels.stats.contingency_tables.mcnemar``: the exact binomial test when
    ``b01 + b10 < 25``, else the chi-square statistic with continuity correction
    ``(|b01 - b10| - 1)^2 / (b01 + b10)``. Returns ``b01, b10, statistic, pvalue, exact, n``.
    """
    t = np.asarray(y_true).astype(str)
    a = np.asarray(pred_a).astype(str)
    b = np.asarray(pred_b).astype(str)
    if not (t.shape == a.shape == b.shape) or t.ndim != 1:
        raise ValueError(
            f"mcnemar_paired: y_true {t.shape}, pred_a {a.shape}, pred_b {b.shape} must be "
            "1-D arrays over the same test samples."
        )
    ca, cb = a == t, b == t
    n11 = int(np.sum(ca & cb))
    b10 = int(np.sum(ca & ~cb))
    b01 = int(np.sum(~ca & cb))
    n00 = int(np.sum(~ca & ~cb))
    exact = (b01 + b10) < 25
    if b01 + b10 == 0:
        # No discordant pair: the classifiers are indistinguishable on these samples.
        return {"b01": 0, "b10": 0, "statistic": 0.0, "pvalue": 1.0, "exact": True,
                "n": int(t.size)}
    # statsmodels is imported here: it costs ~1 s per job and only `compare` needs it.
    from statsmodels.stats.contingency_tables import mcnemar

    res = mcnemar([[n11, b10], [b01, n00]], exact=exact, correction=True)
    return {
        "b01": b01,
        "b10": b10,
        "statistic": float(res.statistic),
        "pvalue": float(res.pvalue),
        "exact": bool(exact),
        "n": int(t.size),
    }
