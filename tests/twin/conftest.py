"""Fixtures of the tests in tests/twin/ (the builders are in tests/twin_data.py)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest
from twin_data import twin_hhi_config

from hapsal.twin import hhi

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi


@pytest.fixture(scope="module")
def cfg() -> TwinHhi:
    """The shipped pHHI twin config as its typed model (read-only: tests derive edited
    copies with twin_data.edited)."""
    return twin_hhi_config()


@pytest.fixture(scope="module")
def dyad(cfg) -> dict:
    """The dyad of seed 11 drawn from :func:`cfg`."""
    return hhi.draw_dyad(cfg, 11)
