"""Classifiers, train/test protocols and decimation (Sections 2.4.2, 2.5, 3.2.1.3).

* :func:`estimator_params` — the keyword arguments of a configured model
  (``classification.models.<kind>``, typed);
* :func:`make_classifier` — the random forest of Section 2.4.2 (100 trees, information
  gain = ``criterion="entropy"``, unconstrained depth) and the SVM / ANN comparisons of
  Section 2.5.2 (scaled inputs).
* :func:`split_trial_ids` / :func:`split_trials` — the trial-wise protocol: 8 of 12 trials of
  every subject train, the other 4 test (pHHI); 24 / 8 of 32 in pHRI (Section 3.2.1.3).
* :func:`loso_split` / :func:`loso_predictions` — leave-one-subject-out (L1O, Section 2.4.2).
* :func:`decimate` — thin each trial to the classification rate (every k-th sample for an
  integer ratio, the first sample after each target-grid point otherwise; consecutive
  1 kHz samples are nearly identical, so this bounds the training cost without changing
  the protocol).

Dataset DataFrames have the columns ``subject, trial, label`` and the feature columns
(docs/data_formats.md, "Features").
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from hapsal.classification.splits import assert_disjoint, split_keys

if TYPE_CHECKING:  # scikit-learn is imported where a model is made (start-up, issue 23)
    from sklearn.base import BaseEstimator

    from hapsal.config_models import Mlp, RandomForest, Svm

CLASSIFIER_KINDS: tuple[str, ...] = ("rf", "svm", "mlp")

_RF_DEFAULTS: dict[str, Any] = {
    "n_estimators": 100,
    "criterion": "entropy",
    "max_depth": None,
    "n_jobs": 1,
}
_SVM_DEFAULTS: dict[str, Any] = {"kernel": "rbf", "C": 1.0, "gamma": "scale"}
_MLP_DEFAULTS: dict[str, Any] = {"hidden_layer_sizes": (64, 32), "max_iter": 300}


def _merge(kind: str, estimator_cls: type, defaults: dict, params: dict | None) -> dict:
    merged = dict(defaults)
    merged.update(params or {})
    allowed = set(estimator_cls().get_params())
    unknown = sorted(set(merged) - allowed - {"random_state"})
    if unknown:
        raise ValueError(
            f"classification.{kind}: unknown parameter(s) {unknown} for "
            f"{estimator_cls.__name__}; allowed: {sorted(allowed)}."
        )
    merged.pop("random_state", None)  # the seed argument is the only source of randomness
    return merged


def estimator_params(spec: RandomForest | Svm | Mlp) -> dict[str, Any]:
    """The keyword arguments ``classification.models.<kind>`` gives (its declared fields
    that were set, then its extra keys such as ``max_train_samples``), as a new dict for
    :func:`make_classifier`. Their order is not the config's: the estimator does not
    depend on the order of its keyword arguments."""
    from pydantic import MISSING

    return {k: v for k, v in spec if v is not MISSING}


def make_classifier(kind: str, params: dict | None, seed: int) -> BaseEstimator:
    """A fresh, unfitted classifier (Section 2.4.2; SVM/ANN of Section 2.5.2).

    * ``"rf"``: ``RandomForestClassifier`` (defaults ``n_estimators=100``,
      ``criterion="entropy"`` — information gain, ``max_depth=None``, ``n_jobs=1``).
    * ``"svm"``: ``StandardScaler`` + ``SVC`` (RBF; ``C``, ``gamma`` from params).
    * ``"mlp"``: ``StandardScaler`` + ``MLPClassifier`` (``hidden_layer_sizes``, ``max_iter``
      ...; lists are turned into tuples).

    ``params`` override the defaults and are checked against the estimator's parameters;
    ``random_state`` is always ``seed``.
    """
    kind = str(kind).lower()
    # Imported here, each only for its kind: `hapsal dataset` (decimate) and the forest jobs
    # need no SVM/MLP modules, and a job's start-up is a large share of its time.
    if kind == "rf":
        from sklearn.ensemble import RandomForestClassifier

        p = _merge(kind, RandomForestClassifier, _RF_DEFAULTS, params)
        return RandomForestClassifier(random_state=seed, **p)
    if kind == "svm":
        from sklearn.pipeline import Pipeline
        from sklearn.preprocessing import StandardScaler
        from sklearn.svm import SVC

        p = _merge(kind, SVC, _SVM_DEFAULTS, params)
        return Pipeline([("scaler", StandardScaler()), ("svc", SVC(random_state=seed, **p))])
    if kind == "mlp":
        from sklearn.neural_network import MLPClassifier
        from sklearn.pipeline import Pipeline
        from sklearn.preprocessing import StandardScaler

        p = _merge(kind, MLPClassifier, _MLP_DEFAULTS, params)
        if isinstance(p.get("hidden_layer_sizes"), list):
            p["hidden_layer_sizes"] = tuple(int(h) for h in p["hidden_layer_sizes"])
        return Pipeline(
            [("scaler", StandardScaler()), ("mlp", MLPClassifier(random_state=seed, **p))]
        )
    raise ValueError(
        f"classifier kind {kind!r} is unknown: use one of {', '.join(CLASSIFIER_KINDS)}."
    )


def _require_columns(df: pd.DataFrame, cols: Sequence[str], what: str) -> None:
    missing = [c for c in cols if c not in df.columns]
    if missing:
        raise ValueError(f"{what}: missing column(s) {missing}; the dataset needs {list(cols)}.")


def split_trial_ids(
    trials: Sequence[str],
    test_trials: Sequence[str] | int | None = None,
    test_every: int | None = None,
) -> tuple[list[str], list[str]]:
    """Partition trial ids into (train, test) (Section 2.4.2 / 3.2.1.3).

    Either ``test_trials`` lists the test ids explicitly (default protocol in pHHI:
    ``T03, T06, T09, T12`` — 4 of 12), or ``test_every=k`` takes every k-th trial of the
    sorted ids (k = 3 gives the same 4 of 12; k = 4 gives 8 of 32 in pHRI). An integer
    ``test_trials`` is read as ``test_every`` (so one config key serves both forms). Every
    listed test trial must exist and both parts must be non-empty.
    """
    ids = sorted({str(t) for t in trials})
    if isinstance(test_trials, int | np.integer) and not isinstance(test_trials, bool):
        test_trials, test_every = None, int(test_trials)
    if test_trials is not None:
        test = sorted({str(t) for t in test_trials})
        unknown = [t for t in test if t not in ids]
        if unknown:
            raise ValueError(
                f"classification.test_trials: {unknown} not among the dataset's trials "
                f"{ids}; fix the trial ids in the config."
            )
    elif test_every is not None:
        k = int(test_every)
        if k < 2:
            raise ValueError(f"classification.test_every={test_every}: must be an integer >= 2.")
        test = ids[k - 1 :: k]
    else:
        raise ValueError("split_trial_ids: give test_trials or test_every.")
    train = [t for t in ids if t not in set(test)]
    if not train or not test:
        raise ValueError(
            f"trial split: train={train}, test={test}; both must be non-empty — "
            "check classification.test_trials."
        )
    assert_disjoint(train, test, len(ids), "trial split (trial ids)")
    return train, test


def split_trials(
    df: pd.DataFrame,
    test_trials: Sequence[str] | int | None = None,
    test_every: int | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Split a dataset into (train, test) by trial id, for all subjects (Section 2.4.2).

    ``test_trials`` / ``test_every`` as in :func:`split_trial_ids`; every subject
    contributes the same trial ids to each part.
    """
    _require_columns(df, ["subject", "trial"], "split_trials")
    _, test = split_trial_ids(df["trial"].astype(str).unique(), test_trials, test_every)
    is_test = df["trial"].astype(str).isin(test).to_numpy()
    train_df, test_df = df.loc[~is_test], df.loc[is_test]
    assert_disjoint(split_keys(train_df, ["trial"]), split_keys(test_df, ["trial"]), len(df),
                    "trial split")
    return train_df, test_df


def loso_split(df: pd.DataFrame, held_out_subject: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Leave-one-subject-out split (L1O, Section 2.4.2): (all other subjects, that subject)."""
    _require_columns(df, ["subject"], "loso_split")
    subj = df["subject"].astype(str)
    held = str(held_out_subject)
    if held not in set(subj):
        raise ValueError(
            f"loso_split: subject {held!r} not in the dataset ({sorted(set(subj))})."
        )
    is_test = (subj == held).to_numpy()
    if is_test.all():
        raise ValueError("loso_split: the dataset has a single subject; L1O needs >= 2.")
    train_df, test_df = df.loc[~is_test], df.loc[is_test]
    assert_disjoint(split_keys(train_df, ["subject"]), split_keys(test_df, ["subject"]),
                    len(df), f"L1O split (held out {held})")
    return train_df, test_df


def _stride_fraction(source_hz: float, target_hz: float) -> tuple[int, int]:
    """target / source as a fraction p / q <= 1 (an integer ratio k gives exactly 1 / k)."""
    from fractions import Fraction

    ratio = source_hz / target_hz
    k = round(ratio)
    if k >= 1 and abs(ratio - k) <= 1e-6 * k:
        return 1, int(k)
    frac = (Fraction(target_hz) / Fraction(source_hz)).limit_denominator(10_000)
    return frac.numerator, frac.denominator


def decimate(
    df: pd.DataFrame, source_rate_hz: float | Sequence[float] | np.ndarray | pd.Series,
    target_rate_hz: float | None,
) -> pd.DataFrame:
    """Thin each (subject, trial) to ``target_rate_hz`` rows per second of recording.

    ``source_rate_hz`` is one rate for all rows or the recording rate of each row (trials
    recorded at different rates, e.g. 120 Hz next to 1 kHz). Within a trial, row ``i``
    (position among that trial's rows, in time order) is kept iff
    ``(i * p) mod q < p`` with ``p / q = target / source``: the first row at or after each
    point ``k / target`` of the target grid. For an integer ratio ``k`` this is every
    k-th row from the first; for a non-integer one (120 Hz -> 50 Hz: rows 0, 3, 5, 8, 10,
    12, ...) the kept rows lie at most one source sample after the grid points.
    Rows are training samples, not a signal to reconstruct, so nothing is filtered: a
    low-pass would change the [0, 1]-bounded metric values and smear labels across
    behaviour boundaries. ``target_rate_hz`` None (or equal to every source rate) returns
    ``df`` unchanged; a trial recorded slower than the target is an error (no upsampling).
    """
    if target_rate_hz is None:
        return df
    tgt = float(target_rate_hz)
    scalar = np.ndim(source_rate_hz) == 0
    src = np.full(len(df), float(source_rate_hz)) if scalar else \
        np.asarray(source_rate_hz, dtype=np.float64)
    if len(src) != len(df):
        raise ValueError(f"decimate: {len(src)} source rates for {len(df)} rows.")
    if tgt <= 0 or (src <= 0).any() or not np.isfinite(src).all():
        raise ValueError(
            f"decimate: rates must be positive (source={np.unique(src)} Hz, target={tgt} Hz)."
        )
    if (src == tgt).all():
        return df
    _require_columns(df, ["subject", "trial"], "decimate")
    slow = src < tgt * (1 - 1e-9)
    if slow.any():
        row = df.iloc[int(np.argmax(slow))]
        raise ValueError(
            f"classification rate_hz={tgt:g}: subject {row['subject']} trial {row['trial']} "
            f"was recorded at {src[np.argmax(slow)]:g} Hz, below it (rows are never "
            f"upsampled). Fix: set rate_hz to at most {src.min():g} Hz or null."
        )
    pos = df.groupby(["subject", "trial"], sort=False).cumcount().to_numpy(dtype=np.int64)
    p = np.empty(len(df), dtype=np.int64)
    q = np.empty(len(df), dtype=np.int64)
    for rate in np.unique(src):
        sel = src == rate
        p[sel], q[sel] = _stride_fraction(float(rate), tgt)
    return df.loc[(pos * p) % q < p]


def fit_predict(
    model: BaseEstimator,
    train_df: pd.DataFrame,
    test_df: pd.DataFrame,
    features: Sequence[str],
    label: str = "label",
) -> np.ndarray:
    """Fit ``model`` on ``train_df[features]`` -> ``label`` and predict ``test_df``."""
    cols = list(features)
    _require_columns(train_df, [*cols, label], "training set")
    _require_columns(test_df, cols, "test set")
    if len(train_df) == 0 or len(test_df) == 0:
        raise ValueError(
            f"fit_predict: empty train ({len(train_df)}) or test ({len(test_df)}) set."
        )
    model.fit(train_df[cols].to_numpy(dtype=float), train_df[label].astype(str).to_numpy())
    return np.asarray(model.predict(test_df[cols].to_numpy(dtype=float)))


def loso_predictions(
    df: pd.DataFrame,
    features: Sequence[str],
    make_model: Callable[[], BaseEstimator],
    label: str = "label",
) -> pd.DataFrame:
    """L1O predictions (Section 2.4.2): each subject predicted by a model fitted on the rest.

    Returns ``subject, trial, y_true, y_pred`` (plus ``time`` when present), in subject order.
    """
    _require_columns(df, ["subject", "trial", label], "loso_predictions")
    parts = []
    for subject in sorted(df["subject"].astype(str).unique()):
        train, test = loso_split(df, subject)
        assert_disjoint(split_keys(train, ["subject"]), split_keys(test, ["subject"]), len(df),
                        f"L1O fold {subject}")
        y_pred = fit_predict(make_model(), train, test, features, label)
        part = pd.DataFrame(
            {
                "subject": test["subject"].astype(str).to_numpy(),
                "trial": test["trial"].astype(str).to_numpy(),
                "y_true": test[label].astype(str).to_numpy(),
                "y_pred": y_pred.astype(str),
            }
        )
        if "time" in test.columns:
            part.insert(2, "time", test["time"].to_numpy())
        parts.append(part)
    out = pd.concat(parts, ignore_index=True)
    # Every row is predicted exactly once, by a model that never saw its subject.
    if len(out) != len(df):
        raise ValueError(f"loso_predictions: {len(out)} predictions for {len(df)} rows.")
    return out
