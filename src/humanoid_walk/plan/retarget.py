"""A swing re-aimed in flight: the swing foot leaves its old trajectory at the re-aim time with
that trajectory's position, velocity and acceleration and reaches the new footstep at rest.

Each horizontal coordinate (x, y, yaw) follows the quintic with those six boundary conditions
(position, velocity and acceleration at both ends), so the foot's target is continuous up to
its acceleration: no jump for the IK, whatever the displacement. The height keeps the old
swing's profile when the touch-down time is unchanged (the lift and the landing stay those of
the plan), and is a quintic to the target's z too when the landing moves in time; the sole's
roll and pitch move to the target's with the minimum-jerk scaling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.swing import in_flight_pose, min_jerk

_H_S = 1e-4
"""Half-step of the central difference that gives the old swing's acceleration, seconds."""


class Swing(Protocol):
    """What the walking loop samples of a swing foot (`swing.SwingTrajectory` and re-aimed ones)."""

    t_start_s: float
    t_end_s: float

    def sample(self, t_s: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(position (3,) m, velocity (3,) m/s, yaw rad, yaw rate rad/s) at time t (clamped)."""
        ...

    def pose(self, t_s: float) -> ContactPose:
        """The foot's pose at time t (clamped): position and yaw as `sample`, with roll and pitch."""
        ...


def quintic_coefficients(p0: float, v0: float, a0: float, p1: float, duration_s: float) -> np.ndarray:
    """(6,) coefficients c of p(tau) = sum c_i tau^i, tau in [0, T]: p, p', p'' = (p0, v0, a0) at 0
    and (p1, 0, 0) at T (the textbook quintic, e.g. Biagiotti & Melchiorri, Trajectory Planning
    for Automatic Machines, 2008, Sec. 2.1.7)."""
    T = float(duration_s)
    h = p1 - p0
    c3 = (20 * h - (12 * v0) * T - (3 * a0) * T * T) / (2 * T ** 3)
    c4 = (-30 * h + (16 * v0) * T + (3 * a0) * T * T) / (2 * T ** 4)
    c5 = (12 * h - (6 * v0) * T - a0 * T * T) / (2 * T ** 5)
    return np.array([p0, v0, a0 / 2, c3, c4, c5])


def _eval(c: np.ndarray, tau: float) -> tuple[float, float]:
    p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))))
    v = c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))
    return p, v


@dataclass(frozen=True)
class RetargetedSwing:
    """`base` until `t_from_s`, then a quintic per coordinate to `target` at `t_end_s` (at rest).

    `t_start_s` stays the base's lift-off, so the normalised swing time of the foot anchor runs
    from the plan's lift-off to the new touch-down."""

    base: Swing
    target: ContactPose
    t_from_s: float
    t_end_s: float
    t_start_s: float = field(init=False)
    _coef: tuple[np.ndarray, ...] = field(init=False, repr=False)
    _tilt_from: ContactPose = field(init=False, repr=False)
    _keeps_height: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.t_from_s) and math.isfinite(self.t_end_s) and self.t_end_s > self.t_from_s):
            raise UserError(f"re-aimed swing: times must satisfy t_from < t_end, got {self.t_from_s}, {self.t_end_s}")
        if not self.target.is_finite():
            raise UserError(f"re-aimed swing: target {self.target.as_tuple()} is not finite")
        object.__setattr__(self, "t_start_s", float(self.base.t_start_s))
        t, h = self.t_from_s, _H_S
        pos, vel, yaw, yaw_rate = self.base.sample(t)
        pos_m, vel_m, yaw_m, rate_m = self.base.sample(t - h)
        pos_p, vel_p, yaw_p, rate_p = self.base.sample(t + h)
        acc = (vel_p - vel_m) / (2 * h)
        yaw_acc = (rate_p - rate_m) / (2 * h)
        # the target yaw on the branch nearest the current yaw
        yaw1 = yaw + math.remainder(self.target.yaw_rad - yaw, 2 * math.pi)
        T = self.t_end_s - t
        coef = [quintic_coefficients(pos[0], vel[0], acc[0], self.target.x_m, T),
                quintic_coefficients(pos[1], vel[1], acc[1], self.target.y_m, T),
                quintic_coefficients(pos[2], vel[2], acc[2], self.target.z_m, T),
                quintic_coefficients(yaw, yaw_rate, yaw_acc, yaw1, T)]
        object.__setattr__(self, "_coef", tuple(coef))
        object.__setattr__(self, "_tilt_from", self.base.pose(t))
        same_landing = abs(self.t_end_s - self.base.t_end_s) < 1e-9
        same_height = abs(self.base.pose(self.base.t_end_s).z_m - self.target.z_m) < 1e-9
        object.__setattr__(self, "_keeps_height", same_landing and same_height)

    @property
    def keeps_height(self) -> bool:
        """The touch-down time and height are the base's: the height follows the base swing."""
        return self._keeps_height

    def sample(self, t_s: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        if t_s <= self.t_from_s:
            return self.base.sample(t_s)
        tau = min(t_s, self.t_end_s) - self.t_from_s
        cx, cy, cz, cyaw = self._coef
        x, vx = _eval(cx, tau)
        y, vy = _eval(cy, tau)
        yaw, rate = _eval(cyaw, tau)
        if self.keeps_height:
            pz, vz, _, _ = self.base.sample(t_s)
            z, dz = float(pz[2]), float(vz[2])
        else:
            z, dz = _eval(cz, tau)
        if t_s >= self.t_end_s:
            return np.array([x, y, z]), np.zeros(3), yaw, 0.0
        return np.array([x, y, z]), np.array([vx, vy, dz]), yaw, rate

    def pose(self, t_s: float) -> ContactPose:
        """The base's pose until the re-aim; then `sample`'s position and yaw, the roll and pitch
        moving from the base's at the re-aim to the target's (minimum-jerk time scaling)."""
        if t_s <= self.t_from_s:
            return self.base.pose(t_s)
        pos, _, yaw, _ = self.sample(t_s)
        s = min_jerk((t_s - self.t_from_s) / (self.t_end_s - self.t_from_s))
        return in_flight_pose(pos, yaw, self._tilt_from, self.target, s)
