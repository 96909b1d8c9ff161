"""Forward kinematics of a URDF model: link poses at joint angles, the centre of mass, tilt."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.robot.urdf_kinematics import axis_rotation, centre_of_mass, link_poses, tilt_rad
from humanoid_walk.robot.urdf_model import parse_urdf
from tests.robot import synthetic

BENT = {"left_hip_pitch": -0.35, "left_knee": 0.7, "left_ankle_pitch": -0.35}


def test_axis_rotation_is_rodrigues():
    np.testing.assert_allclose(axis_rotation(np.array([0.0, 0.0, 2.0]), math.pi / 2) @ [1, 0, 0], [0, 1, 0],
                               atol=1e-15)
    np.testing.assert_array_equal(axis_rotation(np.array([0.0, 1.0, 0.0]), 0.0), np.eye(3))


def test_zero_angles_stack_the_joint_origins():
    poses = link_poses(parse_urdf(synthetic.urdf()), {})
    np.testing.assert_array_equal(poses["base_link"], np.eye(4))
    np.testing.assert_allclose(poses["left_sole"][:3, 3], [0.0, 0.1, -0.65], atol=1e-15)
    np.testing.assert_allclose(poses["right_sole"][:3, 3], [0.0, -0.1, -0.65], atol=1e-15)


def test_bent_knees_lower_the_sole_and_keep_it_flat():
    poses = link_poses(parse_urdf(synthetic.urdf()), BENT)
    c = math.cos(0.35)
    np.testing.assert_allclose(poses["left_knee_link"][:3, 3], [0.3 * math.sin(0.35), 0.1, -0.3 * c], atol=1e-12)
    np.testing.assert_allclose(poses["left_sole"][:3, 3], [0.0, 0.1, -0.6 * c - 0.05], atol=1e-12)
    assert tilt_rad(poses["left_sole"]) == pytest.approx(0.0, abs=1e-7)
    assert tilt_rad(poses["left_knee_link"]) == pytest.approx(0.35)


def test_centre_of_mass_weighs_every_link_at_its_pose():
    model = parse_urdf(synthetic.urdf())
    mass, com = centre_of_mass(model, link_poses(model, {}))
    # base 10 + pelvis 1 at the origin; per leg three links at the hip, one 0.3 m and two 0.6 m lower
    assert mass == pytest.approx(23.0)
    np.testing.assert_allclose(com, [0.0, 0.0, 2 * (-0.3 - 1.2) / 23.0], atol=1e-15)
