"""Fixtures of the benchmark's tests: one short Talos `forward` walk set up once."""

from __future__ import annotations

import pytest

BENCH_DURATION_S = 1.5
"""Simulated seconds of the benchmark tests' walk (Talos forward: the first lift-off is inside)."""


@pytest.fixture(scope="session")
def talos_forward():
    """(cfg, robot, scenario) of a BENCH_DURATION_S Talos `forward` walk."""
    from humanoid_walk.config import RunConfig
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot

    cfg = RunConfig(robot="talos", scenario="forward")
    cfg.sim.duration_s = BENCH_DURATION_S
    robot = build_robot("talos", cfg)
    sc = load_scenario("forward", robot.desc, cfg.sim.control_dt_s)
    return cfg, robot, sc
