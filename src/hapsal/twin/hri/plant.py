"""Plant of the pHRI twin: the robot's motion controller, the box and the two F/T sensors (3.1.1).

The robot is velocity controlled: its motion controller tracks ``V_REF`` with a first-order
lag (``controller.motion_tau_s``), giving the object velocity ``V`` and acceleration ``a``.
The box only translates in the horizontal xy plane; Newton-Euler then fixes what the robot
must apply (object frame parallel to the base frame, ``g = (0, 0, -9.81)``)::

    F_R = m a + c V - F_H - m g
    tau_R(O) = delta x m (a - g) - tau_H(O)              (torques about the frame origin O)
    tau_K(O) = r_K x F_K + tau_m_K                       (eq. 2.1; r_K sensor origin)

``delta`` (``object.com_offset_m``) is the true COM minus the declared origin.  Each sensor
logs ``R_K^T F_K`` and ``R_K^T tau_m_K`` plus white noise, so the torque stage
(``tau = r x (R F_s) + R tau_s``) recovers the object-frame wrenches the controller sees.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hapsal.config import or_default
from hapsal.hri.admittance import FirstOrderLag

if TYPE_CHECKING:
    from hapsal.config_models import TwinHri

__all__ = ["Plant", "G"]

G = 9.81


class Plant:
    """Motion controller + box + sensors of one trial (the ``twin_hri`` model)."""

    def __init__(self, cfg: TwinHri, rng: np.random.Generator, n_max: int) -> None:
        obj, sens = cfg.object, cfg.sensors
        self.dt = 1.0 / float(cfg.sample_rate_hz)
        self.m = float(obj.mass_kg)
        self.c = float(obj.damping_Ns_m)  # schema default 0.0 fills the config
        # optional without a schema default (MISSING): absent = COM at the object's origin
        self.delta = np.asarray(or_default(obj.com_offset_m, [0.0, 0.0, 0.0]), float)
        self.r = {k: np.asarray(getattr(sens, k).position_m, float) for k in "HR"}
        self.rot = {k: np.asarray(getattr(sens, k).rotation_sensor_to_object, float)
                    for k in "HR"}
        for k, Rm in self.rot.items():
            if Rm.shape != (3, 3) or not np.allclose(Rm @ Rm.T, np.eye(3), atol=1e-9):
                raise ValueError(f"config/sections/twin_hri.yaml: twin_hri.sensors.{k}."
                                 "rotation_sensor_to_object must be a 3x3 rotation matrix")
        sn_F, sn_T = float(sens.noise_force_N), float(sens.noise_torque_Nm)
        # (n, 4, 3): noise of F_H, tau_mH, F_R, tau_mR
        sd = np.array([sn_F, sn_T, sn_F, sn_T])[:, None]
        self.noise = rng.standard_normal((n_max, 4, 3)) * sd
        self.lag = FirstOrderLag(1.0, float(cfg.controller.motion_tau_s), self.dt, dim=2)

    def velocity_step(self, vref: np.ndarray) -> np.ndarray:
        """Velocity at the end of this period for the command ``vref`` held over it."""
        return self.lag.step(vref).copy()

    def wrenches(self, F_H: np.ndarray, tau_mH: np.ndarray, a: np.ndarray, V: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """True object-frame ``F_H, tau_H(O), F_R, tau_R(O)`` from the human's force and wrist
        torque and the object's xy acceleration/velocity; works on (3,) or (n, 3) arrays."""
        F_H, tau_mH = np.asarray(F_H, float), np.asarray(tau_mH, float)
        a3 = np.zeros(F_H.shape)
        a3[..., :2] = a
        V3 = np.zeros(F_H.shape)
        V3[..., :2] = V
        a3g = a3.copy()
        a3g[..., 2] += G
        F_R = self.m * a3g + self.c * V3 - F_H
        tau_H = np.cross(self.r["H"], F_H) + tau_mH
        tau_R = np.cross(self.delta, self.m * a3g) - tau_H
        return F_H, tau_H, F_R, tau_R

    def measured(self, k, F_H, tau_H, F_R, tau_R):
        """Noisy object-frame readings of sample(s) ``k`` (what the controller sees); the
        torques stay about the object origin (the measured part is noisy, ``r x F`` uses the
        noisy force, as the torque stage computes it)."""
        nz = self.noise[k]
        F_Hm = F_H + nz[..., 0, :]
        F_Rm = F_R + nz[..., 2, :]
        tau_Hm = tau_H + np.cross(self.r["H"], nz[..., 0, :]) + nz[..., 1, :]
        tau_Rm = tau_R + np.cross(self.r["R"], nz[..., 2, :]) + nz[..., 3, :]
        return F_Hm, tau_Hm, F_Rm, tau_Rm

    def sensor_frame(self, F_Hm, tau_Hm, F_Rm, tau_Rm) -> np.ndarray:
        """(n, 12) logged columns ``H_F, H_T, R_F, R_T`` (sensor frames, torque about the
        sensor origin) from the measured object-frame wrenches."""
        cols = []
        for K, F, tau in (("H", F_Hm, tau_Hm), ("R", F_Rm, tau_Rm)):
            tau_m = tau - np.cross(self.r[K], F)
            cols += [F @ self.rot[K], tau_m @ self.rot[K]]   # rows: R^T v
        return np.hstack(cols)
