"""The draft's values: the body's measures in the posture, walking values, servo gains, fixes."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from humanoid_walk.robot.draft_feet import find_feet
from humanoid_walk.robot.draft_foot_rectangle import FootRectangle
from humanoid_walk.robot.draft_posture import draft_posture
from humanoid_walk.robot.draft_values import BodyMeasures, body_measures, draft_values
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import parse_urdf
from tests.robot import synthetic

FOOT = FootRectangle(0.2, 0.1, 0.04, 0.0)
C = math.cos(0.35)


def _values(tmp_path: Path, **options) -> tuple[dict, BodyMeasures, list[str]]:
    urdf = tmp_path / "robot" / "synthetic.urdf"
    urdf.parent.mkdir(exist_ok=True)
    urdf.write_text(synthetic.urdf(**options))
    model, notes = parse_urdf(urdf.read_text()), []
    poses0 = link_poses(model, {})
    feet = find_feet(model, urdf.parent, poses0, notes)
    posture, _ = draft_posture(model, urdf, feet, poses0, notes)
    body = body_measures(model, feet, posture, poses0)
    return draft_values(model, urdf, feet, posture, body, FOOT, notes), body, notes


def test_the_measures_in_the_bent_posture(tmp_path):
    _, body, _ = _values(tmp_path)
    # soles 0.6 cos(0.35) + 0.05 below the hips; per leg one link 0.3 cos(0.35), two 0.6 cos(0.35) down
    assert body.mass_kg == pytest.approx(23.0) and body.leg_length_m == pytest.approx(0.65)
    assert body.root_height_m == pytest.approx(0.6 * C + 0.05)
    assert body.com_height_m == pytest.approx(0.6 * C + 0.05 - 3 * C / 23)
    assert body.foot_spacing_m == pytest.approx(0.2)


def test_walking_values_servo_gains_and_fall_bounds_scale_with_the_body(tmp_path):
    values, body, notes = _values(tmp_path)
    assert values["walk"] == {
        "com_height_m": round(0.97 * body.com_height_m, 3), "foot_spacing_m": 0.2, "step_height_m": 0.039,
        "single_support_s": 0.8, "double_support_s": 0.1, "step_length_max_m": 0.227, "step_width_min_m": 0.12,
        "step_width_max_m": 0.33, "step_yaw_max_rad": 0.3, "step_height_max_m": 0.163}
    assert values["servo"] == {"legs": {"joints": values["leg_joints"], "kp": 920.0, "kv": 73.6, "armature": 0.023}}
    assert values["fall"] == {"base_height_min_m": 0.368, "trunk_tilt_max_rad": 0.6}
    assert values["description"] == "drafted by robots init from robot"
    assert values["mujoco"] == {} and values["trunk_link"] == "base_link" and values["root_yaw_rad"] == 0.0
    assert notes == ["servo gains from the mass (legs kp 920): the first thing to tune"]


def test_other_joints_get_a_softer_rest_group(tmp_path):
    values, _, _ = _values(tmp_path, finger=True)
    assert values["servo"]["rest"] == {"joints": ["*"], "kp": 69.0, "kv": 4.83, "armature": 0.005}


def test_a_robot_facing_minus_x_gets_a_level_trunk_frame(tmp_path):
    values, _, notes = _values(tmp_path, yaw=math.pi)
    assert values["trunk_link"] == "trunk_level" and abs(values["root_yaw_rad"]) == pytest.approx(math.pi)
    assert values["frames"]["trunk_level"]["parent"] == "base_link"
    assert notes[0].startswith("the URDF faces yaw 3.142 rad")


def test_inertias_mujoco_rejects_get_their_fixes(tmp_path):
    values, _, _ = _values(tmp_path, unbalanced="left_knee_link", zero_inertia="right_knee_link")
    assert values["mujoco"] == {"balanceinertia": True, "boundinertia": 1e-6}
