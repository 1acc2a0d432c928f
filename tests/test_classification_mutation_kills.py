"""Hand-worked cases for hapsal.classification found by mutation testing (issue 14, point 6).

Each test pins a value, a text or an order that the other classification tests left free:
the twin-sensitivity summary and variant table, the stage functions (dataset, row cap,
comparison), the split guards and their error texts, the claim rules at their boundaries.
Expected values are worked by hand in the comments, not recomputed with the code's formula.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hapsal.classification import sensitivity as cs


# ------------------------------------------------------------ sensitivity: summary, table
def _summary_inputs():
    claims = pd.DataFrame({"claim": ["plane > space", "L1O close"],
                           "criterion": ["all pairs", "rule"],
                           "holds_in": [2, 3], "m": [3, 3]})
    spread = pd.DataFrame({"run": ["FSB"], "m": [3], "mean_pct": [50.0], "sd_pct": [2.5],
                           "min_pct": [47.5], "max_pct": [52.5]})
    nan = float("nan")
    sens = pd.DataFrame({
        "run": ["FSB", "FSB", "WPB", "WPB", "L1O_WPB"],
        "parameter": ["k_a", "tau", "k_a", "tau", "k_a"],
        # FSB: |-0.9| beats 0.5 only by absolute value; WPB: tau has no rho (dropped)
        "spearman_rho": [0.5, -0.9, 0.5, nan, nan],
        "sobol_s1": [nan, nan, 0.25, 0.75, nan],
    })
    return claims, spread, sens


def test_summary_markdown_full_text() -> None:
    claims, spread, sens = _summary_inputs()
    text = cs.summary_markdown(claims, spread, sens, {"k_a": [0.5, 2.0], "tau": [0.1, 0.3]},
                               "lhs", 7, "NOTE")
    expected = (
        "# Twin sensitivity analysis (pHHI, Chapter 2)\n"
        "\n"
        "3 twin variants (lhs, seed 7) drawn from these ranges "
        "(config/sections/twin_sensitivity.yaml, with their sources):\n"
        "\n"
        "- `k_a`: [0.5, 2]\n"
        "- `tau`: [0.1, 0.3]\n"
        "\n"
        "## Claims: in how many variants each holds\n"
        "\n"
        "Same decision rules as `results/paper_comparison.md` "
        "(`hapsal.classification.claims`).\n"
        "\n"
        "- plane > space (all pairs): holds in 2 of 3 twin variants\n"
        "- L1O close (rule): holds in 3 of 3 twin variants\n"
        "\n"
        "## Accuracy over the variants (%)\n"
        "\n"
        "| run | m | mean_pct | sd_pct | min_pct | max_pct |\n"
        "|---|---|---|---|---|---|\n"
        "| FSB | 3 | 50.00 | 2.50 | 47.50 | 52.50 |\n"
        "\n"
        "## Most influential parameter per accuracy\n"
        "\n"
        "Largest |Spearman rho| over the parameters (with M variants; a rank correlation of "
        "few variants is weak evidence). Sobol indices: NOTE.\n"
        "\n"
        "- FSB: `tau` (rho = -0.90)\n"
        "- WPB: `k_a` (rho = +0.50, S1 = 0.25)\n"
        "- L1O_WPB: no rank correlation (constant accuracy or M < 3)\n"
        "\n"
        "Columns and units of the tables: `hapsal.classification.sensitivity` "
        "(module docstring) and the README, *Twin sensitivity analysis*.\n"
    )
    assert text == expected


def test_summary_markdown_without_variants_says_zero() -> None:
    claims, spread, sens = _summary_inputs()
    text = cs.summary_markdown(claims.iloc[:0], spread.iloc[:0], sens.iloc[:0], {}, "sobol",
                               1, "n")
    assert text.splitlines()[2].startswith("0 twin variants (sobol, seed 1) drawn")


def test_variants_table_joins_design_accuracy_and_claims() -> None:
    # integer variant ids in the design, strings in the results: joined as text
    design = pd.DataFrame({"variant": [1, 2], "block": ["A", "B"], "base": [0, 0],
                           "p": [0.5, 1.5]})
    accuracy = pd.DataFrame({"variant": ["1", "1", "2", "2"],
                             "run": ["WPB", "FSB", "WPB", "FSB"],
                             "accuracy_pct": [90.0, 50.0, 80.0, 55.0]})
    claims = pd.DataFrame({"variant": ["1", "1", "2", "2"],
                           "claim": ["z claim", "a claim", "z claim", "a claim"],
                           "criterion": ["rule", "pairs", "rule", "pairs"],
                           "holds": [1, 0, 0, 1]})  # 0/1, turned into booleans
    out = cs.variants_table(design, accuracy, claims)
    expected = pd.DataFrame({
        "variant": ["1", "2"], "block": ["A", "B"], "base": [0, 0], "p": [0.5, 1.5],
        "acc_WPB": [90.0, 80.0], "acc_FSB": [50.0, 55.0],
        "holds:z claim | rule": [True, False], "holds:a claim | pairs": [False, True],
    })
    pd.testing.assert_frame_equal(out, expected, check_names=False)
    assert list(out.columns) == list(expected.columns)
