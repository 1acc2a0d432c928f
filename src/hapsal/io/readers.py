"""Readers for raw trials (Parquet, CSV, MATLAB .mat) and their JSON sidecars.

A recorded trial is read as is, its orientation converted to the canonical Euler angles
(:mod:`hapsal.io.orientation`), its columns renamed to the canonical names of
docs/data_formats.md through ``io.column_map``, its values converted from the declared
units (sidecar ``units``, else ``io.units.<study>``) to SI, and the result validated
(:mod:`hapsal.io.validate`) and checked for plausibility (:mod:`hapsal.io.plausibility`).
Per-subject settings come from the subject's ``import.yaml`` (:mod:`hapsal.io.importspec`).
pHHI: 1 kHz F/T of experimenter and subject (Sec. 2.1.1); pHRI: 125 Hz F/T of human and
robot (Sec. 3.1.1); recorded trials may have any rate from 100 Hz to 2 kHz.

Accepted ``.mat`` layouts (MATLAB v4/v5/v7 files; v7.3/HDF5 is not supported):

1. ``columns`` + matrix: a cell array (or char matrix) ``columns`` of k names and exactly
   one other variable, a numeric n x k matrix (conventionally ``data``);
2. one struct: a single variable that is a struct with one field per column, each a
   numeric vector of length n;
3. flat: every variable is a numeric vector of length n, named after its column.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from hapsal.config import or_default
from hapsal.io import validate as _validate
from hapsal.io.schema import (
    CANONICAL_UNITS,
    CTRL_PREFIX,
    KNOWN_SCENARIOS,
    PARTNERS,
    UNIT_TABLE,
    input_error,
    required_columns,
)

if TYPE_CHECKING:
    from hapsal.config_models import Io

__all__ = [
    "READERS",
    "ROTATION_TOLERANCE",
    "apply_column_map",
    "convert_units",
    "load_trial",
    "read_sidecar",
    "read_trial_sidecar",
    "read_table",
    "resolve_units",
    "sidecar_path",
]

#: Orthonormality / determinant tolerance of ``rotation_sensor_to_object``.
ROTATION_TOLERANCE = 1e-6
SIDECAR_REQUIRED_KEYS = ("study", "scenario", "sample_rate_hz", "units", "sensors")
_REEXPORT = "re-export the file from the recording software (the copy is corrupted or truncated)"


# --------------------------------------------------------------------------- tables
def _read_parquet(path: Path) -> pd.DataFrame:
    import pyarrow.parquet as pq

    try:
        return pq.read_table(path).to_pandas()
    except Exception as exc:  # pyarrow raises ArrowInvalid, OSError, ... for bad files
        raise input_error(path, "file", f"cannot read Parquet ({exc})", _REEXPORT) from exc


#: CSV layout of a subject's exports (import.yaml ``csv``); the defaults are plain CSV.
CSV_DEFAULTS = {"sep": ",", "decimal": ".", "skip_rows": 0}


def _read_csv(path: Path, layout: Mapping[str, Any] | None = None) -> pd.DataFrame:
    lay = {**CSV_DEFAULTS, **(layout or {})}
    header = _check_csv_layout(path, lay)
    try:
        df = pd.read_csv(path, sep=lay["sep"], decimal=lay["decimal"],
                         skiprows=int(lay["skip_rows"]))
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise input_error(path, "file", f"cannot parse CSV ({exc})", _REEXPORT) from exc
    if df.empty:
        raise input_error(path, "file", "CSV has a header but no rows", _REEXPORT)
    _check_csv_last_row(path, header, len(df), lay["sep"])
    return df


def _csv_fields(line: str, sep: str = ",") -> int:
    import csv

    return len(next(csv.reader([line], delimiter=sep), []))


def _head_lines(path: Path, n: int = 20, skip: int = 0) -> list[str]:
    try:
        with open(path, encoding="utf-8", newline="") as fh:
            lines = [fh.readline() for _ in range(n + skip)][skip:]
    except UnicodeDecodeError:
        return []  # pandas names the decoding error
    return [ln.rstrip("\r\n") for ln in lines if ln.strip()]


def _check_csv_layout(path: Path, lay: Mapping[str, Any] = CSV_DEFAULTS) -> int:
    """The header is the first line (after ``skip_rows``) and the fields are separated by
    ``sep`` -> the header's field count. A preamble before the header or another separator
    is one line naming it and the import.yaml ``csv`` setting that reads it."""
    sep, skip = lay["sep"], int(lay["skip_rows"])
    lines = _head_lines(path, skip=skip)
    if not lines:
        return 0
    counts = [_csv_fields(ln, sep) for ln in lines]
    first = lines[0]
    other = [s for s in (";", "\t", ",", "|") if s != sep and s in first]
    if counts[0] == 1 and other:
        found = other[0]
        raise input_error(
            path, f"file: line {skip + 1}", f"the header is separated by {found!r}, not "
            f"{sep!r}: the file reads as one column ({first[:60]!r}...)",
            f"declare the layout in the subject's import.yaml (csv: {{sep: {found!r}"
            + (", decimal: ','" if found == ";" else "") + "}), or re-export the trial as "
            "comma-separated values with '.' as the decimal point")
    body = counts[len(counts) // 2:]
    width = max(set(body), key=body.count)  # the field count of most rows
    k = counts.index(width) if width in counts else 0
    # a names line, not a data row with an index field the header lacks
    if k and _names_line(lines[k], sep, lay["decimal"]):
        raise input_error(
            path, f"file: lines {skip + 1}-{skip + k}",
            f"the header is not on line {skip + 1}: {k} line(s) before it "
            f"({lines[0][:40]!r}...) have {sorted(set(counts[:k]))} field(s), the rows have "
            f"{width}",
            f"declare them in the subject's import.yaml (csv: {{skip_rows: {skip + k}}}), or "
            f"delete the {k} line(s) before the column names")
    return counts[0]


def _names_line(line: str, sep: str = ",", decimal: str = ".") -> bool:
    """A line of column names: some field is not a number (read with ``decimal``)."""
    import csv

    def number(field: str) -> bool:
        try:
            float(field.replace(decimal, ".") if decimal != "." else field)
        except ValueError:
            return not field.strip()
        return True

    return not all(number(f) for f in next(csv.reader([line], delimiter=sep), []))


def _check_csv_last_row(path: Path, header: int, n_rows: int, sep: str = ",") -> None:
    """A last row with fewer fields than the header: the file was cut off."""
    with open(path, "rb") as fh:
        fh.seek(0, 2)
        fh.seek(max(0, fh.tell() - 65536))
        tail = fh.read().decode("utf-8", errors="replace").rstrip("\r\n")
    last = tail.rsplit("\n", 1)[-1].rstrip("\r")
    got = _csv_fields(last, sep)
    if header and got < header:
        raise input_error(
            path, f"row {n_rows - 1} (the last line)",
            f"incomplete: {got} of the header's {header} fields (the file is truncated)",
            "re-export the trial from the recording software, or delete its incomplete "
            "last line")


def _mat_vector(value: Any, path: Path, name: str) -> np.ndarray:
    arr = np.asarray(value)
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.number) or np.issubdtype(arr.dtype, np.bool_)
    ):
        raise input_error(path, f"variable {name}", f"not numeric (dtype {arr.dtype})", _MAT_FIX)
    arr = np.atleast_1d(arr.squeeze())
    if arr.ndim != 1:
        raise input_error(path, f"variable {name}", f"shape {arr.shape} is not a vector", _MAT_FIX)
    return arr


_MAT_FIX = (
    "save the trial as a struct with one field per column, as one vector per column, or as "
    "an n x k matrix plus a 'columns' cell array of k names (docs in hapsal.io.readers)"
)


def _mat_names(value: Any, path: Path) -> list[str]:
    arr = np.asarray(value, dtype=object).ravel()
    names = [str(v).strip() for v in arr]
    if not names or any(not n for n in names):
        raise input_error(path, "variable columns", "empty column name(s)", _MAT_FIX)
    return names


def _read_mat(path: Path) -> pd.DataFrame:
    import scipy.io

    try:
        mat = scipy.io.loadmat(path, simplify_cells=True)
    except NotImplementedError as exc:  # MATLAB v7.3 (HDF5)
        raise input_error(
            path,
            "file",
            f"MATLAB v7.3 (HDF5) files are not supported ({exc})",
            "re-save in MATLAB with save(file, ..., '-v7')",
        ) from exc
    except Exception as exc:  # scipy raises ValueError/OSError/... for bad files
        raise input_error(path, "file", f"cannot read MATLAB file ({exc})", _REEXPORT) from exc
    variables = {k: v for k, v in mat.items() if not k.startswith("__")}
    if not variables:
        raise input_error(path, "file", "no variables in the MATLAB file", _MAT_FIX)

    if "columns" in variables:  # layout 1: matrix + column names
        names = _mat_names(variables.pop("columns"), path)
        if len(variables) != 1:
            raise input_error(
                path,
                "variables",
                f"'columns' needs exactly one data matrix, found {sorted(variables)}",
                _MAT_FIX,
            )
        ((mname, matrix),) = variables.items()
        data = np.asarray(matrix)
        if data.dtype == object or not np.issubdtype(data.dtype, np.number):
            raise input_error(path, f"variable {mname}", "not a numeric matrix", _MAT_FIX)
        if data.ndim == 1:  # simplify_cells squeezes 1 x k / n x 1 matrices
            data = data.reshape(1, -1) if data.size == len(names) else data.reshape(-1, 1)
        if data.ndim != 2 or data.shape[1] != len(names):
            raise input_error(
                path,
                f"variable {mname}",
                f"shape {data.shape} does not match {len(names)} column names",
                _MAT_FIX,
            )
        return pd.DataFrame(data, columns=names)

    if len(variables) == 1 and isinstance(next(iter(variables.values())), dict):
        variables = next(iter(variables.values()))  # layout 2: one struct

    cols = {name: _mat_vector(value, path, name) for name, value in variables.items()}
    lengths = {len(v) for v in cols.values()}
    if len(lengths) != 1:
        raise input_error(
            path,
            "variables",
            f"column vectors have different lengths { {k: len(v) for k, v in cols.items()} }",
            _MAT_FIX,
        )
    return pd.DataFrame(cols)


READERS = {".parquet": _read_parquet, ".csv": _read_csv, ".mat": _read_mat}


def read_table(path: Path, csv_layout: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """Read a raw trial table, dispatching on the suffix (.parquet, .csv, .mat).

    Columns keep their recorded names and dtypes; see the module docstring for the
    accepted .mat layouts. ``csv_layout``: a CSV export's layout (import.yaml ``csv``: ``sep``,
    ``decimal``, ``skip_rows``; :data:`CSV_DEFAULTS` otherwise). Unreadable, corrupted or
    truncated files raise :class:`HapsalInputError` naming the file and the fix.
    """
    path = Path(path)
    reader = READERS.get(path.suffix.lower())
    if reader is None:
        raise input_error(
            path,
            "file",
            f"unsupported file type {path.suffix!r}",
            f"export the trial as one of {sorted(READERS)}",
        )
    if not path.is_file():
        raise input_error(path, "file", "file not found", "check the raw data path")
    df = reader(path, csv_layout) if reader is _read_csv else reader(path)
    if not isinstance(df.index, pd.RangeIndex):
        df = df.reset_index()  # a non-default index (e.g. time saved as index) is data
    dup = df.columns[df.columns.duplicated()].tolist()
    if dup:
        raise input_error(path, "columns", f"duplicated column name(s) {dup}", _REEXPORT)
    return df.reset_index(drop=True)


# --------------------------------------------------------------------------- sidecar
def sidecar_path(path: Path) -> Path:
    """The sidecar of a trial: same directory and stem, ``.json`` (the path itself if json)."""
    path = Path(path)
    return path if path.suffix.lower() == ".json" else path.with_suffix(".json")


def _matrix(value: Any, shape: tuple[int, ...], path: Path, field: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != shape or not np.isfinite(arr).all():
        raise input_error(
            path,
            field,
            f"must be a finite numeric array of shape {shape}, got {value!r}",
            "write the sensor geometry as in docs/data_formats.md",
        )
    return arr


_GEOMETRY_KEYS = ("position_m", "rotation_sensor_to_object")


def _fill_defaults(meta: dict, defaults: Mapping[str, Any]) -> tuple[dict, set[str]]:
    """Sidecar keys it leaves out, taken from the subject's import spec / io defaults ->
    (filled sidecar, the dotted keys filled, e.g. ``sensors.S.rotation_sensor_to_object``)."""
    out, filled = dict(meta), set()
    for key in ("study", "scenario", "sample_rate_hz", "subject", "trial"):
        if key not in out and defaults.get(key) is not None:
            out[key] = defaults[key]
            filled.add(key)
    out.setdefault("units", {})
    sensors = out.get("sensors", {})
    if isinstance(sensors, dict) and defaults.get("sensors"):
        sensors = {k: dict(v) if isinstance(v, dict) else v for k, v in sensors.items()}
        for partner, geo in defaults["sensors"].items():
            entry = sensors.setdefault(partner, {})
            if isinstance(entry, dict):
                for key in _GEOMETRY_KEYS:
                    if key not in entry and key in geo:
                        entry[key] = geo[key]
                        filled.add(f"sensors.{partner}.{key}")
        out["sensors"] = sensors
    return out, filled


class _Origins:
    """Where each setting of one trial came from, for the messages: the sidecar, or
    (a key the sidecar left out) the subject's import.yaml or the io config."""

    def __init__(self, spath: Path, defaults: Mapping[str, Any] | None,
                 filled: set[str], study: str = "") -> None:
        self.spath, self.filled, self.study = spath, filled, study
        self.spec = (defaults or {}).get("import_spec")

    def default(self, dotted: str) -> tuple[Path | None, str]:
        """(file, field) of a setting taken from the spec or the io config."""
        from hapsal.io.importspec import setting_origin

        return setting_origin(self.spec, dotted, self.study)

    def __call__(self, dotted: str) -> tuple[Path | None, str]:
        """(file, field) of a sidecar key: the sidecar unless it was filled in."""
        return self.default(dotted) if dotted in self.filled else (self.spath, dotted)


def _named(where: tuple[Path | None, str]) -> str:
    """``field in file`` (``field in the io config`` for the global section)."""
    path, field = where
    return f"{field} in {path if path is not None else 'the io config'}"


def read_sidecar(path: Path, defaults: Mapping[str, Any] | None = None) -> dict:
    """Read and validate a trial's sidecar JSON (docs/data_formats.md).

    ``path`` is the sidecar or the trial file (its ``.json`` sibling is used). Required
    keys: study, scenario, sample_rate_hz (> 0), units (column -> unit) and sensors with,
    for each partner of the study, ``position_m`` (3) and ``rotation_sensor_to_object``
    (3x3, orthonormal with det +1 within :data:`ROTATION_TOLERANCE`).

    ``defaults`` (from the subject's ``import.yaml`` and ``io`` config, see
    :func:`hapsal.io.importspec.sidecar_defaults`) fill keys the sidecar leaves out:
    study, scenario, sample_rate_hz, subject, trial and the sensor geometry; ``units``
    then defaults to ``{}`` (the config's units apply). With a ``scenario`` default the
    sidecar file itself may be absent.
    """
    return _read_sidecar(path, defaults)[0]


def read_trial_sidecar(path: Path, study: str, io_cfg: Io | None,
                       subject: str | None = None) -> dict:
    """The sidecar of raw trial ``path`` as :func:`load_trial` reads it: with the subject's
    typed io (``io_cfg``, merged with its import.yaml) its missing keys come from the import
    spec (:func:`hapsal.io.importspec.sidecar_defaults`); without, the file as it is."""
    from hapsal.io.importspec import sidecar_defaults

    defaults = None if io_cfg is None else sidecar_defaults(io_cfg, study, path, subject)
    return read_sidecar(sidecar_path(Path(path)), defaults)


def _read_sidecar(path: Path, defaults: Mapping[str, Any] | None
                  ) -> tuple[dict, _Origins]:
    """:func:`read_sidecar` -> (sidecar, where each of its settings came from)."""
    spath = sidecar_path(Path(path))
    meta, filled = _sidecar_document(spath, defaults), set()
    if defaults:
        meta, filled = _fill_defaults(meta, defaults)
    missing = [k for k in SIDECAR_REQUIRED_KEYS if k not in meta]
    if missing:
        raise input_error(spath, "keys", f"missing key(s) {missing}",
                          "add them to the sidecar (or to the subject's import.yaml)")
    study = meta["study"]
    if study not in PARTNERS:
        raise input_error(spath, "study", f"unknown study {study!r}", f"use {sorted(PARTNERS)}")
    if meta["scenario"] not in KNOWN_SCENARIOS[study]:
        raise input_error(
            spath, "scenario", f"unknown {study} scenario {meta['scenario']!r}",
            f"use one of {', '.join(KNOWN_SCENARIOS[study])}",
        )
    rate = meta["sample_rate_hz"]
    if (
        isinstance(rate, bool)
        or not isinstance(rate, int | float)
        or not (math.isfinite(rate) and rate > 0)
    ):
        raise input_error(
            spath,
            "sample_rate_hz",
            f"must be a positive number, got {rate!r}",
            "write the DAQ rate in Hz (1000 for pHHI, 125 for pHRI)",
        )
    units = meta["units"]
    if not isinstance(units, dict) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in units.items()
    ):
        raise input_error(spath, "units", "must map column names to unit strings", "fix it")
    sensors = meta["sensors"]
    if not isinstance(sensors, dict):
        raise input_error(spath, "sensors", "must be an object per partner", "fix it")
    origins = _Origins(spath, defaults, filled, study)
    for partner in PARTNERS[study]:
        _check_sensor_geometry(sensors.get(partner), spath, partner, origins)
    return meta, origins


def _sidecar_document(spath: Path, defaults: Mapping[str, Any] | None) -> dict:
    """The sidecar's JSON object; ``{}`` when it is absent but an import spec gives the
    trial's scenario (the spec's defaults then fill it); else a one-line error."""
    if spath.is_file():
        try:
            meta = json.loads(spath.read_text(encoding="utf-8"))
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise input_error(spath, "file", f"invalid JSON ({exc})",
                              "fix or re-write it") from exc
        if not isinstance(meta, dict):
            raise input_error(spath, "file", "top level is not an object",
                              "write a JSON object")
        return meta
    if defaults and defaults.get("scenario") is not None:
        return {}
    raise input_error(
        spath,
        "file",
        "sidecar not found",
        f"write {spath.name} beside the trial with keys {list(SIDECAR_REQUIRED_KEYS)}, "
        "or give the subject an import.yaml with the trial's scenario (docs/data_formats.md)",
    )


def _check_sensor_geometry(entry: Any, spath: Path, partner: str,
                           origins: _Origins | None = None) -> None:
    """One partner's ``position_m`` (3) and ``rotation_sensor_to_object`` (a proper
    rotation within :data:`ROTATION_TOLERANCE`): a wrong mounting turns every force. A bad
    value is named in the file it came from (``origins``: the sidecar or import.yaml)."""
    if not isinstance(entry, dict) or not all(k in entry for k in _GEOMETRY_KEYS):
        raise input_error(
            spath,
            f"sensors.{partner}",
            "missing sensor geometry",
            "add position_m and rotation_sensor_to_object for this partner "
            "(sidecar, or sensors in the subject's import.yaml)",
        )
    origins = origins or _Origins(spath, None, set())
    _matrix(entry.get("position_m"), (3,), *origins(f"sensors.{partner}.position_m"))
    where, field = origins(f"sensors.{partner}.rotation_sensor_to_object")
    R = _matrix(entry.get("rotation_sensor_to_object"), (3, 3), where, field)
    ortho = float(np.max(np.abs(R.T @ R - np.eye(3))))
    det = float(np.linalg.det(R))
    if ortho > ROTATION_TOLERANCE or abs(det - 1.0) > ROTATION_TOLERANCE:
        raise input_error(
            where,
            field,
            f"not a proper rotation (max|R^T R - I| = {ortho:.3g}, det = {det:.9g}; "
            f"tolerance {ROTATION_TOLERANCE:g})",
            "write an orthonormal matrix with det +1 mapping sensor to object frame",
        )


# --------------------------------------------------------------------------- mapping
def _allowed_canonical(study: str | None) -> set[str]:
    if study is None:
        return set(CANONICAL_UNITS)
    return set(required_columns(study))


def apply_column_map(
    df: pd.DataFrame,
    column_map: Mapping[str, str] | None,
    path: Path | None,
    units: Mapping[str, str] | None = None,
    study: str | None = None,
) -> pd.DataFrame:
    """Rename recorded columns to canonical names; optionally convert units.

    ``column_map`` maps canonical -> recorded name (``io.column_map.<study>``); canonical
    columns it does not list are expected under their own name (identity). Keys must be
    canonical columns (of ``study`` if given) or ``ctrl_*``. If ``units`` (canonical ->
    declared unit) is given, values are converted to SI with :func:`convert_units`.
    Missing columns are left for :func:`hapsal.io.validate.check_required_columns`.
    """
    column_map = dict(column_map or {})
    allowed = _allowed_canonical(study)
    field = f"io.column_map.{study}" if study else "io.column_map"
    for canon, rec in column_map.items():
        if canon not in allowed and not str(canon).startswith(CTRL_PREFIX):
            raise input_error(
                path,
                f"{field}.{canon}",
                "not a canonical column",
                f"use keys from {sorted(allowed)} (or ctrl_*), mapped to recorded names",
            )
        if not isinstance(rec, str) or not rec:
            raise input_error(path, f"{field}.{canon}", f"bad recorded name {rec!r}", "fix it")
    recorded = list(column_map.values())
    dups = sorted({r for r in recorded if recorded.count(r) > 1})
    if dups:
        raise input_error(
            path,
            field,
            f"recorded column(s) {dups} mapped to several canonical names",
            "map each recorded column once",
        )
    rename = {rec: canon for canon, rec in column_map.items() if rec in df.columns and rec != canon}
    # A canonical name already present in the file and also produced by the map is ambiguous.
    clash = [c for c in rename.values() if c in df.columns and c not in rename]
    if clash:
        raise input_error(
            path,
            field,
            f"canonical column(s) {clash} exist in the file and are also mapped from another "
            "recorded column",
            "drop the duplicate from the export or fix io.column_map",
        )
    out = df.rename(columns=rename)
    if units is not None:
        out = convert_units(out, units, path)
    return out


def _unit_factor(col: str, unit: str, path: Path | None, field: str | None = None) -> float:
    field = field or f"units.{col}"
    if unit not in UNIT_TABLE:
        raise input_error(
            path,
            field,
            f"unknown unit {unit!r}",
            f"declare one of the accepted units {sorted(UNIT_TABLE)}",
        )
    dim, factor = UNIT_TABLE[unit]
    want = CANONICAL_UNITS[col]
    want_dim = UNIT_TABLE[want][0]
    if dim != want_dim:
        accepted = sorted(u for u, (d, _) in UNIT_TABLE.items() if d == want_dim)
        raise input_error(
            path,
            field,
            f"unit {unit!r} is a {dim}, column {col} is a {want_dim}",
            f"declare one of {accepted}",
        )
    return factor


def convert_units(df: pd.DataFrame, units: Mapping[str, str], path: Path | None) -> pd.DataFrame:
    """Convert canonical columns from their declared units to SI (s, N, N*m, m, rad).

    ``units`` maps canonical column -> declared unit (e.g. ``mN``, ``mm``, ``deg``, ``ms``);
    only canonical columns present in both ``df`` and ``units`` are scaled (``ctrl_*`` are
    unit-free controller outputs). Converted columns become float64.
    """
    out = df.copy()
    for col, unit in units.items():
        if col not in CANONICAL_UNITS or col not in out.columns:
            continue
        factor = _unit_factor(col, unit, path)
        values = _validate.column_float64(out[col], col, path)
        out[col] = values * factor if factor != 1.0 else values
    return out


def resolve_units(
    sidecar_units: Mapping[str, str] | None,
    config_units: Mapping[str, str] | None,
    column_map: Mapping[str, str] | None,
    study: str,
    path: Path | None,
    fixed: Mapping[str, str] | None = None,
    config_origin: Callable[[str], tuple[Path | None, str]] | None = None,
) -> dict[str, str]:
    """Declared unit of every required column: sidecar (canonical or recorded key) > config.

    ``fixed`` units win over both (columns the importer made itself: a time derived from
    the rate is in s, Euler angles converted from quaternions/matrices in rad). Raises if
    any required column has no declared unit, or a unit is unknown / of the wrong dimension;
    the message names the file the unit came from: ``path`` (the sidecar) or, for a config
    unit, ``config_origin("units.<col>")`` (the subject's import.yaml or the io config).
    """
    return _resolve_units(sidecar_units, config_units, column_map, study, path, fixed,
                          config_origin)[0]


def _resolve_units(sidecar_units, config_units, column_map, study: str, path: Path | None,
                   fixed=None, config_origin=None
                   ) -> tuple[dict[str, str], dict[str, tuple[Path | None, str]]]:
    """:func:`resolve_units` -> (units, column -> (file, field) it was declared in)."""
    sidecar_units, config_units = dict(sidecar_units or {}), dict(config_units or {})
    column_map, fixed = dict(column_map or {}), dict(fixed or {})
    resolved: dict[str, str] = {}
    where: dict[str, tuple[Path | None, str]] = {}
    for col in required_columns(study):
        rec = column_map.get(col, col)
        if col in fixed:
            resolved[col], where[col] = fixed[col], (path, f"units.{col}")
        elif col in sidecar_units or rec in sidecar_units:
            key = col if col in sidecar_units else rec
            resolved[col], where[col] = sidecar_units[key], (path, f"units.{key}")
        elif col in config_units:
            resolved[col] = config_units[col]
            where[col] = (config_origin(f"units.{col}") if config_origin
                          else (path, f"units.{col}"))
    undeclared = [c for c in required_columns(study) if c not in resolved]
    if undeclared:
        raise input_error(
            path,
            "units",
            f"no unit declared for column(s) {undeclared}",
            f"declare them in the sidecar 'units', in the subject's import.yaml 'units' or "
            f"in config io.units.{study}",
        )
    for col, unit in resolved.items():
        _unit_factor(col, unit, *where[col])
    return resolved, where


# --------------------------------------------------------------------------- trial
def _per_study(part: Any, study: str) -> Any:
    """``io.<part>.<study>`` of the typed io (column_map, units, orientation, sensors); None
    when the config leaves the study out."""
    return or_default(getattr(part, study))


def _orientation_spec(meta: Mapping[str, Any], io_cfg: Io, study: str,
                      spath: Path) -> tuple[str, list[str] | None]:
    """Orientation format and recorded columns: sidecar ``orientation`` > io / import spec."""
    spec = meta.get("orientation")
    where = spath
    if spec is None:
        orient = _per_study(io_cfg.orientation, study)
        spec = {} if orient is None else {k: v for k, v in orient if or_default(v) is not None}
        where = None
    if not isinstance(spec, Mapping):
        raise input_error(where, "orientation", f"must be a mapping, got {spec!r}",
                          "write {'format': ..., 'columns': [...]}")
    fmt = spec.get("format", "euler_xyz")
    cols = spec.get("columns")
    if cols is not None and (not isinstance(cols, list) or not all(
            isinstance(c, str) and c for c in cols)):
        raise input_error(where, "orientation.columns", f"must be a list of names, got {cols!r}",
                          "list the recorded column names in the format's order")
    return fmt, cols


def load_trial(path: Path, study: str, io_cfg: Io,
               subject: str | None = None) -> tuple[pd.DataFrame, dict]:
    """Read, map, convert and validate one raw trial -> (canonical frame, meta).

    Steps: :func:`read_table`; :func:`read_sidecar` (missing keys filled from the subject's
    import spec, :func:`hapsal.io.importspec.sidecar_defaults`); the orientation converted
    to ``rot_x rot_y rot_z`` (:mod:`hapsal.io.orientation`); :func:`apply_column_map` with
    ``io_cfg.column_map.<study>``; ``time`` derived as ``row / sample_rate_hz`` when the
    import spec says ``time_source: sample_rate``; required channels present; units from the
    sidecar or ``io_cfg.units.<study>`` converted to SI;
    :func:`hapsal.io.validate.validate_trial` with ``gap_policy``, ``max_gap_samples`` and
    ``rate_tolerance``; then the plausibility checks
    (:func:`hapsal.io.plausibility.run_checks`, ``io_cfg.checks``). ``io_cfg`` is the typed
    ``io`` section (:class:`~hapsal.config_models.Io`), merged with the subject's
    ``import.yaml`` (:func:`hapsal.io.importspec.subject_io`, then
    :func:`hapsal.config_models.typed`; its ``subject`` block is a plain mapping). ``subject``
    (the subject sheet's id) must match the sidecar's ``subject`` if it has one.

    The frame is float64 with canonical columns (``ctrl_*`` last, pHRI only). ``meta`` is
    the sidecar with ``units`` set to the canonical units and ``units_declared`` (the
    recorded units), ``column_map`` (applied), ``orientation`` (format and columns used),
    ``time_source``, ``dropped_columns``, ``interpolated_gaps`` (``[{column, row,
    length}]``), ``warnings`` (checks whose policy is ``warn``) and ``declared_in``
    (where ``sample_rate_hz`` and ``units.time`` were set: sidecar, import.yaml or io
    config; the rate check's fix names them) added.
    """
    from hapsal.io import plausibility
    from hapsal.io.importspec import sidecar_defaults
    from hapsal.io.orientation import EULER_COLUMNS, orientation_to_euler

    path = Path(path)
    # typed io: a key the rule did not pass is a one-line error naming it when read
    # (docs/stage_params.md); `subject` (a recorded subject's import.yaml block) is optional
    subj = getattr(io_cfg, "subject", None) or {}
    required_columns(study)  # validates study
    df = read_table(path, subj.get("csv"))
    meta, origins = _read_sidecar(path, sidecar_defaults(io_cfg, study, path, subject))
    spath = sidecar_path(path)
    _check_identity(meta, path, spath, study, subject)
    fmt, orient_cols = _orientation_spec(meta, io_cfg, study, spath)
    df, orient_used = orientation_to_euler(df, fmt, orient_cols, path)
    column_map = dict(_per_study(io_cfg.column_map, study) or {})
    time_source = subj.get("time_source", "column")
    _check_mapped_columns(df, column_map, path, origins, time_source)
    mapped = apply_column_map(df, column_map, path, study=study)
    dropped_time = []
    if time_source == "sample_rate":
        mapped, dropped_time = _time_from_rate(mapped, column_map, meta["sample_rate_hz"])
    _validate.check_required_columns(mapped, study, path, fix=_map_fix(origins, study))
    declared, unit_where = _resolve_units(
        meta["units"], dict(_per_study(io_cfg.units, study) or {}), column_map, study, spath,
        fixed={
            **({"time": "s"} if time_source == "sample_rate" else {}),
            # Quaternions and matrices are unit-free; their Euler angles come out in rad.
            **({c: "rad" for c in EULER_COLUMNS} if fmt != "euler_xyz" else {}),
        },
        config_origin=origins.default,
    )
    converted = convert_units(mapped, declared, path)
    keep = _validate.canonical_columns(list(converted.columns), study)
    out_meta = _out_meta(meta, study, declared, column_map, time_source)
    out_meta["orientation"] = {"format": fmt, "columns": orient_used or list(EULER_COLUMNS)}
    out_meta["dropped_columns"] = dropped_time + [str(c) for c in converted.columns
                                                  if c not in keep]
    out_meta["declared_in"] = {"sample_rate_hz": _named(origins("sample_rate_hz")),
                               "units.time": _named(unit_where["time"])}  # rate check's fix

    channels = [c for c in required_columns(study) if c != "time"]
    # Strict reads: io.schema.yaml requires these keys and the rule passes the whole io
    # section, so a missing one is a ConfigError naming it, not a code default (issue 24).
    policy, max_gap = io_cfg.gap_policy, io_cfg.max_gap_samples
    tol = float(io_cfg.rate_tolerance)
    # a recorded subject's import.yaml may set its own gap policy (importspec)
    where = ("gap_policy in the subject's import.yaml (or io.gap_policy for every subject)"
             if subj else "io.gap_policy")
    frame = _validate.validate_trial(converted, out_meta, study, path, policy, max_gap, tol,
                                     column_map, where)
    out_meta["interpolated_gaps"] = (_nonfinite_gaps(converted[channels], path)
                                     if policy == "interpolate" else [])
    out_meta["warnings"] = plausibility.run_checks(
        frame, out_meta, study, path, io_cfg.checks,
        _per_study(io_cfg.sensors, study), time_from_rate=time_source == "sample_rate",
    )
    return frame, out_meta


def _out_meta(meta: dict, study: str, declared: dict, column_map: dict,
              time_source: str) -> dict:
    """The trial's meta after import: canonical units, the declared ones and the map."""
    out = dict(meta)
    out["units_declared"] = declared
    out["units"] = {
        **{str(k): v for k, v in meta["units"].items() if str(k).startswith(CTRL_PREFIX)},
        **{c: CANONICAL_UNITS[c] for c in required_columns(study)},
    }
    out["column_map"] = column_map
    out["time_source"] = time_source
    return out


def _map_fix(origins: _Origins, study: str) -> str | None:
    """The missing-channel fix for a subject with an import.yaml: map them there."""
    if not origins.spec:
        return None
    return (f"map them in {origins.spec} under column_map (<canonical>: <recorded name>), "
            "or re-export the file with these columns")


def _check_mapped_columns(df: pd.DataFrame, column_map: Mapping[str, str], path: Path,
                          origins: _Origins, time_source: str) -> None:
    """Every recorded name the column map gives a required channel is in the file; the
    message names the map entry and the file it is in (import.yaml or the io config)."""
    for canon, rec in column_map.items():
        if (str(canon).startswith(CTRL_PREFIX) or canon in df.columns or rec in df.columns
                or (canon == "time" and time_source == "sample_rate")):
            continue
        where, field = origins.default(f"column_map.{canon}")
        named = _named((where, field))
        present = ", ".join(map(str, df.columns[:40]))
        raise input_error(
            path, f"column {rec!r}",
            f"not in the file, but {named} maps {canon} to it (file has: {present})",
            f"correct {named} to the file's name for {canon}, or re-export the file with "
            f"a column {rec!r}",
        )


def _check_identity(meta: dict, path: Path, spath: Path, study: str,
                    subject: str | None) -> None:
    """The sidecar's ``study``, ``subject`` and ``trial`` agree with where the file sits:
    a trial filed under the wrong study, subject or name would silently enter other cells."""
    if meta["study"] != study:
        raise input_error(
            spath,
            "study",
            f"sidecar says {meta['study']!r}, pipeline expects {study!r}",
            "put the trial under the right study directory or fix the sidecar",
        )
    if subject is not None and str(meta.get("subject", subject)) != subject:
        raise input_error(spath, "subject", f"sidecar says {meta['subject']!r}, the subject "
                          f"sheet row is {subject!r}", "fix the sidecar or the sheet")
    stem = path.name.split(".")[0]
    if str(meta.get("trial", stem)) != stem:
        raise input_error(spath, "trial", f"sidecar says {meta['trial']!r}, the file is "
                          f"{path.name}", "name the file after its trial or fix the sidecar")


def _time_from_rate(mapped: pd.DataFrame, column_map: Mapping, sample_rate_hz: float
                    ) -> tuple[pd.DataFrame, list[str]]:
    """``time`` = row / ``sample_rate_hz`` (``time_source: sample_rate``) -> (frame, the
    recorded time column dropped, if any). Row 0 is t = 0: the grasp beep / start message,
    as for a recorded time."""
    dropped = []
    if "time" in mapped.columns:
        dropped = [str(column_map.get("time", "time"))]
        mapped = mapped.drop(columns=["time"])
    mapped.insert(0, "time", np.arange(len(mapped)) / float(sample_rate_hz))
    return mapped, dropped


def _nonfinite_gaps(channels: pd.DataFrame, path: Path) -> list[dict]:
    """``[{column, row, length}]`` of every run of non-finite values before interpolation
    (``gap_policy: interpolate``), so the sidecar records what was filled in."""
    before = _validate.coerce_float64(channels, path)
    gaps = []
    for col in channels.columns:
        starts, lengths = _validate.nonfinite_runs(before[col].to_numpy())
        gaps += [{"column": col, "row": int(s), "length": int(n)}
                 for s, n in zip(starts, lengths, strict=True)]
    return gaps
