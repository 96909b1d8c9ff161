"""The draft's legs, feet and sole frames, found from a synthetic URDF at zero angles."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot.draft_feet import Feet, find_feet
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import parse_urdf
from tests.robot import synthetic


def _feet(text: str, tmp_path) -> tuple[Feet, list[str]]:
    model, notes = parse_urdf(text), []
    return find_feet(model, tmp_path, link_poses(model, {}), notes), notes


def test_named_sole_links_and_the_legs_down_to_them(tmp_path):
    feet, notes = _feet(synthetic.urdf(), tmp_path)
    assert (feet.links, feet.soles, feet.frames, notes) == (("left_ankle_roll_link", "right_ankle_roll_link"),
                                                              ("left_sole", "right_sole"),
                                                              {}, [])
    assert feet.legs == tuple([f"{s}_{j}" for j in synthetic.LEG] for s in ("left", "right"))
    assert feet.heading_rad == 0.0


def test_without_sole_links_a_frame_is_added_at_the_bottom_of_the_geometry(tmp_path):
    feet, notes = _feet(synthetic.urdf(foot_box=True, soles=False), tmp_path)
    assert feet.soles == ("left_ankle_roll_link_sole", "right_ankle_roll_link_sole")
    assert feet.frames["left_ankle_roll_link_sole"] == {"parent": "left_ankle_roll_link", "xyz": [0.0, 0.0, -0.05]}
    assert notes[0] == ("sole frame 'left_ankle_roll_link_sole' added 0.0500 m below 'left_ankle_roll_link' "
                        "(its lowest collision point)")
    assert feet.sole_pose(link_poses(parse_urdf(synthetic.urdf(soles=False)), {}), feet.soles[1])[2, 3] == (
        pytest.approx(-0.65))


def test_left_is_the_foot_at_plus_y_when_facing_the_soles_x(tmp_path):
    turned, _ = _feet(synthetic.urdf(yaw=math.pi), tmp_path)
    assert abs(turned.heading_rad) == pytest.approx(math.pi) and turned.soles[0] == "left_sole"
    mirrored = synthetic.urdf().replace('xyz="0 0.1 0"', 'xyz="0 Y 0"').replace('xyz="0 -0.1 0"', 'xyz="0 0.1 0"')
    swapped, _ = _feet(mirrored.replace('xyz="0 Y 0"', 'xyz="0 -0.1 0"'), tmp_path)
    assert swapped.soles == ("right_sole", "left_sole") and swapped.legs[0][0] == "right_hip_yaw"


def test_a_foot_with_only_visual_geometry_gets_its_sole_from_it_flagged_as_a_guess(tmp_path):
    feet, notes = _feet(synthetic.urdf(foot_visual=True, soles=False), tmp_path)
    assert feet.frames["left_ankle_roll_link_sole"] == {"parent": "left_ankle_roll_link", "xyz": [0.0, 0.0, -0.05]}
    assert notes[0] == ("GUESS: sole frame 'left_ankle_roll_link_sole' added 0.0500 m below 'left_ankle_roll_link' "
                        "(its lowest visual point: no collision geometry, check it)")


def test_a_foot_without_any_geometry_gets_a_sole_frame_at_its_origin_flagged(tmp_path):
    feet, notes = _feet(synthetic.urdf(soles=False), tmp_path)
    assert feet.frames["right_ankle_roll_link_sole"] == {"parent": "right_ankle_roll_link", "xyz": [0.0, 0.0, 0.0]}
    assert notes[0].startswith("GUESS: foot 'left_ankle_roll_link' has no collision or visual geometry: "
                               "sole frame 'left_ankle_roll_link_sole' put at its origin (the ankle)")


def test_short_legs_are_no_biped(tmp_path):
    short = synthetic.urdf().replace('type="revolute"><parent link="left_knee_link"/>',
                                     'type="fixed"><parent link="left_knee_link"/>')
    with pytest.raises(UserError, match=r"not a biped: found 1 leg\(s\)"):
        _feet(short, tmp_path)
