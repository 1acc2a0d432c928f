"""Random draws of the pHHI twin (Sections 2.1.3-2.1.4): dyads, conflict modes, reaction-time
and speed jitter, tremor and the internal force.

Every draw comes from a seeded generator passed in (subject seed for the dyad, trial seed for
the trial); the order of draws is part of the output, so each function documents what it
draws and the callers keep the order of the original loop.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

if TYPE_CHECKING:
    from hapsal.config_models import Dist, ResolutionProbabilities, TwinHhi

_DYAD_KEYS_COMMON = ("stiffness_n_per_m", "damping_ns_per_m", "rot_stiffness_nm_per_rad",
                     "rot_damping_nms_per_rad", "reaction_time_s", "speed_factor",
                     "force_noise_n", "weight_share", "ff_acc_gain")
_DYAD_KEYS_SUBJECT = ("yield_time_s", "post_yield_dwell_s")
CONFLICT_MODES = ("subject_yields", "compromise", "hold_weakens")


def _draw_spec(rng: np.random.Generator, spec: Dist, key: str) -> float:
    """One draw of a truncated normal ``{mean, sd, min, max}`` (a schema ``dist``)."""
    mean, sd, lo, hi = (float(v) for v in (spec.mean, spec.sd, spec.min, spec.max))
    if lo > hi:  # cross-field rule the schema cannot state
        raise ValueError(f"twin_hhi config: '{key}': min {lo:g} > max {hi:g}. Fix: give "
                         "min <= max.")
    return float(np.clip(mean + sd * rng.standard_normal(), lo, hi))


def draw_dyad(cfg: TwinHhi, seed: int) -> dict:
    """Per-dyad partner parameters drawn from ``cfg.dyad`` with default_rng(seed) (pure).

    Returns ``{"experimenter": {...}, "subject": {...}}``; ``grip_torque_nm`` is a 3-vector
    (object frame) of the constant wrist torque that comes with each partner's grasp.
    """
    rng = np.random.default_rng(seed)
    out: dict = {}
    for role in ("experimenter", "subject"):
        specs = getattr(cfg.dyad, role)
        keys = _DYAD_KEYS_COMMON + (_DYAD_KEYS_SUBJECT if role == "subject" else ())
        par = {k: _draw_spec(rng, getattr(specs, k), f"dyad.{role}.{k}") for k in keys}
        gspec = specs.grip_torque_nm
        par["grip_torque_nm"] = [_draw_spec(rng, gspec, f"dyad.{role}.grip_torque_nm")
                                 for _ in range(3)]
        out[role] = par
    out["shared"] = _draw_shared(cfg, seed)
    return out


def stream(seed: int, tag: int) -> np.random.Generator:
    """Independent random stream for the issue-13 mechanisms: their draws leave every
    earlier stream (dyad partners, reaction times, tremor, sensors) unchanged."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(tag)]))


def dyad_factor(rng: np.random.Generator, cv: float) -> float:
    """Between-dyad scale factor 1 + cv z (z standard normal), clipped to 1 +- 2.5 cv."""
    return float(np.clip(1.0 + cv * rng.standard_normal(), 1.0 - 2.5 * cv, 1.0 + 2.5 * cv))


def draw_conflict_mode(rng: np.random.Generator,
                       probabilities: ResolutionProbabilities) -> str:
    """One conflict-resolution mode (CONFLICT_MODES) drawn with the configured probabilities
    (``conflict.resolution_probabilities``; the schema gives each mode a probability in
    [0, 1])."""
    p = np.array([float(getattr(probabilities, k)) for k in CONFLICT_MODES])
    if not math.isclose(p.sum(), 1.0, abs_tol=1e-6):  # cross-field: the schema cannot sum
        raise ValueError("twin_hhi config: 'conflict.resolution_probabilities' sum to "
                         f"{p.sum():g}. Fix: make the three probabilities sum to 1.")
    return CONFLICT_MODES[int(np.searchsorted(np.cumsum(p) / p.sum(), rng.uniform(),
                                              side="right"))]


def _draw_shared(cfg: TwinHhi, seed: int) -> dict:
    """Dyad-level traits shared by both partners: amplitude and speed factors, mean internal
    force (N, squeeze > 0) and, with ``conflict.draw_per: dyad``, the resolution mode."""
    rng = stream(seed, 13)
    shared = {"amplitude_factor": dyad_factor(rng, float(cfg.dyad.amplitude_cv)),
              "speed_factor": dyad_factor(rng, float(cfg.dyad.speed_cv)),
              "internal_force_N": _draw_spec(rng, cfg.internal_force.dyad_mean_N,
                                             "internal_force.dyad_mean_N")}
    per = cfg.conflict.draw_per  # dyad or trial (schema enum)
    mode = draw_conflict_mode(rng, cfg.conflict.resolution_probabilities)
    shared["conflict_mode"] = mode if per == "dyad" else None
    return shared


def internal_force_series(rng: np.random.Generator, n: int, mean: float, sd: float,
                          tau: float, fs: float) -> np.ndarray:
    """Internal force f(t) = mean + x(t), x a stationary Ornstein-Uhlenbeck process of standard
    deviation ``sd`` and time constant ``tau`` (exact AR(1) discretisation at ``fs``)."""
    a = math.exp(-1.0 / (tau * fs))
    w = rng.standard_normal(n) * sd * math.sqrt(1.0 - a * a)
    w[0] = sd * rng.standard_normal()  # start in the stationary distribution
    return mean + ar1_filter(1.0, a, w)



def tremor(rng: np.random.Generator, n: int, sd_force: float, fc: float, fs: float) -> np.ndarray:
    """Low-pass filtered physiological force noise (N) and wrist torque noise (N m), (n, 6)."""
    a = math.exp(-2.0 * math.pi * fc / fs)
    white = rng.standard_normal((n, 6))
    gain = math.sqrt(1.0 - a * a) / (1.0 - a)  # restores unit variance after the AR(1) filter
    col = ar1_filter(1.0 - a, a, white) * gain
    col[:, :3] *= sd_force
    col[:, 3:] *= sd_force * 0.01  # ~1 cm equivalent lever of the wrist
    return col


def agent_jitter(rng: np.random.Generator, par: dict, cfg: TwinHhi, shared: dict,
                 n_tokens: int) -> tuple[list, list]:
    """Per-primitive reaction times and speed factors of one partner (Section 2.1.3): first
    ``n_tokens + 4`` reaction-time normals, then as many speed normals."""
    ag = cfg.agents
    n_draw = n_tokens + 4
    rt0 = par["reaction_time_s"]
    jit = float(ag.reaction_jitter_s)
    rts = [max(0.1, rt0 + jit * v) for v in rng.standard_normal(n_draw)]
    sj = float(ag.speed_jitter)
    speeds = [par["speed_factor"] * float(shared["speed_factor"]) * max(0.5, 1.0 + sj * v)
              for v in rng.standard_normal(n_draw)]
    return rts, speeds


@njit(cache=True)
def _ar1_column(b0: float, a1: float, x, y) -> None:
    z = 0.0
    for n in range(x.shape[0]):
        xn = x[n]
        y[n] = z + b0 * xn
        z = xn * 0.0 - y[n] * a1  # last delay: b1 = 0 (b padded to len(a))


@njit(cache=True)
def _ar1(b0: float, a: float, x):
    y = np.empty_like(x)
    if x.ndim == 1:
        _ar1_column(b0, -a, x, y)
    else:
        for c in range(x.shape[1]):
            _ar1_column(b0, -a, x[:, c], y[:, c])
    return y


def ar1_filter(b0: float, a: float, x: np.ndarray) -> np.ndarray:
    """y[n] = b0 x[n] + a y[n-1] along axis 0 from rest, rounded exactly as
    ``scipy.signal.lfilter([b0], [1, -a], x, axis=0)`` rounds it (its direct form II
    transposed: y = z + b0 x, z = x b1 - y a1 with b1 = 0, a1 = -a), so that the job need not
    import scipy.signal (about 1.5 CPU-s of start-up)."""
    x = np.asarray(x, dtype=np.float64)
    if x.ndim not in (1, 2):
        raise ValueError(f"ar1_filter: x has {x.ndim} dimensions. Fix: pass a 1-D series or a "
                         "2-D array filtered along axis 0.")
    return _ar1(float(b0), float(a), x)
