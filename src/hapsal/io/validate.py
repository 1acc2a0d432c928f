"""Strict validation of a raw trial mapped to canonical columns (docs/data_formats.md).

Checks, in order: required channels present, every column numeric, units declared and
canonical, ``time`` finite and strictly increasing, sample rate within ``rate_tolerance``
of the sidecar's ``sample_rate_hz`` (pHHI 1 kHz, Sec. 2.1.1; pHRI 125 Hz, Sec. 3.1.1), and
finite channel values under the configured gap policy (``io.gap_policy``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from hapsal.io.schema import (
    CANONICAL_UNITS,
    CTRL_PREFIX,
    UNIT_TABLE,
    input_error,
    required_columns,
)

__all__ = [
    "GAP_POLICIES",
    "apply_gap_policy",
    "canonical_columns",
    "check_required_columns",
    "check_sample_rate",
    "check_time",
    "check_units",
    "coerce_float64",
    "column_float64",
    "nonfinite_runs",
    "validate_trial",
]

GAP_POLICIES = ("error", "interpolate")

PathLike = str | os.PathLike | None


def canonical_columns(columns: Sequence[str], study: str) -> list[str]:
    """Canonical output columns: required ones in canonical order, then ``ctrl_*`` (pHRI).

    ``ctrl_*`` keep their recorded order; any other column is not part of the contract.
    """
    extra = [c for c in columns if study == "hri" and str(c).startswith(CTRL_PREFIX)]
    return [*required_columns(study), *extra]


def check_required_columns(df: pd.DataFrame, study: str, path: PathLike,
                           fix: str | None = None) -> None:
    """Raise listing every missing required channel; the fix points to ``io.column_map``
    (or ``fix``: a recorded subject's import.yaml)."""
    missing = [c for c in required_columns(study) if c not in df.columns]
    if missing:
        present = ", ".join(map(str, df.columns[:40]))
        raise input_error(
            path,
            "columns",
            f"missing required channel(s) {missing} (file has: {present})",
            fix or f"map them with io.column_map.{study}.<canonical>: <recorded name> "
            "in config/sections/io.yaml, or re-export the file with these columns",
        )


def column_float64(s: pd.Series, col: str, path: PathLike) -> np.ndarray:
    """One column as a float64 array; a non-numeric entry is an error naming the row."""
    if pd.api.types.is_bool_dtype(s) or pd.api.types.is_numeric_dtype(s):
        return s.to_numpy(dtype=np.float64, na_value=np.nan)
    num = pd.to_numeric(s, errors="coerce")
    bad = num.isna().to_numpy() & s.notna().to_numpy()
    if bad.any():
        row = int(np.argmax(bad))
        raise input_error(
            path,
            f"column {col}: row {row}",
            f"non-numeric value {s.iloc[row]!r}",
            "re-export the file with numeric values (ctrl_* modes encoded as numbers)",
        )
    return num.to_numpy(dtype=np.float64, na_value=np.nan)


def coerce_float64(df: pd.DataFrame, path: PathLike) -> pd.DataFrame:
    """Return ``df`` with every column as float64; a non-numeric entry is an error."""
    out = {col: column_float64(df[col], col, path) for col in df.columns}
    return pd.DataFrame(out, index=pd.RangeIndex(len(df)), columns=list(df.columns))


def check_units(units: Mapping[str, str] | None, study: str, path: PathLike) -> None:
    """Every required column must declare a known unit equal to its canonical SI unit.

    Use this on data that has already been converted (``readers.convert_units``): a
    declared non-canonical unit means the values are not in canonical units.
    """
    units = dict(units or {})
    undeclared = [c for c in required_columns(study) if c not in units]
    if undeclared:
        raise input_error(
            path,
            "units",
            f"no unit declared for column(s) {undeclared}",
            f"declare them in the sidecar 'units' or in config io.units.{study}",
        )
    for col in required_columns(study):
        unit = units[col]
        if unit not in UNIT_TABLE:
            raise input_error(
                path,
                f"units.{col}",
                f"unknown unit {unit!r}",
                f"use one of {sorted(UNIT_TABLE)}",
            )
        dim, factor = UNIT_TABLE[unit]
        want_dim = UNIT_TABLE[CANONICAL_UNITS[col]][0]
        if dim != want_dim or factor != 1.0:
            raise input_error(
                path,
                f"units.{col}",
                f"values are in {unit!r}, canonical unit is {CANONICAL_UNITS[col]!r}",
                "convert with hapsal.io.readers.convert_units (load_trial does this)",
            )


def check_time(time: np.ndarray, path: PathLike) -> None:
    """``time`` must be finite and strictly increasing (duplicated vs decreasing reported)."""
    t = np.asarray(time, dtype=np.float64)
    if t.size < 2:
        raise input_error(
            path, "time", f"only {t.size} sample(s)", "export the whole trial (>= 2 samples)"
        )
    finite = np.isfinite(t)
    if not finite.all():
        row = int(np.argmin(finite))
        raise input_error(
            path,
            f"time: row {row}",
            f"non-finite timestamp {float(t[row])!r}",
            "re-export the file; timestamps are never interpolated",
        )
    dt = np.diff(t)
    bad = dt <= 0
    if bad.any():
        row = int(np.argmax(bad)) + 1
        kind = "duplicated" if dt[row - 1] == 0 else "decreasing"
        prev, cur = float(t[row - 1]), float(t[row])
        raise input_error(
            path,
            f"time: row {row}",
            f"{kind} timestamp (time[{row - 1}] = {prev!r} s, time[{row}] = {cur!r} s); "
            "time must be strictly increasing",
            "re-export the file without repeated/reordered samples, or check the time unit",
        )


def check_sample_rate(
    time: np.ndarray, declared_hz: Any, path: PathLike, tolerance: float = 0.01,
    declared_in: Mapping[str, str] | None = None,
) -> float:
    """Measured rate ``1 / median(dt)`` must be within ``tolerance`` of ``declared_hz``.

    Returns the measured rate (Hz). The median makes the check robust to a few dropped
    samples; a wrong declared rate or a wrong time unit fails it. ``declared_in`` names
    where ``sample_rate_hz`` and ``units.time`` were set (``"sample_rate_hz in
    R01/import.yaml"``; :func:`hapsal.io.readers.load_trial`), for the fix.
    """
    declared_in = declared_in or {}
    rate_in = declared_in.get("sample_rate_hz", "sample_rate_hz in the sidecar")
    unit_in = declared_in.get("units.time")
    try:
        declared = float(declared_hz)
    except (TypeError, ValueError):
        declared = float("nan")
    if not np.isfinite(declared) or declared <= 0:
        raise input_error(
            path,
            "sample_rate_hz",
            f"invalid declared sample rate {declared_hz!r}",
            "set sample_rate_hz in the sidecar to a positive number (Hz)",
        )
    median_dt = float(np.median(np.diff(np.asarray(time, dtype=np.float64))))
    measured = 1.0 / median_dt
    rel = abs(measured - declared) / declared
    if rel > tolerance:
        raise input_error(
            path,
            "time",
            f"measured sample rate {measured:.6g} Hz (median dt {median_dt:.6g} s) differs "
            f"from declared sample_rate_hz {declared:.6g} Hz by {100 * rel:.3g}% "
            f"(tolerance {100 * tolerance:.3g}%)",
            f"correct {rate_in}, or the time column's unit"
            + (f" ({unit_in})" if unit_in else ""),
        )
    return measured


def nonfinite_runs(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start indices and lengths of runs of consecutive non-finite (NaN/inf) values."""
    bad = ~np.isfinite(np.asarray(values, dtype=np.float64))
    edges = np.diff(np.concatenate(([0], bad.astype(np.int8), [0])))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    return starts, ends - starts


def _run_description(values: np.ndarray, start: int, length: int) -> str:
    kind = "NaN" if np.isnan(values[start]) else "inf"
    return f"{length} consecutive non-finite value(s) ({kind} first)"


def apply_gap_policy(
    df: pd.DataFrame,
    columns: Sequence[str],
    path: PathLike,
    gap_policy: str = "error",
    max_gap_samples: int = 5,
    source_names: Mapping[str, str] | None = None,
    policy_where: str = "io.gap_policy",
) -> pd.DataFrame:
    """Enforce finite values in ``columns`` (``io.gap_policy``).

    ``"error"``: the earliest run of NaN/inf (column, first row, run length) is reported.
    ``"interpolate"``: interior runs of at most ``max_gap_samples`` samples are filled by
    linear interpolation in ``time``; a longer run or one touching the first/last sample
    is an error. Returns a new frame; ``df`` is not modified. ``source_names`` (canonical
    -> the file's column, ``io.column_map``) lets an error name the column as the file has
    it; ``policy_where`` is where the fix says to set the policy (a recorded subject's
    ``import.yaml`` can set it for that subject).
    """
    names = dict(source_names or {})

    def label(col: str) -> str:
        rec = names.get(col, col)
        return f"column {col}" if rec == col else f"column {col} (file column {rec})"

    if gap_policy not in GAP_POLICIES:
        raise input_error(
            None,
            "io.gap_policy",
            f"unknown gap policy {gap_policy!r}",
            f"use one of {list(GAP_POLICIES)}",
        )
    max_gap = int(max_gap_samples)
    if max_gap < 0:
        raise input_error(None, "io.max_gap_samples", "must be >= 0", "set a non-negative int")
    out = df.copy()
    t = out["time"].to_numpy(dtype=np.float64)
    n = len(out)
    # Earliest offending run across columns (ties -> canonical column order).
    first: tuple[int, str, int] | None = None
    affected: list[str] = []
    for col in columns:
        v = out[col].to_numpy(dtype=np.float64)
        starts, lengths = nonfinite_runs(v)
        if starts.size == 0:
            continue
        if gap_policy == "interpolate":
            edge = (starts == 0) | (starts + lengths == n)
            too_long = lengths > max_gap
            fail = edge | too_long
            if fail.any():
                k = int(np.argmax(fail))
                s, ln = int(starts[k]), int(lengths[k])
                where = (
                    "touches the start/end of the recording"
                    if edge[k]
                    else (f"is longer than io.max_gap_samples = {max_gap}")
                )
                raise input_error(
                    path,
                    f"{label(col)}: row {s}",
                    f"{_run_description(v, s, ln)} at time {float(t[s])!r} s; the gap {where}",
                    "re-export the samples, or raise io.max_gap_samples if bridging "
                    "this gap by linear interpolation is acceptable",
                )
            good = np.isfinite(v)
            v = v.copy()
            v[~good] = np.interp(t[~good], t[good], v[good])
            out[col] = v
        else:
            affected.append(col)
            if first is None or int(starts[0]) < first[0]:
                first = (int(starts[0]), col, int(lengths[0]))
    if first is not None:
        s, col, ln = first
        v = out[col].to_numpy(dtype=np.float64)
        raise input_error(
            path,
            f"{label(col)}: row {s}",
            f"{_run_description(v, s, ln)} at time {float(t[s])!r} s "
            f"(non-finite values in {len(affected)} column(s): {affected})",
            f"re-export the samples, or set {policy_where}: interpolate to bridge gaps of up "
            f"to io.max_gap_samples (= {max_gap}) samples linearly",
        )
    return out


def validate_trial(
    df: pd.DataFrame,
    meta: Mapping[str, Any],
    study: str,
    path: PathLike,
    gap_policy: str = "error",
    max_gap_samples: int = 5,
    rate_tolerance: float = 0.01,
    source_names: Mapping[str, str] | None = None,
    policy_where: str = "io.gap_policy",
) -> pd.DataFrame:
    """Validate a canonical-named trial and return it as float64 in canonical column order.

    ``meta`` is the sidecar (after unit conversion): ``meta["units"]`` must give every
    required column its canonical unit and ``meta["sample_rate_hz"]`` the DAQ rate
    (1 kHz pHHI, Sec. 2.1.1; 125 Hz pHRI, Sec. 3.1.1). ``ctrl_*`` columns (pHRI) are kept
    and may hold NaN (e.g. no target estimate yet); other extra columns are dropped.
    """
    check_required_columns(df, study, path)
    cols = canonical_columns(list(df.columns), study)
    out = coerce_float64(df[cols], path)
    check_units(meta.get("units"), study, path)
    t = out["time"].to_numpy()
    check_time(t, path)
    check_sample_rate(t, meta.get("sample_rate_hz"), path, rate_tolerance,
                      meta.get("declared_in"))
    channels = [c for c in required_columns(study) if c != "time"]
    return apply_gap_policy(out, channels, path, gap_policy, max_gap_samples, source_names,
                            policy_where)
