"""The straight generator on terrain: soles centred on treads (step-over and step-to, up and
down), the approach and exit steps on the flat, slopes, and the errors."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.plan_file import plan_from_dict
from humanoid_walk.plan.stair_steps import SOLE_MARGIN_M, straight_on, walking_zones
from humanoid_walk.robot.description import load_robot
from humanoid_walk.world.terrain import Box, Slope, Stairs, Terrain
from tests.plan.talos_like import FOOT as TL_FOOT
from tests.plan.talos_like import WALK as TL_WALK

TALOS = load_robot("talos")
WALK, FOOT = TALOS.walk, TALOS.foot
UP = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
UP_AND_DOWN = Terrain(stairs=(Stairs(0.45, 0.15, 0.30, 3, landing_m=1.0), Stairs(2.05, -0.15, 0.30, 3)))


def _xz(plan):
    return [(st.side, round(st.pose.x_m, 4), round(st.pose.z_m, 4)) for st in plan.steps]


def test_step_over_puts_one_foot_on_each_tread_centre():
    plan = straight_on(9, 0.2, WALK, FOOT, UP)
    # flat 0.2 m, then step_length_max_m (0.30) short of the first tread's centre (room behind the
    # riser for the trailing foot's climb), then the tread centres 0.6, 0.9, ... one per step, the
    # landing a sole and 1 cm past the last riser
    assert _xz(plan) == [("left", 0.2, 0.0), ("right", 0.3, 0.0), ("left", 0.6, 0.15), ("right", 0.9, 0.3),
                         ("left", 1.2, 0.45), ("right", 1.5, 0.6), ("left", 1.8, 0.75), ("right", 2.0625, 0.9),
                         ("left", 2.0625, 0.9)]
    check_plan(plan, WALK, FOOT, UP)
    assert all(st.pose.is_level and st.pose.y_m == (0.085 if st.side == "left" else -0.085) for st in plan.steps)


def test_the_last_flat_step_before_a_climb_stops_a_step_short_of_the_first_tread():
    plan = straight_on(5, 0.28, WALK, FOOT, Terrain(stairs=(Stairs(0.75, 0.15, 0.30, 3),)))
    # 0.28, 0.56, then 0.84 would put the sole on the riser at 0.75: step-over stops
    # step_length_max_m (0.30) short of the first tread's centre, 0.6, then 0.9
    assert _xz(plan)[:4] == [("left", 0.28, 0.0), ("right", 0.56, 0.0), ("left", 0.6, 0.0), ("right", 0.9, 0.15)]


def test_step_to_puts_both_feet_on_each_tread():
    plan = straight_on(15, 0.2, WALK, FOOT, UP, gait="step-to")
    assert _xz(plan)[2:12] == [("left", 0.6, 0.15), ("right", 0.6, 0.15), ("left", 0.9, 0.3), ("right", 0.9, 0.3),
                               ("left", 1.2, 0.45), ("right", 1.2, 0.45), ("left", 1.5, 0.6), ("right", 1.5, 0.6),
                               ("left", 1.8, 0.75), ("right", 1.8, 0.75)]
    # off the last tread the feet pass each other again; the last step closes beside the other foot
    assert _xz(plan)[12:] == [("left", 2.0625, 0.9), ("right", 2.2625, 0.9), ("left", 2.2625, 0.9)]
    check_plan(plan, WALK, FOOT, UP)


@pytest.mark.parametrize("gait, expected", [
    ("step-over", [("left", 1.9375, 0.45), ("right", 2.2, 0.3), ("left", 2.5, 0.15), ("right", 2.7625, 0.0)]),
    ("step-to", [("left", 1.9375, 0.45), ("right", 2.2, 0.3), ("left", 2.2, 0.3), ("right", 2.5, 0.15),
                 ("left", 2.5, 0.15), ("right", 2.7625, 0.0)]),
])
def test_down_the_stairs_both_gaits(gait, expected):
    plan = straight_on(20, 0.2, WALK, FOOT, UP_AND_DOWN, gait=gait)
    xz = _xz(plan)
    first = next(i for i, s in enumerate(xz) if s[1] == 1.9375)  # the landing's last place before the riser
    assert xz[first:first + len(expected)] == expected
    check_plan(plan, WALK, FOOT, UP_AND_DOWN)


def test_a_generator_table_with_a_gait_on_a_terrain():
    data = {"generator": {"kind": "straight", "n_steps": 14, "step_length_m": 0.2, "gait": "step-to"}}
    assert plan_from_dict(data, WALK, FOOT, terrain=UP) == straight_on(14, 0.2, WALK, FOOT, UP, gait="step-to")
    # without stairs the gait changes nothing
    assert plan_from_dict(data, WALK, FOOT) == straight(14, 0.2, WALK)
    with pytest.raises(UserError, match=r"generator.gait must be one of step-over, step-to, got 'stepto' "
                                        r"\(did you mean 'step-to'\?\)"):
        plan_from_dict({"generator": {**data["generator"], "gait": "stepto"}}, WALK, FOOT, terrain=UP)


def test_on_a_slope_the_nominal_step_with_no_sole_across_its_foot_or_top():
    slope = Terrain(slopes=(Slope(start_x_m=0.5, length_m=2.0, angle_deg=10.0),))
    plan = straight_on(16, 0.2, WALK, FOOT, slope)
    xs = [round(st.pose.x_m, 4) for st in plan.steps]
    # up to the foot of the slope's last place (0.5 - 0.1125), its first (0.5 + 0.1125), then 0.2 m
    assert xs[:5] == [0.2, 0.3875, 0.6125, 0.8125, 1.0125]
    assert xs[10:13] == [2.2125, 2.3875, 2.6125]  # its top at x = 2.5 likewise
    check_plan(plan, WALK, FOOT, slope)
    for st in plan.steps:
        assert len(slope.sole_patches(st.pose, FOOT.on(st.side))) == 1


def test_backward_down_the_stairs_one_walked_up():
    plan = straight_on(6, -0.2, WALK, FOOT, UP, start=ContactPose(2.5, 0.0, 0.0))
    # from the top landing backwards: mirrored zones, its last place before the riser at 1.95,
    # then the tread centres 1.8, 1.5 going down
    assert _xz(plan)[:5] == [("left", 2.3, 0.9), ("right", 2.1, 0.9), ("left", 2.0625, 0.9), ("right", 1.8, 0.75),
                             ("left", 1.5, 0.6)]
    check_plan(plan, WALK, FOOT, UP)


def test_a_tread_too_short_for_the_sole_is_an_error_naming_it():
    with pytest.raises(UserError, match=r"^stairs\[0\].tread\[0\] is 0.22 m deep, shorter than the sole "
                                        r"\(0.205 m\) plus 2 cm: no foot fits on it$"):
        straight_on(4, 0.2, WALK, FOOT, Terrain(stairs=(Stairs(0.45, 0.15, 0.22, 3),)))
    zones = walking_zones(Terrain(stairs=(Stairs(0.45, 0.15, 0.225, 3),)), 1.0, 0.205)  # just fits
    assert [z.name for z in zones] == ["floor", "stairs[0].tread[0]", "stairs[0].tread[1]", "stairs[0].landing"]


def test_turned_or_mixed_walks_on_stairs_are_errors():
    with pytest.raises(UserError, match="start_yaw_rad must be 0, got 0.1"):
        plan_from_dict({"generator": {"kind": "straight", "n_steps": 4, "step_length_m": 0.2, "start_yaw_rad": 0.1}},
                       WALK, FOOT, terrain=UP)
    with pytest.raises(UserError, match="non-zero and of one sign"):
        straight_on(2, [0.2, -0.2], WALK, FOOT, UP, close=False)


def test_boxes_only_keep_the_nominal_steps_and_put_them_on_the_tops():
    boxes = Terrain(boxes=(Box(center_xy_m=(0.4, 0.085), size_xy_m=(0.3, 0.16), top_z_m=0.05),))
    plan = straight_on(2, 0.4, WALK, FOOT, boxes, close=False)
    assert [(st.pose.x_m, st.pose.z_m) for st in plan.steps] == [(0.4, 0.05), (0.8, 0.0)]


# ---- the approach to a staircase ----

STAIRS_6 = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
"""Six risers of 0.15 m on 0.30 m treads from x 0.45: the first tread's centre is at x 0.60."""


def _xs6(plan):
    return [round(st.pose.x_m, 4) for st in plan.steps]


def test_step_over_approach_leaves_the_trailing_foot_room_behind_the_first_riser():
    plan = straight_on(10, 0.2, TL_WALK, TL_FOOT, STAIRS_6)
    xs = _xs6(plan)
    # left 0.2, then the right stops step_length_max_m (0.3) short of the first tread's centre
    # rather than at the last place before the riser (0.45 - 0.01 - 0.1025 = 0.3375)
    assert xs[:4] == [0.2, 0.3, 0.6, 0.9]
    assert 0.45 - (xs[1] + TL_FOOT.length_m / 2) == pytest.approx(0.0475)
    assert [st.pose.z_m for st in plan.steps[:4]] == pytest.approx([0.0, 0.0, 0.15, 0.30])
    assert xs[2] - xs[1] == pytest.approx(TL_WALK.step_length_max_m)


def test_step_to_approach_keeps_the_last_place_before_the_riser():
    plan = straight_on(13, 0.2, TL_WALK, TL_FOOT, STAIRS_6, gait="step-to")
    xs = _xs6(plan)
    assert xs[:4] == [0.2, pytest.approx(0.45 - SOLE_MARGIN_M - TL_FOOT.length_m / 2), 0.6, 0.6]


def test_an_approach_already_within_reach_steps_onto_the_tread():
    near = Terrain(stairs=(Stairs(start_x_m=0.30, rise_m=0.15, tread_m=0.30, count=3),))
    xs = _xs6(straight_on(6, 0.2, TL_WALK, TL_FOOT, near))
    # tread centre 0.45: 0.45 from the start, beyond reach; then 0.15 short of it, then onto it
    assert xs[:3] == [0.15, 0.45, 0.75]


def test_down_a_staircase_the_approach_keeps_the_last_place_before_the_edge():
    down = Terrain(boxes=(Box(center_xy_m=(-0.55, 0.0), size_xy_m=(2.0, 2.0), top_z_m=0.9),),
                       stairs=(Stairs(start_x_m=0.45, rise_m=-0.15, tread_m=0.30, count=6),))
    xs = _xs6(straight_on(10, 0.2, TL_WALK, TL_FOOT, down))
    assert xs[:3] == [0.2, pytest.approx(0.45 - SOLE_MARGIN_M - TL_FOOT.length_m / 2), 0.6]
