"""Digital twins: ``simulate-hhi`` (Section 2.1), ``simulate-hri`` (Chapter 3) and
``twin-trials`` (how each simulated pHHI trial ended, from its sidecar)."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from hapsal.cli import CliError, _add_config_args, _section

log = logging.getLogger(__name__)


def cmd_simulate_hhi(args: argparse.Namespace) -> None:
    """Digital twin of the pHHI experiment (Section 2.1) for one dyad."""
    from hapsal.io.atomic import write_csv, write_json, write_parquet
    from hapsal.twin.hhi import simulate_subject

    cfg = _section(args, "twin_hhi")
    trials = [tuple(t.split(":")) for t in args.trials]
    out = Path(args.out_dir)
    for sim in simulate_subject(cfg, args.subject, args.seed, trials):
        trial = sim.meta["trial"]
        write_parquet(sim.data, out / f"{trial}.parquet")
        write_json(sim.meta, out / f"{trial}.json")
        write_csv(sim.truth, out / f"{trial}.truth.csv")
        log.info("simulate-hhi: subject %s trial %s (%s): %d sample(s), %d behaviour(s)",
                 args.subject, trial, sim.meta["scenario"], len(sim.data), len(sim.truth))
        if sim.meta["twin"]["ended"] == "cap":
            # kept, not dropped: a stalled dyad is a result of the twin, said where it happens
            log.warning("simulate-hhi: subject %s trial %s (%s) ran into twin_hhi."
                        "max_duration_s = %g s before the experimenter's script ended (a "
                        "twin stalemate; docs/twin_sensitivity.md)", args.subject, trial,
                        sim.meta["scenario"], cfg.max_duration_s)


def cmd_simulate_hri(args: argparse.Namespace) -> None:
    """Digital twin of the pHRI experiments (Chapter 3) for one subject."""
    from hapsal.io.atomic import write_csv, write_json, write_parquet
    from hapsal.twin import hri

    cfg = _section(args, "twin_hri")
    online = None
    if args.experiment == "validation" and args.model:
        import pickle

        from hapsal.hri.online import OnlineClassifier

        with open(args.model, "rb") as fh:
            bundle = pickle.load(fh)
        online = OnlineClassifier.from_bundle(bundle, cfg)
    out = Path(args.out_dir)
    for sim in hri.simulate_subject(cfg, args.subject, args.seed, args.experiment, online):
        trial = sim.meta["trial"]
        write_parquet(sim.data, out / f"{trial}.parquet")
        write_json(sim.meta, out / f"{trial}.json")
        write_csv(sim.truth, out / f"{trial}.truth.csv")


def read_sidecar_json(paths: list[str]) -> dict[str, dict]:
    """The raw trial sidecars ``paths`` as parsed JSON, by path; an unreadable one is a
    :class:`CliError` naming its file."""
    import json

    out = {}
    for p in paths:
        try:
            out[p] = json.loads(Path(p).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise CliError(f"{p}: cannot read the trial sidecar ({exc}). Fix: re-simulate the "
                           "trial (`hapsal simulate-hhi`).") from None
    return out


def cmd_twin_trials(args: argparse.Namespace) -> None:
    """How each simulated pHHI trial ended (script or duration cap) and how its conflicts
    were resolved, from the raw sidecars' ``twin`` blocks."""
    from hapsal.classification.robustness import capped_rows, twin_trial_endings
    from hapsal.io.atomic import write_csv
    from hapsal.report.provenance import write_provenance

    try:
        table = twin_trial_endings(read_sidecar_json(args.sidecars))
    except ValueError as exc:
        raise CliError(str(exc)) from None
    write_csv(table, args.out)
    write_provenance(args.out, list(args.sidecars), {}, "twin-trials")
    capped = capped_rows(table)
    log.info("twin-trials: %d trial(s), %d ran into the duration cap", len(table), len(capped))
    for _, row in capped.iterrows():
        log.warning("twin-trials: subject %s trial %s (%s) ran into the duration cap",
                    row["subject"], row["trial"], row["scenario"])


def add_commands(sub) -> None:
    """Register the simulate-hhi, simulate-hri, twin-trials subcommand(s)."""
    p = sub.add_parser("simulate-hhi", help="pHHI digital twin for one dyad")
    _add_config_args(p)
    p.add_argument("--subject", required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--trials", nargs="+", required=True, help="TRIAL:SCENARIO ...")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=cmd_simulate_hhi)

    p = sub.add_parser("simulate-hri", help="pHRI digital twin for one subject")
    _add_config_args(p)
    p.add_argument("--subject", required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--experiment", choices=["training", "validation"], required=True)
    p.add_argument("--model", default=None, help="trained RF bundle (C3 online classifier)")
    p.add_argument("--out-dir", required=True)
    p.set_defaults(func=cmd_simulate_hri)

    p = sub.add_parser("twin-trials",
                       help="per simulated pHHI trial: how it ended, its conflict resolution")
    p.add_argument("--sidecars", nargs="+", required=True,
                   help="raw sidecars <trial>.json written by simulate-hhi")
    p.add_argument("--out", required=True,
                   help="CSV (columns: hapsal.classification.robustness.TWIN_TRIAL_COLUMNS)")
    p.set_defaults(func=cmd_twin_trials)
