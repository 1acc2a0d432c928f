"""The pHHI twin's trial loop (Section 2.1): set-up of one trial's draws and the compiled
1 kHz loop over two partners and the rigid body.

:func:`prepare` makes every random draw of a trial in the order the twin has always made
them (tremor E, jitter E, tremor S, jitter S from the trial seed; conflict mode and internal
force from the issue-13 stream) and keeps the generator for the sensor models;
:func:`run_compiled` runs the loop with numba (``cache=True``: compiled once per machine
into ``__pycache__``). ``run_reference`` (tests/twin_hhi_reference.py) runs the same
:class:`TrialSetup` in pure Python; tests/twin/hhi/test_loop.py holds the two together.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from hapsal.twin.hhi import agent as ag
from hapsal.twin.hhi.body import (
    C_AQ,
    C_G0,
    C_LIFT,
    C_M,
    C_NGX,
    C_NGY,
    C_NGZ,
    C_SETTLE_END,
    C_VQ2,
    C_WQ2,
    N_X,
    accelerations,
    body_constants,
    contact,
    geometry,
    integrate,
    rotation,
)
from hapsal.twin.hhi.draws import (
    agent_jitter,
    draw_conflict_mode,
    internal_force_series,
    stream,
    tremor,
)
from hapsal.twin.hhi.impedance import wrench
from hapsal.twin.hhi.plan import _pmin
from hapsal.twin.hhi.script import scripts
from hapsal.twin.hhi.update import update

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi

N_LOG = 33  # R (9), p (3), a (3), w_b (3), alpha_b (3), E wrench (6), S wrench (6)


@dataclass
class TrialSetup:
    """Everything one trial's loop needs, all draws made (see the module docstring)."""

    cfg: TwinHhi
    geo: dict
    dyad: dict
    mode: str
    tokens: dict  # role -> parsed script
    jitter: dict  # role -> (reaction times, speed factors)
    noise: dict  # role -> (n_cap, 6) tremor
    f_int: np.ndarray  # internal force (N, squeeze > 0) per sample
    n_g: tuple  # unit grip-to-grip axis, object frame
    fs: float
    sub: int
    dt: float
    n_cap: int
    settle_end: float
    dec: int  # truth decimation (samples)
    rng: np.random.Generator  # continues into the sensor models


@dataclass
class LoopResult:
    """Log (n_out, 33) at the sample rate, intention log (k, 11), length and outcome."""

    log: np.ndarray
    intents: np.ndarray
    n_out: int
    ended: str  # "script" or "cap"
    subject_yields: int
    experimenter_gives_in: int


def prepare(cfg: TwinHhi, dyad: dict, scenario: str, seed: int) -> TrialSetup:
    """Draw one trial of ``scenario`` for ``dyad`` (:func:`hapsal.twin.hhi.draws.draw_dyad`)
    from ``seed``; the cross-field checks the schema cannot state are made here."""
    geo = geometry(cfg)
    fs = float(cfg.sample_rate_hz)
    sub = int(cfg.physics_substeps)
    e_tokens, s_tokens = scripts(cfg, scenario)
    for role in ("experimenter", "subject", "shared"):
        if role not in dyad:
            raise ValueError(f"simulate_trial: dyad lacks '{role}'; build it with draw_dyad()")
    shared = dyad["shared"]
    rng = np.random.default_rng(seed)
    rng_new = stream(seed, 13)  # internal force and per-trial conflict mode
    mode = shared["conflict_mode"]
    if mode is None:
        mode = draw_conflict_mode(rng_new, cfg.conflict.resolution_probabilities)
    n_cap = int(round(float(cfg.max_duration_s) * fs)) + 1
    fc = float(cfg.agents.tremor_cutoff_hz)
    noise, jitter = {}, {}
    for role, key, toks in (("E", "experimenter", e_tokens), ("S", "subject", s_tokens)):
        noise[role] = tremor(rng, n_cap, dyad[key]["force_noise_n"], fc, fs)
        jitter[role] = agent_jitter(rng, dyad[key], cfg, shared, len(toks))
    f_int = internal_force_series(
        rng_new, n_cap, float(shared["internal_force_N"]),
        float(cfg.internal_force.within_trial_sd_N),
        float(cfg.internal_force.time_constant_s), fs)
    n_g = np.subtract(geo["grip"]["E"], geo["grip"]["S"])
    if not np.linalg.norm(n_g) > 0:  # cross-field rule the schema cannot state
        raise ValueError("twin_hhi config: 'object.grip_m': E and S grip at the same point. "
                         "Fix: give the two grips different positions.")
    n_g = tuple(float(v) for v in n_g / np.linalg.norm(n_g))
    dec = max(1, int(round(float(cfg.truth.decimation_s) * fs)))
    return TrialSetup(cfg, geo, dyad, mode, {"E": e_tokens, "S": s_tokens}, jitter, noise,
                      f_int, n_g, fs, sub, 1.0 / (fs * sub), n_cap,
                      float(cfg.settle_after_end_s), dec, rng)


def run_compiled(setup: TrialSetup) -> LoopResult:
    """Run the trial loop of ``setup`` compiled (:func:`_loop`)."""
    cfg, geo = setup.cfg, setup.geo
    vq = float(cfg.agents.quiet_speed_m_s)
    wq = float(cfg.agents.quiet_rate_rad_s)
    c = body_constants(cfg, geo, setup.n_g, vq ** 2, wq ** 2, setup.dt)
    targets = np.array([geo["targets"]["red"], geo["targets"]["black"]], dtype=float)
    arrays = []
    for role, key in (("E", "experimenter"), ("S", "subject")):
        rts, speeds = setup.jitter[role]
        P = ag.agent_constants(role, setup.dyad[key], cfg, geo, rts, setup.dyad["shared"],
                               setup.mode)
        ti, tf = ag.token_tables(cfg, setup.tokens[role], geo["targets"])
        arrays.append((P, ag.initial_state(), ti, tf, np.asarray(rts, dtype=float),
                       np.asarray(speeds, dtype=float),
                       np.ascontiguousarray(setup.noise[role], dtype=float)))
    (PE, SE, tiE, tfE, rtsE, spE, nE), (PS, SS, tiS, tfS, rtsS, spS, nS) = arrays
    log = np.empty((setup.n_cap, N_LOG))
    intents = np.empty((setup.n_cap // setup.dec + 1, 11))
    n_out, n_int, ended = _loop(PE, SE, tiE, tfE, rtsE, spE, nE, PS, SS, tiS, tfS, rtsS, spS,
                                nS, targets, np.ascontiguousarray(setup.f_int, dtype=float), c,
                                setup.n_cap, setup.sub, setup.dt, setup.dec, log, intents)
    return LoopResult(log[:n_out].copy(), intents[:n_int].copy(), int(n_out),
                      "script" if ended else "cap", int(SS[ag.S_YIELDS]), int(SE[ag.S_YIELDS]))


@njit(cache=True)
def _observe(X, R, w, Z, c, obs, gE: float, gS: float) -> None:
    """What both partners perceive this step (``obs``, see :mod:`hapsal.twin.hhi.plan`):
    the pose with a continuous yaw, low-passed stillness, lifted/put down, velocities and the
    partners' grasp factors (a partner that let go is felt as the whole weight)."""
    # yaw as the agents perceive it: continuous, not wrapped at +-180 deg (a second
    # quarter turn after a given-in hold goes past 180); turns = 0 leaves it exact
    psi = math.atan2(-R[5], R[8]) + Z[2]
    if psi - Z[3] > math.pi:
        Z[2] -= 2.0 * math.pi
        psi -= 2.0 * math.pi
    elif psi - Z[3] < -math.pi:
        Z[2] += 2.0 * math.pi
        psi += 2.0 * math.pi
    Z[3] = psi
    # perceived stillness: speeds low-passed like a human observer would (no tremor)
    vx, vy, vz = X[3], X[4], X[5]
    Z[0] += (vx * vx + vy * vy + vz * vz - Z[0]) * c[C_AQ]
    Z[1] += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - Z[1]) * c[C_AQ]
    if X[0] > c[C_LIFT]:
        Z[4] = 1.0
    Z[5] = 1.0 if Z[4] != 0.0 and X[0] < 0.02 else 0.0
    obs[0], obs[1], obs[2], obs[3] = X[0], X[1], X[2], psi
    obs[4] = 1.0 if Z[0] < c[C_VQ2] and Z[1] < c[C_WQ2] else 0.0
    obs[5], obs[6] = Z[4], Z[5]
    obs[7], obs[8], obs[9], obs[10] = vx, vy, vz, w[0]
    obs[11], obs[12] = gE, gS


@njit(cache=True)
def _total_wrench(WE, WS, R, c, fi: float, FT) -> None:
    """Squeeze the partners' forces by the internal force ``fi`` (E along -n_g, S along +n_g,
    world frame: equal and opposite, so it moves nothing) and sum both wrenches and gravity
    about the COM into FT."""
    if fi != 0.0:
        ngx, ngy, ngz = c[C_NGX], c[C_NGY], c[C_NGZ]
        nx = R[0] * ngx + R[1] * ngy + R[2] * ngz
        ny = R[3] * ngx + R[4] * ngy + R[5] * ngz
        nz = R[6] * ngx + R[7] * ngy + R[8] * ngz
        WE[0] -= fi * nx
        WE[1] -= fi * ny
        WE[2] -= fi * nz
        WS[0] += fi * nx
        WS[1] += fi * ny
        WS[2] += fi * nz
    FEx, FEy, FEz, rEx, rEy, rEz = WE[0], WE[1], WE[2], WE[6], WE[7], WE[8]
    FSx, FSy, FSz, rSx, rSy, rSz = WS[0], WS[1], WS[2], WS[6], WS[7], WS[8]
    FT[0] = FEx + FSx - c[C_M] * c[C_G0]
    FT[1] = FEy + FSy
    FT[2] = FEz + FSz
    FT[3] = WE[3] + WS[3] + rEy * FEz - rEz * FEy + rSy * FSz - rSz * FSy
    FT[4] = WE[4] + WS[4] + rEz * FEx - rEx * FEz + rSz * FSx - rSx * FSz
    FT[5] = WE[5] + WS[5] + rEx * FEy - rEy * FEx + rSx * FSy - rSy * FSx


@njit(cache=True)
def _log_row(row, R, X, acc, WE, WS) -> None:
    """One row of the sample log: R, p, a, w_b, alpha_b, E wrench, S wrench."""
    for k in range(9):
        row[k] = R[k]
    for k in range(3):
        row[9 + k] = X[k]
        row[12 + k] = acc[k]
        row[15 + k] = X[10 + k]
        row[18 + k] = acc[3 + k]
    for k in range(6):
        row[21 + k] = WE[k]
        row[27 + k] = WS[k]


@njit(cache=True)
def _loop(PE, SE, tiE, tfE, rtsE, spE, nE, PS, SS, tiS, tfS, rtsS, spS, nS, targets, f_int, c,
          n_cap, sub, dt, dec, log, intents):
    """The 1 kHz loop (``sub`` physics steps per sample): perceive, both partners update
    their intention and act, the table pushes back, the body moves. The trial ends
    ``settle_after_end_s`` after E's last primitive (cap ``n_cap`` samples)."""
    X = np.zeros(N_X)
    X[6] = 1.0  # resting, level
    Z = np.zeros(6)  # v^2 and w^2 low-passed, yaw turns, previous yaw, lifted, down
    R, w, obs = np.empty(9), np.empty(3), np.empty(13)
    WE, WS, FT, acc = np.empty(9), np.empty(9), np.empty(6), np.empty(6)
    has_end, t_end, n_out, n_int = False, 0.0, n_cap, 0
    for i in range(n_cap):
        if has_end and i * sub * dt >= t_end - 1e-9:
            n_out = i
            break
        for j in range(sub):
            t = (i * sub + j) * dt
            rotation(X, R)
            for k in range(3):
                w[k] = R[3 * k] * X[10] + R[3 * k + 1] * X[11] + R[3 * k + 2] * X[12]
            _observe(X, R, w, Z, c, obs, SE[ag.S_GRIP], SS[ag.S_GRIP])
            update(PE, SE, tiE, tfE, rtsE, spE, targets, t, dt, obs)
            update(PS, SS, tiS, tfS, rtsS, spS, targets, t, dt, obs)
            if not has_end and SE[ag.S_DONE] != 0.0:
                has_end, t_end = True, SE[ag.S_DONE_T] + c[C_SETTLE_END]
            wrench(PE, SE, R, X, w, nE[i], WE)
            wrench(PS, SS, R, X, w, nS[i], WS)
            _total_wrench(WE, WS, R, c, _pmin(SE[ag.S_GRIP], SS[ag.S_GRIP]) * f_int[i], FT)
            contact(X, R, w, c, FT)
            accelerations(X, R, c, FT, acc)
            if j == 0:
                _log_row(log[i], R, X, acc, WE, WS)
                if i % dec == 0:
                    intents[n_int, 0] = t
                    intents[n_int, 1:6] = SE[ag.S_INTENT:ag.S_INTENT + 5]
                    intents[n_int, 6:11] = SS[ag.S_INTENT:ag.S_INTENT + 5]
                    n_int += 1
            integrate(X, acc, dt)
    return n_out, n_int, has_end and n_out != n_cap
