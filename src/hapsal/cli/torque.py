"""``hapsal torque``: import raw trials and sum torques in the object frame (eq. 2.1)."""

from __future__ import annotations

import argparse
from pathlib import Path

from hapsal.cli import _add_config_args, _pairs, _sidecar_of, _subject_io


def cmd_torque(args: argparse.Namespace) -> None:
    """Import (validate) raw trials and sum torques in the object frame (eq. 2.1)."""
    from hapsal.io.atomic import write_json, write_parquet
    from hapsal.io.readers import load_trial
    from hapsal.io.schema import PARTNERS
    from hapsal.report.provenance import write_provenance
    from hapsal.torque.summation import interpolation_summary, torque_trial

    io_cfg = _subject_io(args)
    partners = PARTNERS[args.study]
    pairs = _pairs(args.inputs, args.outputs)
    # Validate every input before writing anything, so a bad trial leaves no outputs.
    loaded = [load_trial(Path(raw_path), args.study, io_cfg, args.subject)
              for raw_path, _ in pairs]
    spec = (getattr(io_cfg, "subject", None) or {}).get("import_spec")
    for (raw_path, out_path), (raw, meta) in zip(pairs, loaded, strict=True):
        table, side = torque_trial(raw, meta, partners)
        write_parquet(table, out_path)
        write_json(side, Path(out_path).with_suffix(".json"))
        inputs = [raw_path] + [p for p in (_sidecar_of(raw_path), spec)
                               if p and Path(p).is_file()]
        # what gap_policy: interpolate filled in (0 samples when nothing was bridged)
        bridged = interpolation_summary(meta.get("interpolated_gaps") or [])
        bridged.pop("gaps")
        write_provenance(out_path, inputs, io_cfg.as_dict(), "torque",
                         extra={"interpolated": bridged})


def add_commands(sub) -> None:
    """Register the torque subcommand(s)."""
    p = sub.add_parser("torque", help="validate raw trials and sum torques (eq. 2.1)")
    _add_config_args(p)
    p.add_argument("--study", choices=["hhi", "hri"], default="hhi")
    p.add_argument("--inputs", nargs="+", required=True)
    p.add_argument("--outputs", nargs="+", required=True)
    p.add_argument("--subject", default=None, help="subject id (checked against sidecars)")
    p.add_argument("--import-spec", default=None, help="the subject's import.yaml")
    p.set_defaults(func=cmd_torque)
