"""check_plan: every step against the robot's reach, overlap and duration limits; nearest_feasible_pose:
the pose nearest a target that check_plan accepts."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose, wrap_angle
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.limits import check_plan, nearest_feasible_pose
from humanoid_walk.robot.description import FootGeometry
from tests.plan.talos_like import FOOT, WALK


def _plan_with(pose: ContactPose, side="left", index=2, **durations) -> FootstepPlan:
    """A 4-step straight plan whose step `index` is replaced (support from the earlier steps)."""
    base = straight(4, 0.2, WALK)
    steps = list(base.steps)
    old = steps[index]
    steps[index] = Footstep(side, pose, durations.get("ss", old.single_support_s),
                            durations.get("ds", old.double_support_s))
    return replace(base, steps=steps)


@pytest.mark.parametrize("pose, message", [
    (ContactPose(0.75, 0.085), r"step 3 \(left foot\): step length 0.35 m .* step_length_max_m 0.3"),
    (ContactPose(0.45, -0.185), r"step 3 \(left foot\): feet cross"),
    (ContactPose(0.6, 0.0), r"step 3 \(left foot\): lateral distance 0.085 m is under step_width_min_m 0.12"),
    (ContactPose(0.6, 0.4), r"step 3 \(left foot\): lateral distance 0.485 m is over step_width_max_m 0.4"),
    (ContactPose(0.6, 0.085, 0.6), r"step 3 \(left foot\): yaw change 0.6 rad .* step_yaw_max_rad 0.5"),
    (ContactPose(0.6, 0.085, -0.6), r"step 3 \(left foot\): yaw change -0.6 rad"),
    (ContactPose(math.nan, 0.085), r"step 3 \(left foot\): pose .* not finite"),
])
def test_check_plan_rejects_bad_steps(pose, message):
    plan = _plan_with(pose)
    with pytest.raises(UserError, match=message):
        check_plan(plan, WALK, FOOT)


def test_check_plan_rejects_overlap_durations_and_start():
    loose = replace(WALK, step_width_min_m=0.05)
    # 0.13 m apart sideways but turned 0.45 rad in: the toe corner reaches into the other foot
    plan = _plan_with(ContactPose(0.4, 0.045, -0.45), index=2)
    with pytest.raises(UserError, match=r"step 3 \(left foot\): the foot rectangles overlap"):
        check_plan(plan, loose, FOOT)
    check_plan(_plan_with(ContactPose(0.4, 0.045, 0.0)), loose, FOOT)  # same place, parallel: fine
    with pytest.raises(UserError, match=r"step 2 \(right foot\): single_support_s must be > 0, got 0"):
        check_plan(_plan_with(ContactPose(0.4, -0.085), side="right", index=1, ss=0.0), WALK, FOOT)
    with pytest.raises(UserError, match=r"step 4 \(right foot\): double_support_s must be > 0, got nan"):
        check_plan(_plan_with(ContactPose(0.6, -0.085), side="right", index=3, ds=math.nan), WALK, FOOT)
    with pytest.raises(UserError, match=r"step 1 \(left foot\): single_support_s must be > 0, got -0.1"):
        check_plan(_plan_with(ContactPose(0.2, 0.085), index=0, ss=-0.1), WALK, FOOT)
    base = straight(4, 0.2, WALK)
    with pytest.raises(UserError, match="end_double_support_s must be > 0"):
        check_plan(replace(base, end_double_support_s=0.0), WALK, FOOT)
    with pytest.raises(UserError, match="start stance: feet cross"):
        check_plan(replace(base, left_start=ContactPose(0, -0.2)), WALK, FOOT)
    with pytest.raises(UserError, match="left_start pose .* not finite"):
        check_plan(replace(base, left_start=ContactPose(0, math.inf)), WALK, FOOT)
    with pytest.raises(UserError, match="side 'middle'"):
        Footstep("middle", ContactPose(0, 0), 0.7, 0.1)
    # a plan too long for the robot: every generator output is checked the same way
    with pytest.raises(UserError, match=r"step 1 \(left foot\): step length 0.35"):
        check_plan(straight(4, 0.35, WALK), WALK, FOOT)


# ---- nearest_feasible_pose --------------------------------------------------------------------

OFFSET_FOOT = FootGeometry(length_m=0.18, width_m=0.07, offset_x_m=0.035, offset_y_m=0.005)
"""A G1-like sole whose centre is ahead of the sole frame (and a little to the left)."""


def _one_step(side: str, support: ContactPose, pose: ContactPose) -> FootstepPlan:
    """A one-step plan: the `side` foot steps to `pose` beside `support` (start stance 0.17 m apart)."""
    if side == "left":
        return FootstepPlan(support.offset(0.0, 0.17), support, [Footstep("left", pose, 0.7, 0.1)])
    return FootstepPlan(support, support.offset(0.0, -0.17), [Footstep("right", pose, 0.7, 0.1)])


def _feasible(side: str, support: ContactPose, pose: ContactPose, foot: FootGeometry) -> bool:
    try:
        check_plan(_one_step(side, support, pose), WALK, foot)
    except UserError:
        return False
    return True


def _same_pose(a: ContactPose, b: ContactPose) -> float:
    return max(abs(a.x_m - b.x_m), abs(a.y_m - b.y_m), abs(wrap_angle(a.yaw_rad - b.yaw_rad)))


@pytest.mark.parametrize("foot", [FOOT, OFFSET_FOOT], ids=["talos-like", "offset-sole"])
def test_nearest_feasible_pose_passes_check_plan(foot):
    rng = np.random.default_rng(1)
    counts = {"none": 0, "moved": 0, "kept": 0}
    for yaw in (0.0, 0.5, -2.0, 3.1):
        support = ContactPose(0.3, -0.2, yaw)
        for side in ("left", "right"):
            for _ in range(150):
                rel = rng.uniform((-0.5, -0.6, -1.2), (0.5, 0.6, 1.2))
                target = support.offset(*rel)
                target = ContactPose(target.x_m, target.y_m, target.yaw_rad + 2 * math.pi * rng.integers(-1, 2))
                pose = nearest_feasible_pose(target, side, support, WALK, foot)
                if pose is None:
                    counts["none"] += 1
                    assert not _feasible(side, support, target, foot)
                    continue
                check_plan(_one_step(side, support, pose), WALK, foot)
                # within the limits box around the support sole centre
                other = "right" if side == "left" else "left"  # the right sole's offset mirrors the left's
                sc, pc = np.array(pose.sole_centre(foot.on(side))), np.array(support.sole_centre(foot.on(other)))
                d = ContactPose(*sc, pose.yaw_rad).relative_to(ContactPose(*pc, support.yaw_rad))
                assert abs(d.x_m) <= WALK.step_length_max_m + 1e-12
                assert WALK.step_width_min_m - 1e-12 <= abs(d.y_m) <= WALK.step_width_max_m + 1e-12
                assert abs(d.yaw_rad) <= WALK.step_yaw_max_rad + 1e-12
                counts["kept" if _same_pose(pose, target) < 1e-9 else "moved"] += 1
    assert counts["moved"] > 600 and counts["kept"] > 50  # both kinds were exercised
    if foot is OFFSET_FOOT:
        assert counts["none"] == 0  # a narrow sole never overlaps at the width limit


@pytest.mark.parametrize("foot", [FOOT, OFFSET_FOOT], ids=["talos-like", "offset-sole"])
def test_nearest_feasible_pose_returns_a_feasible_target_unchanged(foot):
    rng = np.random.default_rng(2)
    n = 0
    for yaw in (0.0, 0.5, -2.0, 3.1):
        support = ContactPose(-0.1, 0.4, yaw)
        for side in ("left", "right"):
            sign = 1.0 if side == "left" else -1.0
            for _ in range(100):
                dx, lat, dyaw = rng.uniform((-0.3, 0.12, -0.5), (0.3, 0.4, 0.5))
                # a pose whose sole centre is there in the support sole's frame
                centre = ContactPose(*support.sole_centre(foot), support.yaw_rad).offset(dx, sign * lat, dyaw)
                target = centre.offset(-foot.offset_x_m, -foot.offset_y_m)
                if not _feasible(side, support, target, foot):
                    continue  # overlapping
                n += 1
                pose = nearest_feasible_pose(target, side, support, WALK, foot)
                assert pose is not None and _same_pose(pose, target) < 1e-9
    assert n > 600


def test_nearest_feasible_pose_examples():
    support = ContactPose(1.0, 0.5, 0.5)  # a right foot, turned 0.5 rad
    # too long: clipped to 0.3 m along the support foot, the rest kept
    got = nearest_feasible_pose(support.offset(0.45, 0.2, 0.1), "left", support, WALK, FOOT)
    assert _same_pose(got, support.offset(0.3, 0.2, 0.1)) < 1e-12
    # too much turn and too wide: yaw to 0.5 rad, lateral to 0.4 m
    got = nearest_feasible_pose(support.offset(0.1, 0.6, -0.9), "left", support, WALK, FOOT)
    assert _same_pose(got, support.offset(0.1, 0.4, -0.5)) < 1e-12
    # a right foot crossing over to the left, 0.25 m ahead: back to its side at the width minimum
    got = nearest_feasible_pose(support.offset(0.25, 0.05), "right", support, WALK, FOOT)
    assert _same_pose(got, support.offset(0.25, -0.12)) < 1e-12
    # the same beside the support foot overlaps it (0.12 m < the 0.122 m wide soles): none
    assert nearest_feasible_pose(support.offset(0.0, 0.05), "right", support, WALK, FOOT) is None
    assert nearest_feasible_pose(support.offset(0.0, 0.12, 0.5), "left", support, WALK, FOOT) is None
    # with the sole's centre ahead of the frame, the limits apply to the centres
    got = nearest_feasible_pose(support.offset(0.5, 0.2, 0.3), "left", support, WALK, OFFSET_FOOT)
    sc = ContactPose(*got.sole_centre(OFFSET_FOOT), got.yaw_rad)
    rel = sc.relative_to(ContactPose(*support.sole_centre(OFFSET_FOOT), support.yaw_rad))
    assert rel.x_m == pytest.approx(0.3, abs=1e-12) and rel.yaw_rad == pytest.approx(0.3, abs=1e-12)
    check_plan(_one_step("left", support, got), WALK, OFFSET_FOOT)


def test_nearest_feasible_pose_keeps_the_targets_height_and_tilt():
    support = ContactPose(1.0, 0.5, 0.5)
    target = replace(support.offset(0.45, 0.2, 0.1), z_m=0.06, roll_rad=0.02, pitch_rad=-0.05)
    got = nearest_feasible_pose(target, "left", support, WALK, FOOT)
    assert (got.z_m, got.roll_rad, got.pitch_rad) == (0.06, 0.02, -0.05)
    assert _same_pose(got, support.offset(0.3, 0.2, 0.1)) < 1e-12  # clipped as on the floor
