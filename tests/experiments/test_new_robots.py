"""Romeo and iCub, loaded from the URDFs exactly as example-robot-data ships them, walk every target
scenario with the stabilizer: no fall, every step, the measured ZMP at least 5 mm inside the
support polygon in single support and within 20 mm rms of the reference."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments.grid import run_one

SCENARIOS = ("forward", "backward", "lateral", "turn", "curve", "step-positions", "sudden-change")


@pytest.mark.sim
@pytest.mark.slow
@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("robot", ["romeo", "icub"])
def test_new_robot_walks_the_scenario(robot, scenario):
    m = run_one({"robot": robot, "scenario": scenario, "method": "pzcsa", "stabilizer": True})
    assert "error" not in m, m.get("error")
    assert not m["fell"] and not m["failed"]
    assert m["steps_completed"] == m["steps_planned"] > 0
    assert m["zmp_margin_min_single_support_m"] >= 0.005
    assert m["zmp_error_rms_m"] <= 0.020
