"""Tests of ``hapsal.io.orientation`` (src/hapsal/io/orientation.py), by behaviour."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hapsal.io.orientation import euler_from_matrix, euler_from_quaternion, orientation_to_euler
from hapsal.io.schema import HapsalInputError

# ------------------------------------------------------------------------------------------
# Orientation formats -> canonical intrinsic x-y-z Euler angles (hapsal.io.orientation).
#
# Rotations are built by hand (matrix products and Hamilton products written out here, no
# scipy), so the expected Euler angles are known exactly.

def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(b):
    c, s = np.cos(b), np.sin(b)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(c_):
    c, s = np.cos(c_), np.sin(c_)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _hamilton(p, q):
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])


def _quat_xyz(a, b, c):
    """(w, x, y, z) of Rx(a) Ry(b) Rz(c): the product of the three axis quaternions."""
    qa = np.array([np.cos(a / 2), np.sin(a / 2), 0, 0])
    qb = np.array([np.cos(b / 2), 0, np.sin(b / 2), 0])
    qc = np.array([np.cos(c / 2), 0, 0, np.sin(c / 2)])
    return _hamilton(_hamilton(qa, qb), qc)


ANGLES = np.array([
    [0.0, 0.0, 0.0],
    [0.3, -0.2, 1.1],
    [-1.2, 0.7, -2.5],
    [np.pi - 1e-3, 0.1, -0.4],   # yaw just below +pi ...
    [-np.pi + 1e-3, 0.1, -0.4],  # ... and just above -pi: 2e-3 rad apart, not 2 pi
    [2.0, -1.4, 3.0],            # pitch near (not at) the +-pi/2 singularity
])


def test_hand_made_quaternions_give_their_euler_angles():
    q_wxyz = np.array([_quat_xyz(*abc) for abc in ANGLES])
    # The quaternion really is Rx Ry Rz: its matrix equals the hand-made product.
    w, x, y, z = q_wxyz[1]
    R_q = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    np.testing.assert_allclose(R_q, _rx(0.3) @ _ry(-0.2) @ _rz(1.1), atol=1e-15)
    np.testing.assert_allclose(euler_from_quaternion(q_wxyz, True), ANGLES, atol=1e-12)
    q_xyzw = q_wxyz[:, [1, 2, 3, 0]]
    np.testing.assert_allclose(euler_from_quaternion(q_xyzw, False), ANGLES, atol=1e-12)
    # Sign ambiguity: q and -q are the same rotation, hence the same angles.
    np.testing.assert_allclose(euler_from_quaternion(-q_wxyz, True), ANGLES, atol=1e-12)
    # Reading w-first data as w-last is a different rotation (the format matters).
    assert not np.allclose(euler_from_quaternion(q_wxyz[1:2], False), ANGLES[1:2])


def test_hand_made_matrices_give_their_euler_angles():
    m = np.array([(_rx(a) @ _ry(b) @ _rz(c)).ravel() for a, b, c in ANGLES])
    np.testing.assert_allclose(euler_from_matrix(m), ANGLES, atol=1e-12)
    # Row-major: the transpose (inverse rotation) is not the same angles.
    assert not np.allclose(euler_from_matrix(m[1:2].reshape(3, 3).T.reshape(1, 9)), ANGLES[1:2])


def test_yaw_wraps_at_pi_and_unwraps_continuously():
    yaw = np.linspace(2.9, 3.4, 51)  # crosses +pi
    q = np.array([_quat_xyz(a, 0.05, -0.1) for a in yaw])
    euler = euler_from_quaternion(q, True)
    assert euler[:, 0].max() <= np.pi and euler[:, 0].min() > -np.pi
    assert euler[-1, 0] == pytest.approx(3.4 - 2 * np.pi, abs=1e-12)  # wrapped
    np.testing.assert_allclose(np.unwrap(euler[:, 0]), yaw, atol=1e-12)
    np.testing.assert_allclose(euler[:, 1:], np.tile([0.05, -0.1], (51, 1)), atol=1e-12)
    # Exactly pi: either end of the interval is the same rotation.
    at_pi = euler_from_quaternion(np.array([_quat_xyz(np.pi, 0, 0)]), True)
    assert abs(at_pi[0, 0]) == pytest.approx(np.pi, abs=1e-12)


def test_nonfinite_rows_give_nan_and_bad_rows_are_errors():
    q = np.array([_quat_xyz(0.1, 0.2, 0.3), [np.nan, 0, 0, 0], _quat_xyz(0.4, 0, 0)])
    euler = euler_from_quaternion(q, True)
    assert np.isnan(euler[1]).all() and np.isfinite(euler[[0, 2]]).all()
    q[2] *= 1.01  # 1% off a unit quaternion: scaled or mis-exported
    with pytest.raises(HapsalInputError, match=r"row 2: quaternion norm 1.01 is not 1"):
        euler_from_quaternion(q, True, "t.csv", ["qw", "qx", "qy", "qz"])
    m = np.tile(np.eye(3).ravel(), (3, 1))
    m[1, 0] = 1.01
    with pytest.raises(HapsalInputError, match=r"row 1: not a rotation matrix"):
        euler_from_matrix(m, "t.csv")
    m[1] = np.diag([1.0, 1.0, -1.0]).ravel()  # orthonormal reflection
    with pytest.raises(HapsalInputError, match=r"det = -1"):
        euler_from_matrix(m, "t.csv")


def test_orientation_to_euler_replaces_columns():
    q = np.array([_quat_xyz(*abc) for abc in ANGLES[:3]])
    df = pd.DataFrame({"time": [0.0, 0.01, 0.02], "ox": q[:, 1], "oy": q[:, 2],
                       "oz": q[:, 3], "ow": q[:, 0]})
    out, used = orientation_to_euler(df, "quaternion_xyzw", ["ox", "oy", "oz", "ow"], "t.csv")
    assert used == ["ox", "oy", "oz", "ow"]
    assert list(out.columns) == ["time", "rot_x", "rot_y", "rot_z"]
    np.testing.assert_allclose(out[["rot_x", "rot_y", "rot_z"]], ANGLES[:3], atol=1e-12)
    with pytest.raises(HapsalInputError, match=r"\['q_w'\] not in the file"):
        orientation_to_euler(df.rename(columns={"ow": "q_w"}).drop(columns="q_w"),
                             "quaternion_wxyz", ["q_w", "ox", "oy", "oz"], "t.csv")
    with pytest.raises(HapsalInputError, match="needs 9 columns"):
        orientation_to_euler(df, "matrix", ["ox", "oy", "oz"], "t.csv")
    with pytest.raises(HapsalInputError, match="unknown format 'euler_zyx'"):
        orientation_to_euler(df, "euler_zyx", None, "t.csv")
    renamed, _ = orientation_to_euler(df.rename(columns={"ox": "yaw", "oy": "p", "oz": "r"}),
                                      "euler_xyz", ["yaw", "p", "r"], "t.csv")
    assert {"rot_x", "rot_y", "rot_z"} <= set(renamed.columns)


# ------------------------------------------------------------------------------------------
# The tolerances on their boundary and every error's whole text (file, field, problem, fix).

FIX = ("Fix: declare the orientation format and its columns in import.yaml or the sidecar "
       "('orientation': {'format': ..., 'columns': [...]}, docs/data_formats.md).")


def _error(fn, *args) -> str:
    with pytest.raises(HapsalInputError) as err:
        fn(*args)
    return str(err.value)


def test_a_quaternion_off_norm_names_the_file_columns_row_and_fix():
    # row 0 is NaN (left to the gap policy), so the first bad row is 2 of the file
    q = np.array([[np.nan, 0, 0, 0], [1.0, 0, 0, 0], [0.0, 0.0, 0.0, 0.998]])
    assert _error(euler_from_quaternion, q, True, "t.csv", ["qw", "qx", "qy", "qz"]) == (
        "t.csv: orientation columns ['qw', 'qx', 'qy', 'qz']: row 2: quaternion norm 0.998 is "
        "not 1 (tolerance 0.001). Fix: export unit quaternions, or check the declared format "
        "(w first or last) and column order in import.yaml.")
    # 0.9995 is within the tolerance: normalised, the 180-deg turn about z it stands for
    q[2, 3] = 0.9995
    np.testing.assert_allclose(euler_from_quaternion(q, True)[2], [0.0, 0.0, np.pi],
                               atol=1e-12)


def test_the_matrix_tolerance_is_inclusive_and_an_error_names_the_row():
    m = np.tile(np.eye(3).ravel(), (3, 1))
    m[0] = np.nan  # a NaN row is skipped, not counted as row 0 of the finite ones
    m[2, 1] = 1e-3  # R^T R - I has 1e-3 off the diagonal: exactly the tolerance
    assert np.isfinite(euler_from_matrix(m)[2]).all()
    m[2, 1] = 1.5e-3
    assert _error(euler_from_matrix, m, "t.csv", [f"R{i}" for i in range(9)]) == (
        "t.csv: orientation columns ['R0', 'R1', 'R2', 'R3', 'R4', 'R5', 'R6', 'R7', 'R8']: "
        "row 2: not a rotation matrix (max|R^T R - I| = 0.0015, det = 1; tolerance 0.001). "
        "Fix: export the 9 entries of the object-to-world rotation row by row (R_11 R_12 R_13 "
        "R_21 ... R_33), or fix the column order in import.yaml.")


def test_rows_without_a_finite_entry_all_give_nan():
    np.testing.assert_array_equal(euler_from_matrix(np.full((2, 9), np.nan)),
                                  np.full((2, 3), np.nan))
    np.testing.assert_array_equal(euler_from_quaternion(np.full((2, 4), np.inf), False),
                                  np.full((2, 3), np.nan))


def _quat_frame() -> pd.DataFrame:
    q = np.array([_quat_xyz(*abc) for abc in ANGLES[:3]])
    return pd.DataFrame({"time": [0.0, 0.01, 0.02], "q_w": q[:, 0], "q_x": q[:, 1],
                         "q_y": q[:, 2], "q_z": q[:, 3], "E_Fx": [1.0, 2.0, 3.0]})


def test_default_columns_are_the_formats_own_and_the_angles_come_last():
    df = _quat_frame()
    out, used = orientation_to_euler(df, "quaternion_wxyz", None, "t.csv")
    assert used == ["q_w", "q_x", "q_y", "q_z"]
    assert list(out.columns) == ["time", "E_Fx", "rot_x", "rot_y", "rot_z"]
    np.testing.assert_allclose(out[["rot_x", "rot_y", "rot_z"]], ANGLES[:3], atol=1e-12)
    assert out["E_Fx"].tolist() == [1.0, 2.0, 3.0] and "q_w" in df.columns  # input kept
    # scalar last: its default names are taken in x, y, z, w order, the same rotation
    out, used = orientation_to_euler(df, "quaternion_xyzw", [], "t.csv")
    assert used == ["q_x", "q_y", "q_z", "q_w"]
    np.testing.assert_allclose(out[["rot_x", "rot_y", "rot_z"]], ANGLES[:3], atol=1e-12)


def test_a_matrix_export_becomes_the_three_angles():
    names = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    m = np.array([(_rx(a) @ _ry(b) @ _rz(c)).ravel() for a, b, c in ANGLES[:3]])
    df = pd.DataFrame(m, columns=names).assign(time=[0.0, 0.01, 0.02])
    out, used = orientation_to_euler(df, "matrix", None, "t.csv")
    assert used == names and list(out.columns) == ["time", "rot_x", "rot_y", "rot_z"]
    np.testing.assert_allclose(out[["rot_x", "rot_y", "rot_z"]], ANGLES[:3], atol=1e-12)
    m[1, 0] = 2.0
    assert _error(orientation_to_euler, pd.DataFrame(m, columns=names), "matrix", None,
                  "t.csv").startswith(f"t.csv: orientation columns {names}: row 1: not a "
                                      "rotation matrix")


def test_euler_angles_without_columns_are_left_to_the_column_map():
    df = pd.DataFrame({"time": [0.0], "yaw": [0.5]})
    out, used = orientation_to_euler(df, "euler_xyz", None, "t.csv")
    assert out is df and used == []
    # declared columns are renamed, in the format's order; a canonical name may map to itself
    df = pd.DataFrame({"rot_x": [0.1], "p": [0.2], "r": [0.3], "time": [0.0]})
    out, used = orientation_to_euler(df, "euler_xyz", ["rot_x", "p", "r"], "t.csv")
    assert used == ["rot_x", "p", "r"]
    assert out.to_dict("list") == {"rot_x": [0.1], "rot_y": [0.2], "rot_z": [0.3],
                                   "time": [0.0]}
    # ... but a canonical column that is not mapped clashes with the mapped one
    assert _error(orientation_to_euler, df.assign(rot_y=0.0), "euler_xyz", ["rot_x", "p", "r"],
                  "t.csv") == (
        f"t.csv: orientation.columns: canonical column(s) ['rot_y'] exist and are also "
        f"mapped. {FIX}")


def test_orientation_column_errors_name_the_format_and_the_files_columns():
    df = _quat_frame()
    assert _error(orientation_to_euler, df, "matrix", ["q_w", "q_x", "q_y"], "t.csv") == (
        "t.csv: orientation.columns: format matrix needs 9 columns, got 3 ['q_w', 'q_x', "
        f"'q_y']. {FIX}")
    assert _error(orientation_to_euler, df, "quaternion_xyzw", ["q_x", "q_y", "q_z", "qw"],
                  "t.csv") == (
        "t.csv: orientation.columns: quaternion_xyzw column(s) ['qw'] not in the file (file "
        f"has: time, q_w, q_x, q_y, q_z, E_Fx). {FIX}")
    assert _error(orientation_to_euler, df, "euler_zyx", None, "t.csv") == (
        "t.csv: orientation.format: unknown format 'euler_zyx'. Fix: use one of ['euler_xyz', "
        "'matrix', 'quaternion_wxyz', 'quaternion_xyzw'].")
    assert _error(orientation_to_euler, df.assign(rot_z=0.0), "quaternion_wxyz", None,
                  "t.csv") == (
        "t.csv: orientation: file has both quaternion_wxyz columns ['q_w', 'q_x', 'q_y', "
        "'q_z'] and ['rot_z']. Fix: drop one of them from the export, or declare the format "
        "you want used.")
    text = df.astype(object)
    text.loc[1, "q_y"] = "n/a"
    assert _error(orientation_to_euler, text, "quaternion_wxyz", None, "t.csv").startswith(
        "t.csv: column q_y: row 1: non-numeric value 'n/a'.")


def test_a_missing_column_error_lists_the_files_first_40_columns():
    df = pd.DataFrame({f"c{i}": [0.0] for i in range(45)})
    shown = ", ".join(f"c{i}" for i in range(40))
    assert _error(orientation_to_euler, df, "quaternion_wxyz", None, "t.csv") == (
        "t.csv: orientation.columns: quaternion_wxyz column(s) ['q_w', 'q_x', 'q_y', 'q_z'] "
        f"not in the file (file has: {shown}). {FIX}")


def test_a_bad_quaternion_row_names_the_file_and_the_declared_columns():
    df = _quat_frame()
    df.loc[1, ["q_w", "q_x", "q_y", "q_z"]] = [0.5, 0.5, 0.5, 0.0]  # norm 0.866
    assert _error(orientation_to_euler, df, "quaternion_wxyz", None, "t.csv") == (
        "t.csv: orientation columns ['q_w', 'q_x', 'q_y', 'q_z']: row 1: quaternion norm "
        "0.866025 is not 1 (tolerance 0.001). Fix: export unit quaternions, or check the "
        "declared format (w first or last) and column order in import.yaml.")
