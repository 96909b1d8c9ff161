"""The tuning search space: ranges derived from the robot file, its [tune] overrides, and the
values applied to a robot table (its stabilizer gains into its own [stabilizer] table)."""

from __future__ import annotations

import re

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.tune_space import leg_servo_groups, robot_with, search_space, stabilizer_values
from tests.experiments.tune_data import g1_table


def test_ranges_span_the_robots_own_values():
    robot = g1_table()
    space = search_space(robot)
    by_name = {p.name: p for p in space.params}
    assert list(by_name) == ["walk.single_support_s", "walk.double_support_s", "walk.com_height_m",
                             "servo.kp_scale", "servo.kv_scale", "stabilizer.zmp_gain", "stabilizer.dcm_gain"]
    ss, h = robot["walk"]["single_support_s"], robot["walk"]["com_height_m"]
    assert (by_name["walk.single_support_s"].low, by_name["walk.single_support_s"].high) == (
        round(0.75 * ss, 3), round(1.5 * ss, 3))
    assert (by_name["walk.com_height_m"].low, by_name["walk.com_height_m"].high) == (round(0.95 * h, 4),
                                                                                    round(1.06 * h, 4))
    assert all(p.low <= p.nominal <= p.high for p in space.params)
    assert space.nominal()["servo.kp_scale"] == 1.0 and by_name["servo.kp_scale"].log
    assert space.fixed == {}


def test_the_tune_table_narrows_fixes_or_drops_a_parameter():
    robot = g1_table() | {"tune": {"walk.single_support_s": [0.7, 1.1], "stabilizer.zmp_gain": 0.8,
                                   "servo.kv_scale": False}}
    space = search_space(robot)
    by_name = {p.name: p for p in space.params}
    assert (by_name["walk.single_support_s"].low, by_name["walk.single_support_s"].high) == (0.7, 1.1)
    assert "servo.kv_scale" not in by_name and "stabilizer.zmp_gain" not in by_name
    assert space.fixed == {"stabilizer.zmp_gain": 0.8}


@pytest.mark.parametrize(("tune", "message"), [
    ({"walk.single_suport_s": [0.7, 1.0]}, "tune.walk.single_suport_s: unknown parameter (known: walk.single_"),
    ({"walk.com_height_m": [0.7, 0.6]}, "tune.walk.com_height_m = [0.7, 0.6]: give [low, high] (0 <= low < high)"),
    ({"servo.kp_scale": "big"}, "tune.servo.kp_scale = 'big': give [low, high]"),
])
def test_a_bad_tune_entry_is_one_error_naming_it(tune, message):
    with pytest.raises(UserError, match=re.escape(message)):
        search_space(g1_table() | {"tune": tune}, "g1.toml")


def test_values_go_to_the_walk_table_and_scale_only_the_leg_servo_groups():
    robot = g1_table()
    legs = leg_servo_groups(robot)
    assert legs == ["legs"]  # not the waist, arms or wrists
    tuned = robot_with(robot, {"walk.single_support_s": 0.95, "servo.kp_scale": 2.0, "servo.kv_scale": 0.5,
                               "stabilizer.dcm_gain": 2.0})
    assert tuned["walk"]["single_support_s"] == 0.95 and robot["walk"]["single_support_s"] != 0.95
    for name, group in robot["servo"].items():
        factor = (2.0, 0.5) if name in legs else (1.0, 1.0)
        assert (tuned["servo"][name]["kp"], tuned["servo"][name]["kv"]) == pytest.approx(
            (group["kp"] * factor[0], group["kv"] * factor[1]), abs=0.01)
    assert tuned["stabilizer"] == {"dcm_gain": 2.0} and "stabilizer" not in robot
    assert stabilizer_values({"stabilizer.dcm_gain": 2.0, "walk.com_height_m": 0.6}) == {"dcm_gain": 2.0}


def test_the_gains_range_spans_the_robot_file_s_own_gain_else_the_built_in_one():
    own = {p.name: p.nominal for p in search_space(g1_table() | {"stabilizer": {"zmp_gain": 0.9}}).params}
    assert (own["stabilizer.zmp_gain"], own["stabilizer.dcm_gain"]) == (0.9, 1.5)


def test_the_first_matching_servo_group_drives_a_joint():
    robot = {"leg_joints": ["l_hip", "l_knee", "r_hip"],
             "servo": {"hips": {"joints": ["*_hip"]}, "all": {"joints": ["*"]}, "unused": {"joints": ["l_*"]}}}
    assert leg_servo_groups(robot) == ["hips", "all"]
