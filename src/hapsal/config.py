"""Load the workflow configuration outside Snakemake (CLI, benchmarks, notebooks).

Mirrors the Snakefile: ``config/config.yaml`` holds the core keys and each stage's
parameters live in ``config/sections/<section>.yaml`` beside it; later files win.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

#: Stage sections, in the order the Snakefile loads them.
SECTIONS = ("io", "twin_hhi", "segmentation", "classification", "twin_hri", "statistics")


def _update(base: dict, new: dict) -> dict:
    """Recursive dict update (Snakemake's config merge semantics: lists are replaced)."""
    for k, v in new.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _update(base[k], v)
        else:
            base[k] = v
    return base


def load_workflow_config(path: str | Path = "config/config.yaml",
                         overrides: tuple[str | Path, ...] = ()) -> dict:
    """The merged config: main file, its sections, then any override files."""
    path = Path(path)
    with open(path) as fh:
        cfg = yaml.safe_load(fh) or {}
    for name in SECTIONS:
        part = path.parent / "sections" / f"{name}.yaml"
        if part.exists():
            with open(part) as fh:
                _update(cfg, yaml.safe_load(fh) or {})
    for extra in overrides:
        with open(extra) as fh:
            _update(cfg, yaml.safe_load(fh) or {})
    return cfg


def config_value(cfg: dict, dotted: str, section: str) -> Any:
    """``cfg[a][b]...`` for ``dotted = "a.b..."``; a missing key names itself and the fix."""
    node: Any = cfg
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            raise ValueError(
                f"config/sections/{section}.yaml: missing key {section}.{dotted}. "
                f"Fix: add it (see the shipped config/sections/{section}.yaml)."
            )
        node = node[key]
    return node
