"""Twin sensitivity analysis (issue 13, beyond the paper): M variants of the pHHI twin.

Every number of the default run comes from the digital twin, so the question is which of
Chapter 2's conclusions depend on how the twin was built. The config section
``twin_sensitivity`` lists twin parameters (dotted keys of ``twin_hhi``) with a [lo, hi]
range each (and its source); this module draws M variants from those ranges and builds
each variant's ``twin_hhi`` section. The analysis of one variant and the summary across
variants are in :mod:`hapsal.cli.twin_sensitivity` and :mod:`hapsal.classification.robustness`.

How a variant value ``v`` sets the parameter it names (:func:`set_parameter`):

* a number (e.g. ``agents.subject.follow_stiffness_factor`` or ``dyad.subject.speed_factor.sd``)
  is replaced by ``v``;
* a per-dyad truncated normal ``{mean, sd, min, max}`` (e.g.
  ``dyad.subject.yield_time_s``) gets ``mean = v`` and its ``min``/``max`` shifted by
  ``v - mean``: the distribution moves as a whole, its sd and width are kept. With the
  dyad seeds unchanged every dyad's drawn value moves by the same amount (apart from the
  clipping, which moves with the bounds);
* a per-dyad range ``[lo, hi]`` gets its centre set to ``v`` and keeps its width.

Designs (``method``), both seeded (same seed, M and ranges -> the same table):

* ``lhs``: M points of a scrambled Latin hypercube (``scipy.stats.qmc.LatinHypercube``):
  each parameter's range is cut into M equal strata and every stratum holds one variant.
* ``sobol``: the Saltelli design for first-order Sobol indices (Saltelli et al. 2010,
  Comput. Phys. Commun. 181:259): matrices A and B of n scrambled Sobol points each
  (one ``qmc.Sobol`` sequence of dimension 2d, as ``scipy.stats.sobol_indices`` draws
  them) and the d matrices AB_i (A with column i from B), n(d + 2) variants in all. n is
  the largest power of two with n(d + 2) <= M (scipy's estimator needs a power of two), so
  fewer than M variants may run; :func:`design_size` gives the count.

Pure numpy/scipy: ``scipy.stats.qmc`` is imported inside the drawing functions so that the
workflow can import this module at DAG-parse time cheaply (for :func:`design_size`).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import pandas as pd

METHODS = ("lhs", "sobol")

#: Smallest Saltelli base n for which first-order Sobol indices are reported; below it the
#: estimator's variance over n points is meaningless (Saltelli et al. use hundreds).
SOBOL_MIN_BASE = 4


def _where(section: str = "twin_sensitivity") -> str:
    return f"config/sections/{section}.yaml"


def coerce_section(section: Mapping) -> dict:
    """The section with numbers given as strings turned into numbers (pure).

    Snakemake parses a nested ``--config 'twin_sensitivity={m: 100}'`` with YAML's base
    loader, which keeps every scalar a string; ``m`` and ``seed`` become ints and the range
    ends floats where the string is one. Anything else is left for the schema to reject.
    """
    out = copy.deepcopy(dict(section))
    for key in ("m", "seed"):
        v = out.get(key)
        if isinstance(v, str) and v.strip().lstrip("+-").isdigit():
            out[key] = int(v)
    params = out.get("parameters")
    if isinstance(params, dict):
        for k, rng in params.items():
            if isinstance(rng, list):
                params[k] = [_number(x) for x in rng]
    return out


def _number(x: Any) -> Any:
    if isinstance(x, str):
        try:
            return float(x)
        except ValueError:
            return x
    return x


def parameter_ranges(parameters: Mapping[str, Sequence[float]]) -> list[tuple[str, float, float]]:
    """``(dotted key, lo, hi)`` of every parameter, in config order; checks lo < hi."""
    if not parameters:
        raise ValueError(f"{_where()}: twin_sensitivity.parameters is empty. Fix: list at least "
                         "one twin_hhi key with its [lo, hi] range.")
    out = []
    for key, rng in parameters.items():
        try:
            lo, hi = (float(x) for x in rng)
        except (TypeError, ValueError):
            raise ValueError(f"{_where()}: twin_sensitivity.parameters.{key}: {rng!r} is not a "
                             "[lo, hi] pair of numbers. Fix: give two numbers.") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"{_where()}: twin_sensitivity.parameters.{key}: [{lo}, {hi}] "
                             "needs finite lo < hi. Fix: correct the range.")
        out.append((str(key), lo, hi))
    return out


def sobol_base(m: int, d: int) -> int:
    """Saltelli base n: the largest power of two with n(d + 2) <= m (0 if none)."""
    k = int(m) // (int(d) + 2)
    return 1 << (k.bit_length() - 1) if k >= 1 else 0


def design_size(m: int, d: int, method: str) -> int:
    """Number of variants the design of ``method`` runs for ``m`` and ``d`` parameters."""
    if method == "lhs":
        return int(m)
    if method == "sobol":
        n = sobol_base(m, d)
        if n < 1:
            raise ValueError(f"{_where()}: twin_sensitivity.m = {m}: method sobol with {d} "
                             f"parameters needs m >= d + 2 = {d + 2}. Fix: raise m or use "
                             "method lhs.")
        return n * (d + 2)
    raise ValueError(f"{_where()}: twin_sensitivity.method = {method!r}: unknown. Fix: use one "
                     f"of {', '.join(METHODS)}.")


def variant_ids(n: int) -> list[str]:
    """Zero-padded ids ``001`` ... of ``n`` variants (at least three digits)."""
    width = max(3, len(str(int(n))))
    return [f"{i + 1:0{width}d}" for i in range(int(n))]


def draw_variants(parameters: Mapping[str, Sequence[float]], m: int, seed: int,
                  method: str = "lhs") -> pd.DataFrame:
    """The variant table: ``variant`` (id), ``block``, ``base`` and one column per parameter.

    ``block`` is ``lhs`` for a Latin-hypercube design; for ``sobol`` it is ``A``, ``B`` or
    ``AB:<parameter>`` and ``base`` is the row of A/B the variant belongs to (0 .. n-1);
    for ``lhs`` ``base`` is the row index. Values are in the parameters' own units, inside
    [lo, hi]. Deterministic in (``parameters``, ``m``, ``seed``, ``method``).
    """
    import numpy as np
    from scipy.stats import qmc

    ranges = parameter_ranges(parameters)
    names = [k for k, _, _ in ranges]
    lo = np.array([r[1] for r in ranges])
    hi = np.array([r[2] for r in ranges])
    d = len(ranges)
    size = design_size(m, d, method)
    if method == "lhs":
        if size < 1:
            raise ValueError(f"{_where()}: twin_sensitivity.m = {m}: need at least one "
                             "variant. Fix: set m >= 1.")
        unit = qmc.LatinHypercube(d, rng=np.random.default_rng(int(seed))).random(size)
        blocks, base = ["lhs"] * size, list(range(size))
    else:
        n = size // (d + 2)
        ab = qmc.Sobol(2 * d, rng=np.random.default_rng(int(seed))).random(n)
        a, b = ab[:, :d], ab[:, d:]
        parts, blocks = [a, b], ["A"] * n + ["B"] * n
        for i, name in enumerate(names):
            abi = a.copy()
            abi[:, i] = b[:, i]
            parts.append(abi)
            blocks += [f"AB:{name}"] * n
        unit = np.vstack(parts)
        base = list(range(n)) * (d + 2)
    values = lo + unit * (hi - lo)
    table = pd.DataFrame(values, columns=names)
    table.insert(0, "base", base)
    table.insert(0, "block", blocks)
    table.insert(0, "variant", variant_ids(size))
    return table


def set_parameter(cfg: dict, dotted: str, value: float) -> None:
    """Set the twin parameter ``dotted`` of ``cfg`` (in place) from a variant value.

    A number is replaced; a ``{mean, sd, min, max}`` truncated normal is moved as a whole
    (mean = value, bounds shifted alike); a ``[lo, hi]`` range is re-centred on the value
    with its width kept (module docstring). Anything else is an error naming the key.
    """
    keys = dotted.split(".")
    node: Any = cfg
    for i, k in enumerate(keys[:-1]):
        if not isinstance(node, dict) or k not in node:
            raise ValueError(_missing(dotted, ".".join(keys[: i + 1])))
        node = node[k]
    last = keys[-1]
    if not isinstance(node, dict) or last not in node:
        raise ValueError(_missing(dotted, dotted))
    old = node[last]
    v = float(value)
    if isinstance(old, bool):
        raise ValueError(_kind(dotted, old))
    if isinstance(old, (int, float)):
        node[last] = v
    elif isinstance(old, dict) and {"mean", "min", "max"} <= set(old):
        shift = v - float(old["mean"])
        node[last] = {**old, "mean": v, "min": float(old["min"]) + shift,
                      "max": float(old["max"]) + shift}
    elif (isinstance(old, list) and len(old) == 2
          and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in old)):
        half = 0.5 * (float(old[1]) - float(old[0]))
        node[last] = [v - half, v + half]
    else:
        raise ValueError(_kind(dotted, old))


def _missing(dotted: str, upto: str) -> str:
    return (f"{_where()}: twin_sensitivity.parameters.{dotted}: twin_hhi has no key '{upto}'. "
            "Fix: use a dotted key of config/sections/twin_hhi.yaml.")


def _kind(dotted: str, old: Any) -> str:
    return (f"{_where()}: twin_sensitivity.parameters.{dotted}: twin_hhi.{dotted} is "
            f"{type(old).__name__} {old!r}, not a number, a {{mean, sd, min, max}} "
            "distribution or a [lo, hi] range. Fix: name one of those.")


def variant_config(twin_cfg: Mapping, values: Mapping[str, float]) -> dict:
    """A deep copy of the ``twin_hhi`` section with every ``values`` key set (pure).

    Derived on the section's mapping (a rule's JSON, or a typed section's ``as_dict()``),
    since the result is written out (the variant's twin_hhi.json) and passed on as a rule's
    ``--params-json``; the twin types it where it simulates (:func:`hapsal.config_models.typed`)."""
    out = copy.deepcopy(dict(twin_cfg))
    for dotted, v in values.items():
        set_parameter(out, dotted, v)
    return out


def check_parameters(twin_cfg: Mapping, parameters: Mapping[str, Sequence[float]],
                     validate: Callable[[dict], Any]) -> None:
    """Every parameter names a settable twin key and each end of its range gives a valid
    ``twin_hhi`` section (that key at lo, then at hi, the others as configured), so a bad
    range fails when the design is made, not in a variant job; raises the one-line error
    naming the key and the range.

    ``validate`` checks one derived section and raises a ``ValueError`` (the caller's
    boundary: ``hapsal twin-sensitivity-design`` passes
    ``hapsal.config.validate_section("twin_hhi", ...)``), so the twin package itself never
    runs the schema; ``twin_cfg`` is the already validated section."""
    ranges = parameter_ranges(parameters)
    variant_config(twin_cfg, {k: lo for k, lo, _ in ranges})
    for key, lo, hi in ranges:
        for end, v in (("low", lo), ("high", hi)):
            derived = variant_config(twin_cfg, {key: v})
            try:
                validate(derived)
            except ValueError as err:
                detail = str(err).removeprefix("variant: ").split(". Fix:")[0]
                raise ValueError(
                    f"{_where()}: twin_sensitivity.parameters.{key}: range [{lo:g}, {hi:g}] "
                    f"at its {end} end {v:g} gives an invalid twin_hhi ({detail}). Fix: keep "
                    "the range inside what workflow/schemas/sections/twin_hhi.schema.yaml "
                    "allows.") from None


def variant_values(design: pd.DataFrame, variant: str,
                   parameters: Sequence[str]) -> dict[str, float]:
    """The parameter values of one variant (row ``variant`` of the design table)."""
    row = design[design["variant"].astype(str) == str(variant)]
    if len(row) != 1:
        raise ValueError(f"variant {variant!r}: {len(row)} rows in the design table. Fix: "
                         "rebuild results/sensitivity/design.csv (twin_sensitivity_design).")
    missing = [p for p in parameters if p not in row.columns]
    if missing:
        raise ValueError(f"design table lacks parameter column(s) {missing}. Fix: rebuild it.")
    return {p: float(row[p].iloc[0]) for p in parameters}
