"""The run configuration's checks, and a push's direction, text and checks."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.config import PushConfig, RunConfig, config_with
from humanoid_walk.errors import UserError


def test_whole_body_period_must_be_a_multiple_of_the_tick():
    cfg = RunConfig()
    cfg.sim.whole_body_dt_s = 0.012
    with pytest.raises(UserError, match="whole_body_dt_s 0.012"):
        cfg.validate()
    cfg.sim.whole_body_dt_s = 0.005
    cfg.validate()


def test_dotted_options_nest_and_merge():
    from humanoid_walk.config import nest_dotted

    assert nest_dotted({"pattern.method": "preview", "pattern": {"n_order": 200}, "robot": "g1"}) == \
        {"pattern": {"method": "preview", "n_order": 200}, "robot": "g1"}
    with pytest.raises(UserError, match="'robot' is a value, not a table"):
        nest_dotted({"robot": "g1", "robot.name": "x"})


def test_config_with_validates_through_from_dict():
    from humanoid_walk.config import config_with

    base = RunConfig(robot="g1")
    cfg = config_with({"pattern.method": "preview", "sim.settle_s": 0.5}, base=base)
    assert (cfg.robot, cfg.pattern.method, cfg.sim.settle_s, cfg.pattern.n_order) == ("g1", "preview", 0.5, 320)
    assert base.pattern.method == "pzcsa"  # the base is not changed
    with pytest.raises(UserError, match=r"^case 3: pattern.n_order must be an integer, got 'x'$"):
        config_with({"pattern.n_order": "x"}, where="case 3")
    with pytest.raises(UserError, match=r"^case 3: pattern.poles\[1\] must be > -1 and < 1, got 1.5$"):
        config_with({"pattern.poles": [0.9, 1.5]}, where="case 3")


@pytest.mark.parametrize("push, unit", [
    (PushConfig(direction_deg=0.0), (1.0, 0.0)),
    (PushConfig(direction_deg=90.0), (0.0, 1.0)),
    (PushConfig(direction_deg=225.0), (-0.7071068, -0.7071068)),
    (PushConfig(direction_deg=-90.0), (0.0, -1.0)),  # any real angle, not normalised
    (PushConfig(direction="backward"), (-1.0, 0.0)),
    (PushConfig(direction="right", direction_deg=90.0), (0.0, 1.0)),  # the angle wins over the name
])
def test_a_push_unit_vector_is_the_angle_or_the_named_direction(push, unit):
    assert push.unit_xy() == pytest.approx(unit, abs=1e-7)


def test_the_push_event_text_names_the_direction_or_the_angle():
    assert PushConfig(300.0, 0.1, 2.0, "forward").describe() == "300 N forward for 0.1 s"
    assert PushConfig(80.0, 0.25, 2.0, "left").describe() == "80 N left for 0.25 s"
    assert PushConfig(300.0, 0.1, 2.0, "left", direction_deg=45.0).describe() == "300 N at 45 deg for 0.1 s"
    assert PushConfig(12.5, 0.1, 2.0, direction_deg=-30.5).describe() == "12.5 N at -30.5 deg for 0.1 s"


@pytest.mark.parametrize("push, message", [
    ({"direction_deg": math.nan}, r"^push.direction_deg must be finite, got nan$"),
    ({"direction_deg": math.inf}, r"^push.direction_deg must be finite, got inf$"),
    ({"direction": "up"}, r"^push.direction must be one of forward, backward, left, right, got 'up'$"),
    ({"time_s": -1.0}, r"^push.time_s must be >= 0, got -1.0$"),
])
def test_a_bad_config_push_is_one_user_error(push, message):
    cfg = RunConfig(push=PushConfig(**push))
    with pytest.raises(UserError, match=message):
        cfg.validate()


def test_a_config_file_push_takes_an_angle_and_saves_it_only_when_given(tmp_path):
    path = tmp_path / "config.toml"
    path.write_text('[push]\nforce_n = 50.0\ntime_s = 2.0\ndirection_deg = 135\n')
    cfg = RunConfig.from_toml(path)
    cfg.validate()
    assert (cfg.push.direction_deg, cfg.push.unit_xy()) == (135.0, pytest.approx((-0.7071068, 0.7071068)))
    assert "direction_deg = 135.0" in cfg.to_toml()
    assert "direction_deg" not in RunConfig().to_toml()  # today's config.toml files are unchanged
    path.write_text('[push]\ndirection_deg = "north"\n')
    with pytest.raises(UserError, match=r"config.toml: push.direction_deg must be a number, got 'north'$"):
        RunConfig.from_toml(path)
    path.write_text('[push]\ndirection_deg = nan\n')
    with pytest.raises(UserError, match=r"config.toml: push.direction_deg must be finite, got nan$"):
        RunConfig.from_toml(path)
    path.write_text('[push]\nheading = 10\n')
    with pytest.raises(UserError, match=r"config.toml: push: unknown key 'heading'"):
        RunConfig.from_toml(path)


def test_allowed_values_and_defaults_are_declared_on_the_fields():
    from humanoid_walk.config import LIPM_METHODS, METHODS, PUSH_DIRECTIONS, PatternConfig
    from humanoid_walk.validators import allowed_values

    assert allowed_values(PatternConfig, "method") == METHODS == (*LIPM_METHODS, "placo")
    assert allowed_values(PushConfig, "direction") == tuple(PUSH_DIRECTIONS)
    assert (PatternConfig.n_order, PatternConfig.poles) == (320, (0.9, 0.9)) == \
        (PatternConfig().n_order, PatternConfig().poles)
    cfg = RunConfig()
    cfg.stabilizer.filter_s = 0.0
    with pytest.raises(UserError, match=r"^stabilizer.filter_s must be > 0, got 0.0$"):
        cfg.validate()


def test_a_scenario_push_is_an_event_a_config_push_may_be_none():
    assert PushConfig.from_dict({}) == PushConfig()  # force 0: no push
    assert PushConfig.from_dict({"force_n": 0.0, "duration_s": 0.0}).force_n == 0.0
    event = {"force_n": 80, "duration_s": 0.1, "time_s": 2, "direction": "left"}
    assert PushConfig.from_dict(event, event=True) == PushConfig(80.0, 0.1, 2.0, "left")
    with pytest.raises(UserError, match=r"^s: push.force_n must be > 0, got 0$"):
        PushConfig.from_dict({**event, "force_n": 0}, "s: push", event=True)
    with pytest.raises(UserError, match=r"^s: push: missing key 'time_s'$"):
        PushConfig.from_dict({"force_n": 1, "duration_s": 0.1, "direction": "left"}, "s: push", event=True)


def test_push_from_dict_builds_and_validates():
    assert PushConfig.from_dict({"force_n": 10, "direction_deg": 30}) == PushConfig(10.0, direction_deg=30.0)
    with pytest.raises(UserError, match=r"^spec: push.force_n must be >= 0, got -1.0$"):
        PushConfig.from_dict({"force_n": -1}, "spec: push")


@pytest.mark.parametrize("changes, want", [
    ({}, (True, True, 0.2, 0.85)),
    ({"enabled": False}, (False, False, 0.0, 1.0)),
    ({"feedback": False}, (False, True, 0.2, 0.85)),
    ({"feedforward": False}, (True, False, 0.2, 0.85)),
    ({"feedforward_gain_x": 0.0, "feedforward_gain_y": 0.0}, (True, False, 0.2, 0.85)),
    ({"foot_anchor": False}, (True, True, 0.0, 0.85)),
    ({"velocity_ff": False}, (True, True, 0.2, 1.0)),
])
def test_stabilizer_parts_say_what_a_run_uses(changes, want):
    """Each part has its own switch; the master switch turns them all off (the open loop)."""
    from dataclasses import replace

    from humanoid_walk.config import StabilizerConfig

    p = replace(StabilizerConfig(), **changes).parts()
    assert (p.feedback, p.feedforward, p.foot_anchor_s, p.velocity_ff_scale) == want


def test_stepping_runs_only_with_the_stabilizer_on():
    on = RunConfig.from_dict({"stepping": {"enabled": True}})
    off = RunConfig.from_dict({"stepping": {"enabled": True}, "stabilizer": {"enabled": False}})
    assert on.stepping_active and not off.stepping_active and not RunConfig().stepping_active


def test_stepping_without_the_stabilizer_is_a_warning_naming_both_settings():
    import warnings

    from humanoid_walk.config import config_with
    from humanoid_walk.errors import IgnoredSetting

    with pytest.warns(IgnoredSetting, match=r"^stepping.enabled = true \(--stepping on\) has no effect with "
                                            r"stabilizer.enabled = false \(--stabilizer off\)"):
        config_with({"stepping.enabled": True, "stabilizer.enabled": False})
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("default")  # as a command runs: validated twice, said once
        cfg = config_with({"stepping.enabled": True, "stabilizer.enabled": False})
        cfg.validate()
    assert [w.category for w in shown] == [IgnoredSetting]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # with the stabilizer on, or stepping off: nothing to say
        config_with({"stepping.enabled": True})
        config_with({"stabilizer.enabled": False})


@pytest.mark.parametrize("options, message", [
    ({"method": "preview"}, r"^options: unknown key 'method' \(did you mean 'pattern.method'\?\)"),
    ({"pattern.metod": "preview"}, r"^options: pattern: unknown key 'metod' \(did you mean 'pattern.method'\?\)"),
    ({"pattern.zmp_gain": 1.0}, r"unknown key 'zmp_gain' \(did you mean 'stabilizer.zmp_gain'\?\)"),
    ({"push.force": 50.0}, r"unknown key 'force' \(did you mean 'push.force_n'\?\)"),
    ({"pattern.method": "prevew"}, r"got 'prevew' \(did you mean 'preview'\?\)$"),
])
def test_an_unknown_key_or_choice_names_the_closest_known_one(options, message):
    from humanoid_walk.config import config_with

    with pytest.raises(UserError, match=message):
        config_with(options)


def test_every_config_key_has_a_dotted_name():
    from humanoid_walk.config import dotted_keys

    keys = dotted_keys()
    assert keys[:3] == ("robot", "scenario", "pattern.method")
    assert {"stabilizer.zmp_gain", "sim.duration_s", "push.direction_deg", "stepping.enabled",
            "output.rrd"} <= set(keys)


def test_a_run_takes_the_stabilizer_gains_it_leaves_unset_from_the_robot_then_the_built_in_ones():
    robot = {"zmp_gain": 0.9, "dcm_p_gain": 0.4}
    given = config_with({"stabilizer.zmp_gain": 0.3})
    assert given.stabilizer.zmp_gain == 0.3 and given.stabilizer.dcm_gain is None
    s = given.for_robot(robot).stabilizer
    assert (s.zmp_gain, s.dcm_gain, s.dcm_p_gain, s.dcm_i_gain) == (0.3, 1.5, 0.4, 0.0)  # run, built-in, robot
    s = RunConfig().for_robot(robot).stabilizer
    assert (s.zmp_gain, s.dcm_gain) == (0.9, 1.5)
    resolved = RunConfig().for_robot({})
    assert resolved.for_robot(robot) is resolved  # every gain set: the robot's no longer apply


def test_a_saved_configuration_keeps_the_gains_it_sets_and_leaves_the_others_to_the_robot(tmp_path):
    path = tmp_path / "config.toml"
    path.write_text(config_with({"stabilizer.dcm_gain": 2.0}).to_toml())
    text = path.read_text()
    assert "dcm_gain = 2.0" in text and "zmp_gain" not in text
    assert RunConfig.from_toml(path).for_robot({"zmp_gain": 0.7, "dcm_gain": 3.0}).stabilizer.zmp_gain == 0.7
