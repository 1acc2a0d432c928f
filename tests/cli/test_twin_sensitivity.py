"""Tests of ``hapsal.cli.twin_sensitivity`` (src/hapsal/cli/twin_sensitivity.py), by
behaviour."""

from __future__ import annotations

import pytest

from hapsal.config import load_workflow_config

# ------------------------------------------------------------------------------------------
# Twin sensitivity analysis: a bad parameter range stops the design command with one line
# and nothing written.

def test_design_cli_fails_on_a_bad_range_and_writes_nothing(tmp_path, capsys) -> None:
    import json

    from hapsal.cli import main

    twin = load_workflow_config()["twin_hhi"]
    sens = {"parameters": {"agents.subject.follow_stiffness_factor": [0.2, 1.5]}, "m": 4,
            "seed": 1, "method": "lhs"}
    out = tmp_path / "design.csv"
    with pytest.raises(SystemExit) as ex:
        main(["twin-sensitivity-design", "--params-json", json.dumps(sens), "--twin-json",
              json.dumps(twin), "--out", str(out)])
    assert ex.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "range [0.2, 1.5] at its high end 1.5" in err and "\n" not in err
    assert not out.exists()


# ------------------------------------------------------------------------------------------
# How a variant's trials ended: a sidecar that cannot be read stops with its path.

def test_variant_sidecar_that_is_not_json_is_named_with_its_fix(tmp_path, capsys) -> None:
    from hapsal.cli import CliError
    from hapsal.cli.twin_sensitivity import _read_sidecars

    good, bad = tmp_path / "T01.json", tmp_path / "T02.json"
    good.write_text('{"twin": {"ended": "script"}}')
    bad.write_text("{not json")
    assert _read_sidecars([str(good)]) == {str(good): {"twin": {"ended": "script"}}}
    with pytest.raises(CliError) as ex:
        _read_sidecars([str(good), str(bad)])
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"hapsal: error: {bad}: cannot read the trial sidecar (")
    assert "Fix: re-simulate" in err and err.count("\n") == 1
