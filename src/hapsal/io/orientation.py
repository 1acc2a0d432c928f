"""Object orientation formats -> the canonical ``rot_x rot_y rot_z`` columns.

The canonical orientation (docs/data_formats.md) is the object-to-world rotation
``R = Rx(rot_x) Ry(rot_y) Rz(rot_z)`` as intrinsic x-y-z Euler angles in rad (``rot_x``
is the yaw about the vertical object x-axis, Sec. 2.1.1). Recordings may instead give the
same rotation as

* ``euler_xyz``: the three angles (canonical; units through ``io.units``),
* ``quaternion_wxyz`` / ``quaternion_xyzw``: a unit quaternion, scalar first or last
  (motion capture, robot kinematics); ``q`` and ``-q`` are the same rotation,
* ``matrix``: the 9 entries of ``R`` row by row (``R_11 R_12 R_13 R_21 ... R_33``).

Conversion uses :class:`scipy.spatial.transform.Rotation`; angles come out wrapped to
(-pi, pi] for ``rot_x`` and ``rot_z`` and [-pi/2, pi/2] for ``rot_y`` (the segmentation
unwraps the yaw before differentiating it).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import pandas as pd

from hapsal.io.schema import input_error

__all__ = [
    "DEFAULT_COLUMNS",
    "MATRIX_TOLERANCE",
    "ORIENTATION_FORMATS",
    "QUATERNION_NORM_TOLERANCE",
    "euler_from_matrix",
    "euler_from_quaternion",
    "orientation_to_euler",
]

EULER_COLUMNS: tuple[str, str, str] = ("rot_x", "rot_y", "rot_z")

#: Number of recorded columns of each accepted orientation format.
ORIENTATION_FORMATS: dict[str, int] = {
    "euler_xyz": 3,
    "quaternion_wxyz": 4,
    "quaternion_xyzw": 4,
    "matrix": 9,
}

#: Recorded column names assumed when the spec/sidecar gives no ``columns``.
DEFAULT_COLUMNS: dict[str, tuple[str, ...]] = {
    "euler_xyz": EULER_COLUMNS,
    "quaternion_wxyz": ("q_w", "q_x", "q_y", "q_z"),
    "quaternion_xyzw": ("q_x", "q_y", "q_z", "q_w"),
    "matrix": tuple(f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),
}

#: Allowed | |q| - 1 | of a recorded quaternion (exports round to 4-6 decimals; a
#: scaled or integer-coded quaternion is far off). Within it, q is normalised.
QUATERNION_NORM_TOLERANCE = 1e-3
#: Allowed max |R^T R - I| of a recorded matrix row (exports round to 4-6 decimals).
MATRIX_TOLERANCE = 1e-3

_FIX = "declare the orientation format and its columns in import.yaml or the sidecar " \
       "('orientation': {'format': ..., 'columns': [...]}, docs/data_formats.md)"


def _finite_rows(values: np.ndarray) -> np.ndarray:
    return np.isfinite(values).all(axis=1)


def euler_from_quaternion(
    q: np.ndarray, scalar_first: bool, path: str | os.PathLike | None = None,
    columns: Sequence[str] = (),
) -> np.ndarray:
    """(n, 4) quaternions -> (n, 3) intrinsic x-y-z Euler angles (rad).

    Rows with a non-finite entry give NaN (left to ``io.gap_policy``); a row whose norm is
    off by more than :data:`QUATERNION_NORM_TOLERANCE` is an error naming the row.
    """
    from scipy.spatial.transform import Rotation

    q = np.asarray(q, dtype=np.float64)
    out = np.full((len(q), 3), np.nan)
    ok = _finite_rows(q)
    norm = np.linalg.norm(q[ok], axis=1)
    bad = np.abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE
    if bad.any():
        row = int(np.flatnonzero(ok)[np.argmax(bad)])
        raise input_error(
            path, f"orientation columns {list(columns)}: row {row}",
            f"quaternion norm {float(norm[np.argmax(bad)]):.6g} is not 1 "
            f"(tolerance {QUATERNION_NORM_TOLERANCE:g})",
            "export unit quaternions, or check the declared format (w first or last) and "
            "column order in import.yaml",
        )
    if ok.any():
        rot = Rotation.from_quat(q[ok] / norm[:, None], scalar_first=scalar_first)
        out[ok] = rot.as_euler("XYZ")
    return out


def euler_from_matrix(
    m: np.ndarray, path: str | os.PathLike | None = None, columns: Sequence[str] = ()
) -> np.ndarray:
    """(n, 9) row-major rotation matrices -> (n, 3) intrinsic x-y-z Euler angles (rad).

    Rows with a non-finite entry give NaN; a row that is not a proper rotation (max
    ``|R^T R - I|`` above :data:`MATRIX_TOLERANCE`, or det < 0) is an error naming the row.
    """
    from scipy.spatial.transform import Rotation

    m = np.asarray(m, dtype=np.float64)
    out = np.full((len(m), 3), np.nan)
    ok = _finite_rows(m)
    R = m[ok].reshape(-1, 3, 3)
    ortho = np.abs(np.einsum("nki,nkj->nij", R, R) - np.eye(3)).max(axis=(1, 2), initial=0.0)
    det = np.linalg.det(R)
    bad = (ortho > MATRIX_TOLERANCE) | (det < 0)
    if bad.any():
        k = int(np.argmax(bad))
        row = int(np.flatnonzero(ok)[k])
        raise input_error(
            path, f"orientation columns {list(columns)}: row {row}",
            f"not a rotation matrix (max|R^T R - I| = {float(ortho[k]):.3g}, "
            f"det = {float(det[k]):.6g}; tolerance {MATRIX_TOLERANCE:g})",
            "export the 9 entries of the object-to-world rotation row by row "
            "(R_11 R_12 R_13 R_21 ... R_33), or fix the column order in import.yaml",
        )
    if ok.any():
        out[ok] = Rotation.from_matrix(R).as_euler("XYZ")
    return out


def orientation_to_euler(
    df: pd.DataFrame, fmt: str, columns: Sequence[str] | None,
    path: str | os.PathLike | None = None,
) -> tuple[pd.DataFrame, list[str]]:
    """Replace the recorded orientation columns by the canonical ``rot_x rot_y rot_z``.

    ``fmt`` is one of :data:`ORIENTATION_FORMATS`; ``columns`` the recorded column names in
    the format's order (default :data:`DEFAULT_COLUMNS`). For ``euler_xyz`` the columns are
    only renamed (units are converted later, like any column). Returns the new frame and
    the recorded columns consumed. Missing columns are an error naming them.
    """
    if fmt not in ORIENTATION_FORMATS:
        raise input_error(path, "orientation.format", f"unknown format {fmt!r}",
                          f"use one of {sorted(ORIENTATION_FORMATS)}")
    if fmt == "euler_xyz" and not columns:
        return df, []  # canonical angles, mapped by io.column_map like any column
    cols = list(columns) if columns else list(DEFAULT_COLUMNS[fmt])
    if len(cols) != ORIENTATION_FORMATS[fmt]:
        raise input_error(
            path, "orientation.columns",
            f"format {fmt} needs {ORIENTATION_FORMATS[fmt]} columns, got {len(cols)} {cols}",
            _FIX,
        )
    missing = [c for c in cols if c not in df.columns]
    if missing:
        present = ", ".join(map(str, df.columns[:40]))
        raise input_error(path, "orientation.columns",
                          f"{fmt} column(s) {missing} not in the file (file has: {present})",
                          _FIX)
    if fmt == "euler_xyz":
        clash = [c for c in EULER_COLUMNS if c in df.columns and c not in cols]
        if clash:
            raise input_error(path, "orientation.columns",
                              f"canonical column(s) {clash} exist and are also mapped", _FIX)
        return df.rename(columns=dict(zip(cols, EULER_COLUMNS, strict=True))), cols
    from hapsal.io.validate import coerce_float64

    values = coerce_float64(df[cols], path).to_numpy()
    if fmt == "matrix":
        euler = euler_from_matrix(values, path, cols)
    else:
        euler = euler_from_quaternion(values, fmt == "quaternion_wxyz", path, cols)
    clash = [c for c in EULER_COLUMNS if c in df.columns]
    if clash:
        raise input_error(
            path, "orientation", f"file has both {fmt} columns {cols} and {clash}",
            "drop one of them from the export, or declare the format you want used",
        )
    out = df.drop(columns=cols)
    for k, c in enumerate(EULER_COLUMNS):
        out[c] = euler[:, k]
    return out, cols
