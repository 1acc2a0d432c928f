"""Plausibility checks of a canonical raw trial (``io.checks``; docs/data_formats.md).

Each check is a pure function returning ``None`` (passed) or ``(field, problem, fix)``;
:func:`run_checks` applies every check under its policy (``error``: raise one
:class:`~hapsal.io.schema.HapsalInputError` line; ``warn``: add the line to the returned
warnings, which the torque stage writes into its sidecar and log; ``off``: skip).

* sample rate inside :data:`~hapsal.io.schema.RATE_RANGE_HZ` (``checks.sample_rate``),
* minimum trial duration (``checks.min_duration_s`` per study: pHHI trials hold 5 s before
  the start beep, Sec. 2.1.4; pHRI parking needs 2 s at the target, Sec. 3.2.1.2),
* time gaps: no step between timestamps may skip more than ``max_samples`` samples,
* per-channel sensor range: |F| and |tau| within the sensor's calibrated range (ATI
  Mini40 / Mini45 datasheet calibrations, :data:`~hapsal.io.schema.SENSOR_CALIBRATIONS`),
* saturation: no run of ``min_samples`` or more identical values at or above
  ``fraction`` x the range limit (a clipped channel),
* rest tilt (pHHI): the object lies level on the table between the grasp and the start
  beep (Sec. 2.1.4), so its median tilt (angle of the object x-axis from the vertical
  world X) over the first ``window_s`` must stay below ``max_deg`` -- a quaternion read in
  the wrong component order or Euler angles of another convention tilt it by ~90-180 deg,
* carry tilt (pHHI): the task rotates the object about the vertical only (Table 2.1's
  R_x), so its tilt stays below ``max_deg`` on all but ``100 - percentile`` % of the
  samples. A quaternion of the wrong component order can pass the rest check (the identity
  read scalar-last is a 180-deg turn *about the vertical*, no tilt) and then turns every
  yaw into a tilt.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from hapsal.config import or_default
from hapsal.io.schema import (
    DEFAULT_CALIBRATION,
    FT_AXES,
    PARTNERS,
    RATE_RANGE_HZ,
    SENSOR_CALIBRATIONS,
    input_error,
)

if TYPE_CHECKING:
    from hapsal.config_models import Checks, IoHhiSensors, IoHriSensors, IoSensor

__all__ = [
    "CHECK_POLICIES",
    "DEFAULT_CHECKS",
    "check_min_duration",
    "check_carry_tilt",
    "check_range",
    "check_rest_tilt",
    "check_sample_rate_range",
    "check_saturation",
    "check_time_gaps",
    "run_checks",
    "sensor_limits",
]

PathLike = str | os.PathLike | None
Problem = tuple[str, str, str] | None

CHECK_POLICIES = ("error", "warn", "off")

#: Defaults of ``io.checks`` (the shipped config/sections/io.yaml states the same values
#: with their reasons); used for keys a config leaves out.
DEFAULT_CHECKS: dict[str, Any] = {
    "sample_rate": {"policy": "error", "min_hz": RATE_RANGE_HZ[0], "max_hz": RATE_RANGE_HZ[1]},
    "min_duration": {"policy": "error", "hhi": 5.0, "hri": 2.0},
    "time_gap": {"policy": "error", "max_samples": 5},
    "range": {"policy": "error"},
    "saturation": {"policy": "warn", "min_samples": 5, "fraction": 0.9},
    "rest_tilt": {"policy": "error", "window_s": 4.0, "max_deg": 10.0},
    "carry_tilt": {"policy": "error", "max_deg": 60.0, "percentile": 99.0},
}


def _merged_checks(checks: Checks | None) -> dict[str, dict]:
    """:data:`DEFAULT_CHECKS` updated by the typed ``io.checks`` (the keys it gives)."""
    out = {k: dict(v) for k, v in DEFAULT_CHECKS.items()}
    if checks is not None:
        for name in out:
            value = or_default(getattr(checks, name))
            if value is None:
                continue
            out[name].update((k, v) for k, v in value if or_default(v) is not None)
    for name, value in out.items():
        if value["policy"] not in CHECK_POLICIES:
            raise input_error(None, f"io.checks.{name}.policy", f"{value['policy']!r} is "
                              "not a policy", f"use one of {list(CHECK_POLICIES)}")
    return out


# ----------------------------------------------------------------------------- limits
def _vec3(value: Any, path: PathLike, field: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != (3,) or not (np.isfinite(arr).all() and (arr > 0).all()):
        raise input_error(path, field, f"must be 3 positive numbers (x, y, z), got {value!r}",
                          "write the calibrated range per axis from the sensor's datasheet")
    return arr


def sensor_limits(
    sensor: Mapping[str, Any] | None, default: IoSensor | None, study: str,
    partner: str, path: PathLike = None,
) -> tuple[np.ndarray, np.ndarray, str]:
    """Calibrated range of one sensor -> (|F| limits (3,) N, |tau| limits (3,) N*m, source).

    The trial's sidecar entry ``sensors.<K>`` (a mapping) wins over ``default`` (the typed
    ``io.sensors.<study>.<K>``, merged with the subject's import spec); in each, explicit
    ``range_force_n`` and ``range_torque_nm`` win over a named ``calibration`` (a key of
    :data:`~hapsal.io.schema.SENSOR_CALIBRATIONS`). Without either,
    :data:`~hapsal.io.schema.DEFAULT_CALIBRATION` of the study applies.
    """
    for where, entry in (("sidecar sensors", dict(sensor or {})),
                         ("io.sensors", _given_fields(default))):
        field = f"{where}.{partner}"
        if "range_force_n" in entry or "range_torque_nm" in entry:
            if not ("range_force_n" in entry and "range_torque_nm" in entry):
                raise input_error(path, field, "range_force_n and range_torque_nm go together",
                                  "give both (N and N*m, per axis x, y, z)")
            return (_vec3(entry["range_force_n"], path, f"{field}.range_force_n"),
                    _vec3(entry["range_torque_nm"], path, f"{field}.range_torque_nm"),
                    f"{field} range")
        if entry.get("calibration") is not None:
            name = entry["calibration"]
            if name not in SENSOR_CALIBRATIONS:
                raise input_error(path, f"{field}.calibration", f"unknown calibration {name!r}",
                                  f"use one of {sorted(SENSOR_CALIBRATIONS)} or give "
                                  "range_force_n and range_torque_nm")
            force, torque = SENSOR_CALIBRATIONS[name]
            return np.array(force), np.array(torque), f"ATI {name}"
    name = DEFAULT_CALIBRATION[study]
    force, torque = SENSOR_CALIBRATIONS[name]
    return np.array(force), np.array(torque), f"ATI {name} (default)"


def _given_fields(model: IoSensor | None) -> dict[str, Any]:
    """The fields a typed config part gives (absent optional ones left out), by name: the
    same reading as a sidecar's entry."""
    return {} if model is None else {k: v for k, v in model if or_default(v) is not None}


# ----------------------------------------------------------------------------- checks
def check_sample_rate_range(rate_hz: float, min_hz: float, max_hz: float) -> Problem:
    """The declared rate must lie in [min_hz, max_hz] (default 100 Hz - 2 kHz)."""
    if min_hz <= rate_hz <= max_hz:
        return None
    return ("sample_rate_hz",
            f"{rate_hz:g} Hz is outside the supported {min_hz:g}-{max_hz:g} Hz",
            "check the declared rate (Hz, not kHz) in the sidecar or import.yaml")


def check_min_duration(time: np.ndarray, min_s: float) -> Problem:
    """The trial must last at least ``min_s`` seconds (last minus first timestamp)."""
    duration = float(time[-1] - time[0])
    if duration >= min_s:
        return None
    return ("time", f"trial lasts {duration:.6g} s ({len(time)} samples), shorter than the "
            f"minimum {min_s:g} s", "export the whole trial (a truncated file?), or lower "
            "io.checks.min_duration in import.yaml if such short trials are intended")


def check_time_gaps(time: np.ndarray, rate_hz: float, max_samples: int) -> Problem:
    """No step between consecutive timestamps may skip more than ``max_samples`` samples.

    Skipped samples of a step are ``round(dt * rate) - 1``; the first offending row is named.
    """
    missing = np.rint(np.diff(time) * rate_hz) - 1
    bad = missing > max_samples
    if not bad.any():
        return None
    row = int(np.argmax(bad)) + 1
    return (f"time: row {row}",
            f"time gap of {float(time[row] - time[row - 1]):.6g} s between "
            f"time[{row - 1}] = {float(time[row - 1])!r} s and time[{row}] = "
            f"{float(time[row])!r} s skips {int(missing[row - 1])} samples at "
            f"{rate_hz:g} Hz (allowed {max_samples})",
            "re-export the missing samples, or raise io.checks.time_gap.max_samples")


def _limit_of(col: str, force: np.ndarray, torque: np.ndarray) -> float:
    axis = col.split("_", 1)[1]  # Fx .. Tz
    k = "xyz".index(axis[1])
    return float(force[k] if axis[0] == "F" else torque[k])


def check_range(values: np.ndarray, col: str, limit: float, time: np.ndarray,
                source: str) -> Problem:
    """|value| must not exceed the channel's calibrated range ``limit`` (first sample named)."""
    bad = np.abs(values) > limit
    if not bad.any():
        return None
    row = int(np.argmax(bad))
    unit = "N" if col.split("_", 1)[1].startswith("F") else "N*m"
    return (f"column {col}: row {row}",
            f"{float(values[row]):.6g} {unit} at time {float(time[row])!r} s is outside the "
            f"sensor's calibrated range +-{limit:g} {unit} ({source}; {int(bad.sum())} "
            "sample(s) outside)",
            "check the declared unit of this column, or declare the sensor's calibration "
            "(sensors.<K>.calibration or range_force_n / range_torque_nm in the sidecar or "
            "import.yaml)")


def _identical_runs(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start indices and lengths of runs of identical consecutive values."""
    change = np.flatnonzero(np.diff(values) != 0) + 1
    starts = np.concatenate(([0], change))
    lengths = np.diff(np.concatenate((starts, [len(values)])))
    return starts, lengths


def check_saturation(values: np.ndarray, col: str, limit: float, time: np.ndarray,
                     min_samples: int, fraction: float, source: str) -> Problem:
    """No run of >= ``min_samples`` identical values with |value| >= ``fraction * limit``."""
    if len(values) == 0:
        return None
    starts, lengths = _identical_runs(values)
    hit = (lengths >= min_samples) & (np.abs(values[starts]) >= fraction * limit)
    if not hit.any():
        return None
    k = int(np.argmax(hit))
    s, n = int(starts[k]), int(lengths[k])
    unit = "N" if col.split("_", 1)[1].startswith("F") else "N*m"
    total = int(lengths[hit].sum())
    return (f"column {col}: row {s}",
            f"saturated: {n} identical samples of {float(values[s]):.6g} {unit} from time "
            f"{float(time[s])!r} s, at {100 * abs(float(values[s])) / limit:.3g}% of the "
            f"calibrated range +-{limit:g} {unit} ({source}; {total} saturated sample(s) "
            "in this channel)",
            "re-record with a larger calibration, or accept it with "
            "io.checks.saturation.policy: warn")


def tilt_deg(frame: pd.DataFrame) -> np.ndarray:
    """Tilt (deg) of the object per sample of a canonical frame: the angle between the
    object x-axis and the vertical world X. With ``R = Rx(rot_x) Ry(rot_y) Rz(rot_z)``
    (docs/data_formats.md), ``R[0, 0] = cos(rot_y) cos(rot_z)``: the yaw ``rot_x`` (a
    rotation about the vertical) does not tilt."""
    return _deg_of_cos(_cos_tilt(frame))


def _cos_tilt(frame: pd.DataFrame) -> np.ndarray:
    """cos of the tilt per sample, ``R[0, 0] = cos(rot_y) cos(rot_z)`` (:func:`tilt_deg`)."""
    return (np.cos(frame["rot_y"].to_numpy(dtype=np.float64))
            * np.cos(frame["rot_z"].to_numpy(dtype=np.float64)))


def _deg_of_cos(c):
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def _orientation_fix(orientation: Mapping[str, Any] | None) -> tuple[str, str]:
    """(the orientation setting a tilt error names, the fix it proposes)."""
    orientation = orientation or {}
    fmt = orientation.get("format", "euler_xyz")
    cols = list(orientation.get("columns") or ("rot_x", "rot_y", "rot_z"))
    return (f"orientation {fmt} {cols}",
            "check the quaternion component order (quaternion_wxyz: scalar first, "
            "quaternion_xyzw: scalar last) or the Euler convention (intrinsic x-y-z, rot_x = "
            "yaw about the vertical object x-axis) and the columns' order in orientation."
            "columns")


def check_carry_tilt(frame: pd.DataFrame, max_deg: float, percentile: float,
                     orientation: Mapping[str, Any] | None) -> Problem:
    """pHHI: the object is carried level and rotated about the vertical only (Table 2.1),
    so the ``percentile`` of its tilt over the trial must not exceed ``max_deg`` (a few
    glitching samples of a marker system do not count)."""
    tilt = float(np.nanpercentile(tilt_deg(frame), percentile))
    if tilt <= max_deg:
        return None
    field, fix = _orientation_fix(orientation)
    return (field,
            f"the object tilts by {tilt:.3g} deg from level during the trial (the "
            f"{percentile:g}th percentile; allowed {max_deg:g} deg): the task turns it about "
            "the vertical only, so a yaw is being read as a tilt",
            f"{fix}; or set io.checks.carry_tilt.policy: off if the object was really "
            "tilted")


def rest_tilt_deg(frame: pd.DataFrame, window_s: float) -> float:
    """Median tilt (deg) of the object over the first ``window_s`` s of a canonical frame.

    Tilt = angle between the object x-axis and the vertical world X axis. With
    ``R = Rx(rot_x) Ry(rot_y) Rz(rot_z)`` (docs/data_formats.md), ``R[0, 0] = cos(rot_y)
    cos(rot_z)``: the yaw ``rot_x`` (a rotation about the vertical) does not tilt.
    """
    t = frame["time"].to_numpy(dtype=np.float64)
    rest = t <= t[0] + window_s
    return float(_deg_of_cos(np.nanmedian(_cos_tilt(frame)[rest])))


def check_rest_tilt(frame: pd.DataFrame, window_s: float, max_deg: float,
                    orientation: Mapping[str, Any] | None) -> Problem:
    """pHHI: the object rests level on the table at the start of a trial (Sec. 2.1.4), so
    its median tilt over the first ``window_s`` s must not exceed ``max_deg``."""
    tilt = rest_tilt_deg(frame, window_s)
    if tilt <= max_deg:
        return None
    field, fix = _orientation_fix(orientation)
    return (field,
            f"the object is tilted by {tilt:.3g} deg from level (median over the first "
            f"{window_s:g} s, while it rests on the table before the start beep; allowed "
            f"{max_deg:g} deg)",
            f"{fix}; or set io.checks.rest_tilt.policy: off if the object did not start "
            "level")


def run_checks(
    frame: pd.DataFrame, meta: Mapping[str, Any], study: str, path: PathLike,
    checks: Checks | None, sensor_defaults: IoHhiSensors | IoHriSensors | None = None,
    time_from_rate: bool = False,
) -> list[str]:
    """Run every plausibility check on a canonical SI frame; return the warnings.

    ``meta`` is the trial's sidecar (``sample_rate_hz``, ``sensors``); ``checks`` the typed
    ``io.checks`` (:data:`DEFAULT_CHECKS` fill what it leaves out); ``sensor_defaults`` the
    typed ``io.sensors.<study>`` merged with the import spec. ``time_from_rate`` skips the
    time-gap check (time derived from the rate has none). Raises on the first failing
    check whose policy is ``error``.
    """
    merged = _merged_checks(checks)  # io.checks over DEFAULT_CHECKS, a plain mapping
    warnings: list[str] = []

    def apply(name: str, problem: Problem) -> None:
        if problem is None:
            return
        err = input_error(path, *problem)
        if merged[name]["policy"] == "error":
            raise err
        warnings.append(str(err))

    t = frame["time"].to_numpy(dtype=np.float64)
    rate = float(meta["sample_rate_hz"])
    on = {name: merged[name]["policy"] != "off" for name in merged}
    if on["sample_rate"]:
        sr = merged["sample_rate"]
        apply("sample_rate", check_sample_rate_range(rate, sr["min_hz"], sr["max_hz"]))
    if on["min_duration"]:
        apply("min_duration", check_min_duration(t, float(merged["min_duration"][study])))
    if on["time_gap"] and not time_from_rate:
        apply("time_gap", check_time_gaps(t, rate, int(merged["time_gap"]["max_samples"])))
    if on["rest_tilt"] and study == "hhi":
        rt = merged["rest_tilt"]
        apply("rest_tilt", check_rest_tilt(frame, float(rt["window_s"]), float(rt["max_deg"]),
                                           meta.get("orientation")))
    if on["carry_tilt"] and study == "hhi":
        ct = merged["carry_tilt"]
        apply("carry_tilt", check_carry_tilt(frame, float(ct["max_deg"]),
                                             float(ct["percentile"]), meta.get("orientation")))
    if on["range"] or on["saturation"]:
        sensors = meta.get("sensors") or {}
        sat = merged["saturation"]
        for partner in PARTNERS[study]:
            default = (None if sensor_defaults is None
                       else or_default(getattr(sensor_defaults, partner)))
            force, torque, source = sensor_limits(
                sensors.get(partner), default, study, partner, path)
            for axis in FT_AXES:
                col = f"{partner}_{axis}"
                v = frame[col].to_numpy(dtype=np.float64)
                limit = _limit_of(col, force, torque)
                if on["range"]:
                    apply("range", check_range(v, col, limit, t, source))
                if on["saturation"]:
                    apply("saturation", check_saturation(
                        v, col, limit, t, int(sat["min_samples"]), float(sat["fraction"]),
                        source))
    return warnings
