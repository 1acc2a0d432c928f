"""Configuration access and the trial plans of the pHRI experiments (3.2.1.2, 3.2.2)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hapsal.config import or_default, section_from_file
from hapsal.config_models import typed
from hapsal.protocol import PAPER_CONDITIONS

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["load_config", "target_xy", "training_plan", "validation_plan", "training_order",
           "validation_order", "PAPER_CONDITIONS"]


def load_config(path: str | Path) -> TwinHri:
    """The ``twin_hri`` section of the YAML file ``path`` (e.g. config/sections/twin_hri.yaml),
    validated against ``workflow/schemas/sections/twin_hri.schema.yaml``
    (:func:`hapsal.config.validate_section`, which also fills the schema's defaults), as the
    typed model :class:`~hapsal.config_models.TwinHri` the twin's functions take.

    A boundary, as the CLI's ``--params-json`` / ``--config`` is: the twin's functions take
    the model it returns and do not check it again."""
    return typed("twin_hri", section_from_file(path, "twin_hri"), str(path))


def target_xy(cfg: TwinHri, name: str) -> np.ndarray:
    """xy of a named target of ``geometry.targets``."""
    targets = dict(cfg.geometry.targets)
    if name not in targets:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.geometry.targets has no "
                         f"target {name!r}; use one of {sorted(targets)}")
    return np.asarray(targets[name], float)


def training_plan(cfg: TwinHri) -> list[tuple[str, str]]:
    """32 training trials (TS1..TS16 x 2, 3.2.1.2): one fixed randomised order for everyone
    (:func:`training_order` of ``training``)."""
    tr = cfg.training
    return training_order(list(tr.scenarios), tr.repetitions, tr.order_seed, or_default(tr.order))


def training_order(scenarios: Sequence[str], repetitions: int, order_seed: int,
                   order: Sequence[str] | None = None) -> list[tuple[str, str]]:
    """The training plan from ``training``'s values (the Snakefile's plan reads them from
    the config mapping): four sessions of 8; ``order`` (explicit list) wins over
    ``order_seed``, which permutes ``scenarios`` (in the config's order) x ``repetitions``.
    """
    names = list(scenarios)
    if order is None:
        rng = np.random.default_rng(int(order_seed))
        order = [names[i] for i in rng.permutation(len(names) * int(repetitions))
                 % len(names)]
    bad = [s for s in order if s not in names]
    if bad:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.training.order has unknown "
                         f"scenarios {bad}; use names from training.scenarios")
    return [(f"T{i + 1:02d}", s) for i, s in enumerate(order)]


def _shuffled(combos: list, seed: int, repetitions: int) -> list:
    rng = np.random.default_rng(seed)
    order = []
    for _ in range(repetitions):
        order += [combos[i] for i in rng.permutation(len(combos))]
    return order


def validation_plan(cfg: TwinHri) -> list[tuple[str, str, str]]:
    """Validation trials (3.2.2; :func:`validation_order` of ``validation``)."""
    va = cfg.validation
    return validation_order(list(va.scenarios), va.conditions, va.repetitions, va.order_seed,
                            or_default(va.order), or_default(va.extra_conditions))


def validation_order(scenarios: Sequence[str], conditions: Sequence[str], repetitions: int,
                     order_seed: int, order: Sequence[Sequence[str]] | None = None,
                     extra_conditions: Sequence[str] | None = None
                     ) -> list[tuple[str, str, str]]:
    """Validation trials (3.2.2) from ``validation``'s values: ES1-3 x C1-3 x 2 in two
    sessions (each a fixed shuffle), then the trials of ``extra_conditions`` (ours, e.g.
    ``C3_oracle``; scenarios x repetitions, shuffled with ``order_seed + 1``) so the paper's
    18 trials keep their order."""
    scen = list(scenarios)
    combos = [(s, c) for s in scen for c in conditions]
    if order is None:
        order = _shuffled(combos, int(order_seed), int(repetitions))
    order = [tuple(o) for o in order]
    bad = [o for o in order if o not in combos]
    if bad:
        raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.validation.order has unknown "
                         f"(scenario, condition) pairs {bad}")
    extra = list(extra_conditions or [])
    if extra:
        order += _shuffled([(s, c) for s in scen for c in extra], int(order_seed) + 1,
                           int(repetitions))
    return [(f"V{i + 1:02d}", s, c) for i, (s, c) in enumerate(order)]
