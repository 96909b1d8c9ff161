"""Terrain: stairs, slopes and boxes on the floor, as planar patches that plans, physics and
pictures share.

Frames: world z up, the floor is z = 0, the walking line is +x. Orientations are URDF's
roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll) (`humanoid_walk.frames`).

Geometry rules (every query and every solid follows them):

- The profile: stairs and slopes laid along +x in the order of their `start_x_m`, each over
  |y| <= width_m / 2; outside an element's width the ground is the floor. Each element starts at
  the height of the surface under (start_x_m - 1e-6, 0): the floor, a previous element's landing
  or a box.
- Stairs of `count` risers from height h0: riser i (i = 0 .. count-1) at x = start_x_m + i tread_m;
  tread i, from riser i to riser i+1, at h0 + (i+1) rise_m; after the last riser the landing (its
  top is the last tread) at h0 + count rise_m for landing_m, and beyond it the ground stays at that
  height until the next element starts (the beyond is the same plane, so the same patch).
- A slope from h0 over length_m horizontally rises tan(angle_deg) per metre (negative: down), then
  a landing of landing_m at its end height, then the ground stays there.
- A box is a column from the floor up to top_z_m, turned by yaw_deg about its centre; the highest
  of the profile and the boxes wins, and where two patches meet at the same x (a riser, a box's
  edge) the higher one wins: solids are closed. At equal heights the patch starting there wins.
- No height is below the floor (checked on construction, as are overlapping elements).

A patch is planar: a tread, a landing (with its beyond), a slope, a box top or the floor. Each
query answers one patch; a flat patch's numbers are exact (no plane arithmetic), so that a flat
floor gives the same poses as a planner that knows no terrain, bit for bit.
"""

from __future__ import annotations

import bisect
import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose, rpy_rotation
from humanoid_walk.world.terrain_rules import check_element

UP = (0.0, 0.0, 1.0)
"""The normal of a flat patch."""

FLOOR = "floor"
"""The floor's patch name."""

BEYOND_M = 20.0
"""How far the last element's landing solid reaches from the landing's start (the ground stays at
the landing's height for ever; a solid must end)."""

SLOPE_THICKNESS_M = 0.2
"""How far a slope's slab reaches below its lower end's height all along (its bottom face is
parallel to its top), so that no gap opens between it and the column under it."""

START_PROBE_M = 1e-6
"""An element starts at the height of the surface this far before its start."""


class SoleRectangle(Protocol):
    """The sole rectangle in the sole frame (`robot.description.FootGeometry`, mirrored for the
    side): length along x, width along y, its centre at (offset_x, offset_y)."""

    length_m: float
    width_m: float
    offset_x_m: float
    offset_y_m: float


@dataclass(frozen=True)
class Stairs:
    """`count` risers of `rise_m` (negative: down) every `tread_m`, the first at `start_x_m`,
    `width_m` wide centred on y = 0, then a landing of `landing_m` (module docstring)."""

    start_x_m: float
    rise_m: float
    tread_m: float
    count: int
    width_m: float = 2.0
    landing_m: float = 1.0

    @property
    def end_x_m(self) -> float:
        """Where the landing ends."""
        return self.start_x_m + (self.count - 1) * self.tread_m + self.landing_m


@dataclass(frozen=True)
class Slope:
    """A plane from `start_x_m` over `length_m` (horizontal) at `angle_deg` (positive: up along
    +x), `width_m` wide centred on y = 0, then a landing of `landing_m` (module docstring)."""

    start_x_m: float
    length_m: float
    angle_deg: float
    width_m: float = 2.0
    landing_m: float = 1.0

    @property
    def end_x_m(self) -> float:
        """Where the landing ends."""
        return self.start_x_m + self.length_m + self.landing_m


@dataclass(frozen=True)
class Box:
    """A column from the floor up to `top_z_m`, `size_xy_m` (along its own x, y) centred at
    `center_xy_m` and turned by `yaw_deg` about z: a platform, a stepping stone, an obstacle."""

    center_xy_m: tuple[float, float]
    size_xy_m: tuple[float, float]
    top_z_m: float
    yaw_deg: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "center_xy_m", tuple(self.center_xy_m))
        object.__setattr__(self, "size_xy_m", tuple(self.size_xy_m))


@dataclass(frozen=True)
class SurfacePoint:
    """The top surface under a point (x, y)."""

    patch: str
    """Name of the planar patch: "floor", "stairs[0].tread[2]" (tread 0 = top of riser 0),
    "stairs[0].landing", "slope[0]", "slope[0].landing", "box[1]" (indices from 0, file order
    per kind)."""
    z_m: float
    """Its height at (x, y), world frame."""
    normal: tuple[float, float, float]
    """Unit upward normal of the patch."""


@dataclass(frozen=True)
class Solid:
    """One collision/visual solid: a box with centre, half sizes and rotation R = Rz(yaw) Ry(pitch)
    (yaw about z, then pitch about the box's y, for a slope: negative when it rises along +x), named
    like the patch it tops ("stairs[0].tread[1]", "slope[0].base" is the column under a slope)."""

    name: str
    center_m: tuple[float, float, float]
    half_size_m: tuple[float, float, float]
    yaw_rad: float = 0.0
    pitch_rad: float = 0.0

    def rotation(self) -> np.ndarray:
        """(3, 3) world rotation of the box, Rz(yaw) Ry(pitch)."""
        return rpy_rotation(0.0, self.pitch_rad, self.yaw_rad)


class _Plane(NamedTuple):
    """A patch's plane: z = z0 + (x - x0) tan (every patch's slope is along x)."""

    name: str
    x0_m: float
    z0_m: float
    tan: float
    normal: tuple[float, float, float]

    def z_at(self, x_m: float) -> float:
        return self.z0_m if self.tan == 0.0 else self.z0_m + (x_m - self.x0_m) * self.tan


class _Segment(NamedTuple):
    """A stretch [x0, x1) of the profile over |y| <= half_width, on one plane."""

    x0_m: float
    x1_m: float
    half_width_m: float
    plane: _Plane


class _BoxTop(NamedTuple):
    """A box's footprint (bounding box, centre, rotation, half sizes) and top plane."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    top_z_m: float
    cx: float
    cy: float
    c: float
    s: float
    hx: float
    hy: float
    plane: _Plane


_FLOOR_PLANE = _Plane(FLOOR, 0.0, 0.0, 0.0, UP)


@dataclass(frozen=True)
class Terrain:
    """Stairs, slopes and boxes on the floor z = 0 (module docstring for the rules); no element: the
    flat floor. Checked on construction (UserError naming the element: "terrain.stairs[0].tread_m
    must be > 0, got -0.3")."""

    stairs: tuple[Stairs, ...] = ()
    slopes: tuple[Slope, ...] = ()
    boxes: tuple[Box, ...] = ()
    _segments: tuple[_Segment, ...] = field(init=False, repr=False, compare=False, default=())
    _starts: tuple[float, ...] = field(init=False, repr=False, compare=False, default=())
    _tops: tuple[_BoxTop, ...] = field(init=False, repr=False, compare=False, default=())
    _tops_by_x: tuple[_BoxTop, ...] = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self) -> None:
        for name in ("stairs", "slopes", "boxes"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        for i, s in enumerate(self.stairs):
            check_element(s, f"terrain.stairs[{i}]")
        for i, s in enumerate(self.slopes):
            check_element(s, f"terrain.slope[{i}]")
        for i, b in enumerate(self.boxes):
            check_element(b, f"terrain.box[{i}]")
        self._check_order()
        object.__setattr__(self, "_tops", tuple(_box_top(b, i) for i, b in enumerate(self.boxes)))
        object.__setattr__(self, "_tops_by_x", tuple(sorted(self._tops, key=lambda b: b.x_min)))
        self._check_boxes_apart()
        self._lay_profile()
        self._check_above_floor()
        self._check_boxes_above_profile()

    # ---- construction ------------------------------------------------------------------------

    @property
    def profile(self) -> tuple[Stairs | Slope, ...]:
        """The stairs and slopes along +x, in the order of their starts."""
        return tuple(e for _, e in self._named_profile())

    def _named_profile(self) -> list[tuple[str, Stairs | Slope]]:
        """("stairs[i]" or "slope[i]", element) along +x (indices in file order per kind)."""
        named = [(f"stairs[{i}]", e) for i, e in enumerate(self.stairs)]
        named += [(f"slope[{i}]", e) for i, e in enumerate(self.slopes)]
        return sorted(named, key=lambda ne: ne[1].start_x_m)

    def _lay_profile(self) -> None:
        """The segments of the profile, element by element (each starting on the surface laid so
        far), the last one of each element reaching the next element's start."""
        profile = self._named_profile()
        for k, (name, element) in enumerate(profile):
            h0 = self.height_m(element.start_x_m - START_PROBE_M, 0.0)
            end = profile[k + 1][1].start_x_m if k + 1 < len(profile) else math.inf
            new = _element_segments(element, name, h0, end)
            segments = self._segments + new
            object.__setattr__(self, "_segments", segments)
            object.__setattr__(self, "_starts", tuple(s.x0_m for s in segments))

    # ---- checks ------------------------------------------------------------------------------

    def _check_order(self) -> None:
        """Each profile element starts at or after the end of the previous one's landing."""
        profile = self._named_profile()
        for (name_0, before), (name_1, after) in zip(profile, profile[1:]):
            if after.start_x_m < before.end_x_m - 1e-9:
                raise UserError(f"terrain.{name_1} starts at x = {after.start_x_m:g} m, before the end of "
                                f"terrain.{name_0}'s landing at x = {before.end_x_m:g} m: profile elements must "
                                "not overlap")

    def _check_boxes_apart(self) -> None:
        """No two boxes' footprints overlap (touching is allowed)."""
        for j, b in enumerate(self._tops):
            for i, a in enumerate(self._tops[:j]):
                if _footprints_overlap(a, b):
                    raise UserError(f"terrain.box[{j}] overlaps terrain.box[{i}]")

    def _check_above_floor(self) -> None:
        """No patch of the profile goes below the floor."""
        for seg in self._segments:
            x1 = seg.x1_m if math.isfinite(seg.x1_m) else seg.x0_m
            low = min(seg.plane.z_at(seg.x0_m), seg.plane.z_at(x1))
            if low < 0.0:
                element = seg.plane.name.split(".")[0]
                raise UserError(f"terrain.{element} goes below the floor: {seg.plane.name} reaches z = {low:.4g} m")

    def _check_boxes_above_profile(self) -> None:
        """Each box's top is above the profile under its centre (a buried box is a mistake)."""
        for i, (box, top) in enumerate(zip(self.boxes, self._tops)):
            z, plane = self._profile_plane_at(top.cx, top.cy)
            if not box.top_z_m > z:
                raise UserError(f"terrain.box[{i}].top_z_m = {box.top_z_m:g} is buried: not above "
                                f"{plane.name} at z = {z:.4g} m under its centre")

    # ---- queries -----------------------------------------------------------------------------

    @property
    def is_flat(self) -> bool:
        """No element: every query answers the floor z = 0."""
        return not (self.stairs or self.slopes or self.boxes)

    def _profile_plane_at(self, x_m: float, y_m: float) -> tuple[float, _Plane]:
        """The height and the plane of the profile (the floor, stairs, slopes) under (x, y)."""
        starts = self._starts
        if not starts or x_m < starts[0]:
            return 0.0, _FLOOR_PLANE
        z, plane = 0.0, _FLOOR_PLANE
        i = bisect.bisect_right(starts, x_m) - 1
        x0, _, half_width, seg_plane = self._segments[i]
        if -half_width <= y_m <= half_width:
            z, plane = seg_plane.z_at(x_m), seg_plane
        if x_m == x0 and i > 0:  # on a riser: the higher side wins
            _, _, half_width, prev = self._segments[i - 1]
            if -half_width <= y_m <= half_width and (zp := prev.z_at(x_m)) > z:
                z, plane = zp, prev
        return z, plane

    def _plane_at(self, x_m: float, y_m: float) -> tuple[float, _Plane]:
        """The height and the plane of the top surface under (x, y): the profile's, or a higher
        box's."""
        z, plane = self._profile_plane_at(x_m, y_m)
        for box in self._tops_by_x:
            if box[0] > x_m:
                break
            if box[1] < x_m or box[4] <= z:
                continue
            _, _, y_min, y_max, top_z, cx, cy, c, s, hx, hy, top = box
            if y_min <= y_m <= y_max:
                dx, dy = x_m - cx, y_m - cy
                if abs(c * dx + s * dy) <= hx and abs(c * dy - s * dx) <= hy:
                    z, plane = top_z, top
        return z, plane

    def height_m(self, x_m: float, y_m: float) -> float:
        """Height of the top surface under (x, y), metres, world frame."""
        return self._plane_at(x_m, y_m)[0]

    def surface_at(self, x_m: float, y_m: float) -> SurfacePoint:
        """The patch under (x, y), its height there and its normal."""
        z, plane = self._plane_at(x_m, y_m)
        return SurfacePoint(plane.name, z, plane.normal)

    def footstep_pose(self, x_m: float, y_m: float, yaw_rad: float, foot: SoleRectangle) -> ContactPose:
        """The sole frame at (x, y) with heading `yaw_rad`, put on the patch under the sole
        rectangle's centre (its level projection: the frame turned by yaw only): z so that the
        origin lies in the patch's plane, roll and pitch so that the sole's z axis is the patch's
        normal, yaw kept, so that the sole's x axis is the heading projected vertically on the plane
        (its horizontal part points along yaw). A flat patch gives ContactPose(x, y, yaw, z_m=h)
        with roll = pitch = 0.0 exactly."""
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        cx = x_m + c * foot.offset_x_m - s * foot.offset_y_m
        cy = y_m + s * foot.offset_x_m + c * foot.offset_y_m
        _, plane = self._plane_at(cx, cy)
        z = plane.z_at(x_m)
        if plane.tan == 0.0:
            return ContactPose(x_m, y_m, yaw_rad, z_m=z)
        nx, ny, nz = plane.normal
        lx, ly = c * nx + s * ny, -s * nx + c * ny  # the normal in the yawed frame: Ry(p) Rx(r) e_z
        roll = -math.asin(max(-1.0, min(1.0, ly))) + 0.0
        pitch = math.atan2(lx, nz) + 0.0
        return ContactPose(x_m, y_m, yaw_rad, z_m=z, roll_rad=roll, pitch_rad=pitch)

    def sole_points(self, pose: ContactPose, foot: SoleRectangle) -> list[tuple[float, float]]:
        """World (x, y) of the sole rectangle's corners, edge midpoints and centre."""
        if pose.is_level:
            c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
            r00, r01, r10, r11 = c, -s, s, c
        else:
            R = rpy_rotation(pose.roll_rad, pose.pitch_rad, pose.yaw_rad)
            r00, r01, r10, r11 = float(R[0, 0]), float(R[0, 1]), float(R[1, 0]), float(R[1, 1])
        hx, hy = foot.length_m / 2, foot.width_m / 2
        out = []
        for fx in (-1.0, 0.0, 1.0):
            dx = foot.offset_x_m + fx * hx
            for fy in (-1.0, 0.0, 1.0):
                dy = foot.offset_y_m + fy * hy
                out.append((pose.x_m + r00 * dx + r01 * dy, pose.y_m + r10 * dx + r11 * dy))
        return out

    def sole_patches(self, pose: ContactPose, foot: SoleRectangle) -> frozenset[str]:
        """The patches under the sole's corners, edge midpoints and centre (one name: the sole
        rests on one patch)."""
        if self.is_flat:
            return frozenset((FLOOR,))
        return frozenset(self._plane_at(x, y)[1].name for x, y in self.sole_points(pose, foot))

    def max_height_under(self, pose: ContactPose, foot: SoleRectangle) -> float:
        """The highest surface under the sole's corners, edge midpoints and centre (swing
        clearance)."""
        if self.is_flat:
            return 0.0
        return max(self._plane_at(x, y)[0] for x, y in self.sole_points(pose, foot))

    # ---- descriptions ------------------------------------------------------------------------

    def description(self) -> dict[str, Any]:
        """The elements as plain data (a cache key part, a run's metadata)."""
        return {"stairs": [dataclasses.asdict(e) for e in self.stairs],
                "slopes": [dataclasses.asdict(e) for e in self.slopes],
                "boxes": [dataclasses.asdict(e) for e in self.boxes]}

    def solids(self) -> tuple[Solid, ...]:
        """The boxes MuJoCo and the pictures build: one per tread from the floor up to its height,
        the landing with the ground beyond it (to the next element, or `BEYOND_M` past the
        landing), a slope as a pitched box whose top face is the slope's plane over a column up to
        its lower end, and each box from the floor up. Nothing of zero height."""
        out: list[Solid] = []
        for seg in self._segments:
            out.extend(_segment_solids(seg))
        for i, (b, top) in enumerate(zip(self.boxes, self._tops)):
            out.append(Solid(f"box[{i}]", (top.cx, top.cy, b.top_z_m / 2), (top.hx, top.hy, b.top_z_m / 2),
                             yaw_rad=math.radians(b.yaw_deg)))
        return tuple(s for s in out if s.half_size_m[2] > 0.0)


def _element_segments(element: Stairs | Slope, name: str, h0: float, end_x_m: float) -> tuple[_Segment, ...]:
    """The segments of one profile element starting at height h0, the last reaching `end_x_m`
    (the next element's start; inf for the last element)."""
    hw = element.width_m / 2
    if isinstance(element, Stairs):
        risers = [element.start_x_m + i * element.tread_m for i in range(element.count)]
        out = [_Segment(risers[i], risers[i + 1], hw, _Plane(f"{name}.tread[{i}]", risers[i],
                                                             _snap(h0 + (i + 1) * element.rise_m), 0.0, UP))
               for i in range(element.count - 1)]
        top = _snap(h0 + element.count * element.rise_m)
        out.append(_Segment(risers[-1], end_x_m, hw, _Plane(f"{name}.landing", risers[-1], top, 0.0, UP)))
        return tuple(out)
    a = math.radians(element.angle_deg)
    tan = math.tan(a)
    end = element.start_x_m + element.length_m
    normal = (-math.sin(a) + 0.0, 0.0, math.cos(a)) if tan != 0.0 else UP
    top = _snap(h0 + element.length_m * tan)
    return (_Segment(element.start_x_m, end, hw, _Plane(name, element.start_x_m, h0, tan, normal)),
            _Segment(end, end_x_m, hw, _Plane(f"{name}.landing", end, top, 0.0, UP)))


def _snap(z_m: float) -> float:
    """A height within 1e-9 m of the floor is the floor (stairs down to it end on it exactly)."""
    return 0.0 if abs(z_m) < 1e-9 else z_m


def _box_top(box: Box, index: int) -> _BoxTop:
    a = math.radians(box.yaw_deg)
    c, s = math.cos(a), math.sin(a)
    hx, hy = box.size_xy_m[0] / 2, box.size_xy_m[1] / 2
    ex, ey = abs(c) * hx + abs(s) * hy, abs(s) * hx + abs(c) * hy
    cx, cy = box.center_xy_m
    return _BoxTop(cx - ex, cx + ex, cy - ey, cy + ey, box.top_z_m, cx, cy, c, s, hx, hy,
                   _Plane(f"box[{index}]", cx, box.top_z_m, 0.0, UP))


def _segment_solids(seg: _Segment) -> list[Solid]:
    """A flat segment's box from the floor up to it; a slope's pitched box and the column under it."""
    p = seg.plane
    x1 = seg.x1_m if math.isfinite(seg.x1_m) else seg.x0_m + BEYOND_M
    if p.tan == 0.0:
        half = ((x1 - seg.x0_m) / 2, seg.half_width_m, p.z0_m / 2)
        return [Solid(p.name, ((seg.x0_m + x1) / 2, 0.0, p.z0_m / 2), half)]
    length = x1 - seg.x0_m
    z1 = p.z_at(x1)
    a = math.atan(p.tan)
    thickness = (abs(z1 - p.z0_m) + SLOPE_THICKNESS_M) * math.cos(a)
    nx, _, nz = p.normal
    mid_x, mid_z = seg.x0_m + length / 2, (p.z0_m + z1) / 2
    slab = Solid(p.name, (mid_x - nx * thickness / 2, 0.0, mid_z - nz * thickness / 2),
                 (length / (2 * math.cos(a)), seg.half_width_m, thickness / 2), pitch_rad=-a)
    low = min(p.z0_m, z1)
    return [slab, Solid(p.name + ".base", (mid_x, 0.0, low / 2), (length / 2, seg.half_width_m, low / 2))]


def _footprints_overlap(a: _BoxTop, b: _BoxTop) -> bool:
    """Two boxes' footprints share an area of more than touching (separating axis test on the four
    edge directions)."""
    corners_a, corners_b = _corners(a), _corners(b)
    for c, s in ((a.c, a.s), (b.c, b.s)):
        for ux, uy in ((c, s), (-s, c)):
            pa = [ux * x + uy * y for x, y in corners_a]
            pb = [ux * x + uy * y for x, y in corners_b]
            if max(pa) <= min(pb) + 1e-9 or max(pb) <= min(pa) + 1e-9:
                return False
    return True


def _corners(top: _BoxTop) -> list[tuple[float, float]]:
    return [(top.cx + top.c * fx * top.hx - top.s * fy * top.hy, top.cy + top.s * fx * top.hx + top.c * fy * top.hy)
            for fx, fy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
