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
