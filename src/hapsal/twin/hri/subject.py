"""A simulated pHRI subject: drawn parameters plus what the familiarisation trial taught,
and the whole training or validation experiment of one subject."""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

from hapsal.twin.hri.human import draw_parameters
from hapsal.twin.hri.loop import (
    SimulatedHriTrial,
    familiarisation_feedforward,
    simulate_training_trial,
    simulate_validation_trial,
)
from hapsal.twin.hri.plans import training_plan, validation_plan
from hapsal.twin.seeding import trial_seed

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["draw_subject", "simulate_subject", "trial_seed", "FAMILIARISATION_TRIAL"]

log = logging.getLogger(__name__)

#: trial index of the familiarisation WH trial in :func:`trial_seed`, outside every plan
#: (32 training, 18 + extra validation trials)
FAMILIARISATION_TRIAL = 999


def draw_subject(cfg: TwinHri, seed: int,
                 trial_seed: Callable[[int, int], int] = trial_seed) -> dict:
    """Per-subject human parameters (``human.*`` draws from ``seed``) and the feed-forward
    ``feedforward_Ns_m`` learnt in the familiarisation WH trial (3.2.1.2), simulated with the
    deterministic trial seed ``trial_seed(seed, FAMILIARISATION_TRIAL)``."""
    subj = draw_parameters(cfg, seed)
    subj["feedforward_Ns_m"] = familiarisation_feedforward(
        cfg, subj, trial_seed(seed, FAMILIARISATION_TRIAL))
    return subj


def simulate_subject(cfg: TwinHri, subject: str, seed: int, experiment: str,
                     online_classifier=None,
                     trial_seed: Callable[[int, int], int] = trial_seed
                     ) -> Iterator[SimulatedHriTrial]:
    """Every trial of one subject's ``experiment`` (``training``, 3.2.1.2, or
    ``validation``, 3.2.2), in plan order, one at a time.

    The subject is drawn once from ``seed`` (:func:`draw_subject`); trial ``i`` of the plan
    uses the noise seed ``trial_seed(seed, i)`` (default: ``SeedSequence([seed, i])``,
    :func:`hapsal.twin.seeding.trial_seed`, the scheme of the pHHI twin). ``online_classifier``
    (``hapsal.hri.online.OnlineClassifier``) runs in the C3 trials of the validation.
    """
    if experiment not in ("training", "validation"):
        raise ValueError(f"simulate_subject: experiment {experiment!r}; use 'training' or "
                         "'validation'")
    subj = draw_subject(cfg, seed, trial_seed)
    if experiment == "training":
        plan = [(t, s, None) for t, s in training_plan(cfg)]
    else:
        plan = validation_plan(cfg)
    log.info("simulate-hri: subject %s, %s experiment, %d trial(s)", subject, experiment,
             len(plan))
    for i, (trial, scenario, condition) in enumerate(plan):
        s = trial_seed(seed, i)
        if condition is None:
            sim = simulate_training_trial(cfg, subj, scenario, trial, subject, s)
        else:
            sim = simulate_validation_trial(
                cfg, subj, scenario, condition, trial, subject, s,
                online_classifier=online_classifier if condition == "C3" else None,
            )
        log.info("simulate-hri: subject %s trial %s (%s, %s): %d sample(s), parked %s",
                 subject, trial, scenario, condition or "training", len(sim.data),
                 sim.meta.get("parked"))
        yield sim
