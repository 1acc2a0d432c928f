"""``hapsal <stage> --config FILE`` deep-merges FILE over the defaults like ``--configfile``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from recorded_data import hapsal, trial_frame, write_trial
from workflow_copy import copy_repo

from hapsal.config import cli_config, load_workflow_config, merge_config

ROOT = Path(__file__).resolve().parents[1]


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


def test_partial_config_keeps_the_default_units(tmp_path):
    """The issue's case: a file holding only io.column_map used to drop io.units."""
    df = trial_frame().rename(columns={"E_Fx": "force_x_exp"})
    raw = write_trial(tmp_path / "rec", df, units={})  # the sidecar declares no units
    partial = tmp_path / "my.yaml"
    partial.write_text("io:\n  column_map:\n    hhi: {E_Fx: force_x_exp}\n")
    out = tmp_path / "out/T01.parquet"
    proc = hapsal("torque", "--study", "hhi", "--config", str(partial), "--inputs", str(raw),
                  "--outputs", str(out), cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    np.testing.assert_allclose(pd.read_parquet(out)["F_E_x"].abs().max(),
                               df["force_x_exp"].abs().max())
    cfg = cli_config([partial])
    defaults = load_workflow_config(ROOT / "config/config.yaml")
    assert cfg["io"]["units"] == defaults["io"]["units"]
    assert cfg["io"]["column_map"] == {"hhi": {"E_Fx": "force_x_exp"}, "hri": {}}
    assert cli_config(["config/config.yaml"]) == defaults  # the default file changes nothing


@pytest.mark.slow
def test_cli_config_equals_the_config_snakemake_runs_with(tmp_path):
    work = copy_repo(tmp_path)
    partial = work / "partial.yaml"
    partial.write_text(yaml.safe_dump({
        "io": {"column_map": {"hhi": {"E_Fx": "fx"}}, "checks": {"saturation": {"policy":
                                                                                  "error"}}},
        "classification": {"models": {"rf": {"n_estimators": 7}}, "hhi": {"rate_hz": None}},
        "figures": {"forward_marks": [1]},
    }))
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "--configfile",
         "config/test/config.yaml", "partial.yaml", "--", "results/provenance/config_used.yaml"],
        cwd=work, capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    snakemake_cfg = yaml.safe_load((work / "results/provenance/config_used.yaml").read_text())
    ours = load_workflow_config(work / "config/config.yaml",
                                (work / "config/test/config.yaml", partial))
    assert ours == snakemake_cfg
    assert ours["io"]["units"]["hhi"]["E_Fx"] == "N" and ours["io"]["column_map"]["hri"] == {}
