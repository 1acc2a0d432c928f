"""Shared set-up of the pHHI twin tests (tests/twin/): the shipped twin config and the two
edits the tests make to it (fixtures ``cfg`` and ``dyad`` in tests/twin/conftest.py).

The twin takes its section as the typed model (:class:`hapsal.config_models.TwinHhi`); an
edit is made on the section's mapping (:meth:`as_dict`, copied) and the result typed again
(:func:`edited`). The edits change the agents' instructions, never a label: which
conflict-resolution mode the dyad uses (Section 2.1.4) and a scenario with a script of one's
own; the behaviours then come out of the dynamics as in any other run.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import TYPE_CHECKING

from recorded_data import ROOT

from hapsal.config_models import typed
from hapsal.twin import hhi

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi


def twin_hhi_config() -> TwinHhi:
    """The shipped ``config/sections/twin_hhi.yaml``, loaded and validated by the twin."""
    return hhi.load_config(ROOT / "config" / "sections" / "twin_hhi.yaml")


def edited(cfg: TwinHhi, edit: Callable[[dict], object] | None = None, **top) -> TwinHhi:
    """``cfg`` with its top-level keys ``top`` replaced and ``edit`` applied to a deep copy
    of its mapping, typed again (``cfg`` itself is left as it is)."""
    c = copy.deepcopy(cfg.as_dict())
    c.update(top)
    if edit is not None:
        edit(c)
    return typed("twin_hhi", c, "test")


def with_mode(cfg: TwinHhi, mode: str) -> TwinHhi:
    """Config whose conflicts are all resolved by ``mode`` (probability 1)."""
    return edited(cfg, lambda c: c["conflict"].update(resolution_probabilities={
        m: float(m == mode) for m in hhi.CONFLICT_MODES}))


def with_scenario(cfg: TwinHhi, experimenter: list, subject: list,
                  mode: str = "subject_yields", **top) -> TwinHhi:
    """Config with a scenario "Test": Sc1's entry with the given experimenter and subject
    scripts, conflicts resolved by ``mode``, top-level keys ``top`` replaced."""
    def edit(c: dict) -> None:
        # a scenario of one's own: Sc1's entry (whatever keys the schema gives it) with a
        # new script
        c["scenarios"]["Test"] = {**c["scenarios"]["Sc1"], "experimenter": experimenter}
        c["task"]["subject_script"] = subject

    return with_mode(edited(cfg, edit, **top), mode)


# ----------------------------------------------------------------------------- pHRI twin
def twin_hri_dict() -> dict:
    """The shipped ``config/sections/twin_hri.yaml`` section as a mapping (complete: every
    key the schema gives a default is in the file), to edit a copy of."""
    import yaml

    return yaml.safe_load((ROOT / "config" / "sections" / "twin_hri.yaml").read_text())[
        "twin_hri"]


def hri_config(data: dict | None = None, what: str = "config"):
    """``data`` (default: :func:`twin_hri_dict`) as the typed ``twin_hri`` model the pHRI
    twin and controller take (:func:`hapsal.config_models.typed`: values as given; a partial
    mapping gives a model whose absent keys raise ConfigError on access)."""
    from hapsal.config_models import typed

    return typed("twin_hri", twin_hri_dict() if data is None else data, what)
