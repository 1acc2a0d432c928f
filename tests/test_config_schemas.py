"""Tests of ``hapsal.config_schemas`` (src/hapsal/config_schemas.py), by behaviour."""

from __future__ import annotations

import io
import re
import tokenize
import typing
from pathlib import Path

import yaml

from hapsal.config import SECTIONS
from hapsal.config_models import SECTION_MODELS
from hapsal.config_schemas import HEADER, generate_schemas, stale_schemas

# ------------------------------------------------------------------------------------------
# Every key the config schemas define is read by the code (issue 14: keys that were
# validated but ignored were a correctness bug: a user who set them got no effect, no error).
#
# For each leaf key of ``workflow/schemas/config.schema.yaml`` and the section schemas of
# :data:`hapsal.config.SECTIONS`, the key's name must occur in a string literal (not in a
# comment or docstring) of ``src/`` or the Snakemake rules: config values are read by
# subscript or dotted path (``cfg["alpha"]``, ``"agents.max_force_n"``) or by a tuple of key
# names. It is a name-level check, so a generic name (``seed``, ``k``) used for another key
# passes; the wired keys have their own behaviour tests (tests/cli/test_classification.py,
# tests/cli/test_report.py, tests/report/test_comparison.py). Keys that
# are never spelled out are in :data:`ALLOWED` with the reason.

ROOT = Path(__file__).resolve().parents[1]


#: Keys that no code reads, each with the reason it is kept. Empty: every key is read
#: (``twin_hri.object.dims_m``, the box's extent, entered no model and was removed).
ALLOWED: set[str] = set()


def _resolve(node: dict, root: dict) -> dict:
    ref = node.get("$ref")
    if ref and ref.startswith("#/"):
        target = root
        for part in ref[2:].split("/"):
            target = target[part]
        return _resolve(target, root)
    return node


def leaf_keys(node: dict, root: dict, prefix: str = "") -> set[str]:
    """Dotted paths of every named property below ``node`` whose value has no named
    properties itself (``$ref`` within the file, allOf/anyOf/oneOf followed)."""
    node = _resolve(node, root)
    out: set[str] = set()
    for comb in ("allOf", "anyOf", "oneOf"):
        for sub in node.get(comb, []):
            out |= leaf_keys(sub, root, prefix)
    for name, sub in node.get("properties", {}).items():
        path = f"{prefix}.{name}" if prefix else name
        below = leaf_keys(sub, root, path)
        out |= below or {path}
    return out


def schema_leaf_keys() -> set[str]:
    files = [ROOT / "workflow/schemas/config.schema.yaml"] + [
        ROOT / f"workflow/schemas/sections/{s}.schema.yaml" for s in SECTIONS]
    keys: set[str] = set()
    for f in files:
        schema = yaml.safe_load(f.read_text())
        keys |= leaf_keys(schema, schema)
    return keys


def string_words(text: str) -> set[str]:
    """Words inside the string literals of Python/Snakemake ``text``; comments and
    docstrings (a string that is a statement of its own) are skipped."""
    words: set[str] = set()
    prev, prev_string = tokenize.NEWLINE, ""
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type == tokenize.STRING and prev not in (
                tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.NL):
            body = tok.string[tok.string.find(tok.string[-1]):]  # without an f/r/b prefix
            words.update(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", body))
        elif tok.type == tokenize.NAME and prev_string == ".":  # typed config: cfg.alpha
            words.add(tok.string)
        if tok.type not in (tokenize.COMMENT, tokenize.NL):
            prev, prev_string = tok.type, tok.string
    return words


def code_words() -> set[str]:
    """:func:`string_words` of src/ and the Snakemake rules."""
    files = [*(ROOT / "src").rglob("*.py"), *(ROOT / "workflow/rules").glob("*.smk"),
             ROOT / "Snakefile"]
    return set().union(*(string_words(f.read_text()) for f in files))


def test_leaf_keys_walks_refs_and_combinators():
    schema = {"properties": {"a": {"$ref": "#/definitions/d"}, "b": {"type": "number"},
                             "c": {"allOf": [{"properties": {"x": {}}}]}},
              "definitions": {"d": {"properties": {"m": {}, "n": {"properties": {"o": {}}}}}}}
    assert leaf_keys(schema, schema) == {"a.m", "a.n.o", "b", "c.x"}


def test_string_words_skip_comments_docstrings_and_names():
    text = ('"""doc alpha_key"""\nx = cfg["beta_key"]  # gamma_key\n'
            'def f(eps_key):\n    """delta_key"""\n    return f"{y}.zeta_key"\n')
    assert string_words(text) == {"beta_key", "y", "zeta_key"}


def test_every_schema_key_is_read_somewhere():
    keys = schema_leaf_keys()
    assert len(keys) > 200  # the walk found the sections (guards against an empty walk)
    assert "statistics.alpha" in keys and "figures.forward_marks" in keys
    words = code_words()
    unread = sorted(k for k in keys - ALLOWED if k.rsplit(".", 1)[-1] not in words)
    assert not unread, f"schema keys read nowhere in src/ or workflow/rules: {unread}"


def test_allow_list_holds_only_real_schema_keys():
    assert ALLOWED <= schema_leaf_keys()


def test_walk_covers_every_model_field():
    """The generated schemas' leaf keys are the models' leaf fields (the walk sees what the
    typed config defines)."""
    from pydantic import BaseModel

    from hapsal.config_models import SECTION_MODELS, CoreConfig

    def fields(model: type[BaseModel], prefix: str) -> set[str]:
        out: set[str] = set()
        for name, info in model.model_fields.items():
            ann = info.annotation  # a model, or `Model | MISSING`; dict[str, Model] is a leaf
            args = ann.__args__ if typing.get_origin(ann) is typing.Union else (ann,)
            sub = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
            path = f"{prefix}.{name}" if prefix else name
            out |= fields(sub[0], path) if sub else {path}
        return out

    models = fields(CoreConfig, "")
    for name in SECTIONS:
        models |= fields(SECTION_MODELS[name], name)
    assert models == schema_leaf_keys()



# ------------------------------------------------------------------------------------------
# The typed config (issue 14, point 3): pydantic models are the single source, the JSON
# schemas in workflow/schemas/ are generated from them, and both agree on what they accept.

SCHEMAS = ROOT / "workflow/schemas"


def test_committed_schemas_are_what_the_models_generate():
    """Editing a model without `hapsal config schemas --write`, or a schema by hand, fails."""
    assert stale_schemas(SCHEMAS) == []


def test_generated_schemas_are_stable_sorted_yaml_with_a_header():
    first, second = generate_schemas(), generate_schemas()
    assert first == second
    assert set(first) == {"config.schema.yaml",
                          *(f"sections/{n}.schema.yaml" for n in SECTION_MODELS)}
    for rel, (model, text) in first.items():
        header = HEADER.format(model=model)
        assert text.startswith(header) and "do not edit" in header
        body = yaml.safe_load(text)
        # sorted keys: re-dumping sorted reproduces the file's body byte for byte
        assert text[len(header):] == yaml.safe_dump(body, sort_keys=True, allow_unicode=True,
                                                   default_flow_style=False, width=100), rel
