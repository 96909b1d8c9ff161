"""Closing the loop on the measured ZMP: a correction of the CoM reference sent to the IK.

The pattern generator plans the CoM of a LIPM; the multibody robot under position servos follows
that CoM closely, but its measured ZMP differs from the planned one (swing-leg dynamics, angular
momentum, servo compliance). The stabilizer shifts the commanded CoM by an offset `delta` so that
the measured ZMP follows the reference ZMP, in the spirit of the DCM/ZMP feedback of
lipm_walking_controller (Caron et al., ICRA 2019) adapted to a position-controlled robot:

- DCM feedback (Englsberger et al. 2015): xi = c + c_dot / omega; the desired ZMP is
  p_d = p_ref + k_dcm (xi_meas - xi_ref), which pushes the DCM back onto its reference.
- ZMP admittance: the commanded CoM is moved quasi-statically towards where the ZMP must go,
  delta_dot = k_zmp (p_d - p_meas), so that a steady ZMP error is integrated away
  (p = c - c_ddot / omega^2: a slow shift of the CoM shifts the ZMP by the same amount).
- A leak (delta_dot -= delta / tau_leak) keeps the offset from drifting, and |delta| is clamped.
"""

from __future__ import annotations

import numpy as np

from .config import StabilizerConfig


class Stabilizer:
    """CoM-reference offset from the measured DCM and ZMP (both horizontal axes, metres).

    State: the offset delta (2,) and its rate, integrated as a LIPM driven by the commanded ZMP
    change, delta_ddot = omega^2 (delta - (p_cmd - p_ref)), with
    p_cmd = p_ref + k_dcm (xi_meas - xi_ref) - k_zmp d_hat, where d_hat is a low-pass estimate of
    the measured ZMP's departure from the commanded one (multibody effects the LIPM does not
    model, servo tracking). Moving the CoM target this way is what shifts the ZMP of a stiff
    position-controlled robot: to move the ZMP forward, accelerate the CoM backward.
    """

    def __init__(self, cfg: StabilizerConfig, omega_rad_s: float, dt_s: float, filter_s: float = 0.02):
        self.cfg = cfg
        self.omega = float(omega_rad_s)
        self.dt = float(dt_s)
        self.filter_s = float(filter_s)
        self.reset()

    def reset(self) -> None:
        self.delta_m = np.zeros(2)
        self.delta_vel = np.zeros(2)
        self.d_hat = np.zeros(2)
        self.p_cmd_offset = np.zeros(2)

    def update(self, com_ref_m, com_vel_ref_mps, zmp_ref_m, com_meas_m, com_vel_meas_mps,
               zmp_meas_m) -> np.ndarray:
        """Advance one tick; returns the offset (2,) to add to the reference CoM.

        zmp_meas_m may be NaN (no ground contact): the ZMP estimate is then held.
        """
        if not self.cfg.enabled:
            return self.delta_m
        w, dt = self.omega, self.dt
        xi_err = (np.asarray(com_meas_m) + np.asarray(com_vel_meas_mps) / w) - (
            np.asarray(com_ref_m) + np.asarray(com_vel_ref_mps) / w)
        if np.all(np.isfinite(zmp_meas_m)):
            # the ZMP commanded last tick was p_ref + p_cmd_offset (zmp_ref changes slowly)
            d = np.asarray(zmp_meas_m) - (np.asarray(zmp_ref_m) + self.p_cmd_offset)
            self.d_hat += (dt / self.filter_s) * (d - self.d_hat)
        offset = self.cfg.dcm_gain * xi_err - self.cfg.zmp_gain * self.d_hat
        acc = w * w * (self.delta_m - offset)
        self.delta_vel = self.delta_vel + acc * dt
        self.delta_m = self.delta_m + self.delta_vel * dt
        n = float(np.hypot(*self.delta_m))
        if n > self.cfg.max_offset_m:
            self.delta_m *= self.cfg.max_offset_m / n
            self.delta_vel *= 0.0
        self.p_cmd_offset = self.delta_m - acc / (w * w)
        return self.delta_m
