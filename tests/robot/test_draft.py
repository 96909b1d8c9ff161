"""`robots init`'s draft: soles, legs, facing, foot rectangle and posture derived from a URDF."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.robot import description as robots
from humanoid_walk.robot import robot_data_files as erd
from humanoid_walk.robot.draft import draft_description
from humanoid_walk.robot.draft_toml import draft_toml
from humanoid_walk.robot.frame_checks import check_frames
from humanoid_walk.robot.mujoco_model import build_mj_model
from tests.robot import synthetic

pytestmark = pytest.mark.sim

LEGS = [f"{s}_{j}" for s in ("left", "right") for j in synthetic.LEG]


def _draft(tmp_path, **options):
    path = tmp_path / "synthetic.urdf"
    path.write_text(synthetic.urdf(**options))
    return draft_description(path, "synthetic")


def test_named_soles_legs_and_a_bent_posture(tmp_path):
    v = _draft(tmp_path, foot_box=True).values
    assert (v["root_link"], v["left_sole"], v["right_sole"]) == ("base_link", "left_sole", "right_sole")
    assert v["leg_joints"] == LEGS and v["root_yaw_rad"] == 0.0 and v["trunk_link"] == "base_link"
    assert v["foot"] == {"length_m": 0.2, "width_m": 0.1, "offset_x_m": 0.04, "offset_y_m": 0.0}
    assert v["walk"]["foot_spacing_m"] == pytest.approx(0.2)
    # hip -0.35, knee +0.7, ankle -0.35 about +y: the soles stay flat
    assert {k: v["posture"][k] for k in ("left_hip_pitch", "left_knee", "left_ankle_pitch")} == {
        "left_hip_pitch": -0.35, "left_knee": 0.7, "left_ankle_pitch": -0.35}


def test_a_sole_frame_is_added_at_the_bottom_of_the_foot_geometry(tmp_path):
    v = _draft(tmp_path, foot_box=True, soles=False).values
    assert v["left_sole"] == "left_ankle_roll_link_sole"
    assert v["frames"]["left_ankle_roll_link_sole"] == {"parent": "left_ankle_roll_link", "xyz": [0.0, 0.0, -0.05]}


def test_a_robot_facing_minus_x_gets_root_yaw_and_a_trunk_frame(tmp_path):
    v = _draft(tmp_path, foot_box=True, yaw=math.pi).values
    assert abs(v["root_yaw_rad"]) == pytest.approx(math.pi)
    assert v["trunk_link"] == "trunk_level" and v["frames"]["trunk_level"]["parent"] == "base_link"
    assert v["left_sole"] == "left_sole"  # still the foot at the robot's left


def test_the_draft_loads_and_passes_the_frame_checks(tmp_path):
    draft = _draft(tmp_path, foot_box=True, yaw=math.pi)
    toml = tmp_path / "draft.toml"
    toml.write_text(draft_toml(draft, str(tmp_path / "synthetic.urdf")))
    check_frames(build_mj_model(robots.load_robot(str(toml)), cache=False))


@pytest.mark.parametrize("urdf, sole, srdf", [
    ("talos_data/robots/talos_reduced.urdf", "left_sole_link", True),
    ("g1_description/urdf/g1_29dof_rev_1_0.urdf", "left_ankle_roll_link_sole", False),
    ("romeo_description/urdf/romeo_small.urdf", "l_sole", True),
    ("icub_description/robots/icub_reduced.urdf", "l_sole", False),  # its SRDF pose tilts the soles
])
def test_the_four_shipped_urdfs_give_drafts_that_load(tmp_path, urdf, sole, srdf):
    draft = draft_description(erd.robot_file(urdf), "draft")
    assert draft.values["left_sole"] == sole
    assert ("posture from the SRDF" in draft.notes[0]) is srdf
    toml = tmp_path / "draft.toml"
    toml.write_text(draft_toml(draft, urdf))
    check_frames(build_mj_model(robots.load_robot(str(toml))))
