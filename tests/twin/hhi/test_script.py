"""Tests of ``hapsal.twin.hhi.script`` (src/hapsal/twin/hhi/script.py), by behaviour."""

from __future__ import annotations

import copy
from pathlib import Path

import jsonschema
import pytest
import yaml

from hapsal.config import ConfigError, validate_section
from hapsal.twin import hhi

# ------------------------------------------------------------------------------------------
# Tests of the pHHI digital twin (Chapter 2, Sections 2.1.1-2.1.5, Table 2.1).

ROOT = Path(__file__).resolve().parents[3]


def _one_line_error(cfg, key: str, edit) -> str:
    """The validator's error for ``cfg`` (the typed section; its mapping) changed by
    ``edit``: one line naming ``key`` (``twin_hhi.<key>``) with a fix."""
    bad = copy.deepcopy(cfg.as_dict())
    edit(bad)
    with pytest.raises(ConfigError) as err:
        validate_section("twin_hhi", bad, what="twin_hhi section")
    msg = str(err.value)
    assert "\n" not in msg and f"twin_hhi.{key}" in msg and "Fix:" in msg, msg
    return msg


def test_expected_behaviours_table_2_1():
    assert hhi.expected_behaviours("Sc4") == ["CR", "HT", "CT"]
    assert hhi.expected_behaviours("Sc1") == ["HR", "CT"]
    assert hhi.expected_behaviours("Sc5") == ["HR", "HT", "HT", "HR"]
    with pytest.raises(ValueError, match="Sc9"):
        hhi.expected_behaviours("Sc9")


def test_config_matches_schema(cfg):
    schema = yaml.safe_load(open(ROOT / "workflow/schemas/sections/twin_hhi.schema.yaml"))
    jsonschema.validate({"twin_hhi": cfg.as_dict()}, schema)
    bad = copy.deepcopy(cfg.as_dict())
    bad["sample_rate_hz"] = -5
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"twin_hhi": bad}, schema)


@pytest.mark.parametrize(("key", "edit"), [
    # checks the twin did in code before (``_num``/``_vec``/``_draw_spec``/token parser);
    # now the schema's, so they fail in the validator before any simulation
    ("scenarios.Test.experimenter", lambda c: c["scenarios"].update(
        Test={**c["scenarios"]["Sc1"], "experimenter": ["U", "T_q+:d_red_m", "D"]})),
    ("scenarios.Sc1.experimenter", lambda c: c["scenarios"]["Sc1"].update(
        experimenter=["U", "R_x+", "-"])),  # no put-down D
    ("task.subject_script", lambda c: c["task"].update(subject_script=["U", "R_y+", "D"])),
    ("table", lambda c: c["table"].pop("stiffness_n_per_m")),
    ("sample_rate_hz", lambda c: c.update(sample_rate_hz=50)),
    ("physics_substeps", lambda c: c.update(physics_substeps=0)),
    ("max_duration_s", lambda c: c.update(max_duration_s=0.5)),
    ("object.size_m", lambda c: c["object"].update(size_m=[0.1, 0.0, 0.3])),
    ("object.grip_m.E", lambda c: c["object"]["grip_m"].update(E=[0.0, 0.2])),
    ("object.sensor_outboard_fraction", lambda c: c["object"].update(
        sensor_outboard_fraction=1.2)),
    ("sensors.S.rotation_sensor_to_object", lambda c: c["sensors"]["S"].update(
        rotation_sensor_to_object=[[1, 0, 0], [0, 1, 0]])),
    ("beeps_s", lambda c: c.update(beeps_s=[0.0])),
    ("agents.max_force_n", lambda c: c["agents"].update(max_force_n="forty")),
    ("agents.max_force_n", lambda c: c["agents"].update(max_force_n=True)),
    ("agents.quiet_filter_s", lambda c: c["agents"].update(quiet_filter_s=0.0)),
    ("agents.tremor_cutoff_hz", lambda c: c["agents"].update(tremor_cutoff_hz=0.0)),
    ("task.lift_height_m", lambda c: c["task"].update(lift_height_m=float("nan"))),
    ("camera.rate_hz", lambda c: c["camera"].update(rate_hz=0)),
    ("dyad.amplitude_cv", lambda c: c["dyad"].update(amplitude_cv=0.5)),
    ("dyad.subject.yield_time_s.sd", lambda c: c["dyad"]["subject"]["yield_time_s"].update(
        sd=-0.1)),
    ("dyad.subject", lambda c: c["dyad"]["subject"].pop("yield_time_s")),
    ("dyad.experimenter.reaction_time_s", lambda c: c["dyad"]["experimenter"][
        "reaction_time_s"].pop("max")),
    ("internal_force.time_constant_s", lambda c: c["internal_force"].update(
        time_constant_s=0.0)),
    ("conflict.draw_per", lambda c: c["conflict"].update(draw_per="week")),
    ("conflict.resolution_probabilities", lambda c: c["conflict"].update(
        resolution_probabilities={"subject_yields": 1.0})),
    ("conflict.resolution_probabilities.compromise", lambda c: c["conflict"][
        "resolution_probabilities"].update(compromise=-0.5)),
    ("conflict.compromise_fraction", lambda c: c["conflict"].update(compromise_fraction=1.5)),
    ("conflict.hold_decay_time_s", lambda c: c["conflict"].update(hold_decay_time_s=0.0)),
    ("truth.decimation_s", lambda c: c["truth"].update(decimation_s=0.0)),
])
def test_invalid_values_fail_in_the_validator(cfg, key, edit):
    _one_line_error(cfg, key, edit)
