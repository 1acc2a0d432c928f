"""``results/at_a_glance.md``: the README's "results at a glance" block, rendered from the
files a run writes, and the check that the README's copy still matches a run.

No result number in the README is typed by hand (issue 25): the default run renders this
block (rule ``at_a_glance``, ``workflow/rules/report.smk``), the README holds a copy between
:data:`BEGIN` and :data:`END`, and ``hapsal report check-readme`` fails on any difference.

Inputs are named by role (:data:`INPUTS`), as for :mod:`hapsal.report.comparison`; the
numbers are those of ``results/paper_comparison.md`` (same tables, same formulas: the
reductions of Section 3.2.2.1.1 and the statement verdicts come from that module, same
two decimals). Rows whose roles are not given are left out (e.g. Chapter 3 switched off).

The last line names the run: the commit the tables were made with (``code_version`` of the
``provenance`` role, a ``.prov.json`` sidecar) and the sha256 of
``results/provenance/config_used.yaml`` (the whole config the run used, as sorted YAML, so
comments in the config files do not change it). :func:`compare_block` ignores the commit by
default: the README's copy is committed after the run it came from, so a fresh clone of that
README's commit names a later commit than the copy does while every number is the same.
"""

from __future__ import annotations

import difflib
import json
import re
from collections.abc import Mapping
from pathlib import Path

import pandas as pd
import yaml

from hapsal.report import comparison, comparison_inputs
from hapsal.report.provenance import sha256_file

BEGIN = "<!-- glance:begin -->"
END = "<!-- glance:end -->"

#: Role -> what the file is. The places are the caller's: the rule passes its declared
#: inputs (the workflow's layout: ``workflow/glance_inputs.yaml``).
INPUTS = comparison_inputs.GLANCE_INPUTS  # role -> what the file is
#: Roles each row needs (a row is rendered when all of them are given).
REQUIRED = ("reference", "config_used", "provenance")

_PROV_RE = re.compile(r"^(Run: commit )`([^`]*)`(.*)$")


def _check(inputs: Mapping[str, str | Path]) -> dict[str, Path]:
    out = {}
    for role, path in inputs.items():
        if role not in INPUTS:
            raise ValueError(f"at-a-glance: --input {role}=...: unknown role. Fix: use one of "
                             f"{', '.join(INPUTS)}.")
        if not Path(path).is_file():
            raise ValueError(f"{path}: at-a-glance input {role}: file not found. Fix: give an "
                             "existing file (a finished run's results/) or leave the role out.")
        out[role] = Path(path)
    for role in REQUIRED:
        if role not in out:
            raise ValueError(f"at-a-glance: input {role} ({INPUTS[role]}) is needed. Fix: "
                             f"pass --input {role}=PATH (workflow/glance_inputs.yaml).")
    return out


def _f(x: float, nd: int = 2) -> str:
    """One number as the block prints it: two decimals, as ``results/paper_comparison.md``
    prints them (so the two files show the same digits); the minus sign is U+2212."""
    s = f"{x:.{nd}f}"
    return s.replace("-", "−")


def _kappa(path: Path) -> str:
    return _f(float(pd.read_csv(path)["kappa"].iloc[0]), 3)


def render_glance(inputs: Mapping[str, str | Path]) -> str:
    """The block's Markdown (without the markers) from the files ``inputs`` (role -> path,
    roles of :data:`INPUTS`); nothing else is read, so the same files give the same bytes.

    Rows: Chapter 2 trial-split accuracies of the six feature sets (Section 2.5.1, RF) and WPB
    leave-one-subject-out (2.5.2, mean ± SD over folds); the automatic segmentation's Cohen's
    kappa against the twins' ground truth (2.1.5, 3.2.1.3; ours only); the pHRI forest
    (3.2.1.3) with its bootstrap CI; the F_H_AVE and P_AVE reductions of C3 against C1 and C2
    (3.2.2.1.1: 100·(B − A)/B over all validation trials of a condition); how many of the
    section's 30 significance statements hold at ``statistics.alpha`` of the run's config.
    """
    inp = _check(inputs)
    ref = yaml.safe_load(inp["reference"].read_text())
    cfg = yaml.safe_load(inp["config_used"].read_text())
    alpha = float(cfg["statistics"]["alpha"])
    rows: list[tuple[str, str, str]] = []
    if {"classification_hhi", "loso_hhi"} <= inp.keys():
        cls = pd.read_csv(inp["classification_hhi"]).set_index("run")
        sets = list(ref["hhi"]["trial_split"])
        rows.append((f"Ch. 2 trial-split accuracy, RF (%): {' / '.join(sets)}",
                     " / ".join(_f(ref["hhi"]["trial_split"][s]["accuracy"]) for s in sets),
                     " / ".join(_f(cls.loc[f"{s}_rf", "accuracy_pct"]) for s in sets)))
        lm = pd.read_csv(inp["loso_hhi"]).set_index("run").loc["L1O_mean"]
        rows.append(("Ch. 2 WPB leave-one-subject-out (%, mean ± SD over folds)",
                     _f(ref["hhi"]["loso_WPB"]["accuracy"]),
                     f"{_f(lm['accuracy_pct'])} ± {_f(lm['accuracy_pct_sd'])}"))
    if "segmentation_agreement_hhi" in inp:
        rows.append(("Ch. 2 segmentation vs twin ground truth (Cohen's κ)", "—",
                     _kappa(inp["segmentation_agreement_hhi"])))
    if {"metrics_hri", "ci_hri"} <= inp.keys():
        m = json.loads(inp["metrics_hri"].read_text())
        ci = pd.read_csv(inp["ci_hri"]).set_index("run")
        r = ci.loc["WPB_rf"]
        level = f"{100 * float(r['level']):g}%" if "level" in ci.columns else "95%"
        rows.append((f"Ch. 3 WH/CD/CP forest accuracy (%) [{level} CI]",
                     _f(ref["hri"]["training_WPB"]["accuracy"]),
                     f"{_f(100 * m['accuracy'])} [{_f(100 * r['accuracy_low'])}, "
                     f"{_f(100 * r['accuracy_high'])}]"))
    if "segmentation_agreement_hri" in inp:
        rows.append(("Ch. 3 segmentation vs twin ground truth (Cohen's κ)", "—",
                     _kappa(inp["segmentation_agreement_hri"])))
    if "task_metrics_hri" in inp:
        means = pd.read_csv(inp["task_metrics_hri"]).groupby("condition")[
            ["F_H_AVE", "P_AVE"]].mean()
        for metric, paper in ref["hri"]["reductions_pct"].items():
            ours = [_f(comparison._reduction(means, metric, "C3", b))
                    if {"C3", b} <= set(means.index) else "—" for b in ("C1", "C2")]
            rows.append((f"Ch. 3 {metric} (xy) reduction of C3 vs C1 / C2 (%)",
                         f"{_f(paper['C3_vs_C1'])} / {_f(paper['C3_vs_C2'])}",
                         " / ".join(ours)))
    if "tukey_hri" in inp:
        tukey = pd.read_csv(inp["tukey_hri"])
        n_hold = 0
        for metric, sc, a, b, rel in comparison.HRI_STATEMENTS:
            res = comparison._pair(tukey, metric, sc, a, b)
            n_hold += res is not None and comparison.statement_holds(*res, rel, alpha)
        n = len(comparison.HRI_STATEMENTS)
        rows.append((f"Ch. 3 significance statements of 3.2.2.1.1 that hold (p < {alpha:g})",
                     f"{n} of {n}", f"{n_hold} of {n}"))
    prov = json.loads(inp["provenance"].read_text())
    commit = prov.get("code_version", {}).get("git_describe", "unknown")
    lines = ["| result | paper | ours (digital twins) |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    lines += ["", f"Run: commit `{commit}`, config sha256 `{sha256_file(inp['config_used'])}` "
              "(`results/provenance/config_used.yaml`). Rendered by `hapsal report glance` "
              "into `results/at_a_glance.md`; every table behind it is in "
              "`results/paper_comparison.md` and `results/tables/`."]
    return "\n".join(lines) + "\n"


def readme_block(readme_text: str, readme: str | Path = "README.md") -> str:
    """The text between :data:`BEGIN` and :data:`END` of a README (the marker lines
    excluded); a README without exactly one pair is a one-line error."""
    if readme_text.count(BEGIN) != 1 or readme_text.count(END) != 1:
        raise ValueError(f"{readme}: needs exactly one '{BEGIN}' line and one '{END}' line "
                         "around the results block. Fix: add the two markers, then run "
                         "`hapsal report check-readme --write`.")
    _head, sep, rest = readme_text.partition(BEGIN + "\n")
    if not sep:
        raise ValueError(f"{readme}: '{BEGIN}' must be a line of its own. Fix: put it on its "
                         "own line.")
    block, sep, _tail = rest.partition(END)
    if not sep or (block and not block.endswith("\n")):
        raise ValueError(f"{readme}: '{END}' must follow '{BEGIN}' on a line of its own. "
                         "Fix: move it below the block.")
    return block


def _masked(text: str) -> list[str]:
    """Lines with the commit of the provenance line replaced (:func:`compare_block`)."""
    return [_PROV_RE.sub(r"\1`<commit>`\3", line) for line in text.splitlines()]


def compare_block(readme_block_text: str, glance_text: str, *,
                  strict_commit: bool = False) -> list[str]:
    """Unified diff (list of lines, empty when equal) of the README's copy against the
    rendered block. The commit named in the ``Run:`` line is compared only with
    ``strict_commit`` (see the module docstring); the config sha256 always is."""
    a, b = readme_block_text, glance_text
    la, lb = (a.splitlines(), b.splitlines()) if strict_commit else (_masked(a), _masked(b))
    if la == lb:
        return []
    return list(difflib.unified_diff(a.splitlines(), b.splitlines(), "README.md (copy)",
                                     "results/at_a_glance.md", lineterm=""))


def replace_block(readme_text: str, glance_text: str, readme: str | Path = "README.md") -> str:
    """The README with its block replaced by ``glance_text``."""
    old = readme_block(readme_text, readme)
    start = readme_text.index(BEGIN) + len(BEGIN) + 1
    return readme_text[:start] + glance_text + readme_text[start + len(old):]
