"""Servo torques at their effort limits: per group, and the worst joint."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.robot.description import load_robot
from humanoid_walk.runner.torque_saturation import saturated_ticks, saturation_metrics


def test_at_the_limit_counts_and_unlimited_joints_never_do():
    limits = np.array([[-10.0, 10.0], [-5.0, 5.0], [0.0, 0.0]])
    force = np.array([[10.0, 0.0, 99.0], [-9.995, -5.0, 0.0], [9.0, 4.9, -99.0]])
    np.testing.assert_array_equal(saturated_ticks(force, limits),
                                  [[True, False, False], [True, True, False], [False, False, False]])


def test_groups_and_worst_joint():
    desc = load_robot("talos")
    names = ("leg_left_1_joint", "leg_right_1_joint", "arm_left_1_joint")
    limits = np.array([[-100.0, 100.0]] * 3)
    force = np.zeros((4, 3))
    force[0, 0] = force[1, 1] = force[2, 1] = 100.0  # legs: 3 of 4 ticks; right leg 2 of 4
    m = saturation_metrics(force, limits, names, desc)
    assert m["torque_saturation_fraction"] == {"legs": pytest.approx(0.75), "arms": 0.0}
    assert m["torque_saturation_worst_joint"] == "leg_right_1_joint"
    assert m["torque_saturation_worst_fraction"] == pytest.approx(0.5)


def test_no_ticks_no_figures():
    m = saturation_metrics(np.zeros((0, 1)), np.array([[-1.0, 1.0]]), ("leg_left_1_joint",), load_robot("talos"))
    assert m["torque_saturation_worst_joint"] is None and m["torque_saturation_fraction"] == {}
