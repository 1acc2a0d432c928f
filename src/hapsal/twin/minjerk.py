"""Minimum-jerk motion primitives for the digital-twin agents.

The partners of the pHHI twin (Section 2.1.3, Table 2.1) plan every primitive motion
(U, D, T, R) as a minimum-jerk point-to-point movement (Flash & Hogan 1985):

    x(s) = x0 + (x1 - x0) (10 s^3 - 15 s^4 + 6 s^5),   s = (t - t0) / duration in [0, 1],

which has zero velocity and acceleration at both ends.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def minimum_jerk(
    t: ArrayLike, t0: float, duration: float, x0: ArrayLike, x1: ArrayLike
) -> np.ndarray:
    """Minimum-jerk position profile from ``x0`` (at ``t0``) to ``x1`` (at ``t0 + duration``).

    Vectorised over ``t``; ``x0``/``x1`` may be scalars or equal-shape arrays, in which case
    the result has shape ``t.shape + x0.shape``. Before ``t0`` the profile holds ``x0``,
    after the end it holds ``x1``.
    """
    if not duration > 0:
        raise ValueError(f"minimum_jerk: duration must be > 0 s, got {duration!r}; pass a positive "
                         "movement time")
    t = np.asarray(t, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    x1 = np.asarray(x1, dtype=float)
    if x0.shape != x1.shape:
        raise ValueError(f"minimum_jerk: x0 shape {x0.shape} != x1 shape {x1.shape}; "
                         "give start and end points of equal shape")
    s = np.clip((t - t0) / duration, 0.0, 1.0)
    shape = mj_shape(s)
    if x0.ndim:
        shape = shape.reshape(shape.shape + (1,) * x0.ndim)
    return x0 + (x1 - x0) * shape


def mj_shape(s: ArrayLike) -> np.ndarray:
    """Normalised minimum-jerk shape 10 s^3 - 15 s^4 + 6 s^5 (vectorised, s in [0, 1])."""
    s = np.asarray(s, dtype=float)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


def mj_scalar(s: float) -> tuple[float, float, float]:
    """Shape, first and second derivative w.r.t. phase ``s`` (plain floats, for the sim loop)."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    s2 = s * s
    p = s2 * s * (10.0 + s * (-15.0 + 6.0 * s))
    dp = 30.0 * s2 * (1.0 + s * (-2.0 + s))  # 30 s^2 (1 - s)^2
    ddp = 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s))  # 60 s (1 - s)(1 - 2 s)
    return p, dp, ddp
