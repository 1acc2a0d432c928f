"""Tests of ``hapsal.twin.hri.plans`` (src/hapsal/twin/hri/plans.py), by behaviour."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from twin_data import hri_config

from hapsal.twin import hri

# ------------------------------------------------------------------------------------------
# pHRI digital twin (Chapter 3): sanity of the dynamics, conditions, plans, determinism.

RAW = yaml.safe_load((Path(__file__).resolve().parents[3] / "config/sections/twin_hri.yaml")
                     .read_text())["twin_hri"]
CFG = hri_config(RAW)


SUBJ = hri.draw_subject(CFG, 7)


def test_plans_and_config_errors():
    tp = hri.training_plan(CFG)
    assert len(tp) == 32 and tp == hri.training_plan(CFG)
    names = [s for _, s in tp]
    assert all(names.count(f"TS{i}") == 2 for i in range(1, 17))
    vp = hri.validation_plan(CFG)
    # the paper's 18 trials (ES x C1-C3 x 2) first, in the order they have without extras,
    # then our C3_oracle trials (ES x 2)
    assert len(vp) == 24 and [c for _, _, c in vp[18:]] == ["C3_oracle"] * 6
    assert all(sum(1 for _, s, c in vp if (s, c) == (es, cc)) == 2
               for es in ("ES1", "ES2", "ES3") for cc in ("C1", "C2", "C3", "C3_oracle"))
    paper_only = hri_config({**RAW, "validation": {**RAW["validation"],
                                                   "extra_conditions": []}})
    assert [x[1:] for x in hri.validation_plan(paper_only)] == [x[1:] for x in vp[:18]]
    with pytest.raises(ValueError, match="TS99"):
        hri.simulate_training_trial(CFG, SUBJ, "TS99", "T", "S", seed=1)
    with pytest.raises(ValueError, match="condition"):
        hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C9", "V", "S", seed=1)


def test_config_matches_schema():
    jsonschema = pytest.importorskip("jsonschema")
    root = Path(__file__).resolve().parents[3]
    schema = yaml.safe_load((root / "workflow/schemas/sections/twin_hri.schema.yaml").read_text())
    jsonschema.validate({"twin_hri": RAW}, schema)
    bad = {"twin_hri": {**RAW, "controller": {**RAW["controller"], "n": 0}}}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)


# ------------------------------------------------------------------------------------------
# One validation, at the boundary (issue 24): the file reader / CLI checks the section, the
# twin's entry points take it as validated.

def test_load_config_checks_the_file_once_with_a_one_line_error(tmp_path):
    from hapsal.config import ConfigError

    root = Path(__file__).resolve().parents[3]
    from hapsal.config_models import TwinHri

    loaded = hri.load_config(root / "config/sections/twin_hri.yaml")
    assert isinstance(loaded, TwinHri) and loaded.as_dict() == RAW  # complete file, typed
    assert loaded.controller.n == 30 and loaded.training.scenarios["TS1"].robot == "B"
    bad = {**RAW, "controller": {**RAW["controller"], "n": 0}}
    path = tmp_path / "twin_hri.yaml"
    path.write_text(yaml.safe_dump({"twin_hri": bad}))
    with pytest.raises(ConfigError) as err:
        hri.load_config(path)
    assert str(err.value) == (f"{path}: twin_hri.controller.n: 0 is less than the minimum of 1. "
                              "Fix: correct `twin_hri.controller.n` (allowed values: "
                              "workflow/schemas/sections/twin_hri.schema.yaml).")
    with pytest.raises(ValueError, match=r"missing top-level key 'twin_hri'\. Fix:"):
        path.write_text(yaml.safe_dump(bad))
        hri.load_config(path)


def test_entry_points_do_not_validate_the_section_again(monkeypatch):
    """Plans, subject draws and a trial run on the given section without a schema run (the
    seven entry points used to re-check it on every call)."""
    import hapsal.config

    def no_schema(*args, **kwargs):
        raise AssertionError("a twin entry point ran the schema again")

    monkeypatch.setattr(hapsal.config, "_check", no_schema)
    assert len(hri.training_plan(CFG)) == 32 and len(hri.validation_plan(CFG)) == 24
    subj = hri.draw_subject(CFG, 7)
    assert subj == SUBJ  # the draws depend on the config and the seed only
    sim = hri.simulate_training_trial(CFG, subj, "TS1", "T01", "S", seed=1)
    assert sim.meta["trial"] == "T01" and len(sim.data) > 0


def test_a_sub_section_the_rule_dropped_is_a_config_error_naming_it():
    """The training rule passes ``twin_hri`` without ``validation`` (workflow/rules/hri.smk):
    the training plan and trials run on it, and reading the dropped part is the ConfigError
    naming the key and the fix, not a KeyError."""
    import json

    from hapsal.config import ConfigError
    from hapsal.config_models import params_section

    passed = params_section("twin_hri", json.loads(json.dumps(
        {k: v for k, v in RAW.items() if k != "validation"})))
    assert hri.training_plan(passed) == hri.training_plan(CFG)
    subj = hri.draw_subject(passed, 7)
    assert subj == SUBJ
    sim = hri.simulate_training_trial(passed, subj, "TS1", "T01", "S", seed=1)
    assert sim.meta["robot_target"] == "B" and len(sim.data) > 0
    msg = ("--params-json: twin_hri.validation: not passed by the rule. Fix: add 'validation' "
           "to the rule's stage_params('twin_hri', ...) in workflow/rules/, or run the stage "
           "by hand with --config FILE (the whole config).")
    with pytest.raises(ConfigError) as err:
        hri.validation_plan(passed)
    assert str(err.value) == msg
    with pytest.raises(ConfigError) as err:
        hri.simulate_validation_trial(passed, subj, "ES1", "C1", "V01", "S", seed=1)
    assert str(err.value) == msg
    # an optional key without a schema default reads as absent (the seeded order)
    no_order = hri_config({**RAW, "training": {k: v for k, v in RAW["training"].items()
                                               if k != "order"}})
    assert hri.training_plan(no_order) == hri.training_plan(CFG)
