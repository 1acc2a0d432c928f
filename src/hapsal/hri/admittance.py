"""Admittance controller of the pHRI robot (section 3.1.2, eq. 3.1).

``Y(s) = V_REF(s) / F_T(s) = K_A / (tau_A s + 1)`` discretised with a zero-order hold
(exact for piecewise-constant force): ``a = exp(-dt / tau_A)``,
``V_REF[k+1] = a V_REF[k] + K_A (1 - a) F_T[k]``.  The same first-order ZOH law models the
robot's own motion-controller lag from ``V_REF`` to the physical velocity ``V``
(:class:`FirstOrderLag`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["FirstOrderLag", "AdmittanceFilter", "step_response", "zoh_pole"]


def zoh_pole(tau: float, dt: float) -> float:
    """Discrete pole ``a = exp(-dt/tau)`` of a ZOH-discretised first-order lag (tau > 0)."""
    if not (tau > 0 and dt > 0):
        raise ValueError(f"zoh_pole: tau ({tau}) and dt ({dt}) must be > 0; fix the config")
    return float(np.exp(-dt / tau))


class FirstOrderLag:
    """Vector first-order lag ``G(s) = K / (tau s + 1)``, ZOH-exact discretisation.

    ``step(u)`` applies input ``u[k]`` over one period and returns ``y[k+1]``.
    """

    def __init__(self, gain: float, tau: float, dt: float, dim: int = 2) -> None:
        self.gain = float(gain)
        self.tau = float(tau)
        self.dt = float(dt)
        self.a = zoh_pole(tau, dt)
        self.b = self.gain * (1.0 - self.a)  # input gain so the DC gain is exactly K
        self.y = np.zeros(int(dim))

    def reset(self, y0: np.ndarray | None = None) -> None:
        """Set the state (output) to ``y0`` (zeros by default)."""
        self.y = np.zeros_like(self.y) if y0 is None else np.asarray(y0, float).copy()

    def step(self, u: np.ndarray) -> np.ndarray:
        """Advance one sample with input ``u`` held constant; return the new output."""
        self.y = self.a * self.y + self.b * np.asarray(u, float)
        return self.y


class AdmittanceFilter(FirstOrderLag):
    """Admittance ``Y(s) = K_A / (tau_A s + 1)`` (eq. 3.1): total force F_T [N] -> V_REF [m/s].

    Paper values (3.2): ``K_A = 0.0167`` m/(N s), ``tau_A = 0.054`` s, ``dt = 1/125`` s.
    """

    def __init__(self, K_A: float = 0.0167, tau_A: float = 0.054, dt: float = 1 / 125,
                 dim: int = 2) -> None:
        super().__init__(K_A, tau_A, dt, dim)
        self.K_A = self.gain
        self.tau_A = self.tau


def step_response(K_A: float, tau_A: float, dt: float, n: int, F: np.ndarray | float
                  ) -> np.ndarray:
    """V_REF at samples 0..n-1 for a force step ``F`` applied from sample 0 (eq. 3.1, ZOH).

    Vectorised closed form of the recursion from rest:
    ``V_REF[k] = K_A F (1 - a**k)`` = ``K_A F (1 - exp(-k dt / tau_A))``.
    Returns shape ``(n,) + shape(F)``.
    """
    if n < 0:
        raise ValueError(f"step_response: n ({n}) must be >= 0")
    a = zoh_pole(tau_A, dt)
    k = np.arange(int(n), dtype=float)
    F = np.asarray(F, float)
    return K_A * (1.0 - a ** k).reshape((-1,) + (1,) * F.ndim) * F
