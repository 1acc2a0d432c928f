"""The unknown-label error names the labels as plain text (found by mutation testing, issue
14 point 6): under numpy 2 the labels of ``np.unique`` printed as ``np.str_('X')``."""

from __future__ import annotations

import pytest

from hapsal.classification.evaluation import evaluate


def test_unknown_label_is_named_plainly() -> None:
    with pytest.raises(ValueError) as err:
        evaluate(["A", "X"], ["A", "A"], ["A", "B"])
    assert str(err.value) == ("y_true: label(s) ['X'] are not among classes ['A', 'B']; fix "
                              "classification.classes or the labels.")
