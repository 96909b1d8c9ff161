"""Grids of specs: validated configurations (no attribute set blindly), rows in the specs' order
from warm workers equal to the same runs in this process, and a push (or pushes) that replace the
scenario's."""

from __future__ import annotations

import pytest

from humanoid_walk.config import PushConfig
from humanoid_walk.errors import UserError
from humanoid_walk.experiments.grid import run_grid, run_one, spec_config, spec_pushes

TIMING = {"wall_time_s", "loop_wall_time_s", "real_time_factor", "wall_per_tick_us"}


def test_spec_config_validates():
    cfg = spec_config({"robot": "g1", "scenario": "turn", "method": "preview", "stabilizer": False,
                       "overrides": {"sim": {"duration_s": 2.0}, "model_error": {"mass_scale": 1.1}}})
    assert (cfg.robot, cfg.pattern.method, cfg.stabilizer.enabled, cfg.sim.duration_s,
            cfg.model_error.mass_scale) == ("g1", "preview", False, 2.0, 1.1)
    with pytest.raises(UserError, match="sim: unknown key 'duraton_s'"):
        spec_config({"robot": "g1", "scenario": "turn", "overrides": {"sim": {"duraton_s": 2.0}}})


@pytest.mark.sim
def test_rows_in_order_equal_to_runs_in_this_process():
    short = {"sim": {"duration_s": 1.0}}
    specs = [{"robot": "g1", "scenario": "push", "method": "pzcsa", "stabilizer": True, "overrides": short,
              "push": {"force_n": 60.0, "time_s": 0.5, "duration_s": 0.1, "direction": "left"}},
             {"robot": "talos", "scenario": "forward", "method": "preview", "stabilizer": False, "overrides": short},
             {"robot": "talos", "scenario": "nowhere.toml"}]
    rows = run_grid(specs, processes=2, progress=False)
    assert [r["spec"] for r in rows] == specs
    assert "nowhere.toml" in rows[2]["error"]
    for spec, row in zip(specs[:2], rows):
        here = run_one(spec)
        assert {k: v for k, v in row.items() if k not in TIMING} == {k: v for k, v in here.items() if k not in TIMING}
    unpushed = run_one({**specs[0], "push": {"force_n": 0.0}})
    assert rows[0]["com_error_rms_m"] != unpushed["com_error_rms_m"]  # the spec's push acted at 0.5 s
    assert rows[0]["ticks"] == rows[1]["ticks"] == 200
    half = {"force_n": 30.0, "time_s": 0.5, "duration_s": 0.1, "direction": "left"}
    twice = run_one({**{k: v for k, v in specs[0].items() if k != "push"}, "pushes": [half, half]})
    assert {k: v for k, v in twice.items() if k not in TIMING | {"spec"}} == \
        {k: v for k, v in rows[0].items() if k not in TIMING | {"spec"}}  # two 30 N pushes at one tick add up to 60 N


OWN = (PushConfig(80.0, 0.1, 5.4, "left"), PushConfig(40.0, 0.1, 7.0, direction_deg=30.0))
CFG_PUSH = PushConfig()


def test_spec_pushes_replace_the_scenario_s():
    assert spec_pushes({}, OWN, CFG_PUSH) == OWN
    assert spec_pushes({"push": {"force_n": 0.0}}, OWN, CFG_PUSH) == (PushConfig(0.0, 0.1, 5.4, "left"),)
    assert spec_pushes({"push": {"direction_deg": 45}}, OWN, CFG_PUSH) == \
        (PushConfig(80.0, 0.1, 5.4, "left", direction_deg=45.0),)
    assert spec_pushes({"push": {"force_n": 10.0}}, (), CFG_PUSH) == (PushConfig(force_n=10.0),)
    assert spec_pushes({"push": {"direction": "right"}}, OWN[1:], CFG_PUSH) == \
        (PushConfig(40.0, 0.1, 7.0, "right"),)  # a name given alone drops the base's angle
    assert spec_pushes({"pushes": [{"force_n": 5, "time_s": 1, "direction_deg": 200},
                                   {"force_n": 6, "time_s": 1, "direction": "backward"}]}, OWN, CFG_PUSH) == \
        (PushConfig(5.0, 0.1, 1.0, direction_deg=200.0), PushConfig(6.0, 0.1, 1.0, "backward"))
    assert spec_pushes({"pushes": []}, OWN, CFG_PUSH) == ()


@pytest.mark.parametrize("spec, message", [
    ({"push": {"force_n": 1.0}, "pushes": []}, r": give push or pushes, not both$"),
    ({"push": {"direction_deg": float("nan")}}, r": push.direction_deg must be finite, got nan$"),
    ({"push": {"force_n": -1.0}}, r": push.force_n must be >= 0, got -1.0$"),
    ({"push": {"heading": 3}}, r": push: unknown key 'heading'"),
    ({"pushes": [{"force_n": 1.0}, {"direction": "up"}]}, r": pushes\[1\].direction must be one of .*, got 'up'$"),
    ({"pushes": [{"direction_deg": "north"}]}, r": pushes\[0\].direction_deg must be a number, got 'north'$"),
    ({"pushes": {"force_n": 1.0}}, r": pushes must be a list of tables"),
    ({"pushes": [3]}, r": pushes\[0\] must be a table, got 3$"),
])
def test_a_bad_spec_push_is_one_user_error(spec, message):
    with pytest.raises(UserError, match=message):
        spec_pushes(spec, OWN, CFG_PUSH)
