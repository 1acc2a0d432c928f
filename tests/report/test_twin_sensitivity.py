"""``results/sensitivity/summary.md`` (hapsal.report.twin_sensitivity): the kappa section."""

from __future__ import annotations

import pandas as pd

from hapsal.report.twin_sensitivity import summary_markdown


def _inputs():
    claims = pd.DataFrame({"claim": ["plane > space"], "criterion": ["all pairs"],
                           "holds_in": [1], "m": [2], "fraction": [0.5]})
    spread = pd.DataFrame({"run": ["WPB"], "m": [2], "mean_pct": [85.0], "sd_pct": [7.07],
                           "min_pct": [80.0], "max_pct": [90.0]})
    sens = pd.DataFrame({"run": ["WPB"], "parameter": ["p"], "m": [2],
                         "spearman_rho": [float("nan")], "spearman_pvalue": [float("nan")],
                         "sobol_s1": [float("nan")]})
    return claims, spread, sens


def test_summary_lists_the_kappa_of_every_variant_in_order() -> None:
    text = summary_markdown(*_inputs(), {"p": [0.0, 1.0]}, "lhs", 7, "n/a",
                            {"001": 0.8125, "002": 2 / 3})
    lines = text.splitlines()
    i = lines.index("## Segmentation agreement per variant")
    assert lines[i + 4:i + 6] == ["- variant 001: kappa = 0.812", "- variant 002: kappa = 0.667"]


def _endings(capped: int, clean: int) -> pd.DataFrame:
    rows = ([("S12", f"T{k + 1:02d}", "Sc2", "cap") for k in range(capped)]
            + [("S01", f"T{k + 1:02d}", "Sc1", "script") for k in range(clean)])
    return pd.DataFrame(rows, columns=["subject", "trial", "scenario", "ended"])


def test_summary_names_the_capped_trials_of_each_variant() -> None:
    text = summary_markdown(*_inputs(), {"p": [0.0, 1.0]}, "lhs", 7, "n/a", None,
                            {"001": _endings(0, 3), "002": _endings(1, 2),
                             "003": _endings(7, 0)})
    lines = text.splitlines()
    i = lines.index("## Twin trials that ran into the duration cap")
    assert lines[i + 4:i + 7] == [
        "- variant 001: 0 of 3 trials",
        "- variant 002: 1 of 3 trials (S12 T01 Sc2)",
        "- variant 003: 7 of 7 trials (S12 T01 Sc2, S12 T02 Sc2, S12 T03 Sc2, S12 T04 Sc2, "
        "S12 T05 Sc2, and 2 more)"]


def test_summary_without_kappa_has_no_kappa_section() -> None:
    text = summary_markdown(*_inputs(), {"p": [0.0, 1.0]}, "lhs", 7, "n/a")
    assert "Segmentation agreement" not in text
    assert "duration cap" not in text
    assert "- plane > space (all pairs): holds in 1 of 2 twin variants" in text



# ------------------------------------------------------------------------------------------
# Hand-worked cases for hapsal.classification found by mutation testing (issue 14, point 6).
#
# Each test pins a value, a text or an order that the other classification tests left free:
# the twin-sensitivity summary and variant table, the stage functions (dataset, row cap,
# comparison), the split guards and their error texts, the claim rules at their boundaries.
# Expected values are worked by hand in the comments, not recomputed with the code's formula.

# ------------------------------------------------------------ sensitivity: summary, table
def _summary_inputs():
    claims = pd.DataFrame({"claim": ["plane > space", "L1O close"],
                           "criterion": ["all pairs", "rule"],
                           "holds_in": [2, 3], "m": [3, 3]})
    spread = pd.DataFrame({"run": ["FSB"], "m": [3], "mean_pct": [50.0], "sd_pct": [2.5],
                           "min_pct": [47.5], "max_pct": [52.5]})
    nan = float("nan")
    sens = pd.DataFrame({
        "run": ["FSB", "FSB", "L1O_WPB", "WPB", "WPB"],
        "parameter": ["k_a", "tau", "k_a", "k_a", "tau"],
        # FSB: |-0.9| beats 0.5 only by absolute value; WPB: tau has no rho (dropped);
        # L1O_WPB has none and is not the last run
        "spearman_rho": [0.5, -0.9, nan, 0.5, nan],
        "sobol_s1": [nan, nan, nan, 0.25, 0.75],
    })
    return claims, spread, sens


def test_summary_markdown_full_text() -> None:
    claims, spread, sens = _summary_inputs()
    text = summary_markdown(claims, spread, sens, {"k_a": [0.5, 2.0], "tau": [0.1, 0.3]},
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
        "- L1O_WPB: no rank correlation (constant accuracy or M < 3)\n"
        "- WPB: `k_a` (rho = +0.50, S1 = 0.25)\n"
        "\n"
        "Columns and units of the tables: `hapsal.classification.robustness` "
        "(module docstring) and docs/twin_phhi.md, *Twin sensitivity analysis*.\n"
    )
    assert text == expected


def test_summary_markdown_without_variants_says_zero() -> None:
    claims, spread, sens = _summary_inputs()
    text = summary_markdown(claims.iloc[:0], spread.iloc[:0], sens.iloc[:0], {}, "sobol",
                               1, "n")
    assert text.splitlines()[2].startswith("0 twin variants (sobol, seed 1) drawn")
