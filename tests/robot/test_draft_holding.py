"""The draft's weak joints: a joint that cannot hold the body beyond it is turned until it can."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.robot.draft_feet import find_feet
from humanoid_walk.robot.draft_holding import flag_weak_ankles, hold_posture, holding_torque_nm
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import parse_urdf
from tests.robot import synthetic


def _with_torso(effort: float, lower: float = -1.0, upper: float = 1.0) -> str:
    """The synthetic robot with a 10 kg torso on a waist pitch joint, its CoM 0.1 m ahead of the
    joint and 0.3 m above it at zero."""
    torso = ('<link name="torso"><inertial><mass value="10"/><origin xyz="0.1 0 0.3"/>'
             '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
             '<joint name="waist" type="revolute"><parent link="pelvis"/><child link="torso"/>'
             f'<origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>'
             f'<limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="1"/></joint>')
    return synthetic.urdf().replace("</robot>", torso + "</robot>")


def _hold(text: str) -> tuple[dict[str, float], list[str]]:
    model, notes = parse_urdf(text), []
    poses0 = link_poses(model, {})
    feet = find_feet(model, None, poses0, notes)
    return hold_posture(model, feet, {"left_knee": 0.7}, notes), notes


def test_the_holding_torque_is_the_weight_beyond_the_joint_times_its_lever():
    model = parse_urdf(_with_torso(100.0))
    assert holding_torque_nm(model, {}, "waist") == pytest.approx(-10 * 9.81 * 0.1)
    assert holding_torque_nm(model, {"waist": -math.atan2(0.1, 0.3)}, "waist") == pytest.approx(0.0, abs=1e-9)


def test_a_joint_strong_enough_keeps_its_angle_and_says_nothing():
    posture, notes = _hold(_with_torso(100.0))
    assert posture == {"left_knee": 0.7} and notes == []


def test_a_weak_joint_is_turned_to_where_the_body_beyond_it_balances():
    posture, notes = _hold(_with_torso(5.0))
    assert posture == {"left_knee": 0.7, "waist": -0.32}  # atan(0.1 / 0.3) = 0.322 rad, on a 0.01 rad grid
    assert notes == ["GUESS: waist turned from +0.00 to -0.32 rad: holding the body beyond it there needs 9.8 N m, "
                     "above its 5 N m effort limit (0.1 N m now)"]


def test_a_joint_that_cannot_hold_anywhere_in_its_range_is_flagged():
    posture, notes = _hold(_with_torso(5.0, lower=-0.1, upper=0.1))
    assert "waist" not in posture
    assert notes == ["GUESS: waist needs at least 6.8 N m to hold the body beyond it anywhere in its range, above "
                     "its 5 N m effort limit: the robot cannot stand; check the URDF's effort limits"]


def _ankle_notes(right_ankle_effort: float) -> list[str]:
    text = synthetic.urdf()
    i = text.index('<joint name="right_ankle_pitch"')
    j, k = text.index("<limit", i), text.index("/>", text.index("<limit", i))
    text = text[:j] + f'<limit lower="-2" upper="2" effort="{right_ankle_effort}" velocity="10"' + text[k:]
    model, notes = parse_urdf(text), []
    poses0 = link_poses(model, {})
    flag_weak_ankles(model, find_feet(model, None, poses0, notes), poses0, 23.0, 0.2, notes)
    return notes


def test_an_ankle_too_weak_to_move_the_zmp_over_half_its_foot_is_flagged_with_the_figures():
    """23 kg on a 0.2 m foot: an ankle pitch needs 23 * 9.81 * 0.05 = 11.3 N m to move the ZMP
    half way from the centre to the toe."""
    assert _ankle_notes(12.0) == []
    assert _ankle_notes(5.0) == ["GUESS: right_ankle_pitch's 5 N m effort limit moves the ZMP at most 22 mm from the "
                                 "ankle under the robot's 23.0 kg (the foot reaches 100 mm each way): walking will "
                                 "saturate it; check the URDF's effort limits"]
