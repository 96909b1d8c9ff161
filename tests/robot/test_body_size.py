"""A robot's leg length from its URDF, and its size relative to the reference robot."""

from __future__ import annotations

import dataclasses

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot import body_size
from humanoid_walk.robot.description import load_robot
from tests.robot import synthetic


def test_the_leg_length_is_hip_to_sole_at_zero_angles(tmp_path):
    desc = load_robot(str(synthetic.write(tmp_path, synthetic.urdf())))
    assert body_size.leg_length_m(desc) == pytest.approx(0.65)  # knee 0.3, ankle 0.3, sole 0.05 below


def test_the_reference_robot_is_size_one():
    assert body_size.size_ratio(load_robot(body_size.REFERENCE_ROBOT)) == 1.0


def test_a_leg_joint_not_above_the_sole_is_an_error(tmp_path):
    desc = load_robot(str(synthetic.write(tmp_path, synthetic.urdf())))
    swapped = dataclasses.replace(desc, leg_joints=desc.leg_joints[6:] + desc.leg_joints[:6])
    with pytest.raises(UserError, match="leg joint 'right_hip_yaw' is not above 'left_sole'"):
        body_size.leg_length_m(swapped)
