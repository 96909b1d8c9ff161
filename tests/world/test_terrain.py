"""Terrain: heights and patches under points (treads, risers, landings, slopes, boxes), footstep
poses on them, the sole's patches, the solids, and the checks of a terrain made in code."""

from __future__ import annotations

import math
import pickle
from dataclasses import dataclass

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose, rpy_rotation
from humanoid_walk.world.terrain import Box, Slope, Solid, Stairs, SurfacePoint, Terrain

UP = (0.0, 0.0, 1.0)


@dataclass(frozen=True)
class Foot:
    """A sole rectangle (the fields of robot.description.FootGeometry)."""

    length_m: float = 0.2
    width_m: float = 0.1
    offset_x_m: float = 0.0
    offset_y_m: float = 0.0


STAIRS_UP = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
"""Risers at 0.45, 0.75, ..., 1.95; treads 0..4 at 0.15 .. 0.75; the landing at 0.9 from 1.95."""


def test_no_element_is_the_flat_floor_bit_for_bit():
    flat = Terrain()
    assert flat.is_flat and flat.solids() == () and flat.profile == ()
    for x, y, yaw in ((0.0, 0.0, 0.0), (1.234, -0.09, 0.3), (-7.5, 2.0, -3.0)):
        assert flat.height_m(x, y) == 0.0
        assert flat.surface_at(x, y) == SurfacePoint("floor", 0.0, UP)
        pose = flat.footstep_pose(x, y, yaw, Foot(offset_x_m=0.02, offset_y_m=-0.01))
        assert pose == ContactPose(x, y, yaw) and pose.is_level
        assert flat.sole_patches(pose, Foot()) == frozenset({"floor"})
        assert flat.max_height_under(pose, Foot()) == 0.0
    assert flat.description() == {"stairs": [], "slopes": [], "boxes": []}


def test_heights_on_each_tread_the_landing_and_beyond():
    for i in range(5):
        x = 0.45 + 0.3 * i + 0.15  # the middle of tread i
        assert STAIRS_UP.surface_at(x, 0.3) == SurfacePoint(f"stairs[0].tread[{i}]", 0.15 * (i + 1), UP)
    assert STAIRS_UP.surface_at(0.4499, 0.0) == SurfacePoint("floor", 0.0, UP)
    for x in (2.0, 2.94, 2.96, 40.0):  # the landing (1.95 .. 2.95) and the ground beyond it
        s = STAIRS_UP.surface_at(x, 0.0)
        assert s.patch == "stairs[0].landing" and s.z_m == pytest.approx(0.9, abs=1e-15)
    assert STAIRS_UP.height_m(1.0, 1.0) == pytest.approx(0.3)  # |y| = width / 2: still on the stairs
    assert STAIRS_UP.height_m(1.0, 1.0001) == 0.0  # beside the stairs: the floor
    assert STAIRS_UP.height_m(40.0, -1.5) == 0.0


def test_on_a_riser_the_higher_side_wins():
    """Solids are closed: at the exact x of a riser the upper tread (up: the next one) answers."""
    assert STAIRS_UP.surface_at(0.45, 0.0).patch == "stairs[0].tread[0]"
    assert STAIRS_UP.surface_at(0.75, 0.0) == SurfacePoint("stairs[0].tread[1]", 0.3, UP)
    assert STAIRS_UP.surface_at(np.nextafter(0.75, 0.0), 0.0).patch == "stairs[0].tread[0]"
    up_down = Terrain(stairs=(Stairs(0.45, 0.15, 0.3, 2, landing_m=0.5), Stairs(1.25, -0.15, 0.3, 2, landing_m=0.5)))
    assert up_down.surface_at(1.25, 0.0) == SurfacePoint("stairs[0].landing", 0.3, UP)  # down: the landing before
    assert up_down.surface_at(1.2500001, 0.0) == SurfacePoint("stairs[1].tread[0]", 0.15, UP)
    assert up_down.surface_at(1.55, 0.0) == SurfacePoint("stairs[1].tread[0]", pytest.approx(0.15), UP)
    assert up_down.surface_at(1.56, 0.0) == SurfacePoint("stairs[1].landing", 0.0, UP)


def test_stairs_down_to_the_floor_end_on_it_exactly():
    t = Terrain(stairs=(Stairs(0.5, 0.1, 0.3, 3, landing_m=0.4), Stairs(1.5, -0.1, 0.3, 3)))
    assert t.surface_at(3.0, 0.0) == SurfacePoint("stairs[1].landing", 0.0, UP)
    pose = t.footstep_pose(3.0, 0.1, 0.2, Foot())
    assert pose == ContactPose(3.0, 0.1, 0.2)
    assert [s.name for s in t.solids()].count("stairs[1].landing") == 0  # zero height: the floor is there


def test_a_slope_rises_by_its_tangent_then_its_landing_stays():
    t = Terrain(slopes=(Slope(start_x_m=1.0, length_m=2.0, angle_deg=10.0),))
    tan, a = math.tan(math.radians(10.0)), math.radians(10.0)
    s = t.surface_at(2.0, -0.5)
    assert s.patch == "slope[0]" and s.z_m == pytest.approx(tan, abs=1e-15)
    assert s.normal == pytest.approx((-math.sin(a), 0.0, math.cos(a)), abs=1e-15)
    assert math.hypot(*s.normal) == pytest.approx(1.0, abs=1e-15)
    assert t.surface_at(1.0, 0.0).z_m == 0.0
    for x in (3.0, 3.9, 25.0):
        assert t.surface_at(x, 0.0) == SurfacePoint("slope[0].landing", pytest.approx(2 * tan, abs=1e-15), UP)


def test_a_slope_down_starts_on_the_previous_landing():
    t = Terrain(stairs=(Stairs(0.4, 0.2, 0.3, 2, landing_m=0.6),), slopes=(Slope(1.3, 1.5, -5.0),))
    assert t.profile == (t.stairs[0], t.slopes[0])
    assert t.height_m(1.3, 0.0) == pytest.approx(0.4, abs=1e-15)
    assert t.height_m(2.8, 0.0) == pytest.approx(0.4 - 1.5 * math.tan(math.radians(5.0)), abs=1e-15)
    assert t.surface_at(2.0, 0.0).normal[0] > 0.0  # the normal leans forward on a way down


def test_the_higher_of_profile_and_box_wins():
    boxes = (Box((2.5, 0.0), (0.5, 0.25), 1.0), Box((0.6, 0.5), (0.2, 0.2), 0.2))
    t = Terrain(stairs=STAIRS_UP.stairs, boxes=boxes)
    assert t.surface_at(2.5, 0.1) == SurfacePoint("box[0]", 1.0, UP)  # on the landing, 10 cm higher
    assert t.surface_at(2.5, 0.16).patch == "stairs[0].landing"
    assert t.surface_at(2.75, 0.125).patch == "box[0]"  # a corner: closed
    assert t.surface_at(0.6, 0.5) == SurfacePoint("box[1]", 0.2, UP)  # a step on tread 0
    with pytest.raises(UserError, match=r"terrain.box\[0\].top_z_m = 0.15 is buried: not above stairs\[0\].tread\[0\] "
                                        r"at z = 0.15 m under its centre"):
        Terrain(stairs=t.stairs, boxes=(Box((0.6, 0.5), (0.2, 0.2), 0.15),))


def test_a_yawed_box_covers_its_turned_footprint():
    t = Terrain(boxes=(Box((1.0, 0.0), (0.2, 0.2), 0.05, yaw_deg=45.0),))
    assert t.surface_at(1.14, 0.0) == SurfacePoint("box[0]", 0.05, UP)  # inside the diamond, 0.141 m tip
    assert t.height_m(1.09, 0.09) == 0.0  # inside the unturned square, outside the turned one
    assert t.height_m(1.15, 0.0) == 0.0


def test_stairs_down_from_a_platform_box():
    t = Terrain(stairs=(Stairs(1.0, -0.15, 0.3, 2),), boxes=(Box((0.5, 0.0), (1.0, 2.0), 0.3),))
    assert t.surface_at(1.0, 0.0) == SurfacePoint("box[0]", 0.3, UP)  # the platform's edge is higher
    assert t.surface_at(1.1, 0.0) == SurfacePoint("stairs[0].tread[0]", pytest.approx(0.15), UP)
    assert t.surface_at(1.4, 0.0) == SurfacePoint("stairs[0].landing", 0.0, UP)


def test_a_footstep_on_a_flat_patch_is_level_at_its_height():
    pose = STAIRS_UP.footstep_pose(1.2, 0.1, 0.3, Foot())
    assert pose == ContactPose(1.2, 0.1, 0.3, z_m=STAIRS_UP.height_m(1.2, 0.1))
    assert pose.roll_rad == 0.0 and pose.pitch_rad == 0.0 and pose.z_m == pytest.approx(0.45)


def test_the_patch_is_the_one_under_the_sole_centre():
    """The origin over tread 0, the centre 5 cm ahead over tread 1: the footstep is on tread 1."""
    pose = STAIRS_UP.footstep_pose(0.74, 0.0, 0.0, Foot(offset_x_m=0.05))
    assert pose.z_m == 0.3


def _sole_axes(pose: ContactPose) -> np.ndarray:
    return rpy_rotation(pose.roll_rad, pose.pitch_rad, pose.yaw_rad)


def test_a_footstep_up_a_slope_pitches_its_toe_up():
    t = Terrain(slopes=(Slope(1.0, 2.0, 10.0),))
    pose = t.footstep_pose(2.0, 0.1, 0.0, Foot())
    assert pose.roll_rad == 0.0 and pose.yaw_rad == 0.0
    assert pose.pitch_rad == pytest.approx(-math.radians(10.0), abs=1e-15)  # R = Rz Ry Rx: toe up is negative
    assert pose.z_m == pytest.approx(math.tan(math.radians(10.0)), abs=1e-15)
    R = _sole_axes(pose)
    assert R[2, 0] == pytest.approx(math.sin(math.radians(10.0)), abs=1e-15)  # the sole x axis rises
    np.testing.assert_allclose(R[:, 2], t.surface_at(2.0, 0.1).normal, atol=1e-12)


@pytest.mark.parametrize("yaw", [0.6, -1.2, 2.5, math.pi])
def test_a_yawed_footstep_on_a_slope_keeps_its_yaw_and_lies_in_the_plane(yaw):
    t = Terrain(stairs=(Stairs(0.0, 0.6, 0.3, 1, landing_m=0.5),), slopes=(Slope(1.0, 2.0, -15.0),))
    pose = t.footstep_pose(2.0, -0.2, yaw, Foot(offset_x_m=0.03, offset_y_m=0.01))
    R = _sole_axes(pose)
    np.testing.assert_allclose(R[:, 2], t.surface_at(2.0, -0.2).normal, atol=1e-12)
    assert pose.yaw_rad == yaw
    assert math.atan2(R[1, 0], R[0, 0]) == pytest.approx(math.atan2(math.sin(yaw), math.cos(yaw)), abs=1e-12)
    for dx, dy in ((0.1, 0.05), (-0.1, 0.05), (0.1, -0.05)):  # every sole point in the slope's plane
        x, y, z = pose.point_3d(dx, dy)
        assert z == pytest.approx(t.height_m(x, y), abs=1e-12)


def test_a_sole_across_a_riser_rests_on_two_patches():
    foot = Foot(length_m=0.2, width_m=0.1)
    across = ContactPose(0.75, 0.1, 0.0, z_m=0.3)
    assert STAIRS_UP.sole_patches(across, foot) == frozenset({"stairs[0].tread[0]", "stairs[0].tread[1]"})
    assert STAIRS_UP.max_height_under(across, foot) == 0.3
    centred = STAIRS_UP.footstep_pose(0.9, 0.1, 0.0, foot)
    assert STAIRS_UP.sole_patches(centred, foot) == frozenset({"stairs[0].tread[1]"})
    turned = ContactPose(0.9, 0.1, math.pi / 2, z_m=0.3)  # 0.2 m along y: inside the 0.3 m tread
    assert STAIRS_UP.sole_patches(turned, foot) == frozenset({"stairs[0].tread[1]"})
    assert STAIRS_UP.max_height_under(ContactPose(0.35, 0.0), foot) == 0.0
    assert STAIRS_UP.max_height_under(ContactPose(0.36, 0.0), foot) == 0.15  # the toe over tread 0


def test_solids_top_every_patch():
    solids = {s.name: s for s in STAIRS_UP.solids()}
    assert list(solids) == [f"stairs[0].tread[{i}]" for i in range(5)] + ["stairs[0].landing"]
    for i in range(5):
        s = solids[f"stairs[0].tread[{i}]"]
        assert s.center_m[0] == pytest.approx(0.6 + 0.3 * i) and s.half_size_m[:2] == pytest.approx((0.15, 1.0))
        assert s.center_m[2] - s.half_size_m[2] == 0.0 and 2 * s.half_size_m[2] == pytest.approx(0.15 * (i + 1))
    landing = solids["stairs[0].landing"]
    assert landing.center_m[0] - landing.half_size_m[0] == pytest.approx(1.95)
    assert landing.center_m[0] + landing.half_size_m[0] == pytest.approx(21.95)  # 20 m of ground beyond


def _top_corners(s: Solid) -> np.ndarray:
    R = s.rotation()
    hx, hy, hz = s.half_size_m
    return np.array([np.array(s.center_m) + R @ (fx * hx, fy * hy, hz) for fx in (-1, 1) for fy in (-1, 1)])


def test_a_slope_solid_is_pitched_with_its_top_on_the_plane():
    t = Terrain(stairs=(Stairs(0.3, 0.1, 0.3, 2, landing_m=0.5),), slopes=(Slope(1.1, 2.0, 12.0, landing_m=0.5),))
    solids = {s.name: s for s in t.solids()}
    slab = solids["slope[0]"]
    assert slab.pitch_rad == pytest.approx(-math.radians(12.0)) and slab.yaw_rad == 0.0
    assert slab.rotation()[2, 0] == pytest.approx(math.sin(math.radians(12.0)))  # its x axis rises
    corners = _top_corners(slab)
    assert sorted(set(np.round(corners[:, 0], 12))) == pytest.approx([1.1, 3.1])
    for x, _, z in corners:
        assert z == pytest.approx(0.2 + (x - 1.1) * math.tan(math.radians(12.0)), abs=1e-12)
    R, (hx, _, hz) = rpy_rotation(0.0, slab.pitch_rad, 0.0), slab.half_size_m
    tan = math.tan(math.radians(12.0))
    for fx in (-1, 1):  # the bottom face: 0.2 m below the lower end under the higher end, no gap above the column
        x, _, z = np.array(slab.center_m) + R @ (fx * hx, 0.0, -hz)
        assert z == pytest.approx(0.2 + (x - 1.1) * tan - 2 * tan - 0.2)
    base = solids["slope[0].base"]
    assert base.center_m[2] + base.half_size_m[2] == pytest.approx(0.2)  # the column up to the lower end
    assert solids["slope[0].landing"].center_m[2] * 2 == pytest.approx(0.2 + 2 * math.tan(math.radians(12.0)))


def test_box_solids_stand_on_the_floor_turned_by_their_yaw():
    t = Terrain(boxes=(Box((1.2, 0.09), (0.26, 0.18), 0.05, yaw_deg=30.0),))
    assert t.solids() == (Solid("box[0]", (1.2, 0.09, 0.025), (0.13, 0.09, 0.025), yaw_rad=math.radians(30.0)),)


def test_description_is_plain_data():
    t = Terrain(stairs=(Stairs(0.45, 0.15, 0.3, 6),), boxes=(Box([1.2, 1.5], [0.26, 0.18], 0.05),))
    assert t.description() == {
        "stairs": [{"start_x_m": 0.45, "rise_m": 0.15, "tread_m": 0.3, "count": 6, "width_m": 2.0, "landing_m": 1.0}],
        "slopes": [],
        "boxes": [{"center_xy_m": (1.2, 1.5), "size_xy_m": (0.26, 0.18), "top_z_m": 0.05, "yaw_deg": 0.0}]}
    assert hash(t) == hash(Terrain(stairs=t.stairs, boxes=t.boxes))  # lists became tuples


@pytest.mark.parametrize("terrain, message", [
    (lambda: Terrain(stairs=(Stairs(0.0, 0.15, -0.3, 3),)), r"terrain.stairs\[0\].tread_m must be > 0, got -0.3"),
    (lambda: Terrain(stairs=(Stairs(0.0, 0.0, 0.3, 3),)), r"terrain.stairs\[0\].rise_m must not be 0, got 0.0"),
    (lambda: Terrain(stairs=(Stairs(0.0, 0.1, 0.3, 0),)), r"terrain.stairs\[0\].count must be an integer >= 1, got 0"),
    (lambda: Terrain(slopes=(Slope(0.0, 1.0, 45.0),)),
     r"terrain.slope\[0\].angle_deg must be > -45 and < 45, got 45.0"),
    (lambda: Terrain(slopes=(Slope(0.0, 1.0, float("nan")),)), r"terrain.slope\[0\].angle_deg must be finite, got nan"),
    (lambda: Terrain(boxes=(Box((0.0, 0.0), (0.2, 0.0), 0.1),)),
     r"terrain.box\[0\].size_xy_m\[1\] must be > 0, got 0.0"),
    (lambda: Terrain(stairs=(Stairs(0.0, 0.1, 0.3, 3), Stairs(1.5, 0.1, 0.3, 3))),
     r"terrain.stairs\[1\] starts at x = 1.5 m, before the end of terrain.stairs\[0\]'s landing at x = 1.6 m"),
    (lambda: Terrain(stairs=(Stairs(0.0, 0.1, 0.3, 3),), slopes=(Slope(1.0, 1.0, 5.0),)),
     r"terrain.slope\[0\] starts at x = 1 m, before the end of terrain.stairs\[0\]'s landing"),
    (lambda: Terrain(stairs=(Stairs(0.0, -0.1, 0.3, 3),)),
     r"terrain.stairs\[0\] goes below the floor: stairs\[0\].tread\[0\] reaches z = -0.1 m"),
    (lambda: Terrain(slopes=(Slope(0.0, 1.0, 10.0, landing_m=0.0), Slope(1.0, 2.0, -10.0))),
     r"terrain.slope\[1\] goes below the floor: slope\[1\] reaches z = -0.1763 m"),
    (lambda: Terrain(boxes=(Box((0.0, 0.0), (0.2, 0.2), 0.1), Box((0.15, 0.15), (0.2, 0.2), 0.1, yaw_deg=45.0))),
     r"terrain.box\[1\] overlaps terrain.box\[0\]"),
    (lambda: Terrain(boxes=(Box((0.0, 0.0), (0.2, 0.2), 0.0),)),
     r"terrain.box\[0\].top_z_m = 0 is buried: not above floor"),
])
def test_a_bad_terrain_names_the_element(terrain, message):
    with pytest.raises(UserError, match=message):
        terrain()


def test_touching_boxes_and_back_to_back_elements_are_allowed():
    Terrain(boxes=(Box((0.0, 0.0), (0.2, 0.2), 0.1), Box((0.2, 0.0), (0.2, 0.2), 0.05)))
    t = Terrain(stairs=(Stairs(0.0, 0.1, 0.3, 3, landing_m=0.4), Stairs(1.0, 0.1, 0.3, 2)))
    assert t.surface_at(1.0, 0.0) == SurfacePoint("stairs[1].tread[0]", pytest.approx(0.4), UP)


def test_a_pickled_terrain_answers_the_same():
    """Grid runs send their configuration to worker processes."""
    t = Terrain(stairs=STAIRS_UP.stairs, slopes=(Slope(3.5, 1.0, 8.0),), boxes=(Box((1.0, 1.5), (0.3, 0.3), 0.05),))
    u = pickle.loads(pickle.dumps(t))
    assert u == t
    for x, y in ((0.8, 0.0), (4.0, 0.2), (1.0, 1.5), (-1.0, 0.0)):
        assert u.surface_at(x, y) == t.surface_at(x, y)
