"""Tests of ``hapsal.config_models`` (src/hapsal/config_models.py), by behaviour."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

# ------------------------------------------------------------------------------------------
# The typed config (issue 14, point 3): pydantic models are the single source, the JSON
# schemas in workflow/schemas/ are generated from them, and both agree on what they accept.

ROOT = Path(__file__).resolve().parents[1]


SCHEMAS = ROOT / "workflow/schemas"


def test_hand_written_schemas_refer_to_existing_generated_definitions():
    """import.schema.yaml (a recorded subject's import.yaml) reuses io's definitions."""
    import re

    text = (SCHEMAS / "import.schema.yaml").read_text()
    refs = re.findall(r'\$ref: "sections/io\.schema\.yaml#/([^"]+)"', text)
    assert {"$defs/Unit", "$defs/Orientation", "$defs/IoSensor", "$defs/Checks"} <= set(refs)
    io = yaml.safe_load((SCHEMAS / "sections/io.schema.yaml").read_text())
    for ref in refs:
        node = io
        for part in ref.split("/"):
            node = node[part]
        assert node.get("type") == "object" or "enum" in node, ref


# ------------------------------------------------------------------------------------------
# The two studies' classification keys (issue 24): `classification.hhi` and
# `classification.hri` have one model each, so the keys the workflow indexes for the pHHI
# study are required there and the pHRI study cannot carry them.

def _shipped() -> dict:
    from hapsal.config import load_workflow_config

    return load_workflow_config(ROOT / "config/config.yaml")


HHI_ONLY = ("forward_max", "forward_chunk", "repeated_splits", "rate_sensitivity_hz",
            "label_ablation_feature_sets")


def test_a_config_without_an_hhi_only_key_fails_validation_naming_it():
    import pytest
    from pydantic import ValidationError

    from hapsal.config import ConfigError, validate_config
    from hapsal.config_models import HhiStudy

    for key in HHI_ONLY:
        cfg = _shipped()
        del cfg["classification"]["hhi"][key]
        with pytest.raises(ConfigError) as err:
            validate_config(cfg)
        assert str(err.value) == (
            f"config: classification.hhi: '{key}' is a required property. Fix: correct "
            "`classification.hhi` (allowed values: "
            "workflow/schemas/sections/classification.schema.yaml).")
        with pytest.raises(ValidationError, match=rf"{key}\n  Field required"):
            HhiStudy.model_validate(cfg["classification"]["hhi"])


def test_an_hri_section_carrying_an_hhi_only_key_fails():
    import pytest
    from pydantic import ValidationError

    from hapsal.config import ConfigError, validate_config
    from hapsal.config_models import HriStudy

    for key in HHI_ONLY:
        cfg = _shipped()
        cfg["classification"]["hri"][key] = cfg["classification"]["hhi"][key]
        with pytest.raises(ConfigError) as err:
            validate_config(cfg)
        assert str(err.value).startswith(
            f"config: classification.hri: Additional properties are not allowed ('{key}' was "
            "unexpected). Fix: correct `classification.hri`")
        with pytest.raises(ValidationError, match="Extra inputs are not permitted"):
            HriStudy.model_validate(cfg["classification"]["hri"])


def test_the_studies_share_exactly_the_train_eval_keys():
    """Both models hold classes / test_trials / rate_hz (what `hapsal train-eval` and the
    rules read for either study); the pHHI model adds exactly the hhi-only analyses, all
    required, and the shipped sections validate as they are."""
    from hapsal.config_models import HhiStudy, HriStudy

    shared = {"classes", "test_trials", "rate_hz"}
    assert set(HriStudy.model_fields) == shared
    assert set(HhiStudy.model_fields) == shared | set(HHI_ONLY)
    assert all(f.is_required() for f in HhiStudy.model_fields.values())
    cls = _shipped()["classification"]
    assert HhiStudy.model_validate(cls["hhi"]).forward_max == cls["hhi"]["forward_max"] == 30
    assert HriStudy.model_validate(cls["hri"]).classes == ["WH", "CD", "CP"]


# ------------------------------------------------------------------ typed stage sections
def _default(name):
    from hapsal.config import load_config

    return load_config([str(ROOT / "config/config.yaml")])[name]


def test_a_typed_section_keeps_every_value_exactly_as_given():
    """No coercion: an int stays an int, a list stays the same list object, the key order
    of the mapping it was built from is kept (the same config gives the same bytes)."""
    from hapsal.config_models import typed

    data = {"hhi": {"smoothing_s": 1, "sequence_alternatives": ["displaced"]}}
    seg = typed("segmentation", data, what="--params-json")
    assert type(seg.hhi.smoothing_s) is int and seg.hhi.smoothing_s == 1
    assert seg.hhi.sequence_alternatives is data["hhi"]["sequence_alternatives"]
    assert seg.as_dict() is data and seg.hhi.as_dict() is data["hhi"]
    twin = typed("twin_hhi", _default("twin_hhi"))
    assert list(twin.scenarios) == list(_default("twin_hhi")["scenarios"])
    assert twin.scenarios["Sc1"].experimenter == _default("twin_hhi")["scenarios"]["Sc1"][
        "experimenter"]
    assert twin.dyad.experimenter.stiffness_n_per_m.mean == _default("twin_hhi")["dyad"][
        "experimenter"]["stiffness_n_per_m"]["mean"]


def test_reading_a_key_the_rule_did_not_pass_names_it_and_the_fix():
    from hapsal.config import ConfigError
    from hapsal.config_models import typed

    seg = typed("segmentation", {"hhi": {"smoothing_s": 0.05}}, what="--params-json")
    with pytest.raises(ConfigError, match=r"^--params-json: segmentation\.hhi\.lift_height_m: "
                                          r"not passed by the rule\. Fix: add "
                                          r"'hhi\.lift_height_m' to the rule's stage_params"):
        _ = seg.hhi.lift_height_m
    with pytest.raises(ConfigError, match=r"segmentation\.hri: not passed"):
        _ = seg.hri
    with pytest.raises(AttributeError):  # a name no model declares is a plain typo
        _ = seg.hhi.smothing_s


def test_an_optional_key_left_out_reads_as_missing_and_extras_stay_readable():
    """``X | MISSING`` fields absent from a validated config are MISSING (not an error);
    keys an Open model lets through, and io's ``subject`` block, are attributes."""
    from pydantic import MISSING

    from hapsal.config_models import typed

    io = typed("io", {**_default("io"), "subject": {"import_spec": "raw/S1/import.yaml"}},
               extra=("subject",))
    assert typed("stages", {}).report is MISSING  # optional, no default, left out
    assert io.checks.rest_tilt.max_deg == _default("io")["checks"]["rest_tilt"]["max_deg"]
    assert io.subject == {"import_spec": "raw/S1/import.yaml"}
    hold = typed("twin_hhi", {"agents": {"hold": {"min_hold_s": 0.5, "custom_s": 2.0}}})
    assert hold.agents.hold.custom_s == 2.0 and hold.agents.hold.min_hold_s == 0.5


def test_a_typed_section_survives_copy_and_pickle():
    import copy
    import pickle

    from hapsal.config import ConfigError
    from hapsal.config_models import typed

    seg = typed("segmentation", {"hhi": {"smoothing_s": 0.05}}, what="--params-json")
    for other in (copy.deepcopy(seg), pickle.loads(pickle.dumps(seg))):
        assert other.hhi.smoothing_s == 0.05 and other.as_dict() == seg.as_dict()
        with pytest.raises(ConfigError, match="not passed by the rule"):
            _ = other.hhi.lift_height_m
