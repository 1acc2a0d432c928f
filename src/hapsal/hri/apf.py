"""Hybrid attractive potential field of the proactive robot (section 3.1.3, eq. 3.2).

No repulsive field (no obstacles in the study, so ``F_ATT = -grad U_ATT``).

Regimes, with ``rho_T = |Q - Q_TARGET|``, ``l = |Q_START - Q_TARGET|``,
``rho_S = |Q - Q_START|`` and ``m = (d_s - rho_S)/l + rho_S/d_s`` (exactly as written):

1. ``rho_T <= d_t``               : ``F = -xi (Q - Q_T)``                 (quadratic well)
2. ``l - d_s > rho_T > d_t``      : ``F = -d_t xi (Q - Q_T)/rho_T``       (conic, |F| = d_t xi)
3. ``rho_T >= l - d_s`` (not 1)   : ``F = -d_t xi (Q - Q_T)/rho_T * m``   (start ramp)

Regime 1 is tested first, so it wins wherever its condition holds. On the start-target
line ``m`` rises linearly from ``d_s/l`` at ``Q_START`` to 1 at ``rho_S = d_s``, which makes
regimes 3 and 2 continuous there.  Caveats of the formula as written (kept, documented):

* off the start-target line, or behind the start, ``rho_S`` can exceed ``d_s`` while still
  in regime 3, and ``m`` (hence |F|) grows without bound; pass ``m_max`` to clip it;
* if ``l <= d_s`` then ``l - d_s <= 0``: regime 2 is empty, every point outside the
  catchment area ``d_t`` is in regime 3, and at the start ``m = d_s/l >= 1``, i.e. the ramp
  no longer softens the start (the robot starts at or above the full force ``d_t xi``);
* if ``l <= d_t + d_s`` regime 2 is empty as well (the start ramp meets the quadratic well);
* ``l == 0`` (target at the start) gives ``m`` undefined; we then use regime 1/2 only.
"""

from __future__ import annotations

import numpy as np

__all__ = ["attractive_force", "apf_regime"]


def apf_regime(rho_T: float, l: float, d_t: float, d_s: float) -> int:
    """Regime (1, 2 or 3) of eq. 3.2 for target distance ``rho_T`` (see module docstring)."""
    if rho_T <= d_t:
        return 1
    if l - d_s > rho_T:
        return 2
    return 3


def attractive_force(Q: np.ndarray, Q_target: np.ndarray, Q_start: np.ndarray,
                     d_t: float = 0.08, d_s: float = 0.04, xi: float = 125.0,
                     m_max: float | None = None) -> np.ndarray:
    """Attractive force ``F_ATT`` [N] at object position ``Q`` [m] (eq. 3.2).

    ``Q``, ``Q_target``, ``Q_start`` are same-length position vectors in the robot base
    frame (2-D xy or 3-D). Paper values: ``d_t = 0.08`` m, ``d_s = 0.04`` m, ``xi = 125``
    N/m, so the conic plateau is ``d_t xi = 10`` N.
    """
    Q = np.asarray(Q, float)
    Q_target = np.asarray(Q_target, float)
    Q_start = np.asarray(Q_start, float)
    if not (d_t > 0 and d_s > 0 and xi > 0):
        raise ValueError(f"attractive_force: d_t ({d_t}), d_s ({d_s}), xi ({xi}) must be > 0")
    e = Q - Q_target
    rho_T = float(np.sqrt(e @ e))
    l = float(np.linalg.norm(Q_start - Q_target))
    if rho_T <= d_t:
        return -xi * e
    F = -d_t * xi * e / rho_T
    if l - d_s > rho_T or l == 0.0:
        return F
    rho_S = float(np.linalg.norm(Q - Q_start))
    m = (d_s - rho_S) / l + rho_S / d_s
    if m_max is not None:
        m = min(m, m_max)
    return F * m
