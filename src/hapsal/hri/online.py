"""Online behaviour classification inside the robot loop (sections 3.1.2, 3.2.2.1.1).

* :class:`FastForest`  - a fitted scikit-learn ``RandomForestClassifier`` converted to ONNX
  (skl2onnx) and run by onnxruntime on one thread, one sample at a time.
* :class:`NumpyForest` - an exact numpy re-implementation of ``RandomForestClassifier.predict``
  (all trees traversed level by level at once) used as fallback / reference.
* :class:`OnlineClassifier` - online plane-based features (2.4.1) + fast prediction + voting
  buffer; inactive (prediction ``None``) until the robot has estimated a target.

Exactness.  scikit-learn casts X to float32 for trees and compares ``float32(x) <= thr`` with
``thr`` in float64; tree probabilities are accumulated in float64 in estimator order, divided
by the number of trees and arg-maxed (first maximum wins).  ``NumpyForest`` replicates each of
these steps, so it is identical to sklearn.  ``FastForest`` builds the ONNX graph with a
*double* input and feeds ``float64(float32(x))``: thresholds stay float64 (a float32 ONNX graph
rounds thresholds, which flips samples lying between ``float32(thr)`` and ``thr``).  Its
probability sum may still differ in the last bit from sklearn's, which could only matter on an
exact vote tie; :meth:`FastForest.agreement` measures it on a data set.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import TYPE_CHECKING

import numpy as np

from hapsal.hri.controller import ControllerParams
from hapsal.hri.voting import VotingBuffer
from hapsal.protocol import BEHAVIOUR_CODES

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["BEHAVIOUR_CODES", "label_code", "NumpyForest", "FastForest", "OnlineClassifier"]


def _check_forest(rf) -> None:
    if not hasattr(rf, "estimators_") or not hasattr(rf, "classes_"):
        raise ValueError("online: the model must be a fitted sklearn RandomForestClassifier "
                         "(no estimators_/classes_); fit it before building the online model")
    if getattr(rf, "n_outputs_", 1) != 1:
        raise ValueError("online: only single-output forests are supported")


def label_code(label) -> int:
    """Integer code of a model label: 'WH'/'CD'/'CP' (or already a code 0-3)."""
    if isinstance(label, (int, np.integer)) and 0 <= int(label) <= 3:
        return int(label)
    key = str(label)
    if key not in BEHAVIOUR_CODES:
        raise ValueError(f"OnlineClassifier: model label {label!r} is not one of WH, CD, CP "
                         "(or codes 1-3); retrain with those labels")
    return BEHAVIOUR_CODES[key]


class NumpyForest:
    """Exact numpy replica of ``RandomForestClassifier.predict`` for one or many samples."""

    def __init__(self, rf) -> None:
        _check_forest(rf)
        self.classes_ = np.asarray(rf.classes_)
        self.n_features_in_ = int(rf.n_features_in_)
        n_classes = len(self.classes_)
        feats, thrs, lefts, rights, mgl, probas, roots = [], [], [], [], [], [], []
        off, depth = 0, 0
        for est in rf.estimators_:
            t = est.tree_
            n = t.node_count
            leaf = t.children_left == -1
            idx = np.arange(n) + off
            # leaves loop on themselves so a fixed number of level steps is harmless
            lefts.append(np.where(leaf, idx, t.children_left + off))
            rights.append(np.where(leaf, idx, t.children_right + off))
            feats.append(np.where(leaf, 0, t.feature))
            thrs.append(np.where(leaf, np.inf, t.threshold))
            mg = getattr(t, "missing_go_to_left", None)
            mgl.append(np.zeros(n, bool) if mg is None else np.asarray(mg, bool))
            val = t.value[:, 0, :n_classes].astype(float)
            s = val.sum(axis=1, keepdims=True)
            if not np.allclose(s[leaf], 1.0):  # older sklearn stored counts, not fractions
                s[s == 0] = 1.0
                val = val / s
            probas.append(val)
            roots.append(off)
            off += n
            depth = max(depth, int(t.max_depth))
        self._feat = np.concatenate(feats).astype(np.intp)
        self._thr = np.concatenate(thrs)
        self._left = np.concatenate(lefts).astype(np.intp)
        self._right = np.concatenate(rights).astype(np.intp)
        self._mgl = np.concatenate(mgl)
        self._proba = np.concatenate(probas)
        self._roots = np.asarray(roots, np.intp)
        self._depth = depth
        self._n_trees = len(roots)

    def _leaves(self, x: np.ndarray) -> np.ndarray:
        # x: float64 values of float32-cast inputs, shape (n_features,)
        nodes = self._roots
        for _ in range(self._depth):
            xv = x[self._feat[nodes]]
            go_left = np.where(np.isnan(xv), self._mgl[nodes], xv <= self._thr[nodes])
            nodes = np.where(go_left, self._left[nodes], self._right[nodes])
        return nodes

    def predict_proba_one(self, x: np.ndarray) -> np.ndarray:
        """Forest probabilities of one sample (sequential float64 sum, as sklearn)."""
        x = np.asarray(x).astype(np.float32).astype(np.float64).ravel()
        if x.size != self.n_features_in_:
            raise ValueError(f"NumpyForest: sample has {x.size} features, model expects "
                             f"{self.n_features_in_}")
        # cumsum adds in tree order like sklearn's `out += prediction` loop
        return np.cumsum(self._proba[self._leaves(x)], axis=0)[-1] / self._n_trees

    def predict_one(self, x: np.ndarray) -> Hashable:
        """Label of one sample."""
        return self.classes_[int(np.argmax(self.predict_proba_one(x)))]

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Labels of the rows of ``X`` (loop over rows; for tests and checks)."""
        X = np.atleast_2d(np.asarray(X))
        return np.array([self.predict_one(x) for x in X], dtype=self.classes_.dtype)


def to_onnx_bytes(rf) -> bytes:
    """Serialised ONNX model of a fitted random forest (float64 input, no zipmap)."""
    from skl2onnx import to_onnx

    onx = to_onnx(rf, np.zeros((1, int(rf.n_features_in_)), np.float64),
                  options={id(rf): {"zipmap": False}},
                  target_opset={"": 17, "ai.onnx.ml": 3})
    return onx.SerializeToString()


class FastForest:
    """ONNX (skl2onnx + onnxruntime, 1 thread) version of a fitted random forest."""

    def __init__(self, rf, onnx_bytes: bytes | None = None) -> None:
        _check_forest(rf)
        import onnxruntime as ort

        self.classes_ = np.asarray(rf.classes_)
        self.n_features_in_ = int(rf.n_features_in_)
        # Converting a deep 100-tree forest takes tens of seconds: convert once at training
        # time (``to_onnx_bytes``) and pass the bytes to every simulation job.
        if onnx_bytes is None:
            onnx_bytes = to_onnx_bytes(rf)
        so = ort.SessionOptions()
        so.intra_op_num_threads = 1
        so.inter_op_num_threads = 1
        self._sess = ort.InferenceSession(onnx_bytes, so, providers=["CPUExecutionProvider"])
        self._in = self._sess.get_inputs()[0].name
        self._out = [self._sess.get_outputs()[0].name]
        self._buf = np.zeros((1, self.n_features_in_), np.float64)

    def predict_one(self, x: np.ndarray) -> Hashable:
        """Label of one sample (input cast to float32 then float64, as sklearn sees it)."""
        self._buf[0] = np.asarray(x, np.float64).astype(np.float32)
        return self._sess.run(self._out, {self._in: self._buf})[0][0]

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Labels of the rows of ``X`` in one batch call."""
        X = np.atleast_2d(np.asarray(X, np.float64)).astype(np.float32).astype(np.float64)
        return np.asarray(self._sess.run(self._out, {self._in: X})[0])

    def agreement(self, rf, X: np.ndarray) -> float:
        """Fraction of rows of ``X`` where this model and ``rf.predict`` agree."""
        return float(np.mean(self.predict(X) == rf.predict(X)))


class _SklearnOne:
    """Any fitted estimator, one row at a time (fallback for non-forest models)."""

    def __init__(self, model) -> None:
        self.model = model

    def predict_one(self, x: np.ndarray) -> Hashable:
        return self.model.predict(np.asarray(x, float).reshape(1, -1))[0]


def _default_features() -> Callable[..., np.ndarray]:
    from hapsal.features.metrics import online_plane_features  # owned by the features stage

    return online_plane_features


class OnlineClassifier:
    """Causal per-sample classifier: features -> raw prediction -> voting buffer (3.2.2.1.1).

    ``model``: anything with ``predict_one(x) -> label`` (``FastForest``, ``NumpyForest``).
    ``feature_fn(F_H, tau_H, F_R, tau_R) -> (30,)``: plane-based metrics of one sample
    (default ``hapsal.features.metrics.online_plane_features``); ``feature_index`` optionally
    reorders its output into the model's training column order.  ``nan_value``: if not None,
    non-finite features are replaced by it (must match what the training stage did).
    Labels are mapped to integer codes with :data:`BEHAVIOUR_CODES`.
    """

    def __init__(self, model, feature_fn: Callable[..., np.ndarray] | None = None,
                 window: int = 20, hop: int = 10, feature_index: np.ndarray | None = None,
                 nan_value: float | None = None) -> None:
        self.model = model
        self.feature_fn = feature_fn if feature_fn is not None else _default_features()
        self.feature_index = None if feature_index is None else np.asarray(feature_index)
        self.nan_value = nan_value
        self.voter = VotingBuffer(window, hop)

    @classmethod
    def from_bundle(cls, bundle: dict, cfg: TwinHri | None = None, backend: str = "onnx",
                    partners: tuple[str, str] = ("H", "R")) -> OnlineClassifier:
        """Build from a training bundle ``{"model", "features", "classes"}`` (cli train_eval).

        ``features`` (the model's column names) must be plane-based (WPB) names; they are
        mapped onto :func:`online_plane_features`' order.  ``backend``: ``"onnx"``
        (:class:`FastForest`) or ``"numpy"`` (:class:`NumpyForest`) for random forests; any
        other fitted estimator is wrapped with a one-row ``predict`` (slow).  The voting
        window/hop come from ``cfg.controller`` (the ``twin_hri`` model) when given.
        """
        from hapsal.features.sets import plane_based_names

        if not isinstance(bundle, dict) or "model" not in bundle or "features" not in bundle:
            raise ValueError("OnlineClassifier.from_bundle: bundle must be a dict with 'model' "
                             "and 'features' (written by `hapsal train-eval --save-model`)")
        names = plane_based_names(tuple(partners))
        missing = [f for f in bundle["features"] if f not in names]
        if missing:
            raise ValueError(f"OnlineClassifier.from_bundle: features {missing[:5]} are not "
                             "plane-based (WPB) metrics; the online loop computes only the 30 "
                             "WPB features -- train the C3 model on the WPB set")
        index = np.array([names.index(f) for f in bundle["features"]])
        model = bundle["model"]
        if hasattr(model, "estimators_") and hasattr(model, "classes_"):
            fast = (FastForest(model, bundle.get("onnx")) if backend == "onnx"
                    else NumpyForest(model))
        else:
            fast = _SklearnOne(model)
        if cfg is None:  # by hand, no config: the controller's own defaults (3.2.2.1.1)
            window, hop = ControllerParams.vote_window, ControllerParams.vote_hop
        else:  # from a config: strict, vote_window/vote_hop are required by the schema
            ctl = cfg.controller
            window, hop = ctl.vote_window, ctl.vote_hop
        return cls(fast, window=int(window), hop=int(hop), feature_index=index)

    def reset(self) -> None:
        """Deactivate: forget the voting history (processed prediction back to None)."""
        self.voter.reset()

    def features(self, F_H, tau_H, F_R, tau_R) -> np.ndarray:
        """Feature vector of one sample (object-frame wrenches), model column order."""
        x = np.asarray(self.feature_fn(F_H, tau_H, F_R, tau_R), float)
        if self.feature_index is not None:
            x = x[self.feature_index]
        if self.nan_value is not None:
            x = np.where(np.isfinite(x), x, self.nan_value)
        return x

    def step(self, F_H, tau_H, F_R, tau_R, active: bool = True) -> tuple[int, int]:
        """One control sample; returns ``(raw_code, processed_code)`` (0 = None if inactive)."""
        if not active:
            return 0, 0
        label = self.model.predict_one(self.features(F_H, tau_H, F_R, tau_R))
        raw = label_code(label)
        proc = self.voter.push(raw)
        return raw, (0 if proc is None else int(proc))
