"""Per-subject import spec: ``import.yaml`` in a recorded (or feature-level) subject's folder.

The spec describes how one lab exported one subject: column map, units, orientation
format, sensor geometry and calibration, sample rate, whether there is a time column,
the trials' scenarios, check settings and (``source: features``) the feature-table layout.
It is validated by ``workflow/schemas/import.schema.yaml`` and overrides the global
``io`` defaults for that subject only (:func:`subject_io`); the workflow passes the merged
result as that subject's torque parameter, so editing one spec re-runs only that subject's
jobs and the aggregates. Precedence per trial: sidecar > import spec > ``io`` config.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from hapsal.config import or_default, safe_load_yaml, schema_dir
from hapsal.io.schema import (
    CTRL_PREFIX,
    KNOWN_SCENARIOS,
    PARTNERS,
    input_error,
    required_columns,
)

if TYPE_CHECKING:
    from hapsal.config_models import Io

__all__ = [
    "SPEC_FILENAME",
    "import_spec_path",
    "load_import_spec",
    "schema_path",
    "setting_origin",
    "sidecar_defaults",
    "subject_io",
]

SPEC_FILENAME = "import.yaml"
#: Keys that exist only per subject (not in the global ``io`` section).
SUBJECT_KEYS = ("sample_rate_hz", "time_source", "scenarios", "features", "csv")
_POLICY_KEYS = ("gap_policy", "max_gap_samples", "rate_tolerance")
_RANGE_KEYS = ("range_force_n", "range_torque_nm")


def schema_path() -> Path:
    """``import.schema.yaml``: package data of :func:`hapsal.config.schema_dir` (the
    checkout's ``workflow/schemas`` links to it)."""
    return schema_dir() / "import.schema.yaml"


@cache
def _validator():
    import jsonschema
    from referencing import Registry, Resource

    base = schema_path().parent
    if not schema_path().is_file():
        raise input_error(schema_path(), "file", "import spec schema not found",
                          "reinstall hapsal (the schemas are package data)")

    def retrieve(uri: str) -> Resource:
        return Resource.from_contents(safe_load_yaml((base / uri).read_text()))

    schema = safe_load_yaml(schema_path().read_text())
    return jsonschema.Draft202012Validator(schema, registry=Registry(retrieve=retrieve))


def import_spec_path(folder: str | Path) -> Path | None:
    """The subject folder's ``import.yaml``, or None if it has none."""
    p = Path(folder) / SPEC_FILENAME
    return p if p.is_file() else None


def _check_keys(spec: Mapping, path: Path, study: str) -> None:
    canonical = set(required_columns(study))
    for key in ("column_map", "units"):
        for col in spec.get(key, {}):
            if col not in canonical and not (
                key == "column_map" and study == "hri" and str(col).startswith(CTRL_PREFIX)
            ):
                raise input_error(path, f"{key}.{col}", f"not a canonical {study} column",
                                  f"use keys from {sorted(canonical)}")
    for partner in spec.get("sensors", {}):
        if partner not in PARTNERS[study]:
            raise input_error(path, f"sensors.{partner}", f"not a {study} partner",
                              f"use {list(PARTNERS[study])}")
    for trial, scenario in spec.get("scenarios", {}).items():
        if scenario not in KNOWN_SCENARIOS[study]:
            raise input_error(path, f"scenarios.{trial}", f"unknown {study} scenario "
                              f"{scenario!r}", f"use one of {', '.join(KNOWN_SCENARIOS[study])}")
    if spec.get("time_source") == "sample_rate" and "sample_rate_hz" not in spec:
        raise input_error(path, "time_source", "'sample_rate' needs sample_rate_hz",
                          "add sample_rate_hz (Hz) to import.yaml")


def load_import_spec(path: str | Path, study: str | None = None) -> dict:
    """Read and validate one ``import.yaml``; ``study`` (the sheet's) must match its own.

    Errors are one line naming the file, the key, the problem and the fix.
    """
    path = Path(path)
    try:
        spec = safe_load_yaml(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise input_error(path, "file", f"cannot read YAML ({' '.join(str(exc).split())})",
                          "fix the syntax (docs/data_formats.md, import spec)") from exc
    if not isinstance(spec, dict):
        raise input_error(path, "file", "top level is not a mapping",
                          "write the keys of workflow/schemas/import.schema.yaml")
    errors = sorted(_validator().iter_errors(spec), key=lambda e: list(e.absolute_path))
    if errors:
        err = errors[0]
        key = ".".join(str(p) for p in err.absolute_path) or "<top level>"
        raise input_error(path, key, err.message,
                          f"correct `{key}` (allowed: workflow/schemas/import.schema.yaml)")
    if study is not None and spec["study"] != study:
        raise input_error(path, "study", f"spec says {spec['study']!r}, the subject sheet "
                          f"says {study!r}", "make them agree")
    _check_keys(spec, path, spec["study"])
    return spec


def _merge_sensor(base: Mapping, new: Mapping) -> dict:
    out = dict(base)
    # A calibration and an explicit range describe the same thing: the newer one wins.
    if "calibration" in new:
        for k in _RANGE_KEYS:
            out.pop(k, None)
    if any(k in new for k in _RANGE_KEYS):
        out.pop("calibration", None)
    out.update(copy.deepcopy(dict(new)))
    return out


def subject_io(io_cfg: Mapping[str, Any], spec: Mapping[str, Any] | None,
               spec_path: str | Path | None = None) -> dict:
    """The ``io`` config of one subject: the global section with its import spec merged.

    Per-study maps (``column_map``, ``units``, ``sensors``) are updated key by key for the
    spec's study, ``orientation`` is replaced, the policies and ``checks`` are updated, and
    the per-subject keys (:data:`SUBJECT_KEYS`) go under ``subject`` together with
    ``import_spec`` (the file). Without a spec the global section is returned unchanged.
    Works on the validated io mapping (what the workflow passes as the subject's io); a
    stage types the result (:func:`hapsal.config_models.typed`) before reading it.
    """
    out = copy.deepcopy(dict(io_cfg))
    if not spec:
        return out
    study = spec["study"]
    for key in ("column_map", "units"):
        per_study = out.setdefault(key, {})
        per_study[study] = {**(per_study.get(study) or {}), **spec.get(key, {})}
    if "orientation" in spec:
        out.setdefault("orientation", {})[study] = copy.deepcopy(spec["orientation"])
    if "sensors" in spec:
        sensors = out.setdefault("sensors", {}).setdefault(study, {})
        for partner, entry in spec["sensors"].items():
            sensors[partner] = _merge_sensor(sensors.get(partner) or {}, entry)
    for key in _POLICY_KEYS:
        if key in spec:
            out[key] = spec[key]
    if "checks" in spec:
        checks = out.setdefault("checks", {})
        for name, value in spec["checks"].items():
            checks[name] = {**(checks.get(name) or {}), **value}
    out["subject"] = {
        "import_spec": None if spec_path is None else str(spec_path),
        **{k: copy.deepcopy(spec[k]) for k in SUBJECT_KEYS if k in spec},
    }
    return out


def sidecar_defaults(io_cfg: Io, study: str, trial_path: str | Path,
                     subject: str | None = None) -> dict:
    """Values a trial's sidecar may leave out (see :func:`hapsal.io.readers.read_sidecar`).

    From the subject's import spec (the typed io's ``subject`` block, a recorded subject's
    only): study, sample_rate_hz and the trial's scenario (``scenarios[<file stem>]``); from
    ``io.sensors.<study>``: the sensor entries (by partner, the fields given); and the
    subject id given by the pipeline.
    """
    subj = getattr(io_cfg, "subject", None) or {}
    stem = Path(trial_path).name.split(".")[0]
    out: dict[str, Any] = {"subject": subject, "trial": stem,
                           "import_spec": subj.get("import_spec")}
    if subj:
        out["study"] = study
        out["sample_rate_hz"] = subj.get("sample_rate_hz")
        out["scenario"] = (subj.get("scenarios") or {}).get(stem)
    # a typed part iterates as (name, value) in the config's key order, absent ones MISSING
    sensors = or_default(getattr(io_cfg.sensors, study))
    out["sensors"] = {} if sensors is None else {
        partner: {k: v for k, v in entry if or_default(v) is not None}
        for partner, entry in sensors if or_default(entry) is not None}
    return out


def setting_origin(spec_path: str | Path | None, dotted: str, study: str
                   ) -> tuple[Path | None, str]:
    """``(file, field)`` naming where a merged ``io`` setting came from, for error messages:
    the subject's import spec if it sets ``dotted`` (e.g. ``units.E_Tx``,
    ``sensors.S.rotation_sensor_to_object``), else the ``io`` config (file None, field
    ``io.<key>.<study>.<rest>``). Read only when a message needs it."""
    node: Any = None
    if spec_path and Path(spec_path).is_file():
        try:
            node = safe_load_yaml(Path(spec_path).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, yaml.YAMLError):
            node = None
    keys = dotted.split(".")
    for key in keys:
        node = node.get(key) if isinstance(node, Mapping) else None
    if node is not None:
        return Path(spec_path), dotted
    head, *rest = keys
    return None, ".".join(["io", head, study, *rest]) if rest else f"io.{head}"
