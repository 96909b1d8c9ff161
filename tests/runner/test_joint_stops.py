"""Joints at their position limits: at or beyond a bound counts, a joint resting at a bound and an
unlimited one never do; per group, and the worst joint."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.robot.description import load_robot
from humanoid_walk.runner.joint_stops import AT_STOP_RAD, at_stop_ticks, stop_metrics


def test_at_or_beyond_a_bound_counts_a_resting_or_unlimited_joint_never_does():
    ranges = np.array([[-0.26, 0.26], [-0.5, 1.0], [0.0, 0.0], [0.0, 1.0]])
    rest = np.array([0.0, 0.2, 0.0, 1.0])  # the last rests at its upper bound (a closed gripper)
    q = np.array([[0.26 - AT_STOP_RAD / 2, 0.0, 9.0, 1.0],
                  [-0.2625, -0.5 + 2 * AT_STOP_RAD, -9.0, 0.0],
                  [0.1, 1.003, 0.0, 0.5]])
    np.testing.assert_array_equal(at_stop_ticks(q, ranges, rest), [[True, False, False, False],
                                                                    [True, False, False, False],
                                                                    [False, True, False, False]])


def test_groups_and_the_worst_joint():
    desc = load_robot("g1")
    names = ("left_ankle_roll_joint", "right_ankle_roll_joint", "waist_roll_joint")
    ranges = np.array([[-0.2618, 0.2618], [-0.2618, 0.2618], [-0.52, 0.52]])
    q = np.zeros((4, 3))
    q[0, 0] = q[1, 1] = q[2, 1] = 0.2618  # legs: 3 of 4 ticks; the right ankle 2 of 4
    m = stop_metrics(q, ranges, names, desc)
    assert m["joint_stop_fraction"] == {"legs": pytest.approx(0.75), "waist": 0.0}
    assert m["joint_stop_worst_joint"] == "right_ankle_roll_joint"
    assert m["joint_stop_worst_fraction"] == pytest.approx(0.5)


def test_no_joint_at_a_stop_names_no_joint_and_no_ticks_no_figures():
    desc = load_robot("g1")
    clear = stop_metrics(np.zeros((3, 1)), np.array([[-1.0, 1.0]]), ("left_knee_joint",), desc)
    assert clear["joint_stop_worst_joint"] is None and clear["joint_stop_worst_fraction"] == 0.0
    empty = stop_metrics(np.zeros((0, 1)), np.array([[-1.0, 1.0]]), ("left_knee_joint",), desc)
    assert empty["joint_stop_worst_fraction"] is None and empty["joint_stop_fraction"] == {}
