"""Footsteps and plans: moving a plan into another frame."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.footsteps import transform_plan, transform_steps
from humanoid_walk.plan.generators import curve
from humanoid_walk.plan.limits import check_plan
from tests.plan.talos_like import DT, FOOT, WALK


def test_transform_plan_moves_the_zmp_rigidly():
    plan = curve(6, 0.15, WALK, radius_m=1.0)
    frame = ContactPose(1.0, -2.0, 0.7)
    moved = transform_plan(plan, frame)
    check_plan(moved, WALK, FOOT)
    a, b = plan_to_zmp(plan, FOOT, DT).zmp_xy_m, plan_to_zmp(moved, FOOT, DT).zmp_xy_m
    c, s = math.cos(0.7), math.sin(0.7)
    np.testing.assert_allclose(b, a @ np.array([[c, s], [-s, c]]) + (1.0, -2.0), atol=1e-12)
    assert moved.final_feet[0].yaw_rad == pytest.approx(plan.final_feet[0].yaw_rad + 0.7)
    assert transform_steps(plan.steps, frame) == list(moved.steps)


def test_transform_steps_composes_full_poses():
    """A step given with height and tilt in a level frame keeps them (and the frame's height adds);
    its ground point and yaw are the planar offset's, to the bit."""
    local = ContactPose(0.2, 0.085, 0.1, z_m=0.05, roll_rad=0.02, pitch_rad=-0.04)
    frame = ContactPose(1.0, -2.0, 0.7, z_m=0.1)
    plan = transform_plan(curve(2, 0.15, WALK, radius_m=1.0), frame)
    step = transform_steps([replace(plan.steps[0], pose=local)], frame)[0]
    planar = frame.offset(local.x_m, local.y_m, local.yaw_rad)
    assert (step.pose.x_m, step.pose.y_m, step.pose.yaw_rad) == (planar.x_m, planar.y_m, planar.yaw_rad)
    assert step.pose.z_m == pytest.approx(0.15, abs=1e-15)
    assert (step.pose.roll_rad, step.pose.pitch_rad) == (0.02, -0.04)
