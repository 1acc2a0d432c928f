"""Event-based segmentation of the pHRI training trials (Sections 3.2.1.2, 3.2.1.3; Table 3.1).

The dissertation's annotator segmented the training data "based on the expected behaviors
listed in Table 3.1 by following the procedure employed in Chapter 2" (3.2.1.3). Such an
annotator knows the scenario (the robot's target and the human's initial and final target,
Table 3.1) and the protocol's logged events (3.2.1.2): the start message, the moment the
screen shows a new target, the end ("parked") message; in the adaptive flow also the robot's
mode switches. This module splits the scenario's expected sequence at those events:

1. **Robot mode.** While the robot is a follower (``F_T = F_H``) it cannot disagree: WH.
   A follower lead-in (robot proactive only from ``robot_proactive_s``) is therefore WH.
2. **Target phases.** While the robot is proactive, the behaviour follows from the relation
   of its target to the human's *current* target. The human's target changes once per
   switching scenario (TS9-TS16): at ``target_switch_s`` plus a visual choice reaction time
   ``reaction_s`` (config; Hick-Hyman law, not fitted to any ground truth). Table 3.1's
   sequence is grouped into one unit per target phase (``behaviour_units``): ``WH, CP`` is
   one unit (harmonious approach, then the parking conflict of the same target pair), every
   other behaviour is a unit of its own; TS11 ``CD, WH, CP`` = ``[CD] | [WH, CP]``.
3. **WH -> CP inside a unit** (no event marks it): the partners' targets lie on one line
   from the APF start ``Q_START`` at different distances. ``Q_START`` follows the controller
   that produced the recording (``twin_hri.controller.q_start``, passed as ``q_start``):
   ``trial_start`` (default, Section 3.1.3 "the object's starting position") = the object's
   position at the start message; ``estimate`` = its position when the robot turned
   proactive (the start of each proactive interval; ``apf_q_start``). The conflict is the
   nearer partner parking -- holding the object back along that line -- while the farther
   one drives on (3.2.1.1, TS8). Its onset comes from what shows the nearer partner's intent
   in the recording (2.1.5: "the changes in forces applied in the direction of conflict";
   ``wh_cp_onset``). The human's force is its intent: for a nearer human, the start of the
   rise of the partners' opposing forces in the parking roles (``cp_role_opposition``) from
   its harmonious level. The robot is a velocity source whose measured force mostly mirrors
   the human's (admittance, eq. 3.1), so its intent shows in the motion: for a nearer robot,
   the object slowing to rest although the human pushes on harder (``robot_parking_onset``).
   Change points are threshold-free (two-level least squares, ``cp_split``). Nothing of the
   twin's internals (plans, intents, the APF catchment) is used.

Every segment runs from ``start_s`` to ``parked_s``: during the 2-s wait at the target the
last behaviour goes on (in a conflict the robot still pulls towards its own target; in
harmony both hold the object together). Missing events are derived from what an annotator
has (``resolve_events``): the robot log's ``ctrl_mode`` column for the mode switches, the
object position against the final target and ``geometry.target_tolerance_m`` for
``target_reached_s``, the end of the recording for ``parked_s``. A target switch cannot be
derived; a switching scenario without it, or a switch in a scenario without one, is an
input error. The twin's ground truth is never read here.

Intervals are half-open, ``t_start <= t < t_end``, as in :mod:`hapsal.segmentation.auto`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.hri.controller import Q_STARTS, ControllerParams
from hapsal.io.schema import input_error
from hapsal.protocol import expected_sequence
from hapsal.segmentation.auto import SEGMENT_COLUMNS

if TYPE_CHECKING:
    from hapsal.config_models import Io, Segmentation, SegmentationEvents, SegmentationHri

__all__ = ["TABLE_3_1", "EVENT_FIELDS", "TrialEvents", "behaviour_units", "mode_switches",
           "target_reached_time", "resolve_events", "robot_intervals", "cp_role_opposition",
           "cp_split", "rise_onset", "robot_parking_onset",
           "wh_cp_onset", "segment_trial_events", "hri_method", "load_event_inputs",
           "describe_events"]

#: Table 3.1: (robot target, human initial target, human final target) per training scenario.
TABLE_3_1: dict[str, tuple[str, str, str]] = {
    "TS1": ("B", "B", "B"), "TS2": ("E", "E", "E"), "TS3": ("B", "E", "E"),
    "TS4": ("E", "B", "B"), "TS5": ("B", "A", "A"), "TS6": ("B", "C", "C"),
    "TS7": ("E", "D", "D"), "TS8": ("E", "F", "F"), "TS9": ("B", "B", "F"),
    "TS10": ("E", "E", "B"), "TS11": ("E", "B", "D"), "TS12": ("E", "B", "F"),
    "TS13": ("B", "E", "A"), "TS14": ("B", "E", "C"), "TS15": ("E", "B", "E"),
    "TS16": ("B", "E", "B"),
}

#: The sidecar's ``events`` fields the segmenter reads (docs/data_formats.md).
EVENT_FIELDS = ("start_s", "robot_proactive_s", "robot_follower_s", "target_switch_s",
                "target_reached_s", "parked_s")

@dataclass(frozen=True)
class TrialEvents:
    """Resolved events of one trial (s since the start message) and where each came from:
    ``source[field]`` is ``logged``, ``ctrl_mode``, ``position``, ``trial_start``,
    ``trial_end``, ``assumed`` or ``none`` (no switch / reached time unknown)."""

    start_s: float
    proactive_s: tuple[float, ...]
    follower_s: tuple[float, ...]
    switch_s: float | None
    reached_s: float | None
    parked_s: float
    source: dict = field(default_factory=dict)


# --------------------------------------------------------------------------- helpers
def _events_cfg(cfg: Segmentation | SegmentationHri | SegmentationEvents
                ) -> SegmentationEvents:
    """The ``hri.events`` part of the typed ``segmentation`` section; the section, its
    ``hri`` part or the ``events`` part itself may be given. A key the rule did not pass is
    a :class:`hapsal.config.ConfigError` naming it when it is read."""
    from hapsal.config_models import Segmentation, SegmentationEvents, SegmentationHri

    if isinstance(cfg, Segmentation):
        cfg = cfg.hri
    if isinstance(cfg, SegmentationHri):
        cfg = cfg.events
    if not isinstance(cfg, SegmentationEvents):
        raise TypeError(f"segmentation.hri.events config: got {type(cfg).__name__}; pass the "
                        "typed segmentation section (hapsal.config_models.typed) or a part of it")
    return cfg


def behaviour_units(expected: list[str]) -> list[tuple[str, ...]]:
    """Group an expected sequence (Table 3.1) into one unit per target phase.

    ``WH`` directly followed by ``CP`` is one unit (the approach and the parking conflict of
    one target pair, 3.2.1.1); every other behaviour is a unit by itself.
    ``["CD", "WH", "CP"] -> [("CD",), ("WH", "CP")]``.
    """
    units: list[tuple[str, ...]] = []
    i = 0
    while i < len(expected):
        if expected[i] == "WH" and i + 1 < len(expected) and expected[i + 1] == "CP":
            units.append(("WH", "CP"))
            i += 2
        else:
            units.append((expected[i],))
            i += 1
    return units


def mode_switches(time: np.ndarray, mode: np.ndarray) -> tuple[list[float], list[float]]:
    """Times the robot log's ``ctrl_mode`` (0 follower, 1 proactive) turns 1 and turns 0.

    A log that starts proactive gives the first sample's time as the first proactive time.
    """
    time = np.asarray(time, float)
    on = np.asarray(mode) > 0.5
    rise = np.flatnonzero(on[1:] & ~on[:-1]) + 1
    fall = np.flatnonzero(~on[1:] & on[:-1]) + 1
    pro = time[rise].tolist()
    if on.size and on[0]:
        pro = [float(time[0])] + pro
    return [float(t) for t in pro], [float(t) for t in time[fall]]


def target_reached_time(time: np.ndarray, pos_xy: np.ndarray, target_xy, tol: float
                        ) -> float | None:
    """Start of the final stay within ``tol`` of the target (object rectangle green on the
    screen, 3.2.1.2): the first sample of the last within-tolerance run, provided it lasts to
    the end of the recording; ``None`` if the object is not at the target at the end."""
    d = np.linalg.norm(np.asarray(pos_xy, float) - np.asarray(target_xy, float), axis=1)
    inside = d <= tol
    if not inside.size or not inside[-1]:
        return None
    out = np.flatnonzero(~inside)
    return float(time[out[-1] + 1] if out.size else time[0])


def _number(value, where, name: str, fix: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
        raise input_error(where, f"events.{name}", f"must be a finite number of seconds, "
                          f"got {value!r}", fix)
    return float(value)


def _times(value, where, name: str) -> tuple[float, ...]:
    fix = f"write events.{name} as a list of times in s (since the start message)"
    if isinstance(value, int | float) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, list | tuple):
        raise input_error(where, f"events.{name}", f"must be a list of times, got {value!r}", fix)
    out = tuple(_number(v, where, name, fix) for v in value)
    if any(b < a for a, b in zip(out, out[1:], strict=False)):
        raise input_error(where, f"events.{name}", f"times {list(out)} are not increasing",
                          "sort them")
    return out


def resolve_events(meta: dict, time: np.ndarray, pos_xy: np.ndarray | None = None,
                   ctrl_mode: tuple[np.ndarray, np.ndarray] | None = None,
                   where: str | Path | None = None) -> TrialEvents:
    """The trial's events from the sidecar ``meta["events"]``, with documented fallbacks.

    * ``start_s``: the first sample's time if absent (raw time runs from the start message).
    * ``robot_proactive_s`` / ``robot_follower_s``: if absent, the 0 -> 1 / 1 -> 0 switches of
      the robot log column ``ctrl_mode`` (``ctrl_mode = (time, mode)``); without a log, the
      training protocol's robot is proactive from the start (3.2.1.1) and never a follower.
    * ``target_switch_s``: logged only (null = no switch); never derived.
    * ``target_reached_s``: if absent, ``target_reached_time`` of the object position against
      the human's final target (``geometry.targets``, ``human_targets``) and
      ``geometry.target_tolerance_m``; ``None`` when these are not in the sidecar.
    * ``parked_s``: if absent (or null: the trial hit a time cap), the end of the recording.

    Every event must lie within the recording (``start_s <= t <= end``, end = last sample
    plus one period); ``target_switch_s`` must agree with the scenario (Table 3.1: a switch
    iff the human's initial and final targets differ). Violations raise a one-line
    ``HapsalInputError`` naming the sidecar, the field and the fix.
    """
    time = np.asarray(time, float)
    span = _Span.of(time)
    ev = meta.get("events") or {}
    if not isinstance(ev, dict):
        raise input_error(where, "events", f"must be an object, got {ev!r}",
                          f"write events as {{{', '.join(EVENT_FIELDS)}}}")
    src: dict[str, str] = {}
    start = _start_event(ev, span, src, where)
    pro, fol = _robot_mode_events(ev, start, ctrl_mode, span, src, where)
    parked = _parked_event(ev, start, span, src, where)
    scenario = meta.get("scenario")
    human = meta.get("human_targets") or (list(TABLE_3_1[scenario][1:])
                                          if scenario in TABLE_3_1 else None)
    switch = _switch_event(ev, scenario, human, start, parked, span, src, where)
    reached = _reached_event(ev, meta, human, time, pos_xy, parked, span, src, where)
    return TrialEvents(start, pro, fol, switch, reached, parked, src)


@dataclass(frozen=True)
class _Span:
    """The recording's time span: first sample, last sample plus one period, the period."""

    t_first: float
    t_last: float
    dt: float

    @classmethod
    def of(cls, time: np.ndarray) -> _Span:
        dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
        return cls(float(time[0]), float(time[-1]) + dt, dt)

    def check(self, name: str, t: float, where) -> None:
        """Half a period of slack on both sides: a logged time rounds to the sample grid."""
        if not (self.t_first - 0.5 * self.dt <= t <= self.t_last + 0.5 * self.dt):
            raise input_error(where, f"events.{name}", f"{t} s is outside the recording "
                              f"[{self.t_first:g}, {self.t_last:g}] s",
                              "log event times in s since the start message, within the trial")


def _start_event(ev: dict, span: _Span, src: dict, where) -> float:
    """``start_s``: logged, else the first sample (raw time runs from the start message)."""
    start = ev.get("start_s")
    if start is None:
        start, src["start_s"] = span.t_first, "trial_start"
    else:
        start, src["start_s"] = _number(start, where, "start_s", "log the start message "
                                        "time in s"), "logged"
    span.check("start_s", start, where)
    return start


def _robot_mode_events(ev: dict, start: float, ctrl_mode, span: _Span, src: dict,
                       where) -> tuple[tuple, tuple]:
    """``robot_proactive_s`` / ``robot_follower_s``: logged, else the ``ctrl_mode`` log's
    switches, else the training protocol's robot (proactive from the start, 3.2.1.1)."""
    pro, fol = ev.get("robot_proactive_s"), ev.get("robot_follower_s")
    log_pro = log_fol = None
    if (pro is None or fol is None) and ctrl_mode is not None:
        log_pro, log_fol = mode_switches(*ctrl_mode)
    if pro is not None:
        pro, src["robot_proactive_s"] = _times(pro, where, "robot_proactive_s"), "logged"
    elif log_pro is not None:
        pro, src["robot_proactive_s"] = tuple(log_pro), "ctrl_mode"
    else:
        pro, src["robot_proactive_s"] = (start,), "assumed"
    if fol is not None:
        fol, src["robot_follower_s"] = _times(fol, where, "robot_follower_s"), "logged"
    elif log_fol is not None:
        fol, src["robot_follower_s"] = tuple(log_fol), "ctrl_mode"
    else:
        fol, src["robot_follower_s"] = (), "assumed"
    for name, ts in (("robot_proactive_s", pro), ("robot_follower_s", fol)):
        for t in ts:
            span.check(name, t, where)
    return pro, fol


def _parked_event(ev: dict, start: float, span: _Span, src: dict, where) -> float:
    """``parked_s``: logged, else (absent or null: a time cap) the end of the recording."""
    parked = ev.get("parked_s")
    if parked is None:
        parked, src["parked_s"] = span.t_last, "trial_end"
    else:
        parked = _number(parked, where, "parked_s", "log the end message time in s")
        src["parked_s"] = "logged"
    span.check("parked_s", parked, where)
    if parked <= start:
        raise input_error(where, "events.parked_s", f"{parked} s is not after start_s={start} s",
                          "correct the logged times")
    return parked


def _switch_event(ev: dict, scenario, human, start: float, parked: float, span: _Span,
                  src: dict, where) -> float | None:
    """``target_switch_s``: logged only, never derived; present iff the scenario changes the
    human's target (Table 3.1, or the sidecar's ``human_targets`` for another scenario)."""
    switching = scenario in TABLE_3_1 and TABLE_3_1[scenario][1] != TABLE_3_1[scenario][2]
    if scenario not in TABLE_3_1 and human is not None:
        switching = human[0] != human[-1]
    switch = ev.get("target_switch_s")
    if switch is None:
        if switching:
            raise input_error(where, "events.target_switch_s",
                              f"missing, but scenario {scenario} changes the human's target "
                              "(Table 3.1)", "log the time the screen showed the new target")
        src["target_switch_s"] = "none"
        return None
    switch = _number(switch, where, "target_switch_s", "log the time the screen showed "
                     "the new target, or null")
    span.check("target_switch_s", switch, where)
    if not switching:
        raise input_error(where, "events.target_switch_s",
                          f"{switch} s logged, but scenario {scenario} has no target change "
                          "(Table 3.1)", "set it to null or correct 'scenario'")
    if not (start <= switch < parked):
        raise input_error(where, "events.target_switch_s", f"{switch} s is not between "
                          f"start_s={start} s and parked_s={parked} s",
                          "correct the logged times")
    src["target_switch_s"] = "logged"
    return switch


def _reached_event(ev: dict, meta: dict, human, time: np.ndarray, pos_xy, parked: float,
                   span: _Span, src: dict, where) -> float | None:
    """``target_reached_s``: logged, else from the object position against the human's final
    target and ``geometry.target_tolerance_m`` when the sidecar has them, else ``None``."""
    reached = ev.get("target_reached_s")
    if reached is not None:
        reached = _number(reached, where, "target_reached_s", "log the time the object "
                          "reached the final target, or null")
        span.check("target_reached_s", reached, where)
        src["target_reached_s"] = "logged"
    else:
        geo = meta.get("geometry") or {}
        tol = geo.get("target_tolerance_m")
        targets = geo.get("targets") or {}
        if pos_xy is not None and tol is not None and human and human[-1] in targets:
            reached = target_reached_time(time, pos_xy, targets[human[-1]], float(tol))
        src["target_reached_s"] = "position" if reached is not None else "none"
    if reached is not None and reached > parked + 0.5 * span.dt:
        raise input_error(where, "events.target_reached_s", f"{reached} s is after "
                          f"parked_s={parked} s", "correct the logged times")
    return reached


def robot_intervals(events: TrialEvents) -> list[tuple[float, float, bool]]:
    """``(t0, t1, proactive)`` intervals covering ``[start_s, parked_s)`` from the robot's
    mode switches (follower until the first ``robot_proactive_s``)."""
    marks = sorted([(t, True) for t in events.proactive_s]
                   + [(t, False) for t in events.follower_s])
    t0, state, out = events.start_s, False, []
    for t, s in marks:
        t = min(max(t, events.start_s), events.parked_s)
        if s == state:
            continue
        if t > t0:
            out.append((t0, t, state))
        t0, state = t, s
    if events.parked_s > t0:
        out.append((t0, events.parked_s, state))
    return out


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average along the first axis (edges use the available samples)."""
    return pd.DataFrame(x).rolling(n, center=True, min_periods=1).mean().to_numpy()


def cp_role_opposition(f_h: np.ndarray, f_r: np.ndarray, u: np.ndarray, robot_nearer: bool
                       ) -> np.ndarray:
    """Opposition of the partners along the target line in the parking-conflict roles.

    ``u`` points from ``Q_START`` towards the targets; the partner with the nearer target
    parks first and holds back (force against ``u``) while the other drives on (force along
    ``u``): ``s = min(F_far . u, -F_near . u)``. ``s > 0`` only when both act in these roles
    (its size is the smaller of the two opposing forces); ``s < 0`` when at least one of
    them does not (e.g. both push forward, or the nearer partner leads). Units: N.
    """
    p_h, p_r = np.asarray(f_h) @ u, np.asarray(f_r) @ u
    far, near = (p_h, p_r) if robot_nearer else (p_r, p_h)
    return np.minimum(far, -near)


def cp_split(s: np.ndarray, i0: int, i1: int, min_part: int, rising: bool = True
             ) -> tuple[int, float] | None:
    """Two-level least-squares change point of ``s`` in the window ``[i0, i1)``.

    Maximises ``S_k^2/k + (S - S_k)^2/(n - k)`` (cumulative sums ``S_k``; both parts at
    least ``min_part`` samples) over the splits where the mean rises (``rising``) or falls;
    threshold-free. Returns (absolute split index, mean of ``s`` before it), or ``None`` if
    no split moves the mean that way.
    """
    x = np.asarray(s[i0:i1], float)
    n = x.size
    m = max(1, int(min_part))
    if n < 2 * m:
        return None
    k = np.arange(m, n - m + 1)
    c = np.cumsum(x)
    before = c[k - 1] / k
    after = (c[-1] - c[k - 1]) / (n - k)
    ok = after > before if rising else after < before
    gain = np.where(ok, c[k - 1] ** 2 / k + (c[-1] - c[k - 1]) ** 2 / (n - k), -np.inf)
    if not np.isfinite(gain).any():
        return None
    j = int(np.argmax(gain))
    return i0 + int(k[j]), float(before[j])


def rise_onset(s: np.ndarray, i0: int, split: int, level: float) -> int:
    """Start of the rise of ``s`` to the conflict: the sample after the last one in
    ``[i0, split)`` at or below the harmonious level (the mean before the split) -- "the
    changes in the forces applied in the direction of conflict" (2.1.5)."""
    low = np.flatnonzero(np.asarray(s[i0:split]) <= level)
    return i0 + (int(low[-1]) + 1 if low.size else 0)


def robot_parking_onset(v_u: np.ndarray, f_u: np.ndarray, i0: int, i1: int, min_part: int
                        ) -> int | None:
    """Start of a nearer robot's parking in ``[i0, i1)`` from the motion and the human's push.

    ``v_u``: object speed along the target line (m/s), ``f_u``: the human's force along it
    (N). The object's coming to rest is the falling two-level change point ``split`` of
    ``v_u`` (``cp_split``); its slowing begins at the speed peak in ``[i0, split)``; the onset
    is the lowest human push in ``[peak, split)`` -- from there the object slows although the
    human pushes on harder, i.e. the robot brakes. ``None`` if the object never slows.
    """
    found = cp_split(v_u, i0, i1, min_part, rising=False)
    if found is None:
        return None
    split = found[0]
    peak = i0 + int(np.argmax(np.asarray(v_u[i0:split])))
    return peak + int(np.argmin(np.asarray(f_u[peak:split])))


# --------------------------------------------------------------------------- main step
def wh_cp_onset(sig: dict, q0: np.ndarray, robot_xy: np.ndarray, human_xy: np.ndarray,
                i0: int, i1: int, min_part: int) -> int | None:
    """Index of the WH -> CP boundary in the ``[i0, i1)`` window of a ``WH, CP`` unit.

    ``sig``: smoothed per-sample ``f_h``, ``f_r`` (N, xy) and ``vel`` (m/s, xy). ``u`` points
    from ``Q_START = q0`` to the farther target; the partner with the nearer target parks
    first, and what shows its intent marks the onset:

    * nearer human (its force is its intent): the sustained opposition in the CP roles is
      located by ``cp_split`` of ``cp_role_opposition`` (rising), its start by ``rise_onset``;
    * nearer robot (a velocity source; its force mirrors the human's, eq. 3.1): the object
      comes to rest, located by ``cp_split`` of the speed along ``u`` (falling). The
      slowing starts at the speed peak before it; while the human's push along ``u`` still
      falls the slowing is the human's, from the push's lowest point on the object slows
      although the human pushes harder -- the robot parks (``robot_parking_onset``).

    ``None``: the expected change never shows in the window.
    """
    robot_nearer = bool(np.linalg.norm(robot_xy - q0) < np.linalg.norm(human_xy - q0))
    far = human_xy if robot_nearer else robot_xy
    u = (far - q0) / max(float(np.linalg.norm(far - q0)), 1e-9)
    if not robot_nearer:
        s = cp_role_opposition(sig["f_h"], sig["f_r"], u, robot_nearer)
        found = cp_split(s, i0, i1, min_part)
        return None if found is None else rise_onset(s, i0, *found)
    return robot_parking_onset(np.asarray(sig["vel"]) @ u, np.asarray(sig["f_h"]) @ u,
                               i0, i1, min_part)


#: the controller's default Q_START reading (``ControllerParams.q_start``), so that a caller
#: that names none segments like the controller that names none
Q_START_DEFAULT = ControllerParams.__dataclass_fields__["q_start"].default


def _check_q_start(q_start: str) -> None:
    if q_start not in Q_STARTS:
        raise ValueError(f"segment_trial_events: q_start {q_start!r} unknown; use one of "
                         f"{Q_STARTS}, the setting of the controller that produced the "
                         "recording (config twin_hri.controller.q_start; hapsal segment "
                         "--q-start)")


def apf_q_start(time: np.ndarray, pos: np.ndarray, events: TrialEvents, proactive_from: float,
                q_start: str = Q_START_DEFAULT) -> np.ndarray:
    """``Q_START`` of eq. 3.2 for a proactive interval starting at ``proactive_from`` (s).

    Same definition as the controller that produced the recording
    (:class:`hapsal.hri.controller.RobotController`, ``twin_hri.controller.q_start``):
    ``"trial_start"`` -- the object's position at the start message ``events.start_s``
    (Section 3.1.3: "the object's starting position"); ``"estimate"`` -- its position at
    ``proactive_from``, the sample at which the robot accepted the estimate and turned
    proactive. Position = the first sample at or after the time (``searchsorted``), which is
    the sample the controller read.
    """
    _check_q_start(q_start)
    t = events.start_s if q_start == "trial_start" else proactive_from
    return np.asarray(pos[min(int(np.searchsorted(time, t)), time.size - 1)], float)


def _signals(table: pd.DataFrame, time: np.ndarray, pos: np.ndarray, n: int) -> dict:
    """Smoothed forces (N) and object velocity (m/s), xy, for ``wh_cp_onset``."""
    f_h = _smooth(table[["F_H_x", "F_H_y"]].to_numpy(float), n)
    f_r = _smooth(table[["F_R_x", "F_R_y"]].to_numpy(float), n)
    vel = _smooth(np.gradient(_smooth(pos, n), time, axis=0), n)
    return {"f_h": f_h, "f_r": f_r, "vel": vel}


def _target_xy(meta: dict, name: str, where) -> np.ndarray:
    targets = (meta.get("geometry") or {}).get("targets") or {}
    if name not in targets:
        raise input_error(where, "geometry.targets", f"no position for target {name!r}, needed "
                          "to find the parking conflict", "write the Figure 3.5 target "
                          "positions (robot base frame, m) as geometry.targets")
    return np.asarray(targets[name], float)


def _merge(rows: list[tuple[float, float, str]]) -> pd.DataFrame:
    """Segments from (t0, t1, behaviour) rows in time order: empty rows dropped, touching
    rows of one behaviour (e.g. a follower lead-in and a WH unit) merged."""
    seg = pd.DataFrame([r for r in rows if r[1] > r[0]], columns=SEGMENT_COLUMNS[:3])
    new = (seg["behaviour"] != seg["behaviour"].shift()) | (seg["t_start"] > seg["t_end"].shift())
    seg = (seg.groupby(new.cumsum()).agg(t_start=("t_start", "first"), t_end=("t_end", "last"),
                                         behaviour=("behaviour", "first"))
           .reset_index(drop=True).astype({"t_start": float, "t_end": float}))
    seg["method"] = "events"
    return seg[SEGMENT_COLUMNS]


def segment_trial_events(table: pd.DataFrame, meta: dict,
                         cfg: Segmentation | SegmentationHri | SegmentationEvents,
                         ctrl_mode: tuple[np.ndarray, np.ndarray] | None = None,
                         where: str | Path | None = None,
                         q_start: str = Q_START_DEFAULT) -> pd.DataFrame:
    """Event-based segmentation of one pHRI trial (3.2.1.2, 3.2.1.3, Table 3.1).

    ``table``: torque table (``time, pos_x, pos_y, F_H_x, F_H_y, F_R_x, F_R_y``; object frame
    = base frame for the translation-only motion). ``meta``: the raw sidecar (``scenario``,
    ``events``, and for a ``WH, CP`` unit ``robot_target``/``human_targets`` -- Table 3.1 if
    absent -- and ``geometry.targets``). ``cfg``: the typed ``segmentation`` section (or
    its ``hri`` or ``hri.events`` part). ``ctrl_mode``: ``(time, mode)`` of the robot log, used
    only when the sidecar lacks the mode events. ``where``: the sidecar path for errors.
    ``q_start``: the recording controller's ``Q_START`` reading (``apf_q_start``), the
    reference of the target line of a ``WH, CP`` unit.

    Returns ``t_start, t_end, behaviour, method`` (``"events"``), sorted, non-overlapping,
    covering ``[start_s, parked_s)``. ``attrs``: ``events`` (the resolved ``TrialEvents``),
    ``missing`` ((position, behaviour) of expected behaviours not placed: a unit with no
    proactive time, or a CP whose force pattern never rises -- its unit stays WH).
    """
    sub = _events_cfg(cfg)
    scenario = meta.get("scenario")
    expected = expected_sequence("hri", scenario)
    need = ["time", "pos_x", "pos_y", "F_H_x", "F_H_y", "F_R_x", "F_R_y"]
    missing_cols = [c for c in need if c not in table.columns]
    if missing_cols:
        raise ValueError(f"torque table: missing column(s) {missing_cols}; the torque stage "
                         "must write them (docs/data_formats.md, 'Torque table')")
    _check_q_start(q_start)  # before any work, also for trials without a CP unit
    time = table["time"].to_numpy(float)
    pos = table[["pos_x", "pos_y"]].to_numpy(float)
    ev = resolve_events(meta, time, pos, ctrl_mode, where)
    units = behaviour_units(expected)
    if len(units) != (2 if ev.switch_s is not None else 1):
        raise input_error(where, "scenario", f"{scenario}'s sequence {expected} does not split "
                          "into one behaviour unit per target phase",
                          "use a Table 3.1 scenario whose target changes match the events")
    if ev.switch_s is not None:  # the human pursues the new target after its reaction time
        t_react = min(ev.switch_s + float(sub.reaction_s), ev.parked_s)
        phases = [(ev.start_s, t_react), (t_react, ev.parked_s)]
    else:
        phases = [(ev.start_s, ev.parked_s)]

    n_s = max(1, int(round(float(sub.smoothing_s) / float(np.median(np.diff(time))))))
    rows: list[tuple[float, float, str]] = []
    placed, lost_cp = set(), set()
    sig = None
    for a, b, proactive in robot_intervals(ev):
        if not proactive:  # a follower cannot disagree (F_T = F_H)
            rows.append((a, b, "WH"))
            continue
        q0 = apf_q_start(time, pos, ev, a, q_start)  # the controller's Q_START (eq. 3.2)
        for k, ((p0, p1), unit) in enumerate(zip(phases, units, strict=True)):
            w0, w1 = max(a, p0), min(b, p1)
            if w1 <= w0:
                continue
            placed.add(k)
            if unit != ("WH", "CP"):
                rows.append((w0, w1, unit[0]))
                continue
            sig = _signals(table, time, pos, n_s) if sig is None else sig
            human = meta.get("human_targets") or list(TABLE_3_1[scenario][1:])
            robot = meta.get("robot_target") or TABLE_3_1[scenario][0]
            i0, i1 = (int(i) for i in np.searchsorted(time, [w0, w1]))
            i_cp = wh_cp_onset(sig, q0, _target_xy(meta, robot, where),
                               _target_xy(meta, human[-1], where), i0, i1, n_s)
            if i_cp is None:
                lost_cp.add(k)
                rows.append((w0, w1, "WH"))
                continue
            t_cp = float(time[i_cp])
            if ev.reached_s is not None and w0 < ev.reached_s < t_cp:
                t_cp = ev.reached_s  # a parking conflict starts before the target is reached
            rows += [(w0, t_cp, "WH"), (t_cp, w1, "CP")]
    seg = _merge(rows)
    miss, i = [], 0
    for k, unit in enumerate(units):
        if k not in placed:
            miss += [(i + j, b) for j, b in enumerate(unit)]
        elif k in lost_cp:
            miss.append((i + 1, "CP"))
        i += len(unit)
    seg.attrs["events"] = ev
    seg.attrs["missing"] = miss
    return seg


# --------------------------------------------------------------------------- files
def hri_method(cfg: Segmentation | SegmentationHri) -> str:
    """The configured pHRI segmentation method (``segmentation.hri.method``; ``events``) of
    the typed ``segmentation`` section or its ``hri`` part."""
    from hapsal.config_models import Segmentation

    return str((cfg.hri if isinstance(cfg, Segmentation) else cfg).method)


def load_event_inputs(raw_path: str | Path, io_cfg: Io | None = None,
                      subject: str | None = None
                      ) -> tuple[dict, Path, tuple | None, list[Path]]:
    """Read what the event-based segmenter needs from a raw pHRI trial.

    Returns (sidecar dict, sidecar path, ``(time, ctrl_mode)`` of the robot log or ``None``,
    files read). The raw table is read only when the sidecar's ``events`` lack
    ``robot_proactive_s`` or ``robot_follower_s`` (the ``ctrl_mode`` fallback). With
    ``io_cfg`` (the subject's typed io, merged with its import.yaml) the trial is read as the
    torque stage reads it: the sidecar's missing keys from the import spec
    (:func:`hapsal.io.readers.read_sidecar`), the table through its column map, units and
    time source (:func:`hapsal.io.readers.load_trial`).
    """
    from hapsal.io.readers import load_trial, read_table, read_trial_sidecar, sidecar_path

    raw_path = Path(raw_path)
    spath = sidecar_path(raw_path)
    meta = read_trial_sidecar(raw_path, "hri", io_cfg, subject)
    # a recorded subject's io carries its import.yaml block (a plain dict) as `subject`
    spec = (getattr(io_cfg, "subject", None) or {}).get("import_spec")
    # without a spec the sidecar must exist (read_sidecar says so); with one it may not
    used = ([spath] if io_cfg is None or spath.is_file() else []) + (
        [Path(spec)] if spec else [])
    ev = meta.get("events") or {}
    ctrl = None
    if not isinstance(ev, dict) or not {"robot_proactive_s", "robot_follower_s"} <= set(ev):
        raw = (read_table(raw_path) if io_cfg is None
               else load_trial(raw_path, "hri", io_cfg, subject)[0])
        used.append(raw_path)
        if "ctrl_mode" in raw.columns and "time" in raw.columns:
            ctrl = (raw["time"].to_numpy(float), raw["ctrl_mode"].to_numpy(float))
    return meta, spath, ctrl, used


def describe_events(trial: str, events: TrialEvents) -> str:
    """One log line: the resolved events and their sources."""
    def fmt(v):
        if v is None:
            return "none"
        if isinstance(v, tuple):
            return "[" + ", ".join(f"{t:.3f}" for t in v) + "]"
        return f"{v:.3f}"
    parts = [("start_s", events.start_s), ("robot_proactive_s", events.proactive_s),
             ("robot_follower_s", events.follower_s), ("target_switch_s", events.switch_s),
             ("target_reached_s", events.reached_s), ("parked_s", events.parked_s)]
    return f"{trial}: " + " ".join(f"{k}={fmt(v)}({events.source.get(k, '?')})"
                                   for k, v in parts)
