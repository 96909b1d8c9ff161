"""replace_steps_after: a new plan after a time keeps the past (the paper's sudden change)."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan, Pose2D
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.timeline import PlanTimeline
from tests.plan.talos_like import DT, FOOT, WALK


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
