"""A simulated pHRI subject: drawn parameters plus what the familiarisation trial taught."""

from __future__ import annotations

from hapsal.twin.hri.human import draw_parameters
from hapsal.twin.hri.loop import familiarisation_feedforward
from hapsal.twin.hri.plans import section

__all__ = ["draw_subject"]


def draw_subject(cfg: dict, seed: int) -> dict:
    """Per-subject human parameters (``human.*`` draws from ``seed``) and the feed-forward
    ``feedforward_Ns_m`` learnt in the familiarisation WH trial (3.2.1.2), simulated with the
    deterministic trial seed ``seed * 1000 + 999``."""
    cfg = section(cfg)
    subj = draw_parameters(cfg, seed)
    subj["feedforward_Ns_m"] = familiarisation_feedforward(cfg, subj, int(seed) * 1000 + 999)
    return subj
