"""Plan files (TOML): round trip, defaults, generators, errors that name the key and step."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.footsteps import FootstepPlan
from humanoid_walk.plan.generators import straight, turn
from humanoid_walk.plan.plan_file import load_plan_toml, plan_to_toml
from tests.plan.talos_like import DT, FOOT, WALK


def test_toml_round_trip(tmp_path):
    plan = turn(math.pi / 2, WALK, single_support_s=[0.7, 0.8, 0.9, 1.0, 0.7, 0.8, 0.9, 1.0])
    path = tmp_path / "plan.toml"
    path.write_text(plan_to_toml(plan))
    back = load_plan_toml(path, WALK, FOOT)
    assert back == plan
    np.testing.assert_array_equal(plan_to_zmp(back, FOOT, DT).zmp_xy_m, plan_to_zmp(plan, FOOT, DT).zmp_xy_m)


def test_toml_defaults_and_generator(tmp_path):
    p = tmp_path / "p.toml"
    p.write_text('start_hold_s = 0.5\nsingle_support_s = 0.9\n'
                 '[[steps]]\nside = "left"\nx_m = 0.2\ny_m = 0.085\n'
                 '[[steps]]\nside = "right"\nx_m = 0.2\ny_m = -0.085\ndouble_support_s = 0.3\n')
    plan = load_plan_toml(p, WALK, FOOT)
    assert plan.left_start == ContactPose(0.0, 0.085, 0.0) and plan.start_hold_s == 0.5
    assert [(s.single_support_s, s.double_support_s) for s in plan.steps] == [(0.9, 0.1), (0.9, 0.3)]
    p.write_text('[generator]\nkind = "straight"\nn_steps = 16\nstep_length_m = 0.2\n')
    assert load_plan_toml(p, WALK, FOOT) == straight(16, 0.2, WALK)
    p.write_text('[generator]\nkind = "turn"\ntotal_yaw_deg = 90\nstart_x_m = 1.0\n')
    assert load_plan_toml(p, WALK, FOOT).final_feet[0].yaw_rad == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("text, message", [
    ('[[steps]]\nside = "left"\ny_m = 0.085\n', r"steps: step 1: missing key 'x_m'"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\nheight = 1\n', r"steps: step 1: unknown key 'height'"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\n[[steps]]\nside = "right"\nx_m = nan\ny_m = 0\n',
     r"steps: step 2: x_m must be finite, got nan"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\nsingle_support_s = 0\n',
     r"steps: step 1: single_support_s must be > 0, got 0"),
    ('[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\ndouble_support_s = -0.1\n',
     r"steps: step 1: double_support_s must be > 0"),
    ('[[steps]]\nside = "up"\nx_m = 0.1\ny_m = 0.085\n', r"step 1: side must be one of left, right, got 'up'$"),
    ('end_hold_s = -1\n[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\n', r"end_hold_s must be >= 0"),
    ('speed = 1\n[[steps]]\nside = "left"\nx_m = 0.1\ny_m = 0.085\n', r"unknown key 'speed'"),
    ('start_hold_s = 1.0\n', r"missing \[\[steps\]\]"),
    ('[[steps]]\nside = "left"\nx_m = 0.5\ny_m = 0.085\n', r"step 1 \(left foot\): step length 0.5 m"),
    ('[generator]\nkind = "straight"\nn_steps = 4\n', r"kind 'straight'\): missing key 'step_length_m'"),
    ('[generator]\nkind = "hop"\n', r"kind must be one of"),
    ('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.2\nspeed = 2\n', r"unknown key 'speed'"),
    ('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.2\nsingle_support_s = 0\n',
     r"generator.single_support_s must be > 0"),
    ('[generator]\nkind = "straight"\nn_steps = 2\nstep_length_m = 0.2\nsingle_support_s = [0.5, nan]\n',
     r"single_support_s\[1\] must be finite"),
    ('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.2\n[[steps]]\nside = "left"\n',
     r"'steps' cannot be combined with \[generator\]"),
])
def test_toml_errors_name_the_key_and_step(tmp_path, text, message):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(UserError, match=message):
        load_plan_toml(p, WALK, FOOT)


def test_toml_file_errors(tmp_path):
    with pytest.raises(UserError, match="plan file not found"):
        load_plan_toml(tmp_path / "none.toml", WALK, FOOT)
    p = tmp_path / "broken.toml"
    p.write_text("steps = [\n")
    with pytest.raises(UserError, match="not valid TOML"):
        load_plan_toml(p, WALK, FOOT)


def test_a_raised_pose_is_written_with_its_height_and_a_tilted_one_refused(tmp_path):
    plan = straight(2, 0.2, WALK)
    raised = FootstepPlan(plan.left_start, plan.right_start,
                          [plan.steps[0], replace(plan.steps[1], pose=replace(plan.steps[1].pose, z_m=0.05))])
    text = plan_to_toml(raised)
    assert text.count("z_m") == 1 and "z_m = 0.05" in text
    path = tmp_path / "raised.toml"
    path.write_text(text)
    with pytest.raises(UserError, match=r"steps: step 2 \(right foot\): z_m 0.05 is not on the surface under it"):
        load_plan_toml(path, WALK, FOOT)  # on the floor: the height is checked, not dropped
    tilted = FootstepPlan(replace(plan.left_start, pitch_rad=0.1), plan.right_start, plan.steps)
    with pytest.raises(UserError, match="a tilted pose .*pitch_rad 0.1.* x_m, y_m, z_m, yaw_rad only"):
        plan_to_toml(tilted)
