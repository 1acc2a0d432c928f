"""Tests of ``hapsal.config`` (src/hapsal/config.py), by behaviour."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml
from pydantic import ValidationError

from hapsal.config import (
    SECTIONS,
    ConfigError,
    cli_config,
    load_workflow_config,
    merge_config,
    validate_config,
    validate_section,
)
from hapsal.config_models import SECTION_MODELS, CoreConfig

# ------------------------------------------------------------------------------------------
# ``hapsal <stage> --config FILE`` deep-merges FILE over the defaults like ``--configfile``.

ROOT = Path(__file__).resolve().parents[1]


# ------------------------------------------------------------------ one validator
def _default_config() -> dict:
    return load_workflow_config(ROOT / "config/config.yaml")


def test_merge_config_follows_snakemake_update_config():
    from snakemake.utils import update_config

    base = {"a": {"b": 1, "c": [1, 2], "d": {"e": 1}}, "f": 3, "g": None, "h": {"i": 1}}
    new = {"a": {"c": [9], "d": {}}, "f": {"x": 1}, "g": {"y": 2}, "h": None, "k": {"m": {}}}
    ours = merge_config(yaml.safe_load(yaml.safe_dump(base)), yaml.safe_load(yaml.safe_dump(new)))
    theirs = yaml.safe_load(yaml.safe_dump(base))
    update_config(theirs, yaml.safe_load(yaml.safe_dump(new)))
    assert ours == theirs
    # Lists are replaced, empty mappings change nothing, a mapping replaces a scalar.
    assert ours == {"a": {"b": 1, "c": [9], "d": {"e": 1}}, "f": {"x": 1}, "g": {"y": 2},
                    "h": None, "k": {"m": {}}}


def test_validate_config_accepts_what_snakemake_accepts_and_fills_defaults(tmp_path):
    """On the shipped config our validator and snakemake.utils.validate (over one schema that
    applies the core schema and every section) agree and change nothing; optional keys left
    out get their schema default (Snakemake's validate does not apply defaults that sit in
    $ref'd section files; the code's own fallbacks equal the schema defaults)."""
    from snakemake.utils import validate

    from hapsal.config import SECTIONS, validate_config

    schemas = ROOT / "workflow/schemas"
    combined = tmp_path / "all.schema.yaml"
    combined.write_text(yaml.safe_dump({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "allOf": [{"$ref": str(schemas / "config.schema.yaml")}]
        + [{"$ref": str(schemas / f"sections/{s}.schema.yaml")} for s in SECTIONS]}))
    theirs = _default_config()
    validate(theirs, str(combined))
    assert validate_config(_default_config()) == theirs == _default_config()

    cfg = _default_config()
    del cfg["twin_hri"]["task_threshold_frac"]
    del cfg["twin_hri"]["controller"]["estimator_min_force_N"]
    del cfg["twin_hri"]["object"]["damping_Ns_m"]
    ours = validate_config(cfg)
    assert ours["twin_hri"]["task_threshold_frac"] == 0.02
    assert ours["twin_hri"]["controller"]["estimator_min_force_N"] == 0.0
    assert ours["twin_hri"]["object"]["damping_Ns_m"] == 0.0
    bad = _default_config()
    bad["twin_hri"]["controller"]["vote_window"] = 0
    with pytest.raises(Exception, match="vote_window"):
        validate(bad, str(combined))


@pytest.mark.parametrize(("section", "change", "key", "problem"), [
    ("statistics", {"alpha": 0}, "statistics.alpha",
     "0 is less than or equal to the minimum of 0"),
    ("classification", {"bootstrap": {"n_boot": 10, "seed": 1}}, "classification.bootstrap",
     "'level' is a required property"),
    ("figures", {"forward_marks": [25, 0]}, "figures.forward_marks.1",
     "0 is less than the minimum of 1"),
    ("twin_hri", {"controller": {"vote_hop": 0}}, "twin_hri.controller.vote_hop",
     "0 is less than the minimum of 1"),
])
def test_validate_section_names_key_problem_and_fix(section, change, key, problem):
    from hapsal.config import ConfigError, merge_config, validate_section

    data = merge_config(_default_config()[section], change)
    if section == "classification":
        data["bootstrap"] = change["bootstrap"]
    with pytest.raises(ConfigError) as exc:
        validate_section(section, data)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith(f"config: {key}: {problem}. Fix: correct `{key}`")
    assert "workflow/schemas/" in msg


def test_the_shipped_config_validates_and_sections_check_alone():
    from hapsal.config import SECTIONS, core_keys, load_config, validate_section

    cfg = load_config()
    for name in (*SECTIONS, *core_keys()):
        if name in cfg:
            assert validate_section(name, cfg[name]) is cfg[name]


def test_twin_hri_validates_through_the_schema():
    """The section is checked where it comes in (the twins take it validated)."""
    from hapsal.config import ConfigError, validate_section

    cfg = _default_config()["twin_hri"]
    del cfg["human"]["stiffness_N_m"]["sd"]
    with pytest.raises(ConfigError, match=r"^config: twin_hri\.human\.stiffness_N_m: 'sd' is "
                                          r"a required property"):
        validate_section("twin_hri", cfg)


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_non_finite_numbers_are_rejected(value):
    """NaN passes every JSON Schema bound and infinity passes exclusiveMinimum: the one
    validator rejects both anywhere (the twins need not re-check finiteness)."""
    from hapsal.config import ConfigError, validate_section

    cfg = _default_config()["twin_hri"]
    cfg["geometry"]["targets"]["B"] = [0.65, value]
    with pytest.raises(ConfigError) as exc:
        validate_section("twin_hri", cfg)
    assert str(exc.value) == (f"config: twin_hri.geometry.targets.B.1: {value!r} is not a "
                              "finite number. Fix: give a finite value for "
                              "`twin_hri.geometry.targets.B.1`.")


def test_libyaml_loader_reads_every_shipped_yaml_as_the_python_loader_does():
    from hapsal.config import safe_load_yaml

    files = sorted([*ROOT.glob("config/**/*.yaml"), *ROOT.glob("workflow/schemas/**/*.yaml"),
                    *ROOT.glob("profiles/**/*.yaml")])
    assert len(files) > 15
    for f in files:
        assert safe_load_yaml(f.read_text()) == yaml.safe_load(f.read_text()), f
    # YAML 1.1 scalars as the pure-Python SafeLoader reads them
    assert safe_load_yaml("a: [yes, 1e-3, 0x10, ~, 2026-12-15]") == yaml.safe_load(
        "a: [yes, 1e-3, 0x10, ~, 2026-12-15]")


def test_a_stage_outside_a_workflow_directory_needs_its_config_given(tmp_path, monkeypatch):
    from hapsal.config import ConfigError
    from hapsal.config_models import params_section

    monkeypatch.chdir(tmp_path)  # no config/config.yaml here, and no checkout to fall back on
    with pytest.raises(ConfigError, match=r"^config/config.yaml: not found in the current "
                                          r"directory .*Fix: run hapsal in the workflow"):
        cli_config()
    # a section is validated as given: whole, it passes; partial (a rule passes only the
    # keys its stage reads), it passes too, and reading a key left out names it and the fix
    whole = yaml.safe_load((ROOT / "config/sections/statistics.yaml").read_text())["statistics"]
    assert params_section("statistics", {**whole, "alpha": 0.01}).alpha == 0.01
    part = params_section("statistics", {"alpha": 0.01})
    assert part.as_dict() == {"alpha": 0.01}  # nothing merged in from a default config
    assert part.model_fields_set == {"alpha"}
    with pytest.raises(ConfigError, match=r"^--params-json: statistics.effect_size: not passed "
                                          r"by the rule. Fix: add 'effect_size' to the rule's "
                                          r"stage_params\('statistics', ...\)"):
        _ = part.effect_size
    # the values given are still checked
    with pytest.raises(ConfigError, match="statistics.alpha: 1.5 is greater than"):
        params_section("statistics", {"alpha": 1.5})


def test_package_has_no_path_into_the_checkout():
    """No ``Path(__file__).parents`` in src/hapsal: config, schemas and protocol tables reach
    the package as arguments or as package data."""
    hits = [str(p.relative_to(ROOT)) for p in (ROOT / "src/hapsal").rglob("*.py")
            if "Path(__file__).resolve().parents" in p.read_text()
            or "Path(__file__).parents" in p.read_text()]
    assert hits == [], hits



# ------------------------------------------------------------------------------------------
# The typed config (issue 14, point 3): pydantic models are the single source, the JSON
# schemas in workflow/schemas/ are generated from them, and both agree on what they accept.

def _configs() -> dict[str, dict]:
    main = ROOT / "config/config.yaml"
    return {"default": load_workflow_config(main),
            "tiny": load_workflow_config(main, (ROOT / "config/test/config.yaml",))}


# ------------------------------------------------------------------ generated == committed
def test_one_model_per_section():
    from hapsal.config import OPTIONAL_SECTIONS, core_keys

    assert set(SECTION_MODELS) == set(SECTIONS) | set(OPTIONAL_SECTIONS)
    assert set(core_keys()) == set(CoreConfig.model_fields)


# ------------------------------------------------------------------ models == schemas
@pytest.mark.parametrize("which", ["default", "tiny"])
def test_models_accept_the_shipped_configs(which):
    cfg = _configs()[which]
    CoreConfig.model_validate(cfg)
    for name in SECTIONS:
        SECTION_MODELS[name].model_validate(cfg[name])
    sens = yaml.safe_load((ROOT / "config/sections/twin_sensitivity.yaml").read_text())
    SECTION_MODELS["twin_sensitivity"].model_validate(sens["twin_sensitivity"])
    assert validate_config(copy.deepcopy(cfg)) == cfg  # nothing to fill: the files are complete


@pytest.mark.parametrize(("section", "change", "key", "problem"), [
    # wrong type
    ("statistics", {"alpha": "0.05"}, "statistics.alpha", "'0.05' is not of type 'number'"),
    # out of bound
    ("classification", {"bootstrap": {"level": 1.0}}, "classification.bootstrap.level",
     "1.0 is greater than or equal to the maximum of 1"),
    ("twin_hhi", {"camera": {"rate_hz": 0.5}}, "twin_hhi.camera.rate_hz",
     "0.5 is less than the minimum of 1"),
    # not one of the allowed values
    ("segmentation", {"hri": {"method": "magic"}}, "segmentation.hri.method",
     "'magic' is not one of ['events', 'forces']"),
    # unknown key where the section is closed
    ("twin_hri", {"controller": {"K_B": 1.0}}, "twin_hri.controller",
     "Additional properties are not allowed ('K_B' was unexpected)"),
    # the keys issue 14 removed: Table 2.1 lives in hapsal.protocol, the box extent nowhere
    ("twin_hhi", {"scenarios": {"Sc1": {"expected": ["HR", "CT"]}}}, "twin_hhi.scenarios.Sc1",
     "Additional properties are not allowed ('expected' was unexpected)"),
    ("twin_hri", {"object": {"dims_m": [0.3, 0.25, 0.1]}}, "twin_hri.object",
     "Additional properties are not allowed ('dims_m' was unexpected)"),
])
def test_models_and_schemas_reject_alike_with_one_line(section, change, key, problem):
    data = merge_config(copy.deepcopy(_configs()["default"][section]), change)
    with pytest.raises(ValidationError):
        SECTION_MODELS[section].model_validate(data)
    with pytest.raises(ConfigError) as exc:
        validate_section(section, data)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg == (f"config: {key}: {problem}. Fix: correct `{key}` (allowed values: "
                   f"workflow/schemas/sections/{section}.schema.yaml).")


def test_missing_required_key_is_rejected_and_optional_keys_get_the_model_default():
    from hapsal.config_models import Controller, HriObject, TwinHri

    cfg = _configs()["default"]
    seg = copy.deepcopy(cfg["segmentation"])
    del seg["hhi"]["smoothing_s"]
    with pytest.raises(ConfigError, match=r"^config: segmentation\.hhi: 'smoothing_s' is a "
                                          r"required property\. Fix: "):
        validate_section("segmentation", seg)
    with pytest.raises(ValidationError):
        SECTION_MODELS["segmentation"].model_validate(seg)
    hri = copy.deepcopy(cfg["twin_hri"])
    del hri["task_threshold_frac"], hri["object"]["damping_Ns_m"]
    del hri["controller"]["estimator_min_force_N"]
    filled = validate_section("twin_hri", hri)
    assert filled["task_threshold_frac"] == TwinHri.model_fields["task_threshold_frac"].default
    assert filled["object"]["damping_Ns_m"] == HriObject.model_fields["damping_Ns_m"].default
    assert (filled["controller"]["estimator_min_force_N"]
            == Controller.model_fields["estimator_min_force_N"].default == 0.0)
    assert filled == cfg["twin_hri"]



# ------------------------------------------------------------------------------------------
# Twin sensitivity analysis (issue 13): drawing the variants, building their twin config,
# and the summary across variants on hand-made tables.

def _shipped_section() -> dict:
    import yaml

    from hapsal.config import default_config_path

    path = default_config_path().parent / "sections" / "twin_sensitivity.yaml"
    return yaml.safe_load(path.read_text())


def test_shipped_section_matches_its_schema() -> None:
    import jsonschema
    import yaml

    from hapsal.config import default_config_path

    root = default_config_path().resolve().parents[1]
    cfg = _shipped_section()
    schema = yaml.safe_load(
        (root / "workflow/schemas/sections/twin_sensitivity.schema.yaml").read_text())
    jsonschema.validate(cfg, schema)
    for bad in ({"method": "grid"}, {"m": 0}, {"parameters": {"a.b": [1.0]}},
                {"unexpected_key": 1}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate({"twin_sensitivity": {**cfg["twin_sensitivity"], **bad}}, schema)
