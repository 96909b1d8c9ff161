"""The per-tick targets from the plan: the feet's planned poses (their height and tilt kept, the
swing's in flight) and the CoM target faded in from the standing CoM (one formula for one tick
and for many)."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.control.references import COM_FADE_S, com_targets, feet_targets, standing_weight
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.swing import min_jerk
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
    ua, ub = cur.swings[0].horizontal_window  # a swing between two heights tilts as it moves
    assert poses[1].pitch_rad == pytest.approx(-0.08 * min_jerk((0.5 - ua) / (ub - ua)))
    assert -0.08 < poses[1].pitch_rad < 0.0
    assert swing_u == [None, pytest.approx(0.5)]


COM0 = np.array([0.01, -0.02, 0.90])  # the standing CoM, higher than the walking height
Z_C = 0.87


def test_the_weight_is_a_smoothstep_from_one_to_zero_over_the_fade():
    t = np.array([0.0, COM_FADE_S / 4, COM_FADE_S / 2, COM_FADE_S, 2 * COM_FADE_S])
    np.testing.assert_allclose(standing_weight(t), [1.0, 0.84375, 0.5, 0.0, 0.0], atol=1e-15)
    w = standing_weight(np.linspace(0, COM_FADE_S, 101))
    assert (np.diff(w) <= 0).all()  # never back towards the standing CoM


def test_one_tick_and_many_ticks_give_the_same_bits():
    rng = np.random.default_rng(3)
    ref = rng.normal(0.0, 0.1, (50, 2))
    t = np.linspace(0.0, 1.0, 50)
    many = com_targets(ref, t, COM0, Z_C)
    assert many.shape == (50, 3)
    for k in range(50):
        np.testing.assert_array_equal(com_targets(ref[k], float(t[k]), COM0, Z_C), many[k])


def test_the_target_starts_at_the_standing_com_and_ends_on_the_reference_at_the_lipm_height():
    ref = np.array([0.3, 0.05])
    np.testing.assert_allclose(com_targets(ref, 0.0, COM0, Z_C), COM0, atol=1e-15)  # ref + (com0 - ref)
    np.testing.assert_array_equal(com_targets(ref, COM_FADE_S, COM0, Z_C), [0.3, 0.05, Z_C])
    half = com_targets(ref, COM_FADE_S / 2, COM0, Z_C)
    np.testing.assert_allclose(half, [(0.3 + 0.01) / 2, (0.05 - 0.02) / 2, (Z_C + 0.90) / 2], atol=1e-15)


def test_the_com_target_stands_z_c_above_the_com_base():
    com0 = np.array([0.0, 0.0, 0.9])
    late = COM_FADE_S + 0.1
    assert com_targets(np.array([0.1, 0.0]), late, com0, 0.8, 0.3).tolist() == pytest.approx([0.1, 0.0, 1.1])
    many = com_targets(np.zeros((3, 2)), np.full(3, late), com0, 0.8, np.array([0.0, 0.15, 0.3]))
    assert many[:, 2].tolist() == pytest.approx([0.8, 0.95, 1.1])
    assert com_targets(np.zeros(2), 0.0, com0, 0.8, 0.3)[2] == pytest.approx(0.9)  # t = 0: the standing CoM
