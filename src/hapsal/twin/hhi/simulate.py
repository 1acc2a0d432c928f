"""Simulate pHHI trials and subjects (Section 2.1): set-up, compiled loop, sensor models,
ground truth and the sidecar of each trial."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import pandas as pd

from hapsal.protocol import EXPECTED_HHI
from hapsal.twin.hhi.draws import draw_dyad
from hapsal.twin.hhi.loop import LoopResult, TrialSetup, prepare, run_compiled
from hapsal.twin.hhi.sensors import _UNITS, sensor_table
from hapsal.twin.hhi.truth import truth_segments
from hapsal.twin.seeding import trial_seed  # one scheme for both twins

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi


@dataclass
class SimulatedTrial:
    """One simulated pHHI trial: raw table (docs/data_formats.md), sidecar and ground truth."""

    data: pd.DataFrame
    meta: dict
    truth: pd.DataFrame


def simulate_trial(cfg: TwinHhi, dyad: dict, scenario: str, trial_id: str, subject: str,
                   seed: int) -> SimulatedTrial:
    """Simulate one pHHI trial of ``scenario`` (Table 2.1) for a dyad from :func:`draw_dyad`.

    6-DoF rigid body (semi-implicit Euler, unit quaternion), gravity g = (-9.81, 0, 0),
    unilateral table contact, two impedance agents, F/T + camera sensor models.
    """
    setup = prepare(cfg, dyad, scenario, seed)
    return finish_trial(setup, run_compiled(setup), scenario, trial_id, subject, seed)


def finish_trial(setup: TrialSetup, res: LoopResult, scenario: str, trial_id: str,
                 subject: str, seed: int) -> SimulatedTrial:
    """Raw table (sensor models on the loop's log), ground truth and sidecar of a run."""
    cfg, geo, fs = setup.cfg, setup.geo, setup.fs
    shared = setup.dyad["shared"]
    data = sensor_table(cfg, geo, res.log, fs, setup.rng)
    # the noise-free pose at the intention samples (i % dec == 0): only the paper-faithful
    # truth reads it (twin_hhi.truth.conflict_requires_static), never a sensor signal
    truth = truth_segments(cfg, res.intents, res.n_out / fs,
                           res.log[:res.n_out:setup.dec][:len(res.intents)])
    n_out, ended, mode = res.n_out, res.ended, setup.mode
    meta = {
        "study": "hhi", "subject": subject, "trial": trial_id, "scenario": scenario,
        "sample_rate_hz": int(fs), "camera_rate_hz": float(cfg.camera.rate_hz),
        "beeps_s": list(geo["beeps"]), "units": dict(_UNITS),
        "frames": {
            "world": "origin at the object's resting position on the table, X up, "
                     "gravity (-9.81, 0, 0) m/s^2",
            "object": "origin at the centre of mass; x vertical when level, E handle at +z, "
                      "S handle at -z; rot_x = yaw",
            "sensor": "force/torque the handle applies to the object body, torque about the "
                      "sensor origin, expressed in the sensor frame",
            "pose": "pos_* world COM position; rot_* intrinsic x-y-z Euler angles",
        },
        "sensors": {k: {"position_m": list(geo["sensor_pos"][k]),
                        "rotation_sensor_to_object": geo["sensor_rot"][k].tolist()}
                    for k in "ES"},
        "source": "simulated", "seed": int(seed),
        "twin": {"duration_s": n_out / fs, "ended": ended,
                 "subject_yields": res.subject_yields,
                 "experimenter_gives_in": res.experimenter_gives_in,
                 "conflict_mode": mode,
                 "amplitude_factor": float(shared["amplitude_factor"]),
                 "speed_factor": float(shared["speed_factor"]),
                 "internal_force_mean_N": float(shared["internal_force_N"]),
                 # Table 2.1 (hapsal.protocol); a scenario of one's own anticipates none
                 "expected_behaviours": list(EXPECTED_HHI.get(scenario, ())),
                 "targets_world_yz_m": {k: list(v) for k, v in geo["targets"].items()}},
    }
    return SimulatedTrial(data=data, meta=meta, truth=truth)


def simulate_subject(cfg: TwinHhi, subject: str, seed: int,
                     trials: list[tuple[str, str]]) -> list[SimulatedTrial]:
    """Simulate all ``trials`` [(trial_id, scenario), ...] of one subject (one dyad).

    The dyad is drawn once from the subject seed; trial k uses :func:`trial_seed`(seed, k).
    ``cfg`` is a *validated* ``twin_hhi`` section as its typed model: the boundary checks
    it once (the CLI's ``--params-json`` / ``--config``, :func:`hapsal.twin.hhi.load_config`
    for a file, :func:`hapsal.config.validate_section` then :func:`hapsal.config_models.typed` for
    a dict built by hand); it is not checked again here. The cross-field rules the schema
    cannot state are the twin's own and still raise on the way (draws, script, body and
    loop set-up).
    """
    dyad = draw_dyad(cfg, seed)
    return [simulate_trial(cfg, dyad, scen, tid, subject, trial_seed(seed, k))
            for k, (tid, scen) in enumerate(trials)]
