"""The pHHI twin's scripts (Section 2.1.4, Table 2.1): config file, primitive tokens, scenarios.

A script is a list of primitive tokens (grammar: config/sections/twin_hhi.yaml; the schema's
``token`` pattern admits exactly the forms :func:`parse_token` reads). The config reaches the
twin as an argument: :func:`load_config` reads a file the caller names, nothing here looks
into the checkout.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from hapsal.config import section_from_file
from hapsal.config_models import typed
from hapsal.protocol import expected_sequence

if TYPE_CHECKING:
    from hapsal.config_models import HhiScenario, TwinHhi


def load_config(path: str | Path) -> TwinHhi:
    """The ``twin_hhi`` section of the YAML file ``path`` (e.g. config/sections/twin_hhi.yaml),
    validated against its schema (:func:`hapsal.config.validate_section`), as the typed
    model the twin takes (:func:`hapsal.config_models.typed`).

    This is a boundary, as the CLI is: the file is read here, so it is checked here, once;
    the twin's functions take the section it returns and do not check it again."""
    return typed("twin_hhi", section_from_file(path, "twin_hhi"), str(path))


def parse_token(tok: str) -> tuple:
    """Primitive token -> (kind, axis, sign, mode, key); grammar: config/sections/twin_hhi.yaml
    (the schema's ``token`` pattern admits exactly these forms)."""
    if tok == "-":
        return ("H", None, 0, None, None)
    if tok in ("U", "D"):
        return (tok, None, 0, None, None)
    if tok[0] == "R":  # R_x+ / R_x-
        return ("R", 0, 1 if tok[-1] == "+" else -1, None, None)
    # T_<y|z><+|-><:|@><key>
    return ("T", "xyz".index(tok[2]), 1 if tok[3] == "+" else -1,
            "rel" if tok[4] == ":" else "world", tok[5:])


def check_targets(cfg: TwinHhi, tokens: list, where: str) -> None:
    """Cross-field rule the schema cannot state: a token's key names an existing target
    (world: red/black) or a number of ``task`` (relative distance)."""
    for tok in tokens:
        if tok[0] != "T":
            continue
        if tok[3] == "world" and tok[4] not in ("red", "black"):
            raise ValueError(f"twin_hhi config: {where}: unknown world target {tok[4]!r}. "
                             "Fix: use red or black.")
        dist = getattr(cfg.task, tok[4], None) if tok[3] == "rel" else 0.0
        if isinstance(dist, bool) or not isinstance(dist, int | float) or dist < 0:
            raise ValueError(f"twin_hhi config: {where}: 'task.{tok[4]}' is {dist!r}, not a "
                             "distance >= 0. Fix: name a task distance key such as d_red_m.")


def scenario_script(cfg: TwinHhi, scenario: str) -> HhiScenario:
    """The script of ``scenario`` (a trial's argument, e.g. ``--trials T01:Sc4``)."""
    scen = cfg.scenarios
    if scenario not in scen:
        raise ValueError(f"twin_hhi config: scenario {scenario!r} not in scenarios "
                         f"{sorted(scen)}. Fix: use one of them.")
    return scen[scenario]


def scripts(cfg: TwinHhi, scenario: str) -> tuple[list, list]:
    """Parsed (experimenter, subject) token lists of ``scenario``, targets checked. E's script
    ends with its D (the schema requires one; a trailing '-' is unused)."""
    e_tokens = [parse_token(t) for t in scenario_script(cfg, scenario).experimenter]
    e_tokens = e_tokens[: [t[0] for t in e_tokens].index("D") + 1]
    s_tokens = [parse_token(t) for t in cfg.task.subject_script]
    check_targets(cfg, e_tokens, f"scenarios.{scenario}.experimenter")
    check_targets(cfg, s_tokens, "task.subject_script")
    return e_tokens, s_tokens


def expected_behaviours(scenario: str) -> list[str]:
    """Anticipated behaviours of Table 2.1 for ``scenario`` in order, e.g. Sc4 -> CR, HT, CT
    (:data:`hapsal.protocol.EXPECTED_HHI`; an unknown scenario is an error)."""
    return expected_sequence("hhi", scenario)
