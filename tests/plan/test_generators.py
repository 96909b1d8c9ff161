"""Footstep plans from a few parameters: straight, turn, curve, lateral, stand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.generators import curve, lateral, stand, straight, turn
from humanoid_walk.plan.limits import check_plan
from tests.plan.talos_like import DT, FOOT, WALK


def test_straight_forward_backward_and_lists():
    plan = straight(16, 0.2, WALK)
    check_plan(plan, WALK, FOOT)
    left, right = plan.final_feet
    assert left.x_m == pytest.approx(3.0) and right.x_m == pytest.approx(3.0)
    assert plan.distance_m() == pytest.approx(3.0)
    assert [s.side for s in plan.steps[:3]] == ["left", "right", "left"]
    back = straight(6, -0.15, WALK, first_side="right")
    check_plan(back, WALK, FOOT)
    assert back.final_feet[0].x_m == pytest.approx(-0.75) and back.steps[0].side == "right"
    var = straight(3, [0.1, 0.25, 0.0], WALK, foot_spacing_m=[0.2, 0.25, 0.17],
                   single_support_s=[0.9, 1.8, 0.5], double_support_s=0.3)
    assert [s.pose.x_m for s in var.steps] == pytest.approx([0.1, 0.35, 0.35])
    assert [s.pose.y_m for s in var.steps] == pytest.approx([0.115, -0.135, 0.035])
    assert [s.single_support_s for s in var.steps] == [0.9, 1.8, 0.5]
    with pytest.raises(UserError, match="single_support_s lists 2 values for 3 steps"):
        straight(3, 0.1, WALK, single_support_s=[0.5, 0.6])


def test_turn_in_place_reaches_90_degrees_with_feet_apart():
    plan = turn(math.pi / 2, WALK)
    check_plan(plan, WALK, FOOT)
    assert len(plan.steps) == 8  # 4 pairs of 22.5 deg under the 0.5 rad limit
    left, right = plan.final_feet
    assert left.yaw_rad == pytest.approx(math.pi / 2) and right.yaw_rad == pytest.approx(math.pi / 2)
    np.testing.assert_allclose([left.x_m, left.y_m], [-0.085, 0.0], atol=1e-12)
    np.testing.assert_allclose([right.x_m, right.y_m], [0.085, 0.0], atol=1e-12)
    for st in plan.steps:  # every pose at half the spacing from the turning centre
        assert math.hypot(st.pose.x_m, st.pose.y_m) == pytest.approx(0.085)
    right_turn = turn(-math.radians(60), WALK, yaw_per_step_rad=0.3)
    check_plan(right_turn, WALK, FOOT)
    assert right_turn.steps[0].side == "right" and len(right_turn.steps) == 8
    assert right_turn.final_feet[1].yaw_rad == pytest.approx(-math.radians(60))


def test_curve_poses_lie_on_the_circle():
    R, L, w = 1.0, 0.15, WALK.foot_spacing_m
    plan = curve(12, L, WALK, radius_m=R)
    check_plan(plan, WALK, FOOT)
    for i, st in enumerate(plan.steps):
        r = math.hypot(st.pose.x_m - 0.0, st.pose.y_m - R)
        assert r == pytest.approx(R - w / 2 if st.side == "left" else R + w / 2, abs=1e-12)
        th = L / R * min(i + 1, 11)
        assert st.pose.yaw_rad == pytest.approx(th)  # heading tangent to the circle
        # the foot sits on the radius through its heading
        assert math.atan2(st.pose.x_m, R - st.pose.y_m) == pytest.approx(th)
    assert plan.final_feet[0].yaw_rad == pytest.approx(1.65)
    same = curve(12, L, WALK, yaw_per_step_rad=0.15)
    assert same.steps == plan.steps
    mirror = curve(12, L, WALK, radius_m=-R, first_side="right")
    for a, b in zip(plan.steps, mirror.steps):
        assert (b.pose.x_m, b.pose.y_m, b.pose.yaw_rad) == pytest.approx(
            (a.pose.x_m, -a.pose.y_m, -a.pose.yaw_rad))
    with pytest.raises(UserError, match="exactly one of radius_m and yaw_per_step_rad"):
        curve(4, L, WALK)


def test_lateral_and_stand():
    plan = lateral(6, 0.1, WALK)
    check_plan(plan, WALK, FOOT)
    left, right = plan.final_feet
    assert left.y_m == pytest.approx(0.385) and right.y_m == pytest.approx(0.215)
    assert [s.side for s in plan.steps[:2]] == ["left", "right"]
    assert lateral(2, -0.05, WALK).steps[0].side == "right"
    with pytest.raises(UserError, match="even"):
        lateral(3, 0.1, WALK)
    st = stand(5.0, WALK)
    assert st.steps == () and st.duration_s == pytest.approx(5.0)
    dz = plan_to_zmp(st, FOOT, DT)
    np.testing.assert_allclose(dz.zmp_xy_m, 0.0, atol=1e-12)
    assert not dz.single_support.any()
