"""The workflow configuration: one loader and one validator for Snakemake, the CLI and the
twins.

Layout, as the Snakefile loads it: ``config/config.yaml`` holds the core keys and each
stage's parameters live in ``config/sections/<section>.yaml`` beside it (:data:`SECTIONS`,
the one list of sections); later files win. Files given on top (``hapsal <stage> --config
FILE ...``, like ``snakemake --configfile FILE``) are deep-merged over that default with
Snakemake's own rule (:func:`merge_config`), so a partial file holding one key changes that
key only.

Validation: the typed models of :mod:`hapsal.config_models` define every key (type, bounds,
allowed values, default, description); the JSON schemas in ``workflow/schemas/``
(``config.schema.yaml`` for the core keys, ``sections/<section>.schema.yaml`` per section)
are generated from them (``hapsal config schemas --write``; a test fails when they differ),
so Snakemake and this module validate with the same files.
:func:`validate_config` (whole config) and :func:`validate_section` (one section, e.g. a
rule's ``--params-json``) check against them and fill the schemas' ``default`` values of
optional keys left out (the jsonschema recipe ``snakemake.utils.validate`` uses, which there
does not reach the section files); a violation is one :class:`ConfigError` line naming the
key, the problem and the fix. :func:`load_config` = load + merge + validate.

A rule's ``--params-json`` holds only the keys its stage reads (``stage_params``,
:mod:`hapsal.plan.params`): :func:`hapsal.config_models.params_section` checks the values given
and returns them
as its typed model (:func:`hapsal.config_models.typed`), with nothing merged in from a
default config, so reading a key the rule did not pass is an error naming it
(docs/stage_params.md). Stage functions take these models (attribute access), never dicts.
"""

from __future__ import annotations

import copy
import functools
import math
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

#: Stage sections, in the order the Snakefile loads them: ``config/sections/<name>.yaml``
#: with the schema ``workflow/schemas/sections/<name>.schema.yaml``. The one list.
SECTIONS = ("io", "twin_hhi", "segmentation", "classification", "twin_hri", "statistics")
#: Sections of analyses outside ``all``: read and validated by their own rule file
#: (``workflow/rules/sensitivity.smk``), not loaded into the default config, so the default
#: run's recorded config does not depend on them.
OPTIONAL_SECTIONS = ("twin_sensitivity",)

#: Schema of the core keys of ``config/config.yaml`` (subjects, hhi, features, figures ...).
CORE_SCHEMA = "config.schema.yaml"


class ConfigError(ValueError):
    """A config value the schema rejects; the message is one line: key, problem, fix."""


def merge_config(base: Any, new: dict) -> dict:
    """Deep-merge ``new`` into ``base`` as ``snakemake.utils.update_config`` does.

    Mappings merge key by key (recursively); any other value (list, scalar, None) replaces
    the old one; a mapping replaces a non-mapping. An empty mapping changes nothing.
    Returns the merged mapping (``base`` itself when it is one, updated in place).
    """
    if not isinstance(base, dict):
        base = {}
    for k, v in new.items():
        base[k] = merge_config(base.get(k, {}), v) if isinstance(v, dict) else v
    return base


# libyaml's safe loader where PyYAML was built with it: the same documents as the
# pure-Python SafeLoader, about 8x faster (every job reads its schemas).
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def safe_load_yaml(stream: Any) -> Any:
    """``yaml.safe_load`` with the C loader when available (same result, faster)."""
    return yaml.load(stream, Loader=_YAML_LOADER)


def _read_yaml(path: str | Path) -> dict:
    with open(path) as fh:
        return safe_load_yaml(fh) or {}


def load_workflow_config(path: str | Path = "config/config.yaml",
                         overrides: tuple[str | Path, ...] = ()) -> dict:
    """The merged config: main file, its sections, then any override files."""
    path = Path(path)
    cfg = _read_yaml(path)
    for name in SECTIONS:
        part = path.parent / "sections" / f"{name}.yaml"
        if part.exists():
            cfg = merge_config(cfg, _read_yaml(part))
    for extra in overrides:
        cfg = merge_config(cfg, _read_yaml(extra))
    return cfg


def default_config_path() -> Path | None:
    """``config/config.yaml`` of the current directory: the workflow directory a rule runs
    in (the package never reads a checkout of its own); None when there is none."""
    here = Path("config/config.yaml")
    return here if here.is_file() else None


def cli_config(files: tuple[str | Path, ...] | list[str | Path] = ()) -> dict:
    """The config a ``hapsal`` stage sees: the default config (:func:`default_config_path`
    and its sections) with ``files`` deep-merged over it in order, as Snakemake does with
    ``--configfile``. Passing the default file itself changes nothing."""
    base = default_config_path()
    if base is None:
        raise ConfigError("config/config.yaml: not found in the current directory "
                          f"({Path.cwd()}). Fix: run hapsal in the workflow directory, or "
                          "pass the stage's section with --params-json.")
    extra = [f for f in files if Path(f).resolve() != base.resolve()]
    return load_workflow_config(base, tuple(extra))


def config_value(cfg: dict, dotted: str, section: str) -> Any:
    """``cfg[a][b]...`` for ``dotted = "a.b..."``; a missing key names itself and the fix."""
    node: Any = cfg
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            raise ValueError(
                f"config/sections/{section}.yaml: missing key {section}.{dotted}. "
                f"Fix: add it (see the shipped config/sections/{section}.yaml)."
            )
        node = node[key]
    return node


# ----------------------------------------------------------------------------- validation
def schema_dir() -> Path:
    """The schemas' folder: package data ``hapsal/schemas`` (``importlib.resources``; the
    checkout's ``workflow/schemas`` links to it), so validation needs no checkout."""
    return Path(str(resources.files("hapsal") / "schemas"))


def schema_file(name: str) -> Path:
    """Schema of section ``name`` (one of :data:`SECTIONS`), or the core schema for ``"config"``."""
    if name == "config":
        return schema_dir() / CORE_SCHEMA
    if name not in (*SECTIONS, *OPTIONAL_SECTIONS):
        raise ConfigError(f"config: unknown section {name!r}. Fix: use one of "
                          f"{', '.join(SECTIONS)} or a core key of {CORE_SCHEMA}.")
    return schema_dir() / "sections" / f"{name}.schema.yaml"


def core_keys() -> tuple[str, ...]:
    """Top-level keys defined by the core schema (``subjects``, ``hhi``, ``figures`` ...)."""
    return tuple(_load_schema(str(schema_file("config")))["properties"])


@functools.cache
def _load_schema(path: str) -> dict:
    return _read_yaml(path)


@functools.cache
def _validator(path: str):
    """Draft 2020-12 validator of one schema file that fills ``default`` values on the way
    (the jsonschema FAQ recipe, as in ``snakemake.utils.validate(..., set_default=True)``)."""
    from jsonschema import Draft202012Validator, validators
    from referencing import Registry, Resource

    schema = dict(_load_schema(path))
    schema["$id"] = Path(path).resolve().as_uri()

    def retrieve(uri: str):
        from urllib.parse import urlparse
        from urllib.request import url2pathname

        return Resource.from_contents(_read_yaml(url2pathname(urlparse(uri).path)))

    registry = Registry(retrieve=retrieve).with_resource(schema["$id"],
                                                         Resource.from_contents(schema))
    props = Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, subschema):
        if isinstance(instance, dict):
            for key, sub in properties.items():
                if "default" in sub:
                    instance.setdefault(key, sub["default"])
        yield from props(validator, properties, instance, subschema)

    cls = validators.extend(Draft202012Validator, {"properties": set_defaults})
    return cls(schema, registry=registry)


def _non_finite(node: Any, path: tuple = ()) -> tuple | None:
    """Path of the first NaN or infinite number below ``node`` (JSON Schema's bounds do not
    catch NaN, and ``exclusiveMinimum`` alone lets infinity through)."""
    if isinstance(node, float) and not math.isfinite(node):
        return path
    items = node.items() if isinstance(node, dict) else (
        enumerate(node) if isinstance(node, list) else ())
    for k, v in items:
        found = _non_finite(v, (*path, k))
        if found is not None:
            return found
    return None


def _check(data: dict, path: Path, what: str, sub: str | None = None,
           partial: bool = False) -> None:
    """Raise the schema's best-matching error as one line; ``sub`` checks only that core key;
    ``partial`` lets required keys be absent (a rule's part of a validated config)."""
    from jsonschema.exceptions import best_match

    bad = _non_finite(data)
    if bad is not None:
        key = ".".join(str(p) for p in bad)
        node: Any = data
        for k in bad:
            node = node[k]
        raise ConfigError(f"{what}: {key}: {node!r} is not a finite number. Fix: give a finite "
                          f"value for `{key}`.")

    validator = _validator(str(path)) if sub is None else _sub_validator(str(path), sub)
    errors = validator.iter_errors(data)
    if partial:
        errors = (e for e in errors if e.validator != "required")
    err = best_match(errors)
    if err is None:
        return
    key = ".".join(str(p) for p in err.absolute_path) or "<top level>"
    raise ConfigError(
        f"{what}: {key}: {err.message}. Fix: correct `{key}` "
        f"(allowed values: workflow/schemas/{path.relative_to(schema_dir()).as_posix()})."
    )


def validate_config(cfg: dict, what: str = "config") -> dict:
    """Validate a whole merged config (core keys + every section of :data:`SECTIONS`) in
    place, filling schema defaults; returns ``cfg``. Raises :class:`ConfigError`."""
    if not isinstance(cfg, dict):
        raise ConfigError(f"{what}: <top level>: the config is not a mapping. Fix: give YAML "
                          "mappings (see config/config.yaml).")
    _check(cfg, schema_file("config"), what)
    for name in SECTIONS:
        _check(cfg, schema_file(name), what)
    return cfg


def section_from_file(path: str | Path, name: str) -> Any:
    """The section ``name`` of the YAML file ``path`` (e.g. ``twin_hri`` of
    config/sections/twin_hri.yaml), validated once (:func:`validate_section`).

    The boundary for a caller who names a file instead of passing a rule's section: the
    twins' ``load_config`` read their files through it, so the errors are the same."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: {name} config file not found. Fix: pass the path of a "
                         f"YAML file with a top-level '{name}' key, e.g. "
                         f"config/sections/{name}.yaml.")
    with open(path, encoding="utf-8") as fh:
        doc = safe_load_yaml(fh)
    if not isinstance(doc, dict) or name not in doc:
        raise ValueError(f"{path}: missing top-level key '{name}'. Fix: put the section "
                         f"under '{name}:'.")
    return validate_section(name, doc[name], what=str(path))


def validate_section(name: str, data: Any, what: str = "config") -> Any:
    """Validate one section (``name`` in :data:`SECTIONS` or a core key such as
    ``features``) on its own, e.g. the JSON a rule passes to ``--params-json``; fills schema
    defaults in place and returns ``data`` (a mapping: the boundary for a dict built by
    hand; :func:`hapsal.config_models.typed` then gives the model a stage takes)."""
    if name in (*SECTIONS, *OPTIONAL_SECTIONS):
        _check({name: data}, schema_file(name), what)
        return data
    if name not in core_keys():
        raise ConfigError(f"{what}: {name}: unknown config section. Fix: use one of "
                          f"{', '.join((*SECTIONS, *core_keys()))}.")
    _check({name: data}, schema_file("config"), what, sub=name)
    return data


@functools.cache
def _sub_validator(path: str, name: str):
    """Validator of the core schema restricted to the one key ``name``."""
    full = _validator(path)
    core = full.schema
    sub = {k: v for k, v in core.items() if k not in ("required", "properties", "allOf")}
    sub.update(required=[name], properties={name: core["properties"][name]})
    return full.evolve(schema=sub)


def load_config(files: tuple[str | Path, ...] | list[str | Path] = ()) -> dict:
    """The validated config a stage sees: :func:`cli_config` (defaults + ``files`` merged
    in order) checked by :func:`validate_config`."""
    return validate_config(cli_config(files))


def params_dict(name: str, data: Any, what: str = "--params-json",
                extra: tuple[str, ...] = ()) -> Any:
    """A section exactly as a rule passed it (its ``--params-json``): validated for what it
    holds (types, bounds, allowed values; a key the schema requires may be left out, since
    the rule passes only the keys its stage reads) and returned as given, so the stage
    sees only those keys: nothing is merged in from a default config (the
    Snakefile validated the whole config, defaults filled, before passing any part of it).
    Top-level keys in ``extra`` (e.g. a recorded subject's ``io.subject`` block, checked by
    ``import.schema.yaml``) are kept but not checked against the section schema."""
    rest = {k: v for k, v in data.items() if k not in extra} if isinstance(data, dict) else data
    _check({name: copy.deepcopy(rest)},
           schema_file(name) if name in (*SECTIONS, *OPTIONAL_SECTIONS)
           else schema_file("config"), what,
           sub=None if name in (*SECTIONS, *OPTIONAL_SECTIONS) else _core_key(name, what),
           partial=True)
    return data


def _core_key(name: str, what: str) -> str:
    if name not in core_keys():
        raise ConfigError(f"{what}: {name}: unknown config section. Fix: use one of "
                          f"{', '.join((*SECTIONS, *core_keys()))}.")
    return name


def or_default(value: Any, default: Any = None) -> Any:
    """An optional field of a typed section (annotated ``X | MISSING`` in
    :mod:`hapsal.config_models`: no schema default): ``default`` when the config leaves it
    out. The caller says in a comment what absence means."""
    from pydantic import MISSING  # called with typed config only, so pydantic is loaded

    return default if value is MISSING else value


def section_dict(files: tuple[str | Path, ...] | list[str | Path], name: str) -> Any:
    """One validated section of :func:`load_config`, as a mapping (to merge over)."""
    cfg = load_config(files)
    if name not in cfg:
        raise ConfigError(f"{files[-1] if files else 'config'}: no section '{name}'. "
                          f"Fix: add it to config/sections/{name}.yaml or config/config.yaml.")
    return copy.deepcopy(cfg[name])
