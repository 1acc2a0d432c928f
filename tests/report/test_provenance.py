"""Tests of ``hapsal.report.provenance`` (src/hapsal/report/provenance.py), by behaviour."""

from __future__ import annotations

import json

from hapsal.config_models import typed
from hapsal.report.provenance import provenance_record, write_provenance


def test_a_typed_config_part_is_recorded_as_the_mapping_it_was_built_from(tmp_path):
    """A stage's typed section goes into ``config`` as the config gave it (its keys only,
    values in their types): the same bytes as the mapping itself, none of the model's
    unset fields."""
    section = {"models": {"rf": {"n_jobs": 2, "max_train_samples": 10}}, "seed": 4}
    model = typed("classification", section)
    (tmp_path / "in.txt").write_text("x")
    inputs = [tmp_path / "in.txt"]
    assert provenance_record(inputs, model, "s")["config"] == section
    assert provenance_record(inputs, model.models.rf, "s")["config"] == {
        "n_jobs": 2, "max_train_samples": 10}
    a = write_provenance(tmp_path / "a.csv", inputs, model, "s")
    b = write_provenance(tmp_path / "b.csv", inputs, section, "s")
    assert a.read_bytes() == b.read_bytes()
    assert json.loads(a.read_text())["config"]["seed"] == 4
