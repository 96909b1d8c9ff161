"""Frames that several stages share: the contact pose of a sole (footsteps, phases, swing end
points, foot targets, footstep marks), its rotation and homogeneous transform, composition and
relative poses, angle wrapping, the mean of two angles and the rotation about z.

Frames: world z up, the floor is z = 0; a sole frame has x forward (toe), y left and z along the
sole's normal. Orientation is URDF's roll-pitch-yaw, the convention of the robot descriptions'
`[frames]` rpy: R = Rz(yaw) Ry(pitch) Rx(roll) (roll about x, then pitch about the fixed y, then
yaw about the fixed z; equivalently intrinsic z-y'-x''). A level pose (roll = pitch = 0) is a
frame on the floor turned by yaw; every operation on level poses is written out in the same
floating-point operations as the planar formulas, so a flat plan's numbers do not depend on the
tilted branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, TypeVar

import numpy as np

Angle = TypeVar("Angle", float, np.ndarray)
"""An angle in radians or an array of them."""


def wrap_angle(a: Angle) -> Angle:
    """Angle in [-pi, pi), radians (elementwise on an array)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def mean_angle(a: float, b: float) -> float:
    """The direction halfway between two angles (the bisector of their unit vectors), radians."""
    return math.atan2(math.sin(a) + math.sin(b), math.cos(a) + math.cos(b))


def yaw_rotation(yaw_rad: float) -> np.ndarray:
    """(3, 3) rotation by yaw about z."""
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_rotation(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """(3, 3) R = Rz(yaw) Ry(pitch) Rx(roll), written out."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def rpy_of(rotation: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of a rotation matrix, the inverse of `rpy_rotation` (pitch in
    [-pi/2, pi/2])."""
    pitch = math.asin(max(-1.0, min(1.0, -float(rotation[2, 0]))))
    roll = math.atan2(rotation[2, 1], rotation[2, 2])
    yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    return roll, pitch, yaw


class SoleOffset(Protocol):
    """Where the sole rectangle's centre lies in the sole frame (`robot.description.FootGeometry`)."""

    offset_x_m: float
    offset_y_m: float


@dataclass(frozen=True, slots=True)
class ContactPose:
    """A sole frame in the world: position (metres) and roll, pitch, yaw (radians, URDF order).

    Positional (x, y, yaw) as a planar pose; z and the surface's roll and pitch by keyword,
    zero for a footstep on the floor."""

    x_m: float
    y_m: float
    yaw_rad: float = 0.0
    z_m: float = field(default=0.0, kw_only=True)
    roll_rad: float = field(default=0.0, kw_only=True)
    pitch_rad: float = field(default=0.0, kw_only=True)

    @property
    def is_level(self) -> bool:
        """The sole is horizontal (roll = pitch = 0): its rotation is about z only."""
        return self.roll_rad == 0.0 and self.pitch_rad == 0.0

    def rotation(self) -> np.ndarray:
        """(3, 3) world rotation of the sole frame."""
        if self.is_level:
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return rpy_rotation(self.roll_rad, self.pitch_rad, self.yaw_rad)

    def transform(self) -> np.ndarray:
        """(4, 4) homogeneous transform sole -> world."""
        if self.is_level:
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            return np.array([[c, -s, 0.0, self.x_m], [s, c, 0.0, self.y_m], [0.0, 0.0, 1.0, self.z_m],
                             [0.0, 0.0, 0.0, 1.0]])
        T = np.eye(4)
        T[:3, :3] = rpy_rotation(self.roll_rad, self.pitch_rad, self.yaw_rad)
        T[:3, 3] = (self.x_m, self.y_m, self.z_m)
        return T

    def point(self, dx_m: float, dy_m: float) -> tuple[float, float]:
        """World (x, y) of the point (dx, dy) of the sole plane given in this frame."""
        if self.is_level:
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            return self.x_m + c * dx_m - s * dy_m, self.y_m + s * dx_m + c * dy_m
        x, y, _ = self.point_3d(dx_m, dy_m)
        return x, y

    def point_3d(self, dx_m: float, dy_m: float, dz_m: float = 0.0) -> tuple[float, float, float]:
        """World (x, y, z) of the point (dx, dy, dz) given in this frame."""
        if self.is_level:
            x, y = self.point(dx_m, dy_m)
            return x, y, self.z_m + dz_m
        p = self.rotation() @ (dx_m, dy_m, dz_m)
        return self.x_m + float(p[0]), self.y_m + float(p[1]), self.z_m + float(p[2])

    def compose(self, local: ContactPose) -> ContactPose:
        """The pose `local`, given in this frame, as a world pose (T_self T_local)."""
        if self.is_level:
            x, y = self.point(local.x_m, local.y_m)
            return ContactPose(x, y, self.yaw_rad + local.yaw_rad, z_m=self.z_m + local.z_m,
                               roll_rad=local.roll_rad, pitch_rad=local.pitch_rad)
        return ContactPose.from_transform(self.transform() @ local.transform())

    def offset(self, dx_m: float, dy_m: float, dyaw_rad: float = 0.0) -> ContactPose:
        """The pose (dx, dy, dyaw) of this frame's sole plane as a world pose (a step on the
        same surface: a tilted frame keeps its tilt)."""
        return self.compose(ContactPose(dx_m, dy_m, dyaw_rad))

    def with_point_at_origin(self, dx_m: float, dy_m: float) -> ContactPose:
        """The same orientation, moved so that its point (dx, dy) lies at this pose's origin (a
        sole frame from the pose of its sole centre)."""
        if self.is_level:
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            return ContactPose(self.x_m - (c * dx_m - s * dy_m), self.y_m - (s * dx_m + c * dy_m), self.yaw_rad,
                               z_m=self.z_m)
        d = self.rotation() @ (dx_m, dy_m, 0.0)
        return ContactPose(self.x_m - float(d[0]), self.y_m - float(d[1]), self.yaw_rad, z_m=self.z_m - float(d[2]),
                           roll_rad=self.roll_rad, pitch_rad=self.pitch_rad)

    def relative_to(self, ref: ContactPose) -> ContactPose:
        """This pose in the frame of `ref` (T_ref^-1 T_self; yaw wrapped to [-pi, pi))."""
        if ref.is_level:
            c, s = math.cos(ref.yaw_rad), math.sin(ref.yaw_rad)
            dx, dy = self.x_m - ref.x_m, self.y_m - ref.y_m
            return ContactPose(c * dx + s * dy, -s * dx + c * dy, wrap_angle(self.yaw_rad - ref.yaw_rad),
                               z_m=self.z_m - ref.z_m, roll_rad=self.roll_rad, pitch_rad=self.pitch_rad)
        T = ref.transform()
        inv = np.eye(4)
        inv[:3, :3] = T[:3, :3].T
        inv[:3, 3] = -T[:3, :3].T @ T[:3, 3]
        rel = ContactPose.from_transform(inv @ self.transform())
        return ContactPose(rel.x_m, rel.y_m, wrap_angle(rel.yaw_rad), z_m=rel.z_m, roll_rad=rel.roll_rad,
                           pitch_rad=rel.pitch_rad)

    @staticmethod
    def from_transform(T: np.ndarray) -> ContactPose:
        """The pose of a (4, 4) homogeneous transform (orientation by `rpy_of`)."""
        roll, pitch, yaw = rpy_of(T[:3, :3])
        return ContactPose(float(T[0, 3]), float(T[1, 3]), yaw, z_m=float(T[2, 3]), roll_rad=roll, pitch_rad=pitch)

    def sole_centre(self, foot: SoleOffset) -> tuple[float, float]:
        """World (x, y) of the sole rectangle's centre: origin plus the foot offset in this frame."""
        return self.point(foot.offset_x_m, foot.offset_y_m)

    def as_tuple(self) -> tuple[float, float, float, float, float, float]:
        """(x, y, z, roll, pitch, yaw)."""
        return (self.x_m, self.y_m, self.z_m, self.roll_rad, self.pitch_rad, self.yaw_rad)

    def is_finite(self) -> bool:
        return all(math.isfinite(v) for v in self.as_tuple())
