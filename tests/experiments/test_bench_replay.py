"""The physics replay is the run's own physics: plain mj_step on the run's servo targets ends in
the run's final state bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.experiments.bench_replay import capture_ctrl, raw_physics_s, replay_physics_s
from humanoid_walk.runner.walk import run_walk


@pytest.mark.sim
def test_replay_floor_is_the_runs_physics(talos_forward):
    cfg, robot, sc = talos_forward
    servo = capture_ctrl(robot, cfg, sc)
    assert servo.ctrl.shape == (round(cfg.sim.duration_s / cfg.sim.control_dt_s), robot.mj.model.nu)
    np.testing.assert_array_equal(servo.qpos_end, run_walk(cfg, sc, robot).log.qpos[-1])  # the run itself
    n_sub = round(cfg.sim.control_dt_s / cfg.sim.timestep_s)
    wall, q_replay = replay_physics_s(robot, servo, n_sub, repeat=1)
    assert wall > 0 and math.isfinite(wall)
    np.testing.assert_array_equal(q_replay, servo.qpos_end)  # plain mj_step, the run's own physics
    assert not np.array_equal(servo.qpos_end, servo.qpos0)  # it did walk
    raw = raw_physics_s(robot, 50, repeat=1)
    assert raw > 0 and math.isfinite(raw)
