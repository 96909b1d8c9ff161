"""Frames checked in the nominal posture: each one off gives an error naming the key that fixes it."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.frame_checks import check_frames
from humanoid_walk.robot.mujoco_model import build_mj_model
from tests.robot import synthetic

pytestmark = pytest.mark.sim


def _check(tmp_path, extra: str = "", **urdf_options) -> None:
    desc = robots.load_robot(str(synthetic.write(tmp_path, synthetic.urdf(**urdf_options), extra)))
    check_frames(build_mj_model(desc, cache=False))


def test_a_robot_facing_plus_x_passes(tmp_path):
    _check(tmp_path)


def test_facing_minus_x_names_root_yaw(tmp_path):
    with pytest.raises(UserError, match=r"faces yaw 3.142 rad .* set root_yaw_rad = -3.1416"):
        _check(tmp_path, yaw=math.pi)


def test_root_yaw_corrects_the_facing(tmp_path):
    _check(tmp_path, f"root_yaw_rad = {-math.pi}", yaw=math.pi)


def test_a_trunk_frame_not_z_up_names_the_frames_entry_that_fixes_it(tmp_path):
    with pytest.raises(UserError, match=r'trunk_link \'trunk\' is 1.571 rad from z-up.*\[frames.trunk_level\] '
                                        r'parent = "trunk", rpy = \[-1.5708, -0.0000, 0.0000\]'):
        _check(tmp_path, trunk_rpy="1.5707963 0 0")


def test_the_suggested_trunk_frame_passes(tmp_path):
    extra = '[frames.trunk_level]\nparent = "trunk"\nrpy = [-1.5707963, 0.0, 0.0]\n'
    toml = synthetic.write(tmp_path, synthetic.urdf(trunk_rpy="1.5707963 0 0"), extra)
    text = toml.read_text().replace('trunk_link = "trunk"', 'trunk_link = "trunk_level"')
    toml.write_text(text)
    check_frames(build_mj_model(robots.load_robot(str(toml)), cache=False))


def test_a_tilted_sole_frame_names_the_frames_entry(tmp_path):
    with pytest.raises(UserError, match=r"left_sole 'left_sole' is tilted 0.300 rad .*\[frames.left_sole_level\] "
                                        r'parent = "left_sole", rpy = \[0.0000, -0.3000, 0.0000\]'):
        _check(tmp_path, sole_rpy="0 0.3 0")


def test_a_posture_that_tilts_the_soles_is_named(tmp_path):
    extra = "[posture]\nleft_knee = 0.4\nright_knee = 0.4\n"
    toml = synthetic.write(tmp_path, synthetic.urdf())
    toml.write_text(toml.read_text().replace("[posture]\n", extra))
    with pytest.raises(UserError, match=r"\[posture\] tilts left_sole 'left_sole' by 0.400 rad"):
        check_frames(build_mj_model(robots.load_robot(str(toml)), cache=False))


def test_swapped_soles_are_named(tmp_path):
    toml = synthetic.write(tmp_path, synthetic.urdf())
    text = toml.read_text().replace('left_sole = "left_sole"', 'left_sole = "x"')
    text = text.replace('right_sole = "right_sole"', 'right_sole = "left_sole"').replace('"x"', '"right_sole"')
    toml.write_text(text)
    with pytest.raises(UserError, match="swap left_sole and right_sole"):
        check_frames(build_mj_model(robots.load_robot(str(toml)), cache=False))


@pytest.mark.parametrize("name", ["talos", "g1", "romeo", "icub"])
def test_the_shipped_robots_pass(name):
    check_frames(build_mj_model(robots.load_robot(name)))

