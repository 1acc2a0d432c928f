"""``results/MANIFEST.tsv``: every result file with its sha256, size and the rule that
declares it, named from the workflow's own declared outputs (not Snakemake's metadata)."""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path

#: Files whose bytes legitimately differ between runs (timings, logs) stay out of the
#: manifest so that two runs of one config give the same MANIFEST.tsv.
# sensitivity/: the twin_sensitivity target (not in `all`) writes there; listing it would
# make the default run's manifest depend on whether that analysis ran first.
MANIFEST_EXCLUDE = ("logs/", "benchmarks/", "sensitivity/", "report.html", "MANIFEST.tsv")
#: tracked in the repository (not made by a rule)
REPOSITORY_FILES = ("README.md",)
#: the empty file Snakemake keeps in each ``directory()`` output as its mtime (bookkeeping)
SNAKEMAKE_TIMESTAMP = ".snakemake_timestamp"
#: rule column of a file no rule declares
UNDECLARED = "undeclared"


def result_files(results: str | Path) -> list[str]:
    """Every file under ``results`` that the manifest lists (sorted paths)."""
    root = Path(results)
    return sorted(
        str(p) for p in root.rglob("*")
        if p.is_file() and not any(x in str(p.relative_to(root)) for x in MANIFEST_EXCLUDE)
        and not p.name.endswith(".tmp") and p.name != SNAKEMAKE_TIMESTAMP
    )


def declared_rule_of(files: Iterable[str], patterns: Sequence[Sequence[str]],
                     results: str | Path = "results") -> dict[str, str]:
    """Rule of each file: the first ``[regex, rule]`` of ``patterns`` (the workflow's
    declared outputs) that matches it in full; ``"repository"`` for the repository's own
    files under ``results``; ``"undeclared"`` otherwise (a file no rule declares)."""
    compiled = [(re.compile(rx), rule) for rx, rule in patterns]
    repo = {str(Path(results) / name) for name in REPOSITORY_FILES}
    out = {}
    for f in files:
        if f in repo:
            out[f] = "repository"
            continue
        out[f] = next((rule for rx, rule in compiled if rx.fullmatch(f)), UNDECLARED)
    return out
