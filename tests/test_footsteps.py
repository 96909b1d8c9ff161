"""Footstep plans: desired ZMP, timeline, generators, limits, replanning, TOML."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan, Pose2D, transform_plan, transform_steps
from humanoid_walk.plan.generators import curve, lateral, stand, straight, turn
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.plan_file import load_plan_toml, plan_to_toml
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.timeline import SINGLE, PlanTimeline
from humanoid_walk.robot.description import FootGeometry, WalkParams

FOOT = FootGeometry(length_m=0.205, width_m=0.122)
WALK = WalkParams(com_height_m=0.87, foot_spacing_m=0.17, step_height_m=0.05,
                  single_support_s=0.7, double_support_s=0.1, step_length_max_m=0.3,
                  step_width_min_m=0.12, step_width_max_m=0.4, step_yaw_max_rad=0.5)
DT = 0.005


def zmp_at(dz, t):
    return dz.zmp_xy_m[int(round(t / dz.dt_s))]


# ---- desired ZMP and timeline ----------------------------------------------------------------


def test_plan_to_zmp_values_at_known_times():
    plan = straight(4, 0.2, WALK)  # left 0.2, right 0.4, left 0.6, right closes at 0.6
    dz = plan_to_zmp(plan, FOOT, DT)
    assert dz.t_s[-1] == pytest.approx(1.0 + 4 * 0.8 + 0.1 + 1.0)
    np.testing.assert_allclose(zmp_at(dz, 0.5), [0.0, 0.0], atol=1e-12)  # start hold: middle
    np.testing.assert_allclose(zmp_at(dz, 1.05), [0.0, -0.0425], atol=1e-12)  # half-way to right
    np.testing.assert_allclose(zmp_at(dz, 1.1), [0.0, -0.085], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 1.5), [0.0, -0.085], atol=1e-12)  # step 0: right supports
    np.testing.assert_allclose(zmp_at(dz, 1.85), [0.1, 0.0], atol=1e-12)  # transfer to left (0.2)
    np.testing.assert_allclose(zmp_at(dz, 2.3), [0.2, 0.085], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 3.1), [0.4, -0.085], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 3.9), [0.6, 0.085], atol=1e-12)  # step 3: left supports
    np.testing.assert_allclose(zmp_at(dz, 4.6), [0.6, 0.0], atol=1e-12)  # final middle
    np.testing.assert_allclose(dz.zmp_xy_m[-1], [0.6, 0.0], atol=1e-12)
    assert dz.single_support[int(round(1.5 / DT))] and not dz.single_support[int(round(1.05 / DT))]


def test_zmp_uses_sole_centre_offset_rotated_by_yaw():
    foot = FootGeometry(0.205, 0.122, offset_x_m=0.02, offset_y_m=0.0)
    # facing +y, the right foot is on the +x side; step the left foot 0.2 m ahead (+y)
    left, right = Pose2D(-0.1, 0.0, math.pi / 2), Pose2D(0.1, 0.0, math.pi / 2)
    plan = FootstepPlan(left, right, [Footstep("left", Pose2D(-0.1, 0.2, math.pi / 2), 0.7, 0.1)])
    dz = plan_to_zmp(plan, foot, DT)
    np.testing.assert_allclose(zmp_at(dz, 0.5), [0.0, 0.02], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 1.4), [0.1, 0.02], atol=1e-12)  # right sole centre
    np.testing.assert_allclose(dz.zmp_xy_m[-1], [0.0, 0.12], atol=1e-12)


def test_timeline_phases_labels_and_poses():
    plan = straight(4, 0.2, WALK)
    tl = PlanTimeline(plan, DT)
    dz = plan_to_zmp(plan, FOOT, DT)
    assert tl.n_samples == len(dz.t_s)
    np.testing.assert_array_equal(tl.phase_code == SINGLE, dz.single_support)
    ph = tl.at(1.5)
    assert (ph.kind, ph.step_index, ph.support_side, ph.swing_side, ph.support_label) == \
        ("single", 0, "right", "left", "right")
    assert ph.start_s == pytest.approx(1.1) and ph.end_s == pytest.approx(1.8)
    assert ph.left_start == Pose2D(0.0, 0.085, 0.0) and ph.target == plan.steps[0].pose
    assert ph.swing_start == plan.left_start and ph.support_pose == plan.right_start
    ph = tl.at(1.85)  # double support before step 1 (right foot will swing)
    assert (ph.kind, ph.step_index, ph.support_side, ph.swing_side, ph.support_label) == \
        ("double", 1, "left", "right", "double")
    assert ph.left_start == plan.steps[0].pose
    assert tl.at(0.3).step_index == -1 and tl.at(0.3).target is None
    end = tl.at(100.0)
    assert end.step_index == 4 and (end.left_start, end.right_start) == plan.final_feet
    labels = tl.support_planned
    assert labels[int(round(1.5 / DT))] == "right" and labels[int(round(2.3 / DT))] == "left"
    assert labels[0] == "double" and labels[-1] == "double"
    assert set(np.unique(labels)) == {"double", "left", "right"}
    np.testing.assert_allclose(tl.single_start_s, [1.1, 1.9, 2.7, 3.5])
    np.testing.assert_allclose(tl.single_end_s, [1.8, 2.6, 3.4, 4.2])
    assert tl.sample(tl.index(2.3)) is tl.at(2.3)
    assert tl.step_phase(2)[1].kind == "single" and tl.step_phase(2)[1].step_index == 2


# ---- generators -------------------------------------------------------------------------------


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


# ---- validation -------------------------------------------------------------------------------


def _plan_with(pose: Pose2D, side="left", index=2, **durations) -> FootstepPlan:
    """A 4-step straight plan whose step `index` is replaced (support from the earlier steps)."""
    base = straight(4, 0.2, WALK)
    steps = list(base.steps)
    old = steps[index]
    steps[index] = Footstep(side, pose, durations.get("ss", old.single_support_s),
                            durations.get("ds", old.double_support_s))
    return replace(base, steps=steps)


@pytest.mark.parametrize("pose, message", [
    (Pose2D(0.75, 0.085), r"step 2 \(left foot\): step length 0.35 m .* step_length_max_m 0.3"),
    (Pose2D(0.45, -0.185), r"step 2 \(left foot\): feet cross"),
    (Pose2D(0.6, 0.0), r"step 2 \(left foot\): lateral distance 0.085 m is under step_width_min_m 0.12"),
    (Pose2D(0.6, 0.4), r"step 2 \(left foot\): lateral distance 0.485 m is over step_width_max_m 0.4"),
    (Pose2D(0.6, 0.085, 0.6), r"step 2 \(left foot\): yaw change 0.6 rad .* step_yaw_max_rad 0.5"),
    (Pose2D(0.6, 0.085, -0.6), r"step 2 \(left foot\): yaw change -0.6 rad"),
    (Pose2D(math.nan, 0.085), r"step 2 \(left foot\): pose .* not finite"),
])
def test_check_plan_rejects_bad_steps(pose, message):
    plan = _plan_with(pose)
    with pytest.raises(UserError, match=message):
        check_plan(plan, WALK, FOOT)


def test_check_plan_rejects_overlap_durations_and_start():
    loose = replace(WALK, step_width_min_m=0.05)
    # 0.13 m apart sideways but turned 0.45 rad in: the toe corner reaches into the other foot
    plan = _plan_with(Pose2D(0.4, 0.045, -0.45), index=2)
    with pytest.raises(UserError, match=r"step 2 \(left foot\): the foot rectangles overlap"):
        check_plan(plan, loose, FOOT)
    check_plan(_plan_with(Pose2D(0.4, 0.045, 0.0)), loose, FOOT)  # same place, parallel: fine
    with pytest.raises(UserError, match=r"step 1 \(right foot\): single_support_s must be > 0, got 0"):
        check_plan(_plan_with(Pose2D(0.4, -0.085), side="right", index=1, ss=0.0), WALK, FOOT)
    with pytest.raises(UserError, match=r"step 3 \(right foot\): double_support_s must be > 0, got nan"):
        check_plan(_plan_with(Pose2D(0.6, -0.085), side="right", index=3, ds=math.nan), WALK, FOOT)
    with pytest.raises(UserError, match=r"step 0 \(left foot\): single_support_s must be > 0, got -0.1"):
        check_plan(_plan_with(Pose2D(0.2, 0.085), index=0, ss=-0.1), WALK, FOOT)
    base = straight(4, 0.2, WALK)
    with pytest.raises(UserError, match="end_double_support_s must be > 0"):
        check_plan(replace(base, end_double_support_s=0.0), WALK, FOOT)
    with pytest.raises(UserError, match="start stance: feet cross"):
        check_plan(replace(base, left_start=Pose2D(0, -0.2)), WALK, FOOT)
    with pytest.raises(UserError, match="left_start pose .* not finite"):
        check_plan(replace(base, left_start=Pose2D(0, math.inf)), WALK, FOOT)
    with pytest.raises(UserError, match="side 'middle'"):
        Footstep("middle", Pose2D(0, 0), 0.7, 0.1)
    # a plan too long for the robot: every generator output is checked the same way
    with pytest.raises(UserError, match=r"step 0 \(left foot\): step length 0.35"):
        check_plan(straight(4, 0.35, WALK), WALK, FOOT)


# ---- replanning -------------------------------------------------------------------------------


def _sidestep_steps(plan: FootstepPlan, first: int) -> list[Footstep]:
    """Steps from `first` that walk diagonally left (the lead foot out by 0.08 m)."""
    left, right = plan.feet_before(first)
    feet = {"left": left, "right": right}
    side = plan.steps[first].side
    out = []
    for j in range(6):
        sup = feet["right" if side == "left" else "left"]
        lat = 0.25 if side == "left" else -0.17
        pose = sup.offset(0.15 if j < 5 else 0.0, lat)
        feet[side] = pose
        out.append(Footstep(side, pose, 0.6, 0.2))
        side = "right" if side == "left" else "left"
    return out


def test_replan_keeps_the_past_at_a_step_boundary():
    plan = straight(16, 0.2, WALK)
    t = 3.4  # end of step 2's single support = start of step 3's double support
    new = _sidestep_steps(plan, 3)
    re = replace_steps_after(plan, t, new, DT)
    check_plan(re, WALK, FOOT)
    assert re.steps[:3] == plan.steps[:3] and list(re.steps[3:]) == new
    a, b = plan_to_zmp(plan, FOOT, DT), plan_to_zmp(re, FOOT, DT)
    k = int(round(t / DT))
    np.testing.assert_array_equal(a.zmp_xy_m[:k + 1], b.zmp_xy_m[:k + 1])
    assert not np.allclose(a.zmp_xy_m[k + 1:k + 40], b.zmp_xy_m[k + 1:k + 40])
    ta, tb = PlanTimeline(plan, DT), PlanTimeline(re, DT)
    np.testing.assert_array_equal(ta.support_planned[:k], tb.support_planned[:k])
    np.testing.assert_array_equal(ta.step_index[:k], tb.step_index[:k])


def test_replan_during_single_support_keeps_the_swinging_step():
    plan = straight(16, 0.2, WALK)
    t = 3.0  # step 2 in single support (2.7 - 3.4 s)
    re = replace_steps_after(plan, t, _sidestep_steps(plan, 3), DT)
    assert re.steps[:3] == plan.steps[:3] and re.steps[3] != plan.steps[3]
    k = int(round(t / DT))
    a, b = plan_to_zmp(plan, FOOT, DT), plan_to_zmp(re, FOOT, DT)
    np.testing.assert_array_equal(a.zmp_xy_m[:k], b.zmp_xy_m[:k])
    # the same time grid up to the end of the kept swing
    k_end = int(round(3.4 / DT))
    np.testing.assert_array_equal(a.zmp_xy_m[:k_end + 1], b.zmp_xy_m[:k_end + 1])


def test_replan_during_double_support():
    plan = straight(16, 0.2, WALK)
    t = 3.45  # step 3's double support (3.4 - 3.5 s), ZMP shifting onto the left foot
    new = _sidestep_steps(plan, 3)  # starts with the right foot, as step 3 does
    re = replace_steps_after(plan, t, new, DT)
    assert re.steps[3].double_support_s == plan.steps[3].double_support_s == 0.1
    assert re.steps[3].pose == new[0].pose and re.steps[3].single_support_s == 0.6
    k = int(round(t / DT))
    a, b = plan_to_zmp(plan, FOOT, DT), plan_to_zmp(re, FOOT, DT)
    np.testing.assert_array_equal(a.zmp_xy_m[:k + 1], b.zmp_xy_m[:k + 1])
    wrong = [Footstep("left", Pose2D(0.75, 0.085), 0.7, 0.1)]
    with pytest.raises(UserError, match="step 3 is in its double support .* must swing the right foot"):
        replace_steps_after(plan, t, wrong, DT)
    with pytest.raises(UserError, match="too late"):
        replace_steps_after(plan, plan.duration_s - 0.5, new, DT)
    assert replace_steps_after(plan, plan.duration_s - 0.5, [], DT) is plan
    stop = replace_steps_after(plan, 3.4, [], DT)  # stop after step 2: final transfer at 3.4 s
    assert len(stop.steps) == 3 and stop.duration_s == pytest.approx(3.4 + 0.1 + 1.0)


# ---- TOML -------------------------------------------------------------------------------------


def test_toml_round_trip(tmp_path):
    plan = turn(math.pi / 2, WALK, single_support_s=[0.7, 0.8, 0.9, 1.0, 0.7, 0.8, 0.9, 1.0])
    path = tmp_path / "plan.toml"
    path.write_text(plan_to_toml(plan))
    back = load_plan_toml(path, WALK, FOOT)
    assert back == plan
    np.testing.assert_array_equal(plan_to_zmp(back, FOOT, DT).zmp_xy_m, plan_to_zmp(plan, FOOT, DT).zmp_xy_m)


def test_toml_defaults_and_generator(tmp_path):
    p = tmp_path / "p.toml"
    p.write_text('start_hold_s = 0.5\nsingle_support_s = 0.9\n'
                 '[[steps]]\nside = "left"\nx_m = 0.2\ny_m = 0.085\n'
                 '[[steps]]\nside = "right"\nx_m = 0.2\ny_m = -0.085\ndouble_support_s = 0.3\n')
    plan = load_plan_toml(p, WALK, FOOT)
    assert plan.left_start == Pose2D(0.0, 0.085, 0.0) and plan.start_hold_s == 0.5
    assert [(s.single_support_s, s.double_support_s) for s in plan.steps] == [(0.9, 0.1), (0.9, 0.3)]
    p.write_text('[generator]\nkind = "straight"\nn_steps = 16\nstep_length_m = 0.2\n')
    assert load_plan_toml(p, WALK, FOOT) == straight(16, 0.2, WALK)
    p.write_text('[generator]\nkind = "turn"\ntotal_yaw_deg = 90\nstart_x_m = 1.0\n')
    assert load_plan_toml(p, WALK, FOOT).final_feet[0].yaw_rad == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("text, message", [
    ('[[steps]]\nside = "left"\ny_m = 0.085\n', r"steps\[0\] \(step 0\): missing key 'x_m'"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\nheight = 1\n', r"step 0\): unknown key 'height'"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\n[[steps]]\nside = "right"\nx_m = nan\ny_m = 0\n',
     r"steps\[1\] \(step 1\).x_m must be finite, got nan"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\nsingle_support_s = 0\n',
     r"step 0\).single_support_s must be > 0, got 0"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\ndouble_support_s = -0.1\n',
     r"step 0\).double_support_s must be > 0"),
    ('[[steps]]\nside = "up"\nx_m = 0.1\ny_m = 0.085\n', r"step 0\).side must be 'left' or 'right'"),
    ('end_hold_s = -1\n[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\n', r"end_hold_s must be >= 0"),
    ('speed = 1\n[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\n', r"unknown key 'speed'"),
    ('start_hold_s = 1.0\n', r"missing \[\[steps\]\]"),
    ('[[steps]]\nside = "left"\nx_m = 0.5\ny_m = 0.085\n', r"step 0 \(left foot\): step length 0.5 m"),
    ('[generator]\nkind = "straight"\nn_steps = 4\n', r"kind 'straight'\): missing key 'step_length_m'"),
    ('[generator]\nkind = "hop"\n', r"kind must be one of"),
    ('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.2\nspeed = 2\n', r"unknown key 'speed'"),
    ('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.2\nsingle_support_s = 0\n',
     r"generator.single_support_s must be > 0"),
    ('[generator]\nkind = "straight"\nn_steps = 2\nstep_length_m = 0.2\nsingle_support_s = [0.5, nan]\n',
     r"single_support_s\[1\] must be finite"),
    ('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.2\n[[steps]]\nside = "left"\n',
     r"'steps' cannot be combined with \[generator\]"),
])
def test_toml_errors_name_the_key_and_step(tmp_path, text, message):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(UserError, match=message):
        load_plan_toml(p, WALK, FOOT)


def test_toml_file_errors(tmp_path):
    with pytest.raises(UserError, match="plan file not found"):
        load_plan_toml(tmp_path / "none.toml", WALK, FOOT)
    p = tmp_path / "broken.toml"
    p.write_text("steps = [\n")
    with pytest.raises(UserError, match="not valid TOML"):
        load_plan_toml(p, WALK, FOOT)


def test_transform_plan_moves_the_zmp_rigidly():
    plan = curve(6, 0.15, WALK, radius_m=1.0)
    frame = Pose2D(1.0, -2.0, 0.7)
    moved = transform_plan(plan, frame)
    check_plan(moved, WALK, FOOT)
    a, b = plan_to_zmp(plan, FOOT, DT).zmp_xy_m, plan_to_zmp(moved, FOOT, DT).zmp_xy_m
    c, s = math.cos(0.7), math.sin(0.7)
    np.testing.assert_allclose(b, a @ np.array([[c, s], [-s, c]]) + (1.0, -2.0), atol=1e-12)
    assert moved.final_feet[0].yaw_rad == pytest.approx(plan.final_feet[0].yaw_rad + 0.7)
    assert transform_steps(plan.steps, frame) == list(moved.steps)


def test_replan_at_lift_off_keeps_the_step_that_lifts():
    plan = straight(16, 0.2, WALK)
    t = 3.5  # step 3's single support starts on this tick: its swing has started
    re = replace_steps_after(plan, t, _sidestep_steps(plan, 4), DT)
    assert re.steps[:4] == plan.steps[:4] and re.steps[4] != plan.steps[4]
    check_plan(re, WALK, FOOT)
    k_land = int(round(4.2 / DT))  # step 3 lands: everything up to there is unchanged
    a, b = plan_to_zmp(plan, FOOT, DT), plan_to_zmp(re, FOOT, DT)
    np.testing.assert_array_equal(a.zmp_xy_m[:k_land + 1], b.zmp_xy_m[:k_land + 1])
    # a replan one tick earlier may still change step 3 (its double support is complete)
    early = replace_steps_after(plan, t - DT, _sidestep_steps(plan, 3), DT)
    assert early.steps[3] != plan.steps[3] and early.steps[3].double_support_s == 0.1
