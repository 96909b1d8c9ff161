"""The draft's foot rectangle: the bottom of the foot's collision geometry in the sole frame."""

from __future__ import annotations

import pytest

from humanoid_walk.robot.draft_feet import find_feet
from humanoid_walk.robot.draft_foot_rectangle import FootRectangle, foot_rectangle
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import parse_urdf
from tests.robot import synthetic


def _rectangle(text: str, tmp_path) -> tuple[FootRectangle, list[str]]:
    model, notes = parse_urdf(text), []
    poses0 = link_poses(model, {})
    feet = find_feet(model, tmp_path, poses0, notes)
    return foot_rectangle(model, feet, tmp_path, poses0, notes, leg_length_m=0.6), notes


def test_the_box_under_the_ankle_is_the_rectangle_ahead_of_the_sole_frame(tmp_path):
    rect, notes = _rectangle(synthetic.urdf(foot_box=True), tmp_path)
    assert (rect.length_m, rect.width_m) == pytest.approx((0.2, 0.1))
    assert (rect.offset_x_m, rect.offset_y_m) == pytest.approx((0.04, 0.0))
    assert notes == ["foot rectangle 0.200 x 0.100 m from the collision geometry of 'left_ankle_roll_link' "
                     "(bottom +0.0 mm from the sole frame): check it against the real sole"]


def test_only_geometry_near_the_bottom_counts(tmp_path):
    """A sphere 5 cm across whose bottom is 3 cm above the box's widens nothing."""
    sphere = ('<collision><origin xyz="0.3 0 0.005"/><geometry><sphere radius="0.025"/></geometry></collision>'
              '</link>')
    text = synthetic.urdf(foot_box=True).replace('</collision></link>', '</collision>' + sphere, 1)
    rect, _ = _rectangle(text, tmp_path)
    assert (rect.length_m, rect.offset_x_m) == pytest.approx((0.2, 0.04))


def test_a_foot_with_only_visual_geometry_gets_its_rectangle_flagged_as_a_guess(tmp_path):
    rect, notes = _rectangle(synthetic.urdf(foot_visual=True), tmp_path)
    assert (rect.length_m, rect.width_m, rect.offset_x_m) == pytest.approx((0.2, 0.1, 0.04))
    assert notes[-1].startswith("GUESS: foot rectangle 0.200 x 0.100 m from the visual geometry of "
                                "'left_ankle_roll_link'")


def test_a_foot_without_geometry_gets_a_rectangle_scaled_from_the_leg_and_a_note(tmp_path):
    rect, notes = _rectangle(synthetic.urdf(), tmp_path)
    assert rect == FootRectangle(0.15, 0.072, 0.0, 0.0)  # 0.25 and 0.12 of the 0.6 m leg
    assert notes == ["GUESS: no geometry under 'left_ankle_roll_link': [foot] 0.150 x 0.072 m scaled from the leg "
                     "length, centred on the sole frame: measure it"]
