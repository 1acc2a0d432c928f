"""Atomic, byte-deterministic writers for Parquet, JSON and CSV outputs.

Every writer writes to a hidden temporary file in the target's directory, fsyncs it and
then ``os.replace``-s it onto the target, so a crash (or an exception mid-write) never
leaves a partial target file; the temporary file is removed on failure. Same input ->
same bytes (project rule: deterministic outputs).
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = [
    "PARQUET_COMPRESSION",
    "PARQUET_COMPRESSION_LEVEL",
    "atomic_write",
    "json_dumps",
    "write_csv",
    "write_json",
    "write_parquet",
]

PARQUET_COMPRESSION = "zstd"
PARQUET_COMPRESSION_LEVEL = 3
#: Schema-metadata key under which the caller's ``metadata`` dict is stored (JSON).
PARQUET_METADATA_KEY = b"hapsal"


def atomic_write(path: str | os.PathLike, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp_path)`` then atomically move ``tmp_path`` onto ``path``.

    The temporary file lives in the same directory (``os.replace`` is only atomic within
    one file system). On any exception the temporary file is deleted and the exception
    re-raised; an existing target is left untouched.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        # mkstemp creates 0600; give outputs ordinary read permissions.
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target


def _json_default(obj: Any) -> Any:
    """Map numpy/pathlib scalars and arrays onto plain JSON types."""
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return obj.as_posix()
    raise TypeError(f"object of type {type(obj).__name__} is not JSON serialisable")


def json_dumps(obj: Any) -> str:
    """Canonical JSON text: sorted keys, indent 2, floats by ``repr``, trailing newline.

    NaN/inf are rejected (``allow_nan=False``) because they are not valid JSON.
    """
    text = json.dumps(
        obj, sort_keys=True, indent=2, ensure_ascii=False, allow_nan=False, default=_json_default
    )
    return text + "\n"


def write_json(obj: Any, path: str | os.PathLike) -> Path:
    """Atomically write ``obj`` as canonical JSON (see :func:`json_dumps`), UTF-8."""
    # Serialise first so an unserialisable object fails before any file is touched.
    data = json_dumps(obj).encode("utf-8")
    return atomic_write(path, lambda tmp: tmp.write_bytes(data))


def write_parquet(
    df: pd.DataFrame, path: str | os.PathLike, metadata: Mapping[str, Any] | None = None
) -> Path:
    """Atomically write ``df`` as Parquet with fixed settings (no index, zstd level 3).

    ``metadata`` (JSON-serialisable) is stored in the schema metadata under key
    ``"hapsal"`` as canonical JSON; read it back with
    ``json.loads(pq.read_schema(path).metadata[b"hapsal"])``. Parquet written by pyarrow
    carries no timestamps, so identical frames give identical bytes.
    """
    table = pa.Table.from_pandas(df, preserve_index=False)
    if metadata is not None:
        extra = {PARQUET_METADATA_KEY: json_dumps(dict(metadata)).encode("utf-8")}
        table = table.replace_schema_metadata({**(table.schema.metadata or {}), **extra})

    def _write(tmp: Path) -> None:
        pq.write_table(
            table,
            tmp,
            compression=PARQUET_COMPRESSION,
            compression_level=PARQUET_COMPRESSION_LEVEL,
        )

    return atomic_write(path, _write)


def write_csv(df: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Atomically write ``df`` as UTF-8 CSV without index, ``\\n`` line endings.

    Floats are written by pandas' shortest round-trip ``repr`` formatting.
    """

    def _write(tmp: Path) -> None:
        df.to_csv(tmp, index=False, lineterminator="\n", encoding="utf-8")

    return atomic_write(path, _write)
