"""Footsteps on the surface: poses given in x, y, yaw put on the terrain, explicit heights
checked, flat plans unchanged bit for bit."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.plan_file import plan_from_dict
from humanoid_walk.plan.surface import on_surface, plan_on_surface, sole_grid
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.world.terrain import Slope, Stairs, Terrain
from tests.plan.talos_like import FOOT, WALK

STAIRS = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
EXPLICIT = {"steps": [{"side": "left", "x_m": 0.2, "y_m": 0.085}, {"side": "right", "x_m": 0.3, "y_m": -0.085},
                      {"side": "left", "x_m": 0.3, "y_m": 0.085, "yaw_rad": 0.1}]}


@pytest.mark.parametrize("data", [EXPLICIT, {"generator": {"kind": "straight", "n_steps": 6, "step_length_m": 0.2}},
                                  {"generator": {"kind": "turn", "total_yaw_deg": 60}}])
def test_no_terrain_and_a_flat_one_give_todays_plan_bit_for_bit(data):
    today = plan_from_dict(data, WALK, FOOT)
    flat = plan_from_dict(data, WALK, FOOT, terrain=Terrain())
    assert flat == today
    for st in flat.steps:
        assert st.pose == ContactPose(st.pose.x_m, st.pose.y_m, st.pose.yaw_rad)
        assert (st.pose.z_m, st.pose.roll_rad, st.pose.pitch_rad) == (0.0, 0.0, 0.0)
    assert plan_from_dict({"generator": {"kind": "straight", "n_steps": 6, "step_length_m": 0.2}}, WALK, FOOT,
                          terrain=Terrain()) == straight(6, 0.2, WALK)
    pose = ContactPose(0.3, 0.1, 0.2)
    assert on_surface(pose, FOOT, None) is pose and on_surface(pose, FOOT, Terrain()) is pose
    assert plan_on_surface(today, FOOT, Terrain()) is today


def test_explicit_steps_land_on_the_tread_under_them():
    plan = plan_from_dict({"left_start": {"x_m": 0.33, "y_m": 0.085}, "right_start": {"x_m": 0.33, "y_m": -0.085},
                           "steps": [{"side": "left", "x_m": 0.6, "y_m": 0.085},
                                     {"side": "right", "x_m": 0.6, "y_m": -0.085, "z_m": 0.1505}]},
                          WALK, FOOT, terrain=STAIRS)
    assert [st.pose for st in plan.steps] == [ContactPose(0.6, 0.085, 0.0, z_m=0.15),
                                              ContactPose(0.6, -0.085, 0.0, z_m=0.15)]
    assert plan.left_start == ContactPose(0.33, 0.085) and plan.right_start == ContactPose(0.33, -0.085)


@pytest.mark.parametrize("data, terrain, message", [
    ({"steps": [{"side": "left", "x_m": 0.6, "y_m": 0.085, "z_m": 0.152}]}, STAIRS,
     r"^plan: steps: step 1 \(left foot\): z_m 0.152 is not on the surface under it \(its height there is "
     r"0.15 m; tolerance 1 mm\)$"),
    ({"steps": [{"side": "left", "x_m": 0.6, "y_m": 0.085}, {"side": "right", "x_m": 0.9, "y_m": -0.085,
                                                           "z_m": 0.15}]}, STAIRS,
     r"^plan: steps: step 2 \(right foot\): z_m 0.15 is not on the surface under it \(its height there is 0.3 m"),
    ({"steps": [{"side": "left", "x_m": 0.0, "y_m": 0.085, "z_m": 0.01}]}, None,
     r"step 1 \(left foot\): z_m 0.01 is not on the surface under it \(its height there is 0 m"),
    ({"left_start": {"x_m": 0.0, "y_m": 0.085, "z_m": -0.002}, "steps": []}, None,
     r"^plan: left_start: z_m -0.002 is not on the surface under it \(its height there is 0 m"),
])
def test_an_explicit_height_off_the_surface_is_an_error_naming_both_heights(data, terrain, message):
    with pytest.raises(UserError, match=message):
        plan_from_dict(data, WALK, FOOT, terrain=terrain)


def test_a_zero_height_on_the_floor_is_accepted_and_changes_nothing():
    data = {"steps": [{"side": "left", "x_m": 0.2, "y_m": 0.085, "z_m": 0.0}]}
    plan = plan_from_dict(data, WALK, FOOT)
    assert plan.steps[0].pose == ContactPose(0.2, 0.085, 0.0)


def test_a_footstep_on_a_slope_is_tilted_with_it():
    slope = Terrain(slopes=(Slope(start_x_m=0.5, length_m=2.0, angle_deg=10.0),))
    foot = FootGeometry(length_m=0.205, width_m=0.122, offset_x_m=0.03)
    pose = on_surface(ContactPose(1.0, 0.085, 0.0), foot, slope)
    t = math.tan(math.radians(10.0))
    # the sole centre (0.03 m ahead of the origin) is on the slope; the origin is in its plane
    assert pose.point_3d(0.03, 0.0)[2] == pytest.approx((1.0 + 0.03 * math.cos(math.radians(10)) - 0.5) * t,
                                                        abs=2e-4)
    assert pose.pitch_rad == pytest.approx(-math.radians(10.0), abs=1e-12)  # toe up
    assert pose.roll_rad == pytest.approx(0.0, abs=1e-12) and pose.yaw_rad == pytest.approx(0.0, abs=1e-12)


def test_the_sole_grid_is_corners_edge_midpoints_and_centre():
    foot = FootGeometry(length_m=0.2, width_m=0.1, offset_x_m=0.05)
    pts = sole_grid(ContactPose(1.0, 2.0, math.pi / 2), foot)
    assert len(pts) == 9
    assert pts[0] == pytest.approx((1.0 + 0.05, 2.0 - 0.05))  # heel right corner, turned by 90 degrees
    assert pts[4] == pytest.approx((1.0, 2.05))  # the centre, 0.05 m ahead of the origin
    assert pts[8] == pytest.approx((0.95, 2.15))
