"""Tests of ``hapsal.cli`` (src/hapsal/cli/__init__.py), by behaviour."""

from __future__ import annotations

from pathlib import Path

import pytest
from recorded_data import features_inputs, hapsal

# ------------------------------------------------------------------------------------------
# The `hapsal` command line on reviewers' own files.

# ----------------------------------------------------------------------------- logging
def test_log_level_sets_the_stage_report_and_not_the_outputs(tmp_path, capsys):
    from hapsal.cli import main

    torque, seg = features_inputs(tmp_path)
    outs = {}
    for level in ("INFO", "WARNING", "DEBUG"):
        out = tmp_path / level / "features.parquet"
        argv = ["features", "--params-json", '{"eps": 1e-9}', "--torque", str(torque),
                "--segments", str(seg), "--out", str(out)]
        main(argv if level == "INFO" else ["--log-level", level, *argv])  # INFO: default
        outs[level] = (out.read_bytes(), capsys.readouterr().err)
    info = outs["INFO"][1].splitlines()
    assert info == ["hapsal: info: features: 1 trial(s), 10 sample(s) read, 6 labelled "
                    "sample(s) kept; rows per class: CP=3, HT=3"]
    assert outs["WARNING"][1] == ""
    assert outs["INFO"][0] == outs["WARNING"][0] == outs["DEBUG"][0]  # same bytes


def test_log_level_rejects_unknown_levels():
    proc = hapsal("--log-level", "LOUD", "anova", "--help")
    assert proc.returncode == 2 and "invalid choice: 'LOUD'" in proc.stderr





# ------------------------------------------------------------------------------------------
# The package reads no checkout: its schemas are package data, and the workflow's schema
# folder links to them.

ROOT = Path(__file__).resolve().parents[2]


def test_schemas_are_package_data_and_the_workflow_links_to_them():
    import hapsal
    from hapsal.config import schema_dir, schema_file
    from hapsal.io.importspec import schema_path

    pkg = Path(hapsal.__file__).parent
    assert schema_dir() == pkg / "schemas"
    assert schema_file("twin_hhi") == pkg / "schemas/sections/twin_hhi.schema.yaml"
    assert schema_path() == pkg / "schemas/import.schema.yaml" and schema_path().is_file()
    # Snakemake's `validate` reads workflow/schemas: the same files
    assert (ROOT / "workflow/schemas").resolve() == (ROOT / "src/hapsal/schemas").resolve()


def test_pyproject_ships_every_schema_as_package_data():
    import fnmatch
    import tomllib

    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["hapsal"]
    files = [p.relative_to(ROOT / "src/hapsal").as_posix()
             for p in (ROOT / "src/hapsal/schemas").rglob("*.yaml")]
    assert files and all(any(fnmatch.fnmatch(f, g) for g in globs) for f in files)



# ------------------------------------------------------------------------------------------
# One rule for a trial's sidecar, in the command line and in the readers.

def test_sidecar_of_a_name_with_several_dots(tmp_path):
    """One rule for the trial sidecar: same folder and stem (all but the last suffix)."""
    from hapsal.cli import _sidecar_of
    from hapsal.io.readers import sidecar_path

    for name, side in (("a.b.parquet", "a.b.json"), ("T01.parquet", "T01.json"),
                       ("T01.csv", "T01.json"), ("x.y.z.mat", "x.y.z.json"),
                       ("T01.json", "T01.json")):
        assert _sidecar_of(tmp_path / name) == tmp_path / side
        assert sidecar_path(tmp_path / name) == tmp_path / side


def test_a_stage_reading_a_key_its_rule_did_not_pass_fails_naming_the_key(tmp_path, capsys):
    """--params-json is the whole of what the stage sees: no fallback to a default config."""
    from hapsal.cli import main

    torque, seg = features_inputs(tmp_path)
    with pytest.raises(SystemExit) as ex:
        main(["features", "--params-json", "{}", "--torque", str(torque), "--segments",
              str(seg), "--out", str(tmp_path / "f.parquet")])
    assert ex.value.code == 2
    assert capsys.readouterr().err.strip() == (
        "hapsal: error: --params-json: features.eps: not passed by the rule. Fix: add 'eps' "
        "to the rule's stage_params('features', ...) in workflow/rules/, or run the stage by "
        "hand with --config FILE (the whole config).")
    assert not (tmp_path / "f.parquet").exists()


def test_resources_line_reports_cpu_and_start_up_in_the_format_benchmarks_parse():
    import re

    from hapsal.cli import resources_line

    line = "hapsal: info: " + resources_line("segment", 0.5)
    m = re.search(r"segment: resources: ([\d.]+) CPU-s, 0.50 of them before the stage "
                  r"started; peak RSS ([\d.]+) MB", line)
    assert m is not None, line
    assert float(m[1]) > 0.0 and float(m[2]) > 1.0  # this test process: some CPU, > 1 MB


def test_building_the_parser_imports_no_scientific_stack_beyond_numpy():
    # every job builds the whole parser before its stage starts (docs/speed.md, start-up):
    # a help text or default taken from a module that imports pandas costs every job
    import subprocess
    import sys

    heavy = ("pandas", "pyarrow", "sklearn", "scipy", "matplotlib", "statsmodels",
             "pingouin", "pydantic", "numba", "onnxruntime")
    code = ("import sys; from hapsal.cli import build_parser; build_parser(); "
            f"print(','.join(m for m in {heavy!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "", f"building the parser imported {out}"
