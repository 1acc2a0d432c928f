"""Provenance sidecars and the results manifest.

Every table the pipeline writes gets ``<table>.prov.json`` with the config it depends on,
the sha256 of its inputs, the code version and the package versions. Nothing time- or
host-dependent goes in, so two runs of the same config give the same bytes.
"""

from __future__ import annotations

import hashlib
import subprocess
from collections.abc import Iterable, Mapping
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import Any

from hapsal.io.atomic import write_json

# Packages whose versions can change numbers in the results.
TRACKED_PACKAGES = (
    "numpy", "pandas", "scipy", "pyarrow", "scikit-learn", "statsmodels", "pingouin",
    "matplotlib", "onnxruntime", "skl2onnx", "snakemake",
)


def sha256_file(path: str | Path, chunk: int = 1 << 20) -> str:
    """Hex sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            h.update(block)
    return h.hexdigest()


@cache
def code_version(root: str | Path = ".") -> dict[str, object]:
    """``git describe --always --dirty`` of the workflow directory ``root`` (the current
    directory: the checkout a rule runs in), ``unknown`` outside a git work tree. The
    package never looks for a checkout of its own; its version is in
    :func:`package_versions`."""
    try:
        out = subprocess.run(
            ["git", "describe", "--always", "--dirty", "--abbrev=12"],
            cwd=root, capture_output=True, text=True, check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return {"git_describe": "unknown", "dirty": None}
    return {"git_describe": out, "dirty": out.endswith("-dirty")}


@cache
def package_versions() -> dict[str, str]:
    """Installed versions of the packages that shape the numbers."""
    versions = {}
    for name in TRACKED_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    from hapsal import __version__

    versions["hapsal"] = __version__
    return versions


def provenance_record(
    inputs: Iterable[str | Path], params: Mapping | Any = None, stage: str = ""
) -> dict:
    """Build the provenance record of one output (pure apart from reading the inputs).

    ``params``: the config the output depends on, written as it is: a mapping, or a typed
    config part (:mod:`hapsal.config_models`), written as the mapping it was built from
    (``as_dict()``, the config's own keys, values and order)."""
    if hasattr(params, "as_dict"):
        params = params.as_dict()
    return {
        "stage": stage,
        "config": params or {},
        "inputs": {str(p): sha256_file(p) for p in sorted(map(str, inputs))},
        "code_version": code_version(),
        "packages": package_versions(),
    }


def write_provenance(
    output: str | Path, inputs: Iterable[str | Path], params: Mapping | Any = None,
    stage: str = "", extra: Mapping | None = None,
) -> Path:
    """Write ``<output>.prov.json`` next to ``output`` (atomic); ``extra``: more fields of
    the record (e.g. the segmentation's per-trial diagnostics); ``params`` as in
    :func:`provenance_record`."""
    path = Path(str(output) + ".prov.json")
    write_json({**provenance_record(inputs, params, stage), **(extra or {})}, path)
    return path


def manifest_rows(paths: Iterable[str | Path], rule_of: Mapping[str, str]) -> list[dict]:
    """Rows of ``results/MANIFEST.tsv``: path, sha256, bytes and the rule that made it."""
    rows = []
    for p in sorted(map(str, paths)):
        rows.append(
            {
                "path": p,
                "sha256": sha256_file(p),
                "bytes": Path(p).stat().st_size,
                "rule": rule_of.get(p, "unknown"),
            }
        )
    return rows
