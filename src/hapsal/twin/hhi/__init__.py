"""pHHI digital twin: the Chapter 2 experiment as a physical model (Sections 2.1.1-2.1.5).

A 6-DoF rigid box (Section 2.1.1: 3.1 kg, 30 x 25 x 10 cm) rests on a table and is carried
by two simulated partners. Each partner (experimenter E at +z, subject S at -z) is an agent
with its *own* intended object-pose trajectory (minimum-jerk primitives of Table 2.1 toward
its own targets, own reaction time and speed) and acts on the object only through an
impedance law at its hand plus wrist torques. Harmony and conflict (HT, CT, HR, CR) are never
written into any signal: they arise from the different intentions through the dynamics.

Measured quantities follow docs/data_formats.md: each F/T sensor reports the wrench the
handle applies to the object body (hand wrench corrected for the handle's own weight and
inertia) about the sensor origin in its own frame, so ``tau^m`` (eq. 2.1) arises physically
from the wrist torques and the grip offset. The camera samples the pose at 25 Hz.

The ground truth is derived from the agents' internal intention states only.

Protocol (Section 2.1.4): grasp beep at 0 s (grip ramps in after each reaction time), start
beep at 5 s (lift U). The subject runs {U, R_x+, T_z-, T_y+, R_x-, D} with translations to the
world-fixed red/black targets and relative +-90 deg yaws; the experimenter runs its Table 2.1
script with object-frame relative primitives and '-' holds. A conflict (the subject pushes
against a hold) is resolved in one of three ways, drawn per trial (or per dyad) from
``conflict.resolution_probabilities``; the conflict itself always arises from the different
intentions through the dynamics:

* ``subject_yields``: after sustained resistance (tracking error above a threshold for its
  yield time) the subject stops and follows until the object has been quiet for a dwell;
* ``compromise``: the holder, feeling a sustained push, moves its hold reference a fraction
  of the way toward the goal it infers from the push (the marked target in that direction,
  or the task's rotation); the subject, feeling sustained resistance, retracts its own goal
  by the same fraction toward the pose where the partner held the object; both end at an
  intermediate pose (a second sustained resistance makes the subject yield);
* ``hold_weakens``: the holder's impedance gain decays after it feels a sustained push;
  once it is as compliant as a follower it gives in and follows, ending displaced, if the
  partner still pushes (the object's offset from the hold grows); otherwise it holds
  firmly where the object is.

Against the experimenter's own scripted motions the subject always yields (E is the task
supervisor, Section 2.1.3). Each dyad also carries an internal (squeeze > 0 / stretch < 0)
force: equal and opposite partner forces along the grip-to-grip axis, a dyad-level mean plus
a slow Ornstein-Uhlenbeck fluctuation, so it moves nothing. Between dyads, self-chosen
amplitudes (lift height, rotation angle) and movement speed scale by dyad factors.
The trial ends ``settle_after_end_s`` after the experimenter's D (cap ``max_duration_s``).
The twin's config reaches it as an argument: the ``twin_hhi`` section as its typed model
(:class:`hapsal.config_models.TwinHhi`, attribute access), validated once at the boundary
(the CLI, or :func:`load_config` for a file the caller names) and not checked again inside.
Modules: :mod:`.script` (scripts, tokens), :mod:`.draws` (dyads and trial draws),
:mod:`.agent` (a partner as arrays), :mod:`.plan` and :mod:`.update` (intention state
machine), :mod:`.impedance` (force law), :mod:`.body` (rigid body, table contact),
:mod:`.loop` (the compiled 1 kHz loop), :mod:`.sensors`, :mod:`.truth`, :mod:`.simulate`;
:mod:`.reference` keeps the pure-Python loop the compiled one is tested against;
:mod:`._cache` gives all compiled functions one numba cache stamp.
Parameters and their sources: config/sections/twin_hhi.yaml (schema
workflow/schemas/sections/).
"""

# first: the numba cache locators must be in place before any compiled function is defined
from hapsal.twin.hhi import _cache  # noqa: F401, I001
from hapsal.twin.hhi.draws import (
    CONFLICT_MODES,
    draw_conflict_mode,
    draw_dyad,
    dyad_factor,
    internal_force_series,
)
from hapsal.twin.hhi.script import expected_behaviours, load_config
from hapsal.twin.hhi.sensors import _COLUMNS, _UNITS
from hapsal.twin.hhi.simulate import SimulatedTrial, simulate_subject, simulate_trial
from hapsal.twin.hhi.truth import _K_FOLLOW, _K_HOLD, _K_IDLE, _K_R, _K_T, _K_UD
from hapsal.twin.hhi.truth import truth_segments as _truth
from hapsal.twin.seeding import trial_seed

__all__ = [
    "CONFLICT_MODES", "SimulatedTrial", "draw_conflict_mode", "draw_dyad", "dyad_factor",
    "expected_behaviours", "internal_force_series", "load_config", "simulate_subject",
    "simulate_trial", "trial_seed", "_COLUMNS", "_UNITS", "_K_FOLLOW", "_K_HOLD", "_K_IDLE",
    "_K_R", "_K_T", "_K_UD", "_truth",
]
