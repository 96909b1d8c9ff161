"""The servo group of a joint: the first group whose patterns match its name."""

from __future__ import annotations

import dataclasses

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot.description import ServoGroup, load_robot
from humanoid_walk.robot.servos import servo_for


def test_the_first_matching_group_gives_the_gains():
    talos = load_robot("talos")
    assert servo_for(talos, "leg_left_4_joint").kp == 5000.0
    assert servo_for(talos, "arm_right_2_joint").kp == 300.0
    assert servo_for(talos, "gripper_left_joint").kv == 0.5
    first = ServoGroup(name="knees", patterns=("leg_*_4_joint",), kp=7000.0, kv=600.0)
    knees_first = dataclasses.replace(talos, servo=(first, *talos.servo))
    assert servo_for(knees_first, "leg_left_4_joint").name == "knees"
    assert servo_for(knees_first, "leg_left_3_joint").kp == 5000.0


def test_a_joint_no_group_matches_is_named():
    talos = load_robot("talos")
    with pytest.raises(UserError, match="joint 'tail_joint' matches no servo group"):
        servo_for(talos, "tail_joint")
