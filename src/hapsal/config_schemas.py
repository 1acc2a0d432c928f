"""Generate the config JSON schemas of ``workflow/schemas/`` from the typed models.

:mod:`hapsal.config_models` is the single source; ``workflow/schemas/config.schema.yaml``
(core keys) and ``workflow/schemas/sections/<section>.schema.yaml`` are written from it by
:func:`write_schemas` (``hapsal config schemas --write``) and checked by
:func:`stale_schemas` (``hapsal config schemas --check``, and a test). The output is
deterministic: keys sorted, one YAML style, no pydantic titles.

Each schema validates the *whole* config (as Snakemake's ``validate`` and
:func:`hapsal.config.validate_config` apply it): a section schema requires its own key and
lets the other top-level keys through. ``subjects.schema.yaml`` and ``import.schema.yaml``
(the subject sheet and a recorded subject's ``import.yaml``, not config) stay hand-written.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel
from pydantic.json_schema import GenerateJsonSchema

from hapsal import config_models as cm

DRAFT = "https://json-schema.org/draft/2020-12/schema"
HEADER = ("# GENERATED from src/hapsal/config_models.py ({model}) -- do not edit.\n"
          "# Regenerate: hapsal config schemas --write   (check: hapsal config schemas "
          "--check)\n")
#: Keywords whose value is one subschema / a mapping of subschemas / a list of subschemas.
_ONE = ("items", "additionalProperties", "propertyNames", "contains", "not")
_MAP = ("properties", "$defs", "patternProperties")
_LIST = ("anyOf", "allOf", "oneOf", "prefixItems")


class _Generator(GenerateJsonSchema):
    """pydantic's generator with ``X | None`` as ``type: [X, "null"]`` where X is one plain
    type (as a hand-written schema says it; ``anyOf`` otherwise)."""

    def nullable_schema(self, schema):
        inner = self.generate_inner(schema["schema"])
        if isinstance(inner.get("type"), str) and "$ref" not in inner and "enum" not in inner:
            return {**inner, "type": [inner["type"], "null"]}
        return super().nullable_schema(schema)


def _clean(node: Any) -> Any:
    """Drop pydantic's titles and the no-op ``additionalProperties: true``, recursively."""
    if isinstance(node, list):
        return [_clean(v) for v in node]
    if not isinstance(node, dict):
        return node
    out = {}
    for k, v in node.items():
        if k == "title" or (k == "additionalProperties" and v is True):
            continue
        if k in _MAP:
            out[k] = {name: _clean(sub) for name, sub in v.items()}
        elif k in _ONE or k in _LIST:
            out[k] = _clean(v)
        elif k == "description" and isinstance(v, str):
            out[k] = " ".join(v.split())  # docstrings: one line, indentation-free
        else:
            out[k] = v  # default, enum, const, description...: values, not schemas
    return out


def _model_schema(model: type[BaseModel]) -> dict:
    return _clean(model.model_json_schema(schema_generator=_Generator))


def _description(model: type[BaseModel]) -> str:
    return " ".join((model.__doc__ or "").split())


def section_schema(name: str) -> dict:
    """Schema of the whole config that checks section ``name`` (``required: [name]``)."""
    model = cm.SECTION_MODELS[name]
    body = _model_schema(model)
    defs = body.pop("$defs", {})
    body.pop("description", None)
    defs[model.__name__] = body
    return {"$schema": DRAFT, "description": _description(model), "type": "object",
            "required": [name], "properties": {name: {"$ref": f"#/$defs/{model.__name__}"}},
            "$defs": defs}


def core_schema() -> dict:
    """Schema of the core keys of ``config/config.yaml``."""
    body = _model_schema(cm.CoreConfig)
    return {"$schema": DRAFT, **body}


def generate_schemas() -> dict[str, tuple[str, str]]:
    """Relative path under ``workflow/schemas`` -> (model name, schema YAML text)."""
    out = {"config.schema.yaml": ("CoreConfig", dump(core_schema(), "CoreConfig"))}
    for name, model in cm.SECTION_MODELS.items():
        out[f"sections/{name}.schema.yaml"] = (model.__name__,
                                               dump(section_schema(name), model.__name__))
    return out


def dump(schema: dict, model: str) -> str:
    """Stable YAML text: header comment, keys sorted, block style, unicode kept."""
    text = yaml.safe_dump(schema, sort_keys=True, default_flow_style=False, allow_unicode=True,
                          width=100)
    return HEADER.format(model=model) + text


def stale_schemas(schema_dir: str | Path) -> list[str]:
    """Generated schema files missing from ``schema_dir`` or different from the models."""
    root = Path(schema_dir)
    return [rel for rel, (_, text) in generate_schemas().items()
            if not (root / rel).is_file() or (root / rel).read_text(encoding="utf-8") != text]


def write_schemas(schema_dir: str | Path) -> list[str]:
    """Write every generated schema under ``schema_dir`` (atomically); returns the files
    that changed."""
    from hapsal.io.atomic import atomic_write

    root = Path(schema_dir)
    changed = stale_schemas(root)
    for rel, (_, text) in generate_schemas().items():
        if rel in changed:
            atomic_write(root / rel, lambda tmp, t=text: tmp.write_text(t, encoding="utf-8"))
    return changed
