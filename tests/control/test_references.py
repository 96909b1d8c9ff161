"""The per-tick targets from the plan: the feet's planned poses (their height and tilt kept, the
swing's in flight) and the CoM target faded in from the standing CoM."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.control.references import COM_FADE_S, com_target, com_targets, feet_targets
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.plan_state import PlanState
from tests.plan.talos_like import DT, FOOT, WALK

LEFT = ContactPose(0.0, 0.085, z_m=0.02, roll_rad=0.01)
RIGHT = ContactPose(0.0, -0.085)
STEP = ContactPose(0.2, -0.085, 0.1, z_m=0.06, pitch_rad=-0.08)
PLAN = FootstepPlan(LEFT, RIGHT, [Footstep("right", STEP, 0.7, 0.1)], 1.0, 0.1, 1.0)


def test_on_the_ground_the_feet_are_the_phases_poses():
    cur = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    poses, support, swing_u = feet_targets(cur, cur.timeline.at(0.5), 0.5)
    assert poses == [LEFT, RIGHT] and support == "double" and swing_u == [None, None]
    poses, support, _ = feet_targets(cur, cur.timeline.at(2.5), 2.5)  # after the step
    assert poses == [LEFT, STEP] and support == "double"


def test_in_single_support_the_swing_foot_is_the_swings_pose():
    cur = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    t = 1.1 + 0.35  # mid-swing
    poses, support, swing_u = feet_targets(cur, cur.timeline.at(t), t)
    assert support == "left" and poses[0] == LEFT
    assert poses[1] == cur.swings[0].pose(t)
    assert poses[1].z_m == pytest.approx(0.06 + WALK.step_height_m)  # above the raised landing
    assert poses[1].pitch_rad == pytest.approx(-0.04)  # halfway to the footstep's tilt
    assert swing_u == [None, pytest.approx(0.5)]


def test_the_com_target_fades_in_from_the_standing_com():
    com0 = np.array([0.01, 0.0, 0.9])
    ref = np.array([0.05, 0.02])
    np.testing.assert_allclose(com_target(ref, 0.0, com0, 0.87), com0)
    np.testing.assert_allclose(com_target(ref, COM_FADE_S, com0, 0.87), [0.05, 0.02, 0.87])
    ts = np.array([0.0, 0.1, 0.25, 0.6])
    many = com_targets(np.tile(ref, (4, 1)), ts, com0, 0.87)
    np.testing.assert_allclose(many, [com_target(ref, t, com0, 0.87) for t in ts], atol=1e-15)
