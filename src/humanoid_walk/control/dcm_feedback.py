"""The DCM-feedback stabilizer (`[stabilizer] kind = "dcm-feedback"`): the commanded ZMP from the
measured divergent component of motion, realised through a CoM offset.

The DCM xi = c + c' / omega of the LIPM obeys xi' = omega (xi - p) (Englsberger et al. 2015;
Takenaka et al. 2009): the ZMP p pushes it away. Tracking the reference DCM xi_ref of the pattern
(the pattern's CoM and its velocity) with

    p_cmd = p_ref + k_p (xi - xi_ref) + k_i integral(xi - xi_ref) dt

gives the error dynamics e' = omega (1 - k_p) e - omega k_i integral(e): it decays for k_p > 1,
and the integral term removes a steady error (Morisawa et al. 2012; Kajita's DCM tracking in
lipm_walking_controller's stabilizer, whose integrator leaks for the same reason it is bounded
here). On a stiff position-controlled robot the ZMP offset p_cmd - p_ref is made by moving the CoM
target: the offset delta is a LIPM driven by it, delta'' = omega^2 (delta - p_off), so that the
ZMP of the commanded CoM moves by p_off. Unlike `zmp_feedback`, the loop closes through the
measured CoM: delta's own DCM is not fed back, the robot's is.

Bounds: each axis of the integral term within `dcm_integral_max_m` (anti-windup), the ZMP offset
within `max_zmp_offset_m`, the CoM offset within `max_offset_m`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import StabilizerConfig
from humanoid_walk.control.stabilizer import StabilizerOutput
from humanoid_walk.control.step_adaptation import dcm

if TYPE_CHECKING:
    from humanoid_walk.control.feedback import Feedback
    from humanoid_walk.control.reference_stream import ReferenceSample


def dcm_xy(com_m: np.ndarray, com_vel_mps: np.ndarray, omega_rad_s: float) -> np.ndarray:
    """(2,) horizontal DCM c + c' / omega of a (3,) CoM and velocity, metres (`step_adaptation.dcm`)."""
    return dcm(com_m[:2], com_vel_mps[:2], omega_rad_s)


def clip_norm(v: np.ndarray, limit: float) -> np.ndarray:
    """v scaled down to norm `limit` if it is longer."""
    n = float(np.hypot(v[0], v[1]))
    return v * (limit / n) if n > limit else v


class DcmFeedbackStabilizer:
    """CoM-reference offset (2,) from the measured DCM error (see the module docstring)."""

    def __init__(self, cfg: StabilizerConfig, omega_rad_s: float, dt_s: float) -> None:
        self.cfg = cfg.with_robot_gains({})  # gains a run left to the robot are set by then: built-in ones
        self.omega = float(omega_rad_s)
        self.dt = float(dt_s)
        self.delta_m = np.zeros(2)
        self.delta_vel = np.zeros(2)
        self.integral_m = np.zeros(2)
        """k_i times the integral of the DCM error, metres."""
        self.dcm_error_m = np.full(2, math.nan)
        """The latest measured-minus-reference DCM (NaN before the first measurement)."""
        self.zmp_offset_m = np.zeros(2)
        """The latest commanded ZMP offset p_cmd - p_ref."""

    def update(self, reference: ReferenceSample, feedback: Feedback) -> StabilizerOutput:
        """Advance one period on the measured CoM against the reference of its tick."""
        xi = dcm_xy(feedback.com_m, feedback.com_vel_mps, self.omega)
        xi_ref = dcm_xy(reference.com_m, reference.com_vel_mps, self.omega)
        if np.all(np.isfinite(xi)):
            self.step(xi - xi_ref)
        return self.output()

    def output(self) -> StabilizerOutput:
        return StabilizerOutput(com_offset_m=self.delta_m, com_offset_vel_mps=self.delta_vel,
                                zmp_offset_m=self.zmp_offset_m)

    def step(self, dcm_error_m: np.ndarray) -> np.ndarray:
        """Advance one period on the DCM error (2,); returns delta (2,) to add to the reference CoM."""
        c, w, dt = self.cfg, self.omega, self.dt
        e = np.asarray(dcm_error_m, dtype=float)
        self.dcm_error_m = e.copy()
        lim = c.dcm_integral_max_m
        self.integral_m = np.clip(self.integral_m + c.dcm_i_gain * e * dt, -lim, lim)
        xi_own = self.delta_m + self.delta_vel / w
        p_off = clip_norm(c.dcm_p_gain * e + self.integral_m, c.max_zmp_offset_m) + c.dcm_gain * xi_own
        acc = w * w * (self.delta_m - p_off)
        vel = self.delta_vel + acc * dt
        delta = clip_norm(self.delta_m + vel * dt, c.max_offset_m)
        self.delta_vel, self.delta_m, self.zmp_offset_m = vel, delta, p_off
        return self.delta_m
