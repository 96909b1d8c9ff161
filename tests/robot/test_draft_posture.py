"""The draft's nominal posture: the SRDF's half_sitting when it keeps the soles flat, else bent knees."""

from __future__ import annotations

from pathlib import Path

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot.draft_feet import find_feet
from humanoid_walk.robot.draft_posture import draft_posture, srdf_half_sitting
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import parse_urdf
from tests.robot import synthetic

BENT = {"hip_pitch": -0.35, "knee": 0.7, "ankle_pitch": -0.35}


def _layout(tmp_path: Path, text: str, srdf_joints: dict[str, str] | None) -> Path:
    """example-robot-data's layout: robot/urdf/synthetic.urdf, robot/srdf/synthetic.srdf."""
    (tmp_path / "urdf").mkdir()
    urdf = tmp_path / "urdf" / "synthetic.urdf"
    urdf.write_text(text)
    if srdf_joints is not None:
        (tmp_path / "srdf").mkdir()
        joints = "".join(f'<joint name="{k}" value="{v}"/>' for k, v in srdf_joints.items())
        (tmp_path / "srdf" / "synthetic.srdf").write_text(
            f'<robot><group_state name="half_sitting" group="all">{joints}</group_state></robot>')
    return urdf


def _posture(urdf: Path) -> tuple[dict[str, float], bool, list[str]]:
    model, notes = parse_urdf(urdf.read_text()), []
    poses0 = link_poses(model, {})
    posture, from_srdf = draft_posture(model, urdf, find_feet(model, urdf.parent, poses0, notes), poses0, notes)
    return posture, from_srdf, notes


def test_without_an_srdf_the_knees_bend_about_the_lateral_axis(tmp_path):
    posture, from_srdf, notes = _posture(_layout(tmp_path, synthetic.urdf(), None))
    assert posture == {f"{s}_{j}": v for s in ("left", "right") for j, v in BENT.items()}
    assert not from_srdf and notes == []


def test_a_flat_srdf_half_sitting_is_the_posture(tmp_path):
    flat = {"left_hip_pitch": "-0.2", "left_knee": "0.4", "left_ankle_pitch": "-0.2", "hip_yaw": "1 2", "x": "1"}
    posture, from_srdf, _ = _posture(_layout(tmp_path, synthetic.urdf(), flat))
    assert from_srdf and posture == {"left_hip_pitch": -0.2, "left_knee": 0.4, "left_ankle_pitch": -0.2}


def test_a_tilting_srdf_half_sitting_is_replaced_by_bent_knees_keeping_the_other_joints(tmp_path):
    posture, from_srdf, notes = _posture(_layout(tmp_path, synthetic.urdf(finger=True),
                                                 {"left_knee": "0.4", "finger": "0.5"}))
    assert not from_srdf and posture["finger"] == 0.5 and posture["left_knee"] == 0.7
    assert notes == ["the SRDF's half_sitting leaves the soles tilted: its leg angles replaced by bent knees"]


def test_a_leg_without_three_pitch_joints_is_an_error(tmp_path):
    limit = '<limit lower="-2" upper="2" effort="100" velocity="10"/></joint><link name="left_knee_link">'
    no_hip_pitch = synthetic.urdf().replace(f'<axis xyz="0 1 0"/>{limit}', f'<axis xyz="1 0 0"/>{limit}')
    assert no_hip_pitch != synthetic.urdf()
    with pytest.raises(UserError, match=r"leg left_hip_yaw\.\.\.: fewer than 3 pitch joints"):
        _posture(_layout(tmp_path, no_hip_pitch, None))


def test_srdf_values_are_read_for_the_named_joints_only(tmp_path):
    urdf = _layout(tmp_path, synthetic.urdf(), {"a": "0.1", "b": "0.2 0.3", "c": "0.4"})
    assert srdf_half_sitting(urdf, {"a", "b"}) == {"a": 0.1}
    assert srdf_half_sitting(tmp_path / "a" / "b" / "r.urdf", {"a"}) == {}


def _limited(text: str, joint: str, lower: float, upper: float) -> str:
    """`text` with both legs' `joint` limited to [lower, upper]."""
    for side in ("left", "right"):
        head = f'<joint name="{side}_{joint}" type="revolute">'
        i = text.index(head)
        j = text.index("<limit", i)
        k = text.index("/>", j)
        text = text[:j] + f'<limit lower="{lower}" upper="{upper}" effort="100" velocity="10"' + text[k:]
    return text


def test_an_srdf_half_sitting_outside_the_limits_is_replaced_and_said(tmp_path):
    text = _limited(synthetic.urdf(), "knee", 0.0, 0.3)
    srdf = {"left_hip_pitch": "-0.2", "left_knee": "0.4", "left_ankle_pitch": "-0.2"}
    posture, from_srdf, notes = _posture(_layout(tmp_path, text, srdf))
    assert not from_srdf and notes[0] == ("the SRDF's half_sitting puts left_knee = 0.400 outside the URDF's limits: "
                                          "its leg angles replaced by bent knees")
    assert notes[1].startswith("GUESS: bending the knees either way leaves the URDF's joint limits")
    assert 0.0 <= posture["left_knee"] <= 0.3


def test_knees_that_only_bend_backwards_are_bent_backwards_with_a_note(tmp_path):
    posture, _, notes = _posture(_layout(tmp_path, _limited(synthetic.urdf(), "knee", -1.5, 0.0), None))
    assert (posture["left_hip_pitch"], posture["left_knee"], posture["left_ankle_pitch"]) == (0.35, -0.7, 0.35)
    assert notes == ["GUESS: knees bent backwards: bending them forwards leaves the URDF's joint limits"]


def _sole_heights(urdf: Path, posture: dict[str, float]) -> tuple[float, float]:
    model = parse_urdf(urdf.read_text())
    poses = link_poses(model, posture)
    return poses["left_sole"][2, 3], poses["right_sole"][2, 3]


def _sole_ahead_of_hip(urdf: Path, posture: dict[str, float], side: str) -> float:
    poses = link_poses(parse_urdf(urdf.read_text()), posture)
    return poses[f"{side}_sole"][0, 3] - poses[f"{side}_hip_yaw_link"][0, 3]


def test_limits_that_fit_no_symmetric_bend_get_level_soles_under_the_hips_farthest_from_them(tmp_path):
    urdf = _layout(tmp_path, _limited(synthetic.urdf(), "knee", 0.0, 0.3), None)
    posture, _, notes = _posture(urdf)
    hip, knee, ankle = (posture[f"left_{j}"] for j in ("hip_pitch", "knee", "ankle_pitch"))
    assert knee == pytest.approx(0.15) and -0.1 <= hip < 0.0 and hip + knee + ankle == pytest.approx(0.0)
    assert abs(_sole_ahead_of_hip(urdf, posture, "left")) < 0.03 * 0.65  # under the hip (legs 0.65 m)
    assert notes[-1].startswith("GUESS: bending the knees either way leaves the URDF's joint limits: the legs put "
                                "where they are farthest from them, soles flat under the hips and level (")


def test_legs_bending_different_ways_are_bent_to_the_same_sole_height(tmp_path):
    text = _limited(synthetic.urdf(), "knee", 0.0, 0.3)
    i = text.index('<joint name="right_knee"')
    j, k = text.index("<limit", i), text.index("/>", text.index("<limit", i))
    urdf = _layout(tmp_path, text[:j] + '<limit lower="-0.5" upper="-0.2" effort="100" velocity="10"' + text[k:], None)
    posture, _, _ = _posture(urdf)
    assert posture["left_knee"] > 0.0 > posture["right_knee"]
    left, right = _sole_heights(urdf, posture)
    assert left != pytest.approx(-0.65, abs=1e-4) and abs(left - right) < 0.002  # bent, and level


def test_a_leg_that_cannot_bend_under_its_hip_leaves_both_legs_straight_and_says_it_cannot_walk(tmp_path):
    """A knee that bends only forwards and an ankle that pitches only toe-down keep the sole ahead of
    the hip whenever the knee bends: the legs stay straight (at zero), and the note says why."""
    text = synthetic.urdf()
    i = text.index('<joint name="right_ankle_pitch"')
    j, k = text.index("<limit", i), text.index("/>", text.index("<limit", i))
    text = text[:j] + '<limit lower="0" upper="2" effort="100" velocity="10"' + text[k:]
    i = text.index('<joint name="right_knee"')
    j, k = text.index("<limit", i), text.index("/>", text.index("<limit", i))
    urdf = _layout(tmp_path, text[:j] + '<limit lower="0" upper="2" effort="100" velocity="10"' + text[k:], None)
    posture, _, notes = _posture(urdf)
    assert all(posture[f"{s}_{n}"] == 0.0 for s in ("left", "right") for n in ("hip_pitch", "knee", "ankle_pitch"))
    assert notes[-1] == ("GUESS: right_hip_pitch in [-2.00, +2.00], right_knee in [+0.00, +2.00], "
                         "right_ankle_pitch in [+0.00, +2.00] leave no bent knee with the sole flat under the hip: "
                         "the legs are straight, so the draft stands but cannot walk (a walk lowers the CoM below its "
                         "straight-leg height); check the URDF's limits")


def test_limits_that_fit_no_bent_knee_nor_straight_legs_are_flagged_to_set_by_hand(tmp_path):
    _, _, notes = _posture(_layout(tmp_path, _limited(synthetic.urdf(), "knee", 0.05, 0.08), None))
    assert notes[-1] == ("GUESS: bent knees put left_knee = 0.700, right_knee = 0.700 outside the URDF's limits: "
                         "set [posture] by hand")
