"""The run configuration's checks."""

from __future__ import annotations

import pytest

from humanoid_walk.config import RunConfig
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
    with pytest.raises(UserError, match=r"^case 3: pattern: n_order must be an integer, got 'x'$"):
        config_with({"pattern.n_order": "x"}, where="case 3")
    with pytest.raises(UserError, match=r"^case 3: pole 1.5 is not strictly inside the unit circle$"):
        config_with({"pattern.poles": [0.9, 1.5]}, where="case 3")
