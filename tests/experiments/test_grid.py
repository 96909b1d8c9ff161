"""Grids of specs: validated configurations (no attribute set blindly), rows in the specs' order
from warm workers equal to the same runs in this process, and a push that replaces the scenario's."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.grid import run_grid, run_one, spec_config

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
