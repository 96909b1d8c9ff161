"""The ZMP-feedback stabilizer (`[stabilizer] kind = "zmp-feedback"`): closing the loop on the
measured ZMP of a stiff position-controlled humanoid through a CoM offset.

The pattern generator plans the CoM of a LIPM; the multibody robot under position servos follows
that CoM closely, but its measured ZMP departs from the planned one (the swing leg's angular
momentum, servo tracking, feet creeping). Three parts, all on only with the stabilizer:

1. Feedforward (`dynamics_filter`): the predictable multibody part of the ZMP error, computed by
   a kinematic pre-pass, is removed through a second copy of the pattern generator (Kajita et al.
   2003's two-stage dynamics filter). `multibody_zmp_excess` is its formula.
2. `FootAnchor`: the IK's feet follow the simulated soles, so a creeping support foot does not
   accumulate into the placement error.
3. `ZmpFeedbackStabilizer`: the residual measured-ZMP error fed back through a CoM offset that
   is itself a LIPM (moving the ZMP of a stiff robot means accelerating its CoM the other way).
The first two are the whole-body stage's (`StabilizerConfig.parts`); this module is the third,
one implementation of the `control.stabilizer.Stabilizer` protocol.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import StabilizerConfig
from humanoid_walk.control.stabilizer import StabilizerOutput

if TYPE_CHECKING:
    from humanoid_walk.control.feedback import Feedback
    from humanoid_walk.control.reference_stream import ReferenceSample


class ZmpFeedbackStabilizer:
    """CoM-reference offset delta (2,) from the measured ZMP (both horizontal axes, metres).

    d_hat: first-order low-pass (filter_s) of p_meas - (p_ref + p_off), with p_off the ZMP offset
    commanded last tick (a disturbance observer). The offset is a LIPM,
    delta'' = omega^2 (delta - p_off), driven by p_off = -k_z d_hat + k_xi xi_off, where
    xi_off = delta + delta' / omega is the offset's own DCM, so it stays bounded
    (xi_off' = omega ((1 - k_xi) xi_off + k_z d_hat)). From -k_z d_hat to p_off the transfer is
    (s - omega) / (s + omega (k_xi - 1)): unit gain above omega, -1 / (k_xi - 1) at DC, the LIPM's
    non-minimum-phase zero: slow ZMP errors cannot be cancelled causally, which is why the
    predictable part goes through the feedforward. The measured DCM is not fed back: the servoed
    robot does not diverge like a LIPM, and doing so made G1 fall for every gain tried.
    """

    def __init__(self, cfg: StabilizerConfig, omega_rad_s: float, dt_s: float) -> None:
        self.cfg = cfg.with_robot_gains({})  # gains a run left to the robot are set by then: built-in ones
        self.omega = float(omega_rad_s)
        self.dt = float(dt_s)
        self.reset()

    def reset(self) -> None:
        self.delta_m = np.zeros(2)
        self.delta_vel = np.zeros(2)
        self.d_hat = np.zeros(2)
        self.p_off = np.zeros(2)

    def update(self, reference: ReferenceSample, feedback: Feedback) -> StabilizerOutput:
        """Advance one period on the measured ZMP against the reference ZMP of its tick."""
        self.step(reference.zmp_xy_m, feedback.zmp_xy_m)
        return self.output()

    def output(self) -> StabilizerOutput:
        return StabilizerOutput(com_offset_m=self.delta_m, com_offset_vel_mps=self.delta_vel, zmp_offset_m=self.p_off)

    def step(self, zmp_ref_m: np.ndarray, zmp_meas_m: np.ndarray) -> np.ndarray:
        """Advance one period; returns delta (2,) to add to the reference CoM.

        zmp_meas_m NaN (no ground contact) holds d_hat.
        """
        c, w, dt = self.cfg, self.omega, self.dt
        # plain floats per axis: the same arithmetic as on 2-vectors, without numpy's per-call cost
        mx, my = float(zmp_meas_m[0]), float(zmp_meas_m[1])
        rx, ry = float(zmp_ref_m[0]), float(zmp_ref_m[1])
        (dhx, dhy), (px, py) = self.d_hat, self.p_off
        if math.isfinite(mx) and math.isfinite(my):
            k = dt / c.filter_s
            dhx += k * ((mx - (rx + px)) - dhx)
            dhy += k * ((my - (ry + py)) - dhy)
        (ex, ey), (vx, vy) = self.delta_m, self.delta_vel
        ox = -c.zmp_gain * dhx + c.dcm_gain * (ex + vx / w)
        oy = -c.zmp_gain * dhy + c.dcm_gain * (ey + vy / w)
        w2 = w * w
        ax, ay = w2 * (ex - ox), w2 * (ey - oy)
        vx, vy = vx + ax * dt, vy + ay * dt
        ex, ey = ex + vx * dt, ey + vy * dt
        n = float(np.hypot(ex, ey))
        if n > c.max_offset_m:
            ex, ey = ex * (c.max_offset_m / n), ey * (c.max_offset_m / n)
        self.d_hat = np.array([dhx, dhy])
        self.delta_vel = np.array([vx, vy])
        self.delta_m = np.array([ex, ey])
        self.p_off = np.array([ex - ax / w2, ey - ay / w2])
        return self.delta_m
