"""Swing-foot trajectories: lift-off at rest, apex at a set height, touch-down at rest on target.

Horizontal position and yaw (and the sole's roll and pitch, `pose`) follow the minimum-jerk time
scaling s(u) = 10u^3 - 15u^4 + 6u^5 (Flash & Hogan, J. Neurosci. 1985), u = (t - t_start) /
(t_end - t_start): zero velocity and acceleration at both ends. Height is the degree-7 polynomial

    z(u) = z0 (1 - s(u)) + z1 s(u) + u^3 (1 - u)^3 (a + b (u - 1/2)),

which keeps zero velocity and acceleration at both ends (the u^3 (1-u)^3 factor) and passes through
the apex z(1/2) = max(z0, z1) + height with dz/du(1/2) = 0: a = 64 (apex - (z0 + z1) / 2),
b = -120 (z1 - z0). Yaw moves along the shortest angle. The blend form x0 (1 - s) + x1 s returns the
target exactly at u = 1. Per tick: a few dozen flops.

A step up or down (z0 != z1) must not catch the edge between the two surfaces (a stair's
nosing): the foot moves horizontally only while its sole is at least `clearance_m` above the
higher end, zc = max(z0, z1) + clearance. The height rises from z0 to the apex in the first half
(z0 + (apex - z0) s(2u)) and comes down to z1 in the second (apex + (z1 - apex) s(2u - 1)), at
rest at the apex; the horizontal motion, yaw and tilt follow s((u - ua) / (ub - ua)), where ua is
when the rise reaches zc and ub when the descent leaves it. So on a step up the foot waits for
the height before it moves forward, and on a step down it has finished moving before it comes
down: whatever edges lie between the two soles below max(z0, z1) are passed clearance_m above.
That window is the safe one when nothing is known of the ground between; `window` gives a wider
one that a terrain allows (`swing_window.clear_swing`: a trailing foot lifted straight up behind
the body reaches the hip's and ankle's limits). A level swing (z0 == z1) with no window keeps the
degree-7 profile above, bit for bit; with one, its height rises and falls as a stepped swing's.

`heel_lift_rad` (0 by default: none) pitches the sole heel up over the first part of the swing
(`heel_lift_profile`), turned about its toe (`toe_m` ahead of the sole frame in the sole's x):
the toe keeps the path above, the rest of the sole rises.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.timeline import PlanTimeline


def min_jerk(u: float) -> float:
    """The minimum-jerk time scaling s(u) = 10u^3 - 15u^4 + 6u^5, u clamped to [0, 1]."""
    u = min(1.0, max(0.0, u))
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


HEEL_LIFT_END = 0.6
"""Normalised swing time by which a heel lift is over (`heel_lift_profile`)."""


def heel_lift_profile(u: float) -> float:
    """The share of the heel lift at normalised swing time u: sin^2(pi u / HEEL_LIFT_END) up to
    HEEL_LIFT_END, 0 after: level at lift-off, heel highest at HEEL_LIFT_END / 2, level again
    well before touch-down, each end with zero rate."""
    if not 0.0 < u < HEEL_LIFT_END:
        return 0.0
    return math.sin(math.pi * u / HEEL_LIFT_END) ** 2


DEFAULT_CLEARANCE_M = 0.02
"""Height above the higher end a swing between two heights keeps while it moves horizontally
(`robot.description.WalkParams.swing_clearance_m` by default)."""


def min_jerk_inverse(s: float) -> float:
    """The u in [0, 1] with `min_jerk`(u) = s (s clamped to [0, 1]), by bisection."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if min_jerk(mid) < s:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _min_jerk_rate(w: float) -> float:
    """d/dw of the minimum-jerk scaling: 30 w^2 (1 - w)^2 (0 outside [0, 1])."""
    if w <= 0.0 or w >= 1.0:
        return 0.0
    return 30.0 * w * w * (1.0 - w) * (1.0 - w)


def in_flight_pose(pos: np.ndarray, yaw_rad: float, tilt_from: ContactPose, tilt_to: ContactPose,
                   s: float) -> ContactPose:
    """The swing foot's pose at position `pos` (3,) and yaw, its roll and pitch blended from
    `tilt_from`'s to `tilt_to`'s by s in [0, 1] (level when both are)."""
    r = 1.0 - s
    return ContactPose(pos[0], pos[1], yaw_rad, z_m=pos[2], roll_rad=tilt_from.roll_rad * r + tilt_to.roll_rad * s,
                       pitch_rad=tilt_from.pitch_rad * r + tilt_to.pitch_rad * s)


def _checked(p: ContactPose, where: str) -> ContactPose:
    if not isinstance(p, ContactPose) or not p.is_finite():
        raise UserError(f"swing {where} pose must be a finite ContactPose, got {p!r}")
    return p


def safe_window(z0_m: float, z1_m: float, height_m: float, clearance_m: float) -> tuple[float, float]:
    """(ua, ub): the horizontal window of a swing from height z0 to z1 that moves only while
    `clearance_m` above the higher end, zc = max(z0, z1) + clearance: ua when the rise to the apex
    reaches zc, ub when the descent leaves it (the module docstring; height_m > clearance_m)."""
    apex, zc = max(z0_m, z1_m) + height_m, max(z0_m, z1_m) + clearance_m
    return (0.5 * min_jerk_inverse((zc - z0_m) / (apex - z0_m)),
            0.5 + 0.5 * min_jerk_inverse((apex - zc) / (apex - z1_m)))


@dataclass(frozen=True, init=False)
class SwingTrajectory:
    """The swing from `start` to `end` (their heights are the profile's z0 and z1) over
    [t_start_s, t_end_s], `height_m` above the higher of the two at mid-swing; between two
    heights, moving horizontally only while `clearance_m` above the higher (module docstring)."""

    start: ContactPose
    end: ContactPose
    t_start_s: float
    t_end_s: float
    height_m: float
    clearance_m: float
    heel_lift_rad: float
    """Pitch (heel up, toe down) added to the sole over the first part of the swing, rad
    (`heel_lift_profile`; 0: none), about the sole's toe: the toe keeps the path of the swing
    without it, the rest of the sole is raised."""
    toe_m: float
    """The toe's x in the sole frame, metres: the point the heel lift turns the sole about."""

    def __init__(self, start: ContactPose, end: ContactPose, t_start_s: float, t_end_s: float,
                 height_m: float, clearance_m: float = DEFAULT_CLEARANCE_M,
                 window: tuple[float, float] | None = None, heel_lift_rad: float = 0.0,
                 toe_m: float = 0.0) -> None:
        s0, s1 = _checked(start, "start"), _checked(end, "end")
        if not (math.isfinite(t_start_s) and math.isfinite(t_end_s) and t_end_s > t_start_s):
            raise UserError(f"swing times must satisfy t_start < t_end, got {t_start_s}, {t_end_s}")
        if not (height_m >= 0 and math.isfinite(height_m)):
            raise UserError(f"swing height_m must be >= 0, got {height_m}")
        if not (clearance_m >= 0 and math.isfinite(clearance_m)):
            raise UserError(f"swing clearance_m must be >= 0, got {clearance_m}")
        stepped = s0.z_m != s1.z_m or window is not None
        if not (0.0 <= heel_lift_rad < 0.5 * math.pi):
            raise UserError(f"swing heel_lift_rad must be in [0, pi/2), got {heel_lift_rad}")
        if window is not None and not (0.0 <= window[0] < window[1] <= 1.0):
            raise UserError(f"swing window must satisfy 0 <= start < end <= 1, got {window}")
        if stepped and not height_m > clearance_m:
            raise UserError(f"a swing from z {s0.z_m:.4g} m to z {s1.z_m:.4g} m needs height_m ({height_m:g}) "
                            f"above clearance_m ({clearance_m:g})")
        object.__setattr__(self, "clearance_m", float(clearance_m))
        object.__setattr__(self, "_stepped", stepped)
        object.__setattr__(self, "start", s0)
        object.__setattr__(self, "end", s1)
        object.__setattr__(self, "t_start_s", float(t_start_s))
        object.__setattr__(self, "t_end_s", float(t_end_s))
        object.__setattr__(self, "height_m", float(height_m))
        # Shortest-angle target yaw, equal to end.yaw when no wrap is needed.
        d = math.remainder(s1.yaw_rad - s0.yaw_rad, 2.0 * math.pi)
        yaw1 = s1.yaw_rad if abs((s1.yaw_rad - s0.yaw_rad) - d) < 1e-12 else s0.yaw_rad + d
        object.__setattr__(self, "_yaw1", yaw1)
        apex = max(s0.z_m, s1.z_m) + height_m
        object.__setattr__(self, "_a", 64.0 * (apex - 0.5 * (s0.z_m + s1.z_m)))
        object.__setattr__(self, "_b", -120.0 * (s1.z_m - s0.z_m))
        object.__setattr__(self, "_T", self.t_end_s - self.t_start_s)
        object.__setattr__(self, "_level", s0.is_level and s1.is_level)
        object.__setattr__(self, "heel_lift_rad", float(heel_lift_rad))
        object.__setattr__(self, "toe_m", float(toe_m))
        if window is not None:
            object.__setattr__(self, "_window", (float(window[0]), float(window[1])))
        elif stepped:
            object.__setattr__(self, "_window", safe_window(s0.z_m, s1.z_m, height_m, clearance_m))

    @property
    def apex_z_m(self) -> float:
        return max(self.start.z_m, self.end.z_m) + self.height_m

    @property
    def horizontal_window(self) -> tuple[float, float]:
        """(ua, ub): the part of the normalised swing time in which the foot moves horizontally
        ((0, 1) on a level swing)."""
        return self._window if self._stepped else (0.0, 1.0)

    def _scaling(self, u: float) -> tuple[float, float]:
        """The horizontal time scaling and its time derivative (1/s) of a stepped swing at u."""
        ua, ub = self._window
        w = (u - ua) / (ub - ua)
        return min_jerk(w), _min_jerk_rate(w) / ((ub - ua) * self._T)

    def _stepped_height(self, u: float) -> tuple[float, float]:
        """Height and vertical velocity of a stepped swing at u in (0, 1): up to the apex, then
        down to z1, minimum-jerk each half."""
        z0, z1, apex, T = self.start.z_m, self.end.z_m, self.apex_z_m, self._T
        if u <= 0.5:
            return z0 + (apex - z0) * min_jerk(2 * u), (apex - z0) * _min_jerk_rate(2 * u) * 2 / T
        return apex + (z1 - apex) * min_jerk(2 * u - 1), (z1 - apex) * _min_jerk_rate(2 * u - 1) * 2 / T

    def _sample_stepped(self, u: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        p0, p1 = self.start, self.end
        s, ds = self._scaling(u)
        z, dz = self._stepped_height(u)
        r = 1.0 - s
        pos = np.array([p0.x_m * r + p1.x_m * s, p0.y_m * r + p1.y_m * s, z])
        vel = np.array([(p1.x_m - p0.x_m) * ds, (p1.y_m - p0.y_m) * ds, dz])
        return pos, vel, p0.yaw_rad * r + self._yaw1 * s, (self._yaw1 - p0.yaw_rad) * ds

    def sample(self, t_s: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(position (3,) m, velocity (3,) m/s, yaw rad, yaw rate rad/s) at time t (clamped)."""
        T = self._T
        u = (t_s - self.t_start_s) / T
        p0, p1 = self.start, self.end
        if u <= 0.0:
            return np.array([p0.x_m, p0.y_m, p0.z_m]), np.zeros(3), p0.yaw_rad, 0.0
        if u >= 1.0:
            return np.array([p1.x_m, p1.y_m, p1.z_m]), np.zeros(3), self._yaw1, 0.0
        if self._stepped:
            return self._sample_stepped(u)
        u2 = u * u
        u3 = u2 * u
        v = 1.0 - u
        s = u3 * (10.0 + u * (-15.0 + 6.0 * u))
        ds = 30.0 * u2 * v * v / T  # ds/dt
        r = 1.0 - s
        w3 = u3 * v * v * v  # u^3 (1-u)^3
        q = self._a + self._b * (u - 0.5)
        dw3 = 3.0 * u2 * v * v * (1.0 - 2.0 * u)  # d/du u^3 (1-u)^3
        z = p0.z_m * r + p1.z_m * s + w3 * q
        dz = (p1.z_m - p0.z_m) * ds + (dw3 * q + w3 * self._b) / T
        pos = np.array([p0.x_m * r + p1.x_m * s, p0.y_m * r + p1.y_m * s, z])
        vel = np.array([(p1.x_m - p0.x_m) * ds, (p1.y_m - p0.y_m) * ds, dz])
        return pos, vel, p0.yaw_rad * r + self._yaw1 * s, (self._yaw1 - p0.yaw_rad) * ds

    def pose(self, t_s: float) -> ContactPose:
        """The foot's pose at time t (clamped): `sample`'s position and yaw, roll and pitch moving
        from the start's to the end's with the same time scaling."""
        pos, _, yaw, _ = self.sample(t_s)
        u = min(1.0, max(0.0, (t_s - self.t_start_s) / self._T))
        lift = self.heel_lift_rad * heel_lift_profile(u) if self.heel_lift_rad else 0.0
        if self._level and not lift:  # between level soles the foot stays level: no tilt to blend
            return ContactPose(pos[0], pos[1], yaw, z_m=pos[2])
        s = self._scaling(u)[0] if self._stepped else min_jerk(u)
        p = in_flight_pose(pos, yaw, self.start, self.end, s)
        if not lift:
            return p
        back, up = self.toe_m * (1.0 - math.cos(lift)), self.toe_m * math.sin(lift)
        return ContactPose(p.x_m + back * math.cos(yaw), p.y_m + back * math.sin(yaw), p.yaw_rad, z_m=p.z_m + up,
                           roll_rad=p.roll_rad, pitch_rad=p.pitch_rad + lift)


def swing_for_step(timeline: PlanTimeline, i: int, height_m: float,
                   clearance_m: float = DEFAULT_CLEARANCE_M) -> SwingTrajectory:
    """The swing of step i over its single support: from the foot's pose before the step to the
    planned footstep (the height profile from the one's z to the other's, `clearance_m` above
    the higher while moving between two heights)."""
    plan = timeline.plan
    if not 0 <= i < len(plan.steps):
        raise UserError(f"step index {i} out of range (plan has {len(plan.steps)} steps)")
    step = plan.steps[i]
    left, right = plan.feet_before(i)
    p0 = left if step.side == "left" else right
    p1 = step.pose
    return SwingTrajectory(p0, p1, float(timeline.single_start_s[i]), float(timeline.single_end_s[i]), height_m,
                           clearance_m)
