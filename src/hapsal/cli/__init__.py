"""``hapsal`` command line: one subcommand per pipeline stage, on explicit paths.

The Snakemake rules call exactly these commands, so a reviewer can rerun any stage by
hand on files of their choice, e.g.::

    hapsal torque --study hhi --inputs raw/hhi/S01/T01.parquet --outputs /tmp/T01.parquet

Each stage reads its settings from one config section: ``--config FILE [FILE ...]`` (YAML
files deep-merged over the default config, ``config/config.yaml`` and its sections, exactly
as Snakemake's ``--configfile`` does) or ``--params-json JSON`` (the keys of the section the
rule passes, :mod:`hapsal.plan.params`; the stage sees only those, reading another is an
error naming it, :class:`hapsal.config.PassedSection`). Outputs are written atomically
with a ``.prov.json`` provenance sidecar.
``hapsal --log-level {DEBUG,INFO,WARNING} <stage> ...`` sets how much the stages report on
stderr (default INFO: one line per stage step with its counts); the rules send stderr to
the rule's log.

Layout: this module holds the shared helpers, ``build_parser`` and ``main``; one module per
area registers its subcommands (``twins``, ``torque``, ``segmentation``, ``features``,
``classification``, ``hri_validation``, ``statistics``, ``figures``, ``report``, ``robustness``,
``config``).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any


class CliError(SystemExit):
    """Exit with one clear line on stderr (no traceback) and status 2."""

    def __init__(self, message: str) -> None:
        print(f"hapsal: error: {message}", file=sys.stderr)
        super().__init__(2)


# ----------------------------------------------------------------------------- helpers
def _section(args: argparse.Namespace, name: str) -> Any:
    """The config section ``name`` as the stage's typed model (:func:`hapsal.config_models.typed`):
    the part --params-json holds (nothing merged in), or --config merged over the defaults;
    either way validated once, here (:mod:`hapsal.config`)."""
    from hapsal.config_models import typed

    return typed(name, _section_dict(args, name), _section_source(args))


def _section_source(args: argparse.Namespace) -> str:
    if getattr(args, "params_json", None):
        return "--params-json"
    files = args.config if isinstance(args.config, list) else [args.config]
    return str(files[-1])


def _section_dict(args: argparse.Namespace, name: str) -> dict:
    """:func:`_section` as the validated mapping (to merge an import.yaml over)."""
    from hapsal.config import params_dict, section_dict

    if getattr(args, "params_json", None):
        # A recorded subject's io also carries its import.yaml block (`subject`, checked
        # against import.schema.yaml when the spec is read).
        return params_dict(name, json.loads(args.params_json),
                           extra=("subject",) if name == "io" else ())
    files = args.config if isinstance(args.config, list) else [args.config]
    for f in files:
        if not Path(f).exists():
            raise CliError(f"{f}: config file not found. Fix: pass --config or --params-json.")
    return section_dict(files, name)


def _pairs(inputs: Sequence[str], outputs: Sequence[str]) -> list[tuple[str, str]]:
    if len(inputs) != len(outputs):
        raise CliError(
            f"--inputs has {len(inputs)} paths but --outputs has {len(outputs)}. "
            "Fix: give one output per input, in the same order."
        )
    return list(zip(inputs, outputs, strict=True))


def _sidecar_of(path: str | Path) -> Path:
    """The trial's sidecar: the one rule of :func:`hapsal.io.readers.sidecar_path`."""
    from hapsal.io.readers import sidecar_path

    return sidecar_path(Path(path))


def _read_json(path: str | Path) -> dict:
    with open(path) as fh:
        return json.load(fh)


def _add_config_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", nargs="+", default=["config/config.yaml"],
                   help="config YAML file(s), deep-merged over the defaults like --configfile")
    p.add_argument("--params-json", default=None,
                   help="the keys of the stage's config section its rule passes, as JSON")


def _subject_io(args: argparse.Namespace) -> Any:
    """The io section (typed), merged with --import-spec (a subject's import.yaml) if given."""
    return _typed_io(_with_import_spec(args, _section_dict(args, "io")), _section_source(args))


def _typed_io(io_cfg: dict, what: str) -> Any:
    from hapsal.config_models import typed

    return typed("io", io_cfg, what, extra=("subject",))


def _with_import_spec(args: argparse.Namespace, io_cfg: dict) -> dict:
    if getattr(args, "import_spec", None):
        from hapsal.io.importspec import load_import_spec, subject_io

        io_cfg = subject_io(io_cfg, load_import_spec(args.import_spec, args.study),
                            args.import_spec)
    return io_cfg


def _raw_io(args: argparse.Namespace) -> Any:
    """How a stage whose ``--params-json`` is another section reads raw trials: the io of
    ``--io-json`` (the rule passes the subject's own, as to its torque job) or of
    ``--config``, merged with ``--import-spec`` if given (typed); None if neither flag is
    given (the sidecars are then read as they are)."""
    if getattr(args, "io_json", None):
        from hapsal.config import params_dict

        io_cfg = params_dict("io", json.loads(args.io_json), what="--io-json",
                             extra=("subject",))
        return _typed_io(_with_import_spec(args, io_cfg), "--io-json")
    if not getattr(args, "import_spec", None):
        return None
    from hapsal.config import section_dict

    return _typed_io(_with_import_spec(args, section_dict(args.config, "io")),
                     str(args.config[-1]))


def _add_raw_io_args(p: argparse.ArgumentParser) -> None:
    """``--io-json``, ``--import-spec``, ``--subject``: read raw trials as the torque stage."""
    p.add_argument("--io-json", default=None,
                   help="the subject's io section as JSON (the global io merged with its "
                   "import.yaml; the workflow passes it, as to the torque job)")
    p.add_argument("--import-spec", default=None,
                   help="the subject's import.yaml (by hand: merged over --config's io)")
    p.add_argument("--subject", default=None, help="subject id (checked against sidecars)")


# ----------------------------------------------------------------------------- logging
LOG_LEVELS = ("DEBUG", "INFO", "WARNING")


class _LineFormatter(logging.Formatter):
    """``hapsal: info: <message>``: the same shape as the one-line errors."""

    def format(self, record: logging.LogRecord) -> str:
        return f"hapsal: {record.levelname.lower()}: {record.getMessage()}"


def setup_logging(level: str = "INFO") -> None:
    """Send the ``hapsal.*`` loggers' records at ``level`` and above to stderr, one line each.

    Called by :func:`main`; a second call replaces the handler (tests call ``main`` many
    times in one process), so every record is written once, to the current ``sys.stderr``.
    """
    logger = logging.getLogger("hapsal")
    for h in [h for h in logger.handlers if getattr(h, "hapsal_cli", False)]:
        logger.removeHandler(h)
    handler = logging.StreamHandler(sys.stderr)
    handler.hapsal_cli = True
    handler.setFormatter(_LineFormatter())
    logger.addHandler(handler)
    logger.setLevel(level)


# ----------------------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="hapsal", description=__doc__.split("\n")[0])
    ap.add_argument("--log-level", choices=LOG_LEVELS, default="INFO",
                    help="stage report on stderr: DEBUG, INFO (default: one line per stage "
                         "step with counts) or WARNING (warnings and errors only)")
    sub = ap.add_subparsers(dest="command", required=True)

    from hapsal.cli import (
        classification,
        features,
        hri_validation,
        segmentation,
        statistics,
        torque,
        twins,
    )
    from hapsal.cli import config as config_cli

    for area in (twins, torque, segmentation, features, classification, hri_validation,
                 statistics, config_cli):
        area.add_commands(sub)

    from hapsal.cli.figures import add_figure_commands
    from hapsal.cli.report import add_glance_commands, add_report_commands
    from hapsal.cli.robustness import add_robustness_commands
    from hapsal.cli.twin_sensitivity import add_sensitivity_commands

    add_figure_commands(sub, _add_config_args)
    add_report_commands(sub, _add_config_args)
    add_glance_commands(sub)
    add_robustness_commands(sub)
    add_sensitivity_commands(sub)
    return ap


def _cpu_s() -> float:
    """User + system CPU seconds of this process and its waited-for children so far."""
    import resource

    own, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF,
                                                   resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def resources_line(command: str, start_up_cpu_s: float) -> str:
    """The job's resource line: total CPU-s, CPU-s spent before the stage, peak RSS.

    Snakemake's benchmark files sample the job every 0.5 s for 15 s and then every 30 s,
    so a job's ``cpu_time`` misses what it spent after its last sample (about half of a
    35-s forest job); this line, from ``getrusage`` at exit, is exact and
    ``benchmarks/bench_stages.py`` reads it from the rule's log.
    """
    import resource

    rss_kb = max(resource.getrusage(w).ru_maxrss for w in (resource.RUSAGE_SELF,
                                                            resource.RUSAGE_CHILDREN))
    return (f"{command}: resources: {_cpu_s():.2f} CPU-s, {start_up_cpu_s:.2f} of them "
            f"before the stage started; peak RSS {rss_kb / 1024:.1f} MB")


def main(argv: Sequence[str] | None = None) -> None:
    """Run one subcommand; as a process (``argv`` None) it ends with its resource line."""
    args = build_parser().parse_args(argv)
    setup_logging(args.log_level)
    start_up_cpu_s = _cpu_s()  # interpreter, imports and the parser, before the stage
    try:
        args.func(args)
    except ValueError as exc:  # HapsalInputError and friends: one line, no traceback
        raise CliError(str(exc)) from None
    if argv is None:  # an in-process call (tests, a notebook) would report its host's usage
        logging.getLogger("hapsal").info(resources_line(args.command, start_up_cpu_s))


if __name__ == "__main__":
    main()
