"""PlanState: the plan's timeline, desired ZMP and swings, with some swings given (re-aimed in flight)."""

from __future__ import annotations

import numpy as np

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.retarget import RetargetedSwing
from humanoid_walk.plan.swing import SwingTrajectory, swing_for_step
from tests.plan.talos_like import DT, FOOT, WALK

PLAN = straight(4, 0.2, WALK)  # left 0.2, right 0.4, left 0.6, right closes at 0.6


def _same_swing(a, b, t0: float, t1: float) -> None:
    for t in np.linspace(t0 - 0.1, t1 + 0.1, 37):
        for x, y in zip(a.sample(t), b.sample(t)):
            np.testing.assert_array_equal(x, y)


def test_plan_state_plans_every_swing():
    cur = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    assert len(cur.swings) == 4 and cur.n == len(cur.zmp.t_s) == cur.timeline.n_samples
    for i, sw in enumerate(cur.swings):
        assert isinstance(sw, SwingTrajectory)
        assert (sw.end.x_m, sw.end.y_m) == (PLAN.steps[i].pose.x_m, PLAN.steps[i].pose.y_m)
        assert sw.t_start_s == cur.timeline.single_start_s[i] and sw.height_m == WALK.step_height_m


def test_plan_state_uses_a_given_swing_and_plans_the_others():
    plain = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    re = RetargetedSwing(plain.swings[1], ContactPose(0.45, -0.1), 2.2, 2.6)  # step 1: 1.9 - 2.6 s
    cur = PlanState(PLAN, FOOT, DT, WALK.step_height_m, {1: re})
    assert cur.swings[1] is re
    for i in (0, 2, 3):
        _same_swing(cur.swings[i], swing_for_step(cur.timeline, i, WALK.step_height_m),
                    cur.timeline.single_start_s[i], cur.timeline.single_end_s[i])
    np.testing.assert_allclose(cur.swings[1].sample(2.6)[0], [0.45, -0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(plain.swings[1].sample(2.6)[0], [0.4, -0.085, 0.0], atol=1e-12)
    # the rest is the plan's
    np.testing.assert_array_equal(cur.zmp.zmp_xy_m, plain.zmp.zmp_xy_m)
    np.testing.assert_array_equal(cur.timeline.segment, plain.timeline.segment)
    # no override, an empty one: the same swings
    for given in (None, {}):
        other = PlanState(PLAN, FOOT, DT, WALK.step_height_m, given)
        for a, b in zip(other.swings, plain.swings):
            _same_swing(a, b, a.t_start_s, a.t_end_s)
