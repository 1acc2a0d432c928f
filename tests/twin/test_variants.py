"""Tests of ``hapsal.twin.variants`` (src/hapsal/twin/variants.py), by behaviour."""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import pytest

from hapsal.classification import robustness as cs
from hapsal.config import load_workflow_config
from hapsal.twin import variants as ts

# ------------------------------------------------------------------------------------------
# Tests of the pHHI digital twin (Chapter 2, Sections 2.1.1-2.1.5, Table 2.1).


def test_cli_rejects_an_invalid_section_before_simulating(cfg, tmp_path, capsys):
    """``hapsal simulate-hhi --params-json`` (the rule's and the twin-sensitivity variant's
    path) validates the section: one line on stderr, exit 2, nothing written."""
    from hapsal.cli import main
    from hapsal.twin.variants import variant_config

    bad = variant_config(cfg.as_dict(), {"agents.subject.follow_stiffness_factor": 1.5})
    with pytest.raises(SystemExit) as ex:
        main(["simulate-hhi", "--params-json", json.dumps(bad), "--subject", "s",
              "--seed", "1", "--trials", "T01:Sc1", "--out-dir", str(tmp_path / "out")])
    assert ex.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hapsal: error: --params-json: twin_hhi.agents.subject."
                          "follow_stiffness_factor: ") and "Fix:" in err and "\n" not in err
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------------------------------
# Twin sensitivity analysis (issue 13): drawing the variants, building their twin config,
# and the summary across variants on hand-made tables.

RANGES = {"dyad.subject.yield_time_s": [0.8, 2.0],
          "agents.subject.follow_stiffness_factor": [0.15, 0.6],
          "dyad.subject.speed_factor.sd": [0.05, 0.25]}


def _shipped_section() -> dict:
    import yaml

    from hapsal.config import default_config_path

    path = default_config_path().parent / "sections" / "twin_sensitivity.yaml"
    return yaml.safe_load(path.read_text())


# ------------------------------------------------------------------ drawing
def test_same_seed_same_table_other_seed_other_table() -> None:
    a = ts.draw_variants(RANGES, 8, 11, "lhs")
    b = ts.draw_variants(RANGES, 8, 11, "lhs")
    c = ts.draw_variants(RANGES, 8, 12, "lhs")
    pd.testing.assert_frame_equal(a, b)
    assert not np.allclose(a[list(RANGES)].to_numpy(), c[list(RANGES)].to_numpy())
    assert list(a["variant"]) == [f"{i:03d}" for i in range(1, 9)]


@pytest.mark.parametrize("method", ["lhs", "sobol"])
def test_values_inside_their_ranges(method: str) -> None:
    t = ts.draw_variants(RANGES, 40, 3, method)
    for k, (lo, hi) in RANGES.items():
        assert t[k].between(lo, hi).all(), k
        assert t[k].nunique() > 1


def test_lhs_puts_one_variant_in_each_of_m_strata() -> None:
    m = 10
    t = ts.draw_variants(RANGES, m, 5, "lhs")
    for k, (lo, hi) in RANGES.items():
        stratum = np.floor((t[k].to_numpy() - lo) / (hi - lo) * m).astype(int)
        assert sorted(stratum) == list(range(m)), k


def test_sobol_is_a_saltelli_design() -> None:
    d = len(RANGES)
    # m = 45, d + 2 = 5: 9 base points -> largest power of two 8 -> 40 variants
    assert ts.sobol_base(45, d) == 8 and ts.design_size(45, d, "sobol") == 40
    t = ts.draw_variants(RANGES, 45, 7, "sobol")
    assert len(t) == 40
    a = t[t["block"] == "A"].set_index("base")[list(RANGES)]
    b = t[t["block"] == "B"].set_index("base")[list(RANGES)]
    for i, k in enumerate(RANGES):
        ab = t[t["block"] == f"AB:{k}"].set_index("base")[list(RANGES)]
        others = [c for j, c in enumerate(RANGES) if j != i]
        pd.testing.assert_series_equal(ab[k], b[k])          # column i from B
        pd.testing.assert_frame_equal(ab[others], a[others])  # the rest from A


def test_design_size_errors_name_the_key() -> None:
    with pytest.raises(ValueError, match="twin_sensitivity.m = 3: method sobol"):
        ts.design_size(3, 3, "sobol")
    with pytest.raises(ValueError, match="twin_sensitivity.method"):
        ts.design_size(3, 3, "grid")
    with pytest.raises(ValueError, match=r"parameters.a.b: \[2.0, 1.0\] needs finite lo < hi"):
        ts.parameter_ranges({"a.b": [2.0, 1.0]})


def test_coerce_section_reads_snakemake_config_strings() -> None:
    # `--config 'twin_sensitivity={m: 100, parameters: {a.b: [1, 2]}}'` arrives as strings
    sec = ts.coerce_section({"m": "100", "seed": "7", "method": "lhs",
                             "parameters": {"a.b": ["1", "2.5"]}})
    assert sec == {"m": 100, "seed": 7, "method": "lhs", "parameters": {"a.b": [1.0, 2.5]}}
    assert ts.coerce_section({"m": "many"})["m"] == "many"  # left for the schema to reject


# ------------------------------------------------------------------ variant config
def test_variant_config_sets_number_distribution_and_range() -> None:
    cfg = {"agents": {"f": 0.3},
           "dyad": {"s": {"y": {"mean": 1.2, "sd": 0.3, "min": 0.6, "max": 2.5}}},
           "r": [1.0, 3.0]}
    before = copy.deepcopy(cfg)
    out = ts.variant_config(cfg, {"agents.f": 0.5, "dyad.s.y": 1.5, "r": 5.0,
                                  "dyad.s.y.sd": 0.1})
    assert cfg == before  # pure
    assert out["agents"]["f"] == 0.5
    y = out["dyad"]["s"]["y"]
    # mean 1.2 -> 1.5: the bounds move by +0.3, width kept; the sd key set on its own
    assert y["mean"] == 1.5 and y["min"] == pytest.approx(0.9) and y["max"] == pytest.approx(2.8)
    assert y["sd"] == 0.1
    assert out["r"] == [4.0, 6.0]  # centre 2 -> 5, width 2 kept


def test_variant_config_errors() -> None:
    with pytest.raises(ValueError, match="twin_hhi has no key 'dyad.nobody'"):
        ts.variant_config({"dyad": {}}, {"dyad.nobody.k": 1.0})
    with pytest.raises(ValueError, match="not a number"):
        ts.variant_config({"a": "text"}, {"a": 1.0})


def _schema_check(derived: dict) -> None:
    """What ``hapsal twin-sensitivity-design`` passes as ``validate``."""
    from hapsal.config import validate_section

    validate_section("twin_hhi", derived, "variant")


def test_shipped_parameters_all_name_twin_keys() -> None:
    sec = _shipped_section()["twin_sensitivity"]
    checked = []
    ts.check_parameters(load_workflow_config()["twin_hhi"], sec["parameters"],
                        lambda d: checked.append(_schema_check(d)))
    assert len(checked) == 2 * len(sec["parameters"])  # both ends of every range


def test_check_parameters_runs_only_the_given_validator() -> None:
    """The twin package runs no schema itself: the caller's ``validate`` sees each derived
    section (the key at lo, then at hi) and its ValueError becomes the range's error."""
    twin = {"a": 1.0, "b": {"c": 2.0}}
    seen = []
    ts.check_parameters(twin, {"a": [0.5, 1.5], "b.c": [3.0, 4.0]},
                        lambda d: seen.append((d["a"], d["b"]["c"])))
    assert seen == [(0.5, 2.0), (1.5, 2.0), (1.0, 3.0), (1.0, 4.0)]
    assert twin == {"a": 1.0, "b": {"c": 2.0}}  # the given section is not touched

    def too_big(d):
        if d["a"] > 1.2:
            raise ValueError("variant: twin_hhi.a: 1.5 is too big. Fix: smaller")

    with pytest.raises(ValueError, match=r"parameters\.a: range \[0\.5, 1\.5\] at its high "
                                         r"end 1\.5 gives an invalid twin_hhi \(twin_hhi\.a: "
                                         r"1\.5 is too big\)\. Fix: keep"):
        ts.check_parameters(twin, {"a": [0.5, 1.5]}, too_big)


def test_sobol_first_order_of_an_additive_model() -> None:
    """y = 4 x1 + x2 on [0, 1]^2: S1 = 16/17 and 1/17 (variances 16/12 and 1/12)."""
    ranges = {"x1": [0.0, 1.0], "x2": [0.0, 1.0]}
    design = ts.draw_variants(ranges, 256 * 4, 3, "sobol")
    acc = pd.DataFrame({"variant": design["variant"], "run": "WPB",
                        "accuracy_pct": 4.0 * design["x1"] + design["x2"]})
    table, note = cs.sobol_first_order(design, acc, list(ranges), 4, 1, n_resamples=99)
    again, _ = cs.sobol_first_order(design, acc, list(ranges), 4, 1, n_resamples=99)
    pd.testing.assert_frame_equal(table, again)  # the bootstrap interval is seeded
    assert (table["sobol_s1_low"] <= table["sobol_s1"]).all()
    assert (table["sobol_s1"] <= table["sobol_s1_high"]).all()
    s1 = table.set_index("parameter")["sobol_s1"]
    assert s1["x1"] == pytest.approx(16 / 17, abs=0.03)
    assert s1["x2"] == pytest.approx(1 / 17, abs=0.03)
    assert "n = 256" in note


@pytest.mark.parametrize(("rng", "end"), [([0.15, 1.5], "high end 1.5"),
                                           ([-0.2, 0.6], "low end -0.2")])
def test_design_rejects_a_range_outside_the_twin_schema(rng, end) -> None:
    """follow_stiffness_factor must lie in [0, 1] (twin_hhi schema): a range reaching past
    either bound fails when the design is made, naming the key, the range and the end."""
    twin = load_workflow_config()["twin_hhi"]
    key = "agents.subject.follow_stiffness_factor"
    with pytest.raises(ValueError) as err:
        ts.check_parameters(twin, {**RANGES, key: rng}, _schema_check)
    msg = str(err.value)
    assert msg.startswith(f"config/sections/twin_sensitivity.yaml: twin_sensitivity."
                          f"parameters.{key}: range [{rng[0]:g}, {rng[1]:g}] at its {end} ")
    assert "twin_hhi.agents.subject.follow_stiffness_factor" in msg and "Fix:" in msg
    assert "\n" not in msg
    ts.check_parameters(twin, RANGES, _schema_check)  # in-bounds ranges pass
