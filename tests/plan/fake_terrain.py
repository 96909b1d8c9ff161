"""A small terrain with the methods the plan stage reads (`plan.surface.Surface`), written out
from the terrain interface's geometry rules so that the plan tests need no world stage: stairs and
slopes laid along x from the floor in order, boxes on top, the highest surface winning."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_walk.frames import ContactPose, rpy_of

UP = (0.0, 0.0, 1.0)


@dataclass(frozen=True)
class Stairs:
    start_x_m: float
    rise_m: float
    tread_m: float
    count: int
    width_m: float = 2.0
    landing_m: float = 1.0


@dataclass(frozen=True)
class Slope:
    start_x_m: float
    length_m: float
    angle_deg: float
    width_m: float = 2.0
    landing_m: float = 1.0


@dataclass(frozen=True)
class Box:
    center_xy_m: tuple[float, float]
    size_xy_m: tuple[float, float]
    top_z_m: float
    yaw_deg: float = 0.0


@dataclass(frozen=True)
class Point:
    patch: str
    z_m: float
    normal: tuple[float, float, float]


@dataclass(frozen=True)
class FakeTerrain:
    stairs: tuple[Stairs, ...] = ()
    slopes: tuple[Slope, ...] = ()
    boxes: tuple[Box, ...] = ()

    @property
    def is_flat(self) -> bool:
        return not (self.stairs or self.slopes or self.boxes)

    def _profile(self, x: float, y: float) -> Point:
        """The profile (stairs then slopes, laid in order along x) under (x, y)."""
        elements = sorted([(s.start_x_m, "stairs", i, s) for i, s in enumerate(self.stairs)]
                          + [(s.start_x_m, "slope", i, s) for i, s in enumerate(self.slopes)], key=lambda e: e[0])
        point, h = Point("floor", 0.0, UP), 0.0
        for x0, kind, i, el in elements:
            if x < x0:
                break
            if kind == "stairs":
                k = math.floor((x - x0) / el.tread_m + 1e-12)  # at a riser the higher tread wins
                if el.rise_m < 0 and abs(x - x0 - round((x - x0) / el.tread_m) * el.tread_m) < 1e-12:
                    k -= 1
                if k < 0:
                    on = point
                elif k < el.count - 1:
                    on = Point(f"stairs[{i}].tread[{k}]", h + (k + 1) * el.rise_m, UP)
                else:
                    on = Point(f"stairs[{i}].landing", h + el.count * el.rise_m, UP)
                h_end = h + el.count * el.rise_m
            else:
                t = math.tan(math.radians(el.angle_deg))
                a = math.atan(t)
                if x <= x0 + el.length_m:
                    on = Point(f"slope[{i}]", h + t * (x - x0), (-math.sin(a), 0.0, math.cos(a)))
                else:
                    on = Point(f"slope[{i}].landing", h + t * el.length_m, UP)
                h_end = h + t * el.length_m
            if abs(y) <= el.width_m / 2:
                point = on
            h = h_end
        return point

    def surface_at(self, x_m: float, y_m: float) -> Point:
        best = self._profile(x_m, y_m)
        for i, b in enumerate(self.boxes):
            c, s = math.cos(math.radians(b.yaw_deg)), math.sin(math.radians(b.yaw_deg))
            dx, dy = x_m - b.center_xy_m[0], y_m - b.center_xy_m[1]
            lx, ly = c * dx + s * dy, -s * dx + c * dy
            inside = abs(lx) <= b.size_xy_m[0] / 2 + 1e-12 and abs(ly) <= b.size_xy_m[1] / 2 + 1e-12
            if inside and b.top_z_m > best.z_m:
                best = Point(f"box[{i}]", b.top_z_m, UP)
        return best

    def height_m(self, x_m: float, y_m: float) -> float:
        return self.surface_at(x_m, y_m).z_m

    def footstep_pose(self, x_m: float, y_m: float, yaw_rad: float, foot) -> ContactPose:
        level = ContactPose(x_m, y_m, yaw_rad)
        cx, cy = level.sole_centre(foot)
        sp = self.surface_at(cx, cy)
        if sp.normal == UP:
            return ContactPose(x_m, y_m, yaw_rad, z_m=sp.z_m)
        n = np.array(sp.normal)
        z = sp.z_m - (n[0] * (x_m - cx) + n[1] * (y_m - cy)) / n[2]
        h = np.array([math.cos(yaw_rad), math.sin(yaw_rad), 0.0])
        ex = h - (h @ n) * n
        ex /= np.linalg.norm(ex)
        roll, pitch, yaw = rpy_of(np.column_stack([ex, np.cross(n, ex), n]))
        return ContactPose(x_m, y_m, yaw, z_m=float(z), roll_rad=roll, pitch_rad=pitch)

    def _grid(self, pose: ContactPose, foot) -> list[tuple[float, float]]:
        hx, hy = foot.length_m / 2, foot.width_m / 2
        return [pose.point(foot.offset_x_m + i * hx, foot.offset_y_m + j * hy) for i in (-1, 0, 1) for j in (-1, 0, 1)]

    def sole_patches(self, pose: ContactPose, foot) -> frozenset[str]:
        return frozenset(self.surface_at(x, y).patch for x, y in self._grid(pose, foot))

    def max_height_under(self, pose: ContactPose, foot) -> float:
        return max(self.surface_at(x, y).z_m for x, y in self._grid(pose, foot))
