"""check_plan: every step against the robot's reach, overlap and duration limits."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan, Pose2D
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.limits import check_plan
from tests.plan.talos_like import FOOT, WALK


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
