"""replace_steps_after: a new plan after a time keeps the past (the paper's sudden change);
replace_steps_from: the steps from one on, that one possibly in flight (footstep adaptation)."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.replan import replace_steps_after, replace_steps_from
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
    wrong = [Footstep("left", ContactPose(0.75, 0.085), 0.7, 0.1)]
    with pytest.raises(UserError, match="step 4 is in its double support .* must swing the right foot"):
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


# ---- replace_steps_from (footstep adaptation) -------------------------------------------------


def _moved(plan: FootstepPlan, i: int, dx: float, **first) -> list[Footstep]:
    """Steps i.. of `plan` with step i moved dx forward (its durations from `first`, if given)."""
    steps = list(plan.steps[i:])
    st = steps[0]
    steps[0] = Footstep(st.side, ContactPose(st.pose.x_m + dx, st.pose.y_m, st.pose.yaw_rad),
                        first.get("ss", st.single_support_s), first.get("ds", st.double_support_s))
    return steps


def test_replace_steps_from_keeps_the_earlier_steps_and_the_double_support():
    plan = straight(8, 0.2, WALK)
    new = _moved(plan, 2, 0.1, ss=0.6, ds=0.3)
    re = replace_steps_from(plan, 2, new)
    assert re.steps[:2] == plan.steps[:2]
    first = re.steps[2]
    assert first.side == "left" and first.pose == new[0].pose and first.single_support_s == 0.6
    assert first.pose.x_m == pytest.approx(0.7)
    assert first.double_support_s == plan.steps[2].double_support_s == 0.1  # not the new 0.3
    assert re.steps[3:] == tuple(new[1:])
    assert (re.left_start, re.right_start, re.start_hold_s, re.end_double_support_s, re.end_hold_s) == (
        plan.left_start, plan.right_start, plan.start_hold_s, plan.end_double_support_s, plan.end_hold_s)
    check_plan(re, WALK, FOOT)
    # step 2 lifts off when planned and lands 0.1 s early
    ta, tb = PlanTimeline(plan, DT), PlanTimeline(re, DT)
    assert tb.single_start_s[2] == pytest.approx(ta.single_start_s[2]) == pytest.approx(2.7)
    assert tb.single_end_s[2] == pytest.approx(3.3)


def test_replace_steps_from_rejects_another_foot_and_bad_indices():
    plan = straight(8, 0.2, WALK)
    other = [Footstep("right", ContactPose(0.7, -0.085), 0.7, 0.1)]
    with pytest.raises(UserError, match="step 3 swings the left foot: the first new step must swing it too"):
        replace_steps_from(plan, 2, other)
    with pytest.raises(UserError, match="step 3 swings the left foot"):
        replace_steps_from(plan, 2, [])
    for i in (-1, 8, 12):
        with pytest.raises(UserError, match=rf"step {i + 1} out of range \(plan has 8 steps\)"):  # from 1
            replace_steps_from(plan, i, _moved(plan, 0, 0.0))
    # the last step may be replaced too
    last = replace_steps_from(plan, 7, _moved(plan, 7, 0.05))
    assert last.steps[:7] == plan.steps[:7] and last.steps[7].pose.x_m == pytest.approx(1.45)


@pytest.mark.parametrize("ss", [0.7, 0.6])
def test_replace_steps_from_keeps_the_desired_zmp_up_to_the_touch_down(ss):
    """Only step 2's pose (and its single support) changes: the ZMP is on the right foot until it lands."""
    plan = straight(8, 0.2, WALK)
    re = replace_steps_from(plan, 2, _moved(plan, 2, 0.1, ss=ss))
    a, b = plan_to_zmp(plan, FOOT, DT), plan_to_zmp(re, FOOT, DT)
    k_land = round((2.7 + ss) / DT)
    np.testing.assert_array_equal(a.zmp_xy_m[:k_land + 1], b.zmp_xy_m[:k_land + 1])
    k_lift = round(2.7 / DT)
    np.testing.assert_allclose(b.zmp_xy_m[k_lift:k_land + 1], [[0.4, -0.085]] * (k_land + 1 - k_lift), atol=1e-12)
    # then the double support moves it onto the moved foot, 0.1 m further than planned
    k_next = round((2.7 + ss + 0.1) / DT)
    assert b.zmp_xy_m[k_next, 0] == pytest.approx(0.7) and not np.allclose(a.zmp_xy_m[k_next], b.zmp_xy_m[k_next])
