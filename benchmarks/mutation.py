"""Mutation testing of the science modules with mutmut (issue 14, point 6).

Not part of the default test run: it takes minutes per module. For each module it builds a
scratch copy of ``src/`` and ``tests/`` with only that module's test files (so the
repository's ``pyproject.toml`` stays untouched), writes a ``[tool.mutmut]`` block there that
mutates only that module, runs ``mutmut run`` and counts the outcome of every mutant.
Argument parsing (``src/hapsal/*/cli.py``, e.g. ``classification/cli.py``) is not mutated: it
is tested end to end and is being moved into the ``cli/`` package (issue 14, point 1).
``--resume`` keeps a module's previous results and re-tests only the mutants that newly
added or changed test files touch.

Tests that start a subprocess (``python -m hapsal.cli ...``) must import the *mutated* tree
too: mutmut puts ``mutants/src`` on ``sys.path`` of its own process only, and a child
Python would otherwise import the editable install (``/work/main/src``) or a ``PYTHONPATH``
copy, so a mutant would not be active in it. The scratch copy therefore gets a root
``conftest.py`` (:data:`CONFTEST`, copied into ``mutants/`` with the rest) that sets
``PYTHONPATH`` of the test session to ``mutants/src`` first, dropping any other folder
holding a ``hapsal`` package; the children inherit it, and ``MUTANT_UNDER_TEST`` with it.
(It is set from inside the session, not given to ``mutmut`` itself: a ``PYTHONPATH``
entry that does not exist yet when mutmut starts is cached by Python's import system as
"no finder", and mutmut's own process would then import the unmutated tree.) mutmut's
coverage ("which tests reach which function") is recorded in its own process only, so a
test counts for a mutant only if it also reaches the function in-process; its subprocesses
then run the mutant too.
Test files keep their sub-folder (``tests/<package>/test_<module>.py``), and the scratch
``pyproject.toml`` uses the repository's pytest settings (importlib mode, ``tests/`` on the
path for the shared fixtures).

    .venv/bin/python benchmarks/mutation.py --install          # only install mutmut (hashes)
    .venv/bin/python benchmarks/mutation.py                    # all modules
    .venv/bin/python benchmarks/mutation.py torque statistics  # some modules
    .venv/bin/python benchmarks/mutation.py hri.control hri.metrics hri.online  # hri in parts

``PARTS`` splits a large package into runs that each fit the time there is; ``DESELECT``
leaves slow tests out of one module's runs when a faster test covers the same code.

Output: a table (module, mutants, killed, survived, ..., score, score_excl, cpu_s) printed and
written to ``--out`` (default ``benchmarks/mutation_scores.tsv``; a module's new row
replaces its old one, other modules' rows stay, see :func:`write_rows`), and one file per module
``<workdir>/<module>.survivors.txt`` naming each surviving mutant with its diff. ``score`` =
(killed + timeout) / (mutants - skipped - not checked), as mutmut's own badge computes it
(mutants without any covering test, ``no_tests``, count as not killed). ``score_excl`` is
the same score with the documented equivalent survivors (``equivalent``: listed with their
mutated line and the reason in ``benchmarks/mutation_equivalents.tsv``, and still showing
that line) left out of the denominator. ``cpu_s`` is
the user+system CPU time of the mutmut process tree (children included).

The tool and the packages it needs beyond ``environment.lock`` are pinned with hashes in
``benchmarks/requirements-mutation.lock``; ``--install`` installs exactly those
(``pip install --no-deps --require-hashes``) and then runs ``pip check``.
"""

from __future__ import annotations

import argparse
import re
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "benchmarks" / "requirements-mutation.lock"
# Surviving mutants judged equivalent (module, mutant, mutated line, reason); see _equivalents.
EQUIVALENTS = ROOT / "benchmarks" / "mutation_equivalents.tsv"

# Module -> test files that exercise it (kept small so a module fits on 2 shared cores).
MODULES: dict[str, list[str]] = {
    "torque": [
        "tests/torque/test_summation.py",
    ],
    "features": [
        "tests/features/test_metrics.py",
        "tests/features/test_sets.py",
        "tests/features/test_init.py",
        "tests/features/test_table.py",
        "tests/features/test_imported.py",
    ],
    "statistics": [
        "tests/statistics/test_anova.py",
        "tests/statistics/test_task_performance.py",
    ],
    "classification": [
        "tests/classification/test_evaluation.py",
        "tests/classification/test_models.py",
        "tests/classification/test_selection.py",
        "tests/classification/test_repeated.py",
        "tests/classification/test_splits.py",
        "tests/classification/test_claims.py",
        "tests/classification/test_init.py",
        "tests/classification/test_stage.py",
        "tests/classification/test_robustness.py",
        # in-process `hapsal compare` (main([...])): reaches classification.evaluation
        "tests/cli/test_classification.py",
    ],
    "hri": [
        "tests/hri/test_admittance.py",
        "tests/hri/test_apf.py",
        "tests/hri/test_online.py",
        "tests/hri/test_target.py",
        "tests/hri/test_task_metrics.py",
        "tests/hri/test_voting.py",
        "tests/hri/test_controller.py",
        "tests/hri/test_online_quality.py",
        "tests/hri/test_cohorts.py",
        "tests/hri/test_handover_sensitivity.py",
        "tests/hri/test_deviations.py",
        # in-process `hapsal online-quality` / `cohort-redraws` (main([...]))
        "tests/cli/test_hri_validation.py",
    ],
    "segmentation": [
        "tests/segmentation/test_agreement.py",
        "tests/segmentation/test_auto.py",
        "tests/segmentation/test_hri_events.py",
        "tests/segmentation/test_stage.py",
        "tests/segmentation/test_sequences.py",
        "tests/segmentation/test_readings.py",
        # in-process `hapsal segment` (main([...])): reaches segmentation.stage
        "tests/cli/test_segmentation.py",
    ],
    # the raw-data I/O layer; test_readers.py and test_importspec.py reach validate,
    # plausibility and orientation in-process through load_trial
    "io": [
        "tests/io/test_validate.py",
        "tests/io/test_plausibility.py",
        "tests/io/test_orientation.py",
        "tests/io/test_readers.py",
        "tests/io/test_importspec.py",
        "tests/io/test_atomic.py",
        "tests/io/test_schema.py",
        "tests/io/test_feature_tables.py",
    ],
}

# Slow end-to-end tests left out of a module's mutation run (each would run for every
# mutant it covers): the figure test draws and hashes two figures (~11 s) and checks the
# figures module; the two segmentation tests run the CLI in a subprocess / simulate a dyad
# with the twin (~24 s each); the decimate test runs the CLI in a subprocess (~6 s). The
# functions they reach have unit tests in the same files.
DESELECT: dict[str, list[str]] = {
    "classification": [
        "tests/figures/test_chapter2.py::test_robustness_figures_are_written_and_reproducible",
        "tests/cli/test_features.py::test_dataset_reads_each_trials_rate_from_its_feature_table",
        # the CLI run (~10 s) checks the same training-only ranking as the in-process test
        "tests/classification/test_stage.py::test_cli_train_eval_writes_the_training_only_ranking",
        # these recompile the library function from inspect.getsource (a planted leak); under
        # mutmut that source is the trampoline, which does not compile on its own
        "tests/classification/test_models.py::test_trial_split_is_disjoint_by_trial_and_complete",
        "tests/classification/test_models.py::test_trial_ids_split_guard",
        "tests/classification/test_models.py::test_loso_split_guard",
        "tests/classification/test_repeated.py::test_repeated_splits_guard",
    ],
    "segmentation": [
        "tests/segmentation/test_hri_events.py::test_cli_segments_with_events_and_rejects_a_bad_sidecar",
        "tests/segmentation/test_agreement.py::test_twin_ct_recalled_with_the_dyads_squeeze",
    ],
}

# Parts of a package mutated in separate runs, so that each run fits the time there is on 2
# shared cores (hri has ~1900 mutants): name -> (package, files). Each part uses its
# package's test files and deselections; ``hri`` itself still runs the whole package.
PARTS: dict[str, tuple[str, list[str]]] = {
    "hri.control": ("hri", ["admittance.py", "apf.py", "target.py", "voting.py",
                            "controller.py"]),
    "hri.metrics": ("hri", ["task_metrics.py", "online_quality.py"]),
    "hri.online": ("hri", ["online.py"]),
    # the study-level drivers (cohort re-draws, hand-over sensitivity, deviations): twin runs
    "hri.studies": ("hri", ["cohorts.py", "deviations.py", "handover_sensitivity.py"]),
    # the recorded-data import checks (strict validation, plausibility, orientation formats)
    "io.checks": ("io", ["validate.py", "plausibility.py", "orientation.py"]),
}
MODULES.update({name: MODULES[pkg] for name, (pkg, _) in PARTS.items()})

# Tests left out of a module's mutation run only (they stay in the default suite), because a
# faster test in the module's list covers the same code: the 100-tree forest of
# test_hri_control.py costs ~10 s per mutant of hri/online.py (ONNX conversion), the 8-tree
# forest of test_hri_mutation_kills.py ~1 s. See mutation_scores.md.
DESELECT["hri"] = [
    "tests/hri/test_online.py::test_numpy_forest_equals_sklearn_exactly",
    "tests/hri/test_online.py::test_fast_forest_equals_sklearn",
    "tests/hri/test_online.py::test_online_classifier_from_bundle",
]

DESELECT.update({name: DESELECT[pkg] for name, (pkg, _) in PARTS.items() if pkg in DESELECT})
# The study drivers' twin runs (cohort re-draws: 2 subjects x 2 scenarios x 4 conditions,
# ~5 s; hand-over sensitivity: 5 + 3 trials, ~2.5 s) reach the controller, the task metrics
# and the online classifier; they are the tests of cohorts.py and handover_sensitivity.py
# (hri.studies and the whole-package run), while the other parts keep their unit tests,
# which cover the same functions directly.
for _part in ("hri.control", "hri.metrics", "hri.online"):
    DESELECT[_part] = [
        *DESELECT["hri"],
        "tests/hri/test_cohorts.py::test_each_cohort_gives_every_statement_and_the_four_"
        "reductions",
        "tests/hri/test_handover_sensitivity.py::test_each_condition_runs_measured_and_at_"
        "each_forced_time_after_one_c1",
        "tests/hri/test_handover_sensitivity.py::test_without_a_classifier_only_the_oracle_"
        "is_run",
        "tests/hri/test_deviations.py::test_trials_are_the_pipeline_validation_trials_of_each_"
        "variant",
        "tests/hri/test_deviations.py::test_the_force_floor_delays_the_first_estimate",
    ]

STATUSES = ("killed", "survived", "timeout", "no tests", "skipped", "suspicious", "segfault")


def install() -> None:
    """Install mutmut and its extra dependencies (hash-pinned) into this interpreter's env."""
    pip = [sys.executable, "-m", "pip"]
    subprocess.run(
        [*pip, "install", "--no-deps", "--require-hashes", "-r", str(LOCK)], check=True
    )
    subprocess.run([*pip, "check"], check=True)


def _config(module: str) -> str:
    # The selection is the folder: test files added later are "new tests" to mutmut, so a
    # rerun with --resume re-tests only the affected mutants instead of starting over.
    pkg, files = PARTS.get(module, (module, ["*"]))
    mutate = ", ".join(f'"src/hapsal/{pkg}/{f}"' for f in files)
    return f"""[tool.mutmut]
source_paths = ["src"]
only_mutate = [{mutate}]
do_not_mutate = ["src/hapsal/*/cli.py"]
pytest_add_cli_args_test_selection = ["tests"]
pytest_add_cli_args = ["-q", "-p", "no:cacheprovider", "-m", "not slow"]
also_copy = ["config", "workflow", "Snakefile", "docs", "profiles", "raw", "benchmarks",
             "conftest.py"]

[tool.pytest.ini_options]
testpaths = ["tests"]
addopts = "--import-mode=importlib"
pythonpath = ["tests"]
markers = ["slow: end-to-end runs of the tiny workflow config"]
"""


def _copy_tests(module: str, d: Path) -> None:
    """The module's test files, their folders' ``conftest.py`` and the tests' helper modules
    into ``d/tests`` (and into ``d/mutants/tests`` when a previous run left one), each at
    its path under ``tests/`` (``tests/hri/test_task_metrics.py`` stays in ``hri/``:
    basenames may repeat)."""
    tests = ROOT / "tests"
    helpers = [p for p in tests.glob("*.py") if not p.name.startswith("test_")]
    files = [ROOT / t for t in MODULES[module] if (ROOT / t).exists()] + helpers
    # A test file's folder fixtures (tests/<package>/conftest.py, e.g. the segmentation
    # tests' independent reference split) come with it, or those tests error in the copy.
    conftests = {c for f in files for parent in f.parents if parent != tests
                 and tests in parent.parents for c in [parent / "conftest.py"] if c.exists()}
    files += sorted(conftests)
    for dest in (d / "tests", d / "mutants" / "tests"):
        if dest == d / "mutants" / "tests" and not dest.parent.exists():
            continue
        for f in files:
            target = dest / f.relative_to(tests)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(f, target)


#: Root ``conftest.py`` of the scratch copy (mutmut runs the tests in ``mutants/``, where
#: this file lands next to ``src/``): the test session's ``PYTHONPATH`` starts with the
#: mutated tree, and the caller's entries that hold another ``hapsal`` are dropped (entries
#: such as where mutmut is installed stay), so a test's subprocess imports the mutant.
CONFTEST = '''"""Written by benchmarks/mutation.py: test subprocesses import the mutated tree."""
import os
from pathlib import Path

_SRC = Path(__file__).resolve().parent / "src"
_KEEP = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep)
         if p and not (Path(p) / "hapsal").exists()]
os.environ["PYTHONPATH"] = os.pathsep.join([str(_SRC), *_KEEP])
'''

#: Appended to :data:`CONFTEST` with the module's :data:`DESELECT` list. pytest's own
#: ``--deselect`` matches node-id *prefixes*, so ``test_fast_forest_equals_sklearn`` also
#: dropped ``test_fast_forest_equals_sklearn_on_a_small_forest``; this hook drops exactly the
#: listed tests (with all their parametrizations) and nothing else.
DESELECT_HOOK = '''
_DESELECT = {deselect!r}


def pytest_collection_modifyitems(config, items):
    drop = [i for i in items if i.nodeid.split("[")[0] in _DESELECT]
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = [i for i in items if i.nodeid.split("[")[0] not in _DESELECT]
'''


def _conftest(module: str) -> str:
    """The scratch copy's root ``conftest.py`` for ``module``: the mutated tree for test
    subprocesses and the module's deselected tests (by exact node id)."""
    return CONFTEST + DESELECT_HOOK.format(deselect=sorted(DESELECT.get(module, [])))


def _scratch(module: str, workdir: Path, resume: bool) -> Path:
    d = workdir / module
    if resume and (d / "mutants").exists():
        _copy_tests(module, d)
        return d
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    skip = shutil.ignore_patterns("*.egg-info", "__pycache__")
    shutil.copytree(ROOT / "src", d / "src", ignore=skip)
    _copy_tests(module, d)
    for extra in ("config", "workflow", "Snakefile", "profiles", "docs", "benchmarks"):
        src = ROOT / extra
        if src.is_dir():
            shutil.copytree(src, d / extra, ignore=skip)
        elif src.exists():
            shutil.copy2(src, d / extra)
    (d / "pyproject.toml").write_text(_config(module))
    (d / "conftest.py").write_text(_conftest(module))
    return d


def _mutmut(d: Path, *args: str) -> subprocess.CompletedProcess:
    exe = [sys.executable, "-m", "mutmut", *args]
    return subprocess.run(exe, cwd=d, capture_output=True, text=True)


def _count(d: Path) -> tuple[dict[str, int], list[tuple[str, str]]]:
    res = _mutmut(d, "results", "--all", "true")
    counts = dict.fromkeys(STATUSES, 0)
    survivors = []
    for line in res.stdout.splitlines():
        m = re.match(r"\s*(\S+): (.+)$", line)
        if not m:
            continue
        name, status = m.group(1), m.group(2).strip()
        counts[status] = counts.get(status, 0) + 1
        if status in ("survived", "no tests"):
            survivors.append((name, status))
    return counts, survivors


def _equivalents(module: str) -> dict[str, str]:
    """``{mutant: mutated line}`` of the module's documented equivalent mutants.

    A listed mutant counts as equivalent only while ``mutmut show`` still gives the same
    mutated line, so a list made stale by a code change (mutant numbers shift) excludes
    nothing instead of the wrong mutants.
    """
    if not EQUIVALENTS.exists():
        return {}
    out = {}
    for line in EQUIVALENTS.read_text().splitlines()[1:]:
        if line.strip() and not line.startswith("#"):
            mod, name, mutated, _reason = line.split("\t")
            if mod == module:
                out[name] = mutated
    return out


def _mutated_line(diff: str) -> str:
    """The first added line of a ``mutmut show`` diff, stripped."""
    for line in diff.splitlines():
        if line.startswith("+") and not line.startswith("+++"):
            return line[1:].strip()
    return ""


def _survivors(module: str, d: Path, workdir: Path, survivors: list[tuple[str, str]]) -> int:
    """Write ``<module>.survivors.txt``; return how many survivors are documented equivalents."""
    equiv = _equivalents(module)
    n_equiv = 0
    with open(workdir / f"{module}.survivors.txt", "w") as fh:
        for name, status in survivors:
            diff = _mutmut(d, "show", name).stdout
            is_equiv = status == "survived" and name in equiv \
                and equiv[name] == _mutated_line(diff)
            n_equiv += is_equiv
            fh.write(f"## {name}: {status}{' (equivalent)' if is_equiv else ''}\n")
            fh.write(diff + "\n")
    return n_equiv


def _row(module: str, counts: dict[str, int], cpu: float, wall: float, rc: int,
         n_equiv: int = 0) -> dict:
    total = sum(counts.values())
    checked = total - counts["skipped"] - counts.get("not checked", 0)
    score = (counts["killed"] + counts["timeout"]) / checked if checked else float("nan")
    rest = checked - n_equiv
    score_excl = (counts["killed"] + counts["timeout"]) / rest if rest else float("nan")
    return {
        "module": module,
        "mutants": total,
        "killed": counts["killed"],
        "survived": counts["survived"],
        "timeout": counts["timeout"],
        "no_tests": counts["no tests"],
        "not_checked": counts.get("not checked", 0),
        "other": total - sum(counts[k] for k in ("killed", "survived", "timeout", "no tests"))
        - counts.get("not checked", 0),
        "score": round(100 * score, 1),
        "equivalent": n_equiv,
        "score_excl": round(100 * score_excl, 1),
        "cpu_s": round(cpu, 1),
        "wall_s": round(wall, 1),
        "exit": rc,
    }


def run_module(module: str, workdir: Path, max_children: int, resume: bool = False) -> dict:
    d = _scratch(module, workdir, resume)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    run = _mutmut(d, "run", "--max-children", str(max_children))
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    (workdir / f"{module}.run.log").write_text(run.stdout + run.stderr)
    counts, survivors = _count(d)
    n_equiv = _survivors(module, d, workdir, survivors)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return _row(module, counts, cpu, wall, run.returncode, n_equiv)


def report_module(module: str, workdir: Path) -> dict:
    """Counts of a run that was stopped part-way (``not_checked`` mutants were never run)."""
    d = workdir / module
    counts, survivors = _count(d)
    n_equiv = _survivors(module, d, workdir, survivors)
    return _row(module, counts, float("nan"), float("nan"), -1, n_equiv)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("modules", nargs="*", help=f"any of {', '.join(MODULES)} (default: all)")
    ap.add_argument("--install", action="store_true", help="install mutmut (hash-pinned) first")
    ap.add_argument("--max-children", type=int, default=2, help="parallel mutant runs")
    ap.add_argument("--workdir", type=Path, default=Path("/tmp/hapsal-mutation"))
    ap.add_argument("--report-only", action="store_true",
                    help="only count the results left in --workdir (e.g. of a stopped run)")
    ap.add_argument("--resume", action="store_true",
                    help="keep a module's previous results; re-test only what new tests touch")
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "mutation_scores.tsv")
    a = ap.parse_args(argv)
    unknown = sorted(set(a.modules) - set(MODULES))
    if unknown:
        ap.error(f"unknown module(s) {unknown}; choose from {list(MODULES)}")
    if a.install:
        install()
        if not a.modules:  # `--install` alone only installs (it used to run every module)
            return 0
    a.workdir.mkdir(parents=True, exist_ok=True)
    cols = ("module", "mutants", "killed", "survived", "timeout", "no_tests", "not_checked",
            "other", "score", "equivalent", "score_excl", "cpu_s", "wall_s", "exit")
    rows = []
    print("\t".join(cols), flush=True)
    for module in a.modules or [m for m in MODULES if m not in PARTS]:
        if a.report_only:
            row = report_module(module, a.workdir)
        else:
            row = run_module(module, a.workdir, a.max_children, a.resume)
        rows.append(row)
        print("\t".join(str(row[c]) for c in cols), flush=True)
    write_rows(a.out, cols, rows)
    return 0


def write_rows(out: Path, cols: tuple[str, ...], rows: list[dict]) -> None:
    """Write ``rows`` to the table ``out``, keeping the rows of other modules it holds.

    A module measured again replaces its old row in place; a new module is appended. So
    modules run one at a time (``mutation.py torque``, then ``mutation.py features``, ...)
    add up to one table instead of each run overwriting the last.
    """
    header = "\t".join(cols)
    new = {row["module"]: "\t".join(str(row[c]) for c in cols) for row in rows}
    lines = out.read_text().splitlines() if out.exists() else []
    kept = []
    if lines and lines[0] == header:  # a table of other columns is replaced whole
        for line in lines[1:]:
            module = line.split("\t", 1)[0]
            if line.strip():
                kept.append(new.pop(module, line))
    with open(out, "w") as fh:
        fh.write("\n".join([header, *kept, *new.values()]) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
