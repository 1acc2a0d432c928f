"""Rigid body and table contact of the pHHI twin (Section 2.1.1): geometry of the carried
object, and the compiled pieces of one physics step (rotation matrix, table contact at the
four bottom corners, Euler's equations, semi-implicit Euler with a unit quaternion).

The compiled functions transcribe the reference loop (tests/twin_hhi_reference.py)
operation by operation, in the same order, so that they round the same way (no fastmath: no
re-association or fused multiply-add).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from hapsal.twin.rigid_body import box_inertia, point_inertia

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi

# Body state X: position, velocity (world), unit quaternion (object -> world), body-frame
# angular velocity.
X_P, X_V, X_Q, X_W = 0, 3, 6, 10
N_X = 13
# Body constants C (:func:`body_constants`).
(C_M, C_G0, C_IXX, C_IYY, C_IZZ, C_HX, C_HY, C_HZ, C_KC, C_CC, C_CT, C_MU, C_XT, C_LIFT,
 C_VQ2, C_WQ2, C_AQ, C_NGX, C_NGY, C_NGZ, C_SETTLE_END) = range(21)
N_C = 21


def geometry(cfg: TwinHhi) -> dict:
    """Masses, inertia and attachment points of the Section 2.1.1 object."""
    obj = cfg.object
    m_body = float(obj.body_mass_kg)
    m_handle = float(obj.handle_mass_kg)
    m_sensor = float(obj.sensor_mass_kg)
    frac = float(obj.sensor_outboard_fraction)
    size = tuple(float(v) for v in obj.size_m)
    m_tool = m_handle + frac * m_sensor  # carried by the hand side of each gauge
    m_in = (1.0 - frac) * m_sensor
    mass = m_body + 2.0 * (m_handle + m_sensor)
    geo: dict = {"mass": mass, "m_tool": m_tool, "size": size, "g": float(cfg.gravity_m_s2)}
    inertia = box_inertia(m_body, *size)
    geo["grip"], geo["handle"], geo["sensor_pos"], geo["sensor_rot"] = {}, {}, {}, {}
    for k in "ES":
        sensor = getattr(cfg.sensors, k)
        geo["grip"][k] = tuple(float(v) for v in getattr(obj.grip_m, k))
        geo["handle"][k] = tuple(float(v) for v in getattr(obj.handle_com_m, k))
        geo["sensor_pos"][k] = tuple(float(v) for v in sensor.position_m)
        rot = np.asarray(sensor.rotation_sensor_to_object, dtype=float)
        # the schema gives a 3x3 matrix; that it is a proper rotation it cannot state
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) \
                or not np.isclose(np.linalg.det(rot), 1.0, atol=1e-6):
            raise ValueError(f"twin_hhi config: 'sensors.{k}.rotation_sensor_to_object' is not "
                             "a proper rotation. Fix: give an orthonormal 3x3 matrix with "
                             "determinant +1.")
        geo["sensor_rot"][k] = rot
        inertia = inertia + point_inertia(m_tool, geo["handle"][k])
        inertia = inertia + point_inertia(m_in, geo["sensor_pos"][k])
    geo["I"] = (float(inertia[0, 0]), float(inertia[1, 1]), float(inertia[2, 2]))
    geo["Ixx"] = geo["I"][0]
    task = cfg.task
    d_red, d_black = float(task.d_red_m), float(task.d_black_m)
    u_red = np.asarray(task.red_direction_world, dtype=float)
    u_black = np.asarray(task.black_direction_world, dtype=float)
    red = d_red * u_red / np.linalg.norm(u_red)
    black = red + d_black * u_black / np.linalg.norm(u_black)
    geo["targets"] = {"red": (float(red[1]), float(red[2])),
                      "black": (float(black[1]), float(black[2]))}
    geo["beeps"] = tuple(float(b) for b in cfg.beeps_s)
    if geo["beeps"][1] <= geo["beeps"][0]:  # cross-field; the schema gives two times >= 0
        raise ValueError(f"twin_hhi config: 'beeps_s' = {list(geo['beeps'])}: the start beep "
                         "is not after the grasp beep. Fix: give [grasp, start] with start > "
                         "grasp.")
    return geo


def body_constants(cfg: TwinHhi, geo: dict, n_g: tuple, vq2: float, wq2: float,
                   dt: float) -> np.ndarray:
    """Constants of the physics step as one float array (indices ``C_*``): mass, gravity,
    inertia, half sizes, table contact (resting COM exactly at the world origin), the
    lift/quiet thresholds the agents perceive and the unit grip-to-grip axis ``n_g``."""
    m = geo["mass"]
    g0 = geo["g"]
    hx, hy, hz = (0.5 * v for v in geo["size"])
    table = cfg.table
    k_c = float(table.stiffness_n_per_m)
    c = np.zeros(N_C)
    c[[C_M, C_G0, C_IXX, C_IYY, C_IZZ]] = (m, g0) + tuple(geo["I"])
    c[[C_HX, C_HY, C_HZ]] = hx, hy, hz
    c[C_KC] = k_c
    c[C_CC] = float(table.damping_ns_per_m)
    c[C_CT] = float(table.tangential_damping_ns_per_m)
    c[C_MU] = float(table.friction_coefficient)
    c[C_XT] = -hx + m * g0 / (4.0 * k_c)
    c[C_LIFT] = 0.5 * float(cfg.task.lift_height_m)
    c[C_VQ2], c[C_WQ2] = vq2, wq2
    c[C_AQ] = dt / float(cfg.agents.quiet_filter_s)
    c[[C_NGX, C_NGY, C_NGZ]] = n_g
    c[C_SETTLE_END] = float(cfg.settle_after_end_s)
    return c


@njit(cache=True)
def rotation(X: np.ndarray, R: np.ndarray) -> None:
    """R (row-major 3x3, object -> world) of the unit quaternion X[X_Q:X_Q + 4]."""
    qw, qx, qy, qz = X[6], X[7], X[8], X[9]
    R[0] = 1 - 2 * (qy * qy + qz * qz)
    R[1] = 2 * (qx * qy - qw * qz)
    R[2] = 2 * (qx * qz + qw * qy)
    R[3] = 2 * (qx * qy + qw * qz)
    R[4] = 1 - 2 * (qx * qx + qz * qz)
    R[5] = 2 * (qy * qz - qw * qx)
    R[6] = 2 * (qx * qz - qw * qy)
    R[7] = 2 * (qy * qz + qw * qx)
    R[8] = 1 - 2 * (qx * qx + qy * qy)


@njit(cache=True)
def _split(x: float) -> tuple:
    """Veltkamp split of ``x`` into two 26-bit halves (Dekker 1971, eq. 5.5-5.6)."""
    t = x * 134217729.0  # 2**27 + 1
    hi = t - (t - x)
    return hi, x - hi


@njit(cache=True)
def _mul12(x: float, y: float) -> tuple:
    """Exact product x y = z + zz (Dekker's mul12)."""
    xh, xl = _split(x)
    yh, yl = _split(y)
    p = xh * yh
    q = xh * yl + xl * yh
    z = p + q
    return z, p - z + q + xl * yl


@njit(cache=True)
def hypot(x: float, y: float) -> float:
    """sqrt(x^2 + y^2) rounded as CPython 3.11's ``math.hypot`` rounds it (its vector_norm:
    lossless scaling and squaring, compensated sum, one Newton correction); numba's libm
    hypot differs from it in the last bit for about 0.5 % of arguments, which would make the
    compiled loop drift from the reference."""
    x = abs(x)
    y = abs(y)
    if math.isinf(x) or math.isinf(y):
        return math.inf
    if math.isnan(x) or math.isnan(y):
        return math.nan
    mx = y if y > x else x
    if mx == 0.0:
        return mx
    scale = math.ldexp(1.0, -math.frexp(mx)[1])  # lossless scaling into [0.5, 1)
    csum, f1, f2 = 1.0, 0.0, 0.0
    hi, lo = _mul12(x * scale, x * scale)
    s = csum + hi
    f2 += (csum - s) + hi  # compensated sum: csum + hi = s + error
    csum = s
    f1 += lo
    hi, lo = _mul12(y * scale, y * scale)
    s = csum + hi
    f2 += (csum - s) + hi
    csum = s
    f1 += lo
    h = math.sqrt(csum - 1.0 + (f1 + f2))
    hi, lo = _mul12(-h, h)  # differential correction: residual x^2 + y^2 - h^2
    s = csum + hi
    f2 += (csum - s) + hi
    csum = s
    f1 += lo
    h += (csum - 1.0 + (f1 + f2)) / (2.0 * h)
    return h / scale


@njit(cache=True)
def contact(X: np.ndarray, R: np.ndarray, w: np.ndarray, c: np.ndarray, FT: np.ndarray) -> None:
    """Add the table's unilateral contact (spring-damper normal force, viscous friction capped
    by Coulomb) at the four bottom corners to the total wrench FT (world, about the COM)."""
    px = X[0]
    hx, hy, hz = c[C_HX], c[C_HY], c[C_HZ]
    x_table = c[C_XT]
    # lowest corner height decides whether the table can touch at all
    if not px - hx * R[0] - hy * abs(R[1]) - hz * abs(R[2]) < x_table:
        return
    mu = c[C_MU]
    for k in range(4):
        cx0, cy0, cz0 = -hx, (-hy if k < 2 else hy), (-hz if k % 2 == 0 else hz)
        cx = R[0] * cx0 + R[1] * cy0 + R[2] * cz0
        cy = R[3] * cx0 + R[4] * cy0 + R[5] * cz0
        cz = R[6] * cx0 + R[7] * cy0 + R[8] * cz0
        pen = x_table - (px + cx)
        if pen <= 0.0:
            continue
        cvx = X[3] + w[1] * cz - w[2] * cy
        cvy = X[4] + w[2] * cx - w[0] * cz
        cvz = X[5] + w[0] * cy - w[1] * cx
        fn = c[C_KC] * pen - c[C_CC] * cvx
        if fn <= 0.0:
            continue
        fty, ftz = -c[C_CT] * cvy, -c[C_CT] * cvz
        ftn = hypot(fty, ftz)
        if ftn > mu * fn:
            fty, ftz = fty * mu * fn / ftn, ftz * mu * fn / ftn
        FT[0] += fn
        FT[1] += fty
        FT[2] += ftz
        FT[3] += cy * ftz - cz * fty
        FT[4] += cz * fn - cx * ftz
        FT[5] += cx * fty - cy * fn


@njit(cache=True)
def accelerations(X: np.ndarray, R: np.ndarray, c: np.ndarray, FT: np.ndarray,
                  acc: np.ndarray) -> None:
    """COM acceleration (world) and body-frame angular acceleration (Euler's equations) of the
    total wrench FT into acc[0:3], acc[3:6]."""
    m, Ixx, Iyy, Izz = c[C_M], c[C_IXX], c[C_IYY], c[C_IZZ]
    wbx, wby, wbz = X[10], X[11], X[12]
    Tx, Ty, Tz = FT[3], FT[4], FT[5]
    acc[0] = FT[0] / m
    acc[1] = FT[1] / m
    acc[2] = FT[2] / m
    tbx = R[0] * Tx + R[3] * Ty + R[6] * Tz
    tby = R[1] * Tx + R[4] * Ty + R[7] * Tz
    tbz = R[2] * Tx + R[5] * Ty + R[8] * Tz
    acc[3] = (tbx - (Izz - Iyy) * wby * wbz) / Ixx
    acc[4] = (tby - (Ixx - Izz) * wbz * wbx) / Iyy
    acc[5] = (tbz - (Iyy - Ixx) * wbx * wby) / Izz


@njit(cache=True)
def integrate(X: np.ndarray, acc: np.ndarray, dt: float) -> None:
    """One semi-implicit Euler step (velocity first, then position with the new velocity) and
    the quaternion update dq = q (0, w_b) dt / 2 with re-normalisation."""
    for k in range(3):
        X[3 + k] += acc[k] * dt
    for k in range(3):
        X[k] += X[3 + k] * dt
    for k in range(3):
        X[10 + k] += acc[3 + k] * dt
    qw, qx, qy, qz = X[6], X[7], X[8], X[9]
    wbx, wby, wbz = X[10], X[11], X[12]
    h = 0.5 * dt
    dqw = -(qx * wbx + qy * wby + qz * wbz) * h
    dqx = (qw * wbx + qy * wbz - qz * wby) * h
    dqy = (qw * wby + qz * wbx - qx * wbz) * h
    dqz = (qw * wbz + qx * wby - qy * wbx) * h
    qw += dqw
    qx += dqx
    qy += dqy
    qz += dqz
    qn = 1.0 / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    X[6], X[7], X[8], X[9] = qw * qn, qx * qn, qy * qn, qz * qn
