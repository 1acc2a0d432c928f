"""The pHHI twin's intention state machine (hapsal.twin.hhi.update): when a weakened hold
gives in."""

from __future__ import annotations

import numpy as np
import pytest

from hapsal.twin.hhi.agent import N_P, N_S, P_VQ, P_WQ, S_REF
from hapsal.twin.hhi.update import _dragged_away

VQ, WQ = 0.025, 0.12  # agents.quiet_speed_m_s, agents.quiet_rate_rad_s


def _state(ref_y: float = 0.0, ref_z: float = 0.0, ref_yaw: float = 0.0):
    P, S = np.zeros(N_P), np.zeros(N_S)
    P[P_VQ], P[P_WQ] = VQ, WQ
    S[S_REF:S_REF + 4] = (0.10, ref_y, ref_z, ref_yaw)
    return P, S


def _obs(y: float, z: float, yaw: float, vx: float = 0.0, vy: float = 0.0,
         vz: float = 0.0, wx: float = 0.0) -> np.ndarray:
    """The agents' observation vector (hapsal.twin.hhi.loop): pose 0-3, quiet 4, lifted 5,
    down 6, velocities 7-10, grips 11-12."""
    return np.array([0.10, y, z, yaw, 0.0, 1.0, 0.0, vx, vy, vz, wx, 1.0, 1.0])


@pytest.mark.parametrize("obs, expected", [
    # 5 cm off the hold along +y, moving further out: the partner still pushes
    (_obs(0.05, 0.0, 0.0, vy=0.05), True),
    # ... even slowly (the offset grows; whether the object moves at all is the quiet test)
    (_obs(0.05, 0.0, 0.0, vy=0.005), True),
    # the same offset, moving back toward the hold (its own spring): no push
    (_obs(0.05, 0.0, 0.0, vy=-0.05), False),
    # moving fast, but across the offset (the offset does not grow): no push
    (_obs(0.05, 0.0, 0.0, vz=0.2), False),
    # only sinking (vertical): no push, whatever the speed
    (_obs(0.0, 0.0, 0.0, vx=-0.3), False),
    # turned 0.2 rad off the hold and turning further: the partner still twists
    (_obs(0.0, 0.0, 0.2, wx=0.3), True),
    # turning back toward the hold: no twist
    (_obs(0.0, 0.0, 0.2, wx=-0.3), False),
    # turned the other way, turning further the other way
    (_obs(0.0, 0.0, -0.2, wx=-0.3), True),
    # exactly at the hold, moving: no offset to grow yet
    (_obs(0.0, 0.0, 0.0, vy=0.3, wx=0.5), False),
    # turning back fast while drifting out slowly: each in units of its stillness threshold
    # (0.025 m/s, 0.12 rad/s): 0.05 m x 0.01 m/s / 0.025^2 = 0.8 s against
    # 0.2 rad x 0.3 rad/s / 0.12^2 = 4.2 s back: the offset shrinks
    (_obs(0.05, 0.0, 0.2, vy=0.01, wx=-0.3), False),
    # drifting out faster than it turns back: 0.05 x 0.05 / 0.025^2 = 4 s out, 0.2 x 0.05 /
    # 0.12^2 = 0.69 s back
    (_obs(0.05, 0.0, 0.2, vy=0.05, wx=-0.05), True),
])
def test_a_weakened_hold_feels_a_push_only_while_the_offset_from_it_grows(obs, expected):
    P, S = _state()
    assert _dragged_away(P, S, obs) is expected


def test_the_push_is_read_relative_to_the_hold_reference_not_the_origin():
    """A hold at y = 0.3 m: the object at 0.25 m moving toward +y is moving back."""
    P, S = _state(ref_y=0.3)
    assert _dragged_away(P, S, _obs(0.25, 0.0, 0.0, vy=0.05)) is False
    assert _dragged_away(P, S, _obs(0.25, 0.0, 0.0, vy=-0.05)) is True
