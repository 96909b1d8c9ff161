"""The benchmark's measuring functions on a short run: stage costs add up, the timers leave the
loop's behaviour unchanged and are removed afterwards, the physics replay is the run's physics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.experiments import bench
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.run.walk import run_walk
from humanoid_walk.sim.simulation import Simulation

DURATION_S = 1.5  # Talos forward: the first lift-off is inside this


@pytest.fixture(scope="module")
def setup():
    cfg = RunConfig(robot="talos", scenario="forward")
    cfg.sim.duration_s = DURATION_S
    robot = build_robot("talos", cfg)
    sc = load_scenario("forward", robot.desc, cfg.sim.control_dt_s)
    return cfg, robot, sc


def test_stage_costs_are_positive_and_add_up(setup):
    cfg, robot, sc = setup
    r = bench.time_stages(robot, cfg, sc)
    assert r.ticks == round(DURATION_S / cfg.sim.control_dt_s)
    for key, _ in bench.STAGES:
        v = r.per_tick_us[key]
        assert math.isfinite(v) and v >= 0.0, key
        # forward has no replan; with the dynamics filter on, its set-up ticks the pattern ahead
        if key not in ("replan", "pattern"):
            assert v > 0.0, key
    assert r.per_tick_us["replan"] == 0.0
    if "DynamicsFilter.compute" not in r.missing and cfg.stabilizer.enabled:
        assert r.setup_s[bench.SETUP_PREPASS] > 0  # the pre-pass is set-up, not a tick cost
    assert r.call_s >= r.wall_s  # the call contains the loop (structure, not speed)
    # the named stages are nested inside the loop: they cannot exceed it
    assert r.named_sum_us <= r.total_us * 1.001
    assert math.isclose(r.named_sum_us + r.per_tick_us[bench.REST], r.total_us, rel_tol=1e-9)


def test_instrumentation_changes_nothing_and_is_removed(setup):
    cfg, robot, sc = setup
    step_before = Simulation.__dict__["advance"]
    acc = bench.StageTimes()
    with bench.instrumented(acc):
        assert Simulation.__dict__["advance"] is not step_before
        timed = run_walk(cfg, sc, robot)
    assert Simulation.__dict__["advance"] is step_before
    import mujoco

    from humanoid_walk.sim import simulation as sim_module

    assert sim_module.mujoco is mujoco
    plain = run_walk(cfg, sc, robot)
    for name, col in plain.columns.items():
        if name != "support":
            np.testing.assert_array_equal(np.asarray(timed.columns[name]), np.asarray(col), err_msg=name)
    # every physics substep went through the MuJoCo timer
    assert acc.calls["mujoco"] == 2 * plain.metrics["ticks"] * round(cfg.sim.control_dt_s / cfg.sim.timestep_s)


def test_replay_floor_is_the_runs_physics(setup):
    cfg, robot, sc = setup
    servo = bench.capture_ctrl(robot, cfg, sc)
    assert servo.ctrl.shape == (round(DURATION_S / cfg.sim.control_dt_s), robot.mj.model.nu)
    n_sub = round(cfg.sim.control_dt_s / cfg.sim.timestep_s)
    wall, q_replay = bench.replay_physics_s(robot, servo, n_sub, repeat=1)
    assert wall > 0 and math.isfinite(wall)
    np.testing.assert_array_equal(q_replay, servo.qpos_end)  # plain mj_step, the run's own physics
    assert not np.array_equal(servo.qpos_end, servo.qpos0)  # it did walk
    raw = bench.raw_physics_s(robot, 50, repeat=1)
    assert raw > 0 and math.isfinite(raw)


def test_pattern_costs_cover_every_generator(setup):
    cfg, robot, sc = setup
    rows = bench.pattern_costs(robot, cfg, sc, repeat=1)
    assert [r["method"] for r in rows] == [*bench.STREAMING_METHODS, "placo"]
    for r in rows:
        assert r["us_per_tick"] > 0 and math.isfinite(r["us_per_tick"]), r["method"]
    placo = rows[-1]
    assert placo["replans"] >= 1 and placo["replan_ms_mean"] > 0
    assert placo["us_per_tick_replanning"] > placo["us_per_tick"]
    assert rows[0]["window"] == cfg.pattern.n_order + 2


def test_report_renders(setup):
    r = bench.bench_robot("talos", duration_s=0.5, repeat=1, profile=False, whole_run=False,
                          all_methods=False)
    assert r.replay_matches
    text = bench.markdown([r], "humanoid-walk bench --duration 0.5", None, 1.0)
    assert "## Targets (issue 6)" in text and "advanced PZCSA streaming" in text
    assert "nan" not in text.lower()
