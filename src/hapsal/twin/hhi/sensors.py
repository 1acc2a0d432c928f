"""Sensor models of the pHHI twin (Section 2.1.1, docs/data_formats.md): the two F/T gauges
(handle wrench on the body, bias, noise, quantisation, saturation) and the 25 Hz camera.

Vectorised over samples: the loop logs the body state and the partners' wrenches at 1 kHz,
this module turns that log into the raw table in one pass.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hapsal.io.schema import CANONICAL_UNITS, FT_AXES, required_columns
from hapsal.twin.rigid_body import euler_xyz_from_matrix

if TYPE_CHECKING:
    from hapsal.config_models import TwinHhi

#: Raw-table columns and their units: the canonical pHHI layout of :mod:`hapsal.io.schema`.
_COLUMNS = tuple(required_columns("hhi"))
_UNITS = {c: CANONICAL_UNITS[c] for c in _COLUMNS}


def sensor_table(cfg: TwinHhi, geo: dict, L: np.ndarray, fs: float,
                  rng: np.random.Generator) -> pd.DataFrame:
    """F/T sensor model (handle wrench on the body, noise, bias, quantisation, saturation)
    and the 25 Hz camera (noise, zero-order hold)."""
    n = L.shape[0]
    Rm = L[:, 0:9].reshape(n, 3, 3)
    pos = L[:, 9:12]
    acc = L[:, 12:15]
    wb, alb = L[:, 15:18], L[:, 18:21]

    def to_obj(v: np.ndarray) -> np.ndarray:
        return np.einsum("nji,nj->ni", Rm, v)

    g_w = np.zeros((n, 3))
    g_w[:, 0] = -geo["g"]
    spec_o = to_obj(g_w - acc)  # gravity minus COM acceleration, object frame
    sens = cfg.sensors
    res_f = float(sens.resolution_force_n)
    res_t = float(sens.resolution_torque_nm)
    rng_f = np.asarray(sens.range_force_n, dtype=float)
    rng_t = np.asarray(sens.range_torque_nm, dtype=float)
    cols: dict = {"time": np.arange(n, dtype=float) / fs}
    m_tool = geo["m_tool"]
    for k, off in (("E", 21), ("S", 27)):
        F_o = to_obj(L[:, off:off + 3])
        Tw_o = to_obj(L[:, off + 3:off + 6])
        r_h = np.asarray(geo["handle"][k])
        r_s = np.asarray(geo["sensor_pos"][k])
        r_g = np.asarray(geo["grip"][k])
        # handle acceleration relative to the COM: alpha x r + w x (w x r), object frame
        a_rel = np.cross(alb, r_h) + np.cross(wb, np.cross(wb, r_h))
        f_in = m_tool * (spec_o - a_rel)  # handle's weight minus its inertial force
        F_s = F_o + f_in
        T_s = Tw_o + np.cross(r_g - r_s, F_o) + np.cross(r_h - r_s, f_in)
        Rso = geo["sensor_rot"][k]
        F_sens = F_s @ Rso  # R_so^T F for row vectors
        T_sens = T_s @ Rso
        F_sens += float(sens.bias_force_n) * rng.standard_normal(3)
        T_sens += float(sens.bias_torque_nm) * rng.standard_normal(3)
        F_sens += float(sens.noise_force_n) * rng.standard_normal((n, 3))
        T_sens += float(sens.noise_torque_nm) * rng.standard_normal((n, 3))
        F_sens = np.clip(np.round(F_sens / res_f) * res_f, -rng_f, rng_f)
        T_sens = np.clip(np.round(T_sens / res_t) * res_t, -rng_t, rng_t)
        for c in range(3):
            cols[f"{k}_{FT_AXES[c]}"] = F_sens[:, c]
            cols[f"{k}_{FT_AXES[c + 3]}"] = T_sens[:, c]
    # camera: frames at offset + k / rate, zero-order held to the F/T clock
    cam = cfg.camera
    rate = float(cam.rate_hz)
    offset = rng.uniform(0.0, 1.0 / rate)
    t = cols["time"]
    n_frames = int(np.floor((t[-1] - offset) * rate)) + 1 if n else 0
    n_frames = max(n_frames, 1)
    frame_idx = np.clip(np.round((offset + np.arange(n_frames) / rate) * fs).astype(int), 0, n - 1)
    p_cam = pos[frame_idx] + float(cam.noise_position_m) * rng.standard_normal((n_frames, 3))
    e_cam = euler_xyz_from_matrix(Rm[frame_idx]) + \
        float(cam.noise_angle_rad) * rng.standard_normal((n_frames, 3))
    k_of_t = np.clip(np.floor((t - offset) * rate).astype(int), 0, n_frames - 1)
    for c, name in enumerate(("pos_x", "pos_y", "pos_z")):
        cols[name] = p_cam[k_of_t, c]
    for c, name in enumerate(("rot_x", "rot_y", "rot_z")):
        cols[name] = e_cam[k_of_t, c]
    df = pd.DataFrame({c: np.asarray(cols[c], dtype=np.float64) for c in _COLUMNS})
    return df

