"""The benchmark's measuring functions on short runs: the loop's laps tile the run (every stage,
one lap per tick or per whole-body period, adding up to the loop), the clock leaves the run
unchanged, the physics replay is the run's physics, every generator is costed and the report has
a section per part. Nothing here checks how fast anything is: timings depend on the machine."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

from humanoid_walk.cli.main import main as cli_main
from humanoid_walk.config import RunConfig
from humanoid_walk.experiments import bench
from humanoid_walk.pattern.design import METHODS as LIPM_METHODS
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.runner.walk import run_walk
from humanoid_walk.stage_clock import StageClock

DURATION_S = 1.5  # Talos forward: the first lift-off is inside this
PER_TICK = ("physics", "trace")
PER_PERIOD = ("plan", "feet", "stabilizer", "ik", "feedforward", "servo ramp", "events", "feedback", "stepping")


@pytest.fixture(scope="module")
def setup():
    cfg = RunConfig(robot="talos", scenario="forward")
    cfg.sim.duration_s = DURATION_S
    robot = build_robot("talos", cfg)
    sc = load_scenario("forward", robot.desc, cfg.sim.control_dt_s)
    return cfg, robot, sc


@pytest.fixture(scope="module")
def paper_rows():
    return bench.paper_pattern_costs(n_offline=5000, n_ticks=200, repeat=1)


def test_lap_names_are_the_loops_stages():
    names = [k for k, _ in bench.LAPS]
    assert len(set(names)) == len(names)
    assert set(names) == set(bench.FIXED_LAPS) | set(PER_TICK) | set(PER_PERIOD)


@pytest.mark.sim
def test_laps_tile_the_run(setup):
    cfg, robot, sc = setup
    r = bench.time_stages(robot, cfg, sc)
    dt = cfg.sim.control_dt_s
    ticks = round(DURATION_S / dt)
    periods = math.ceil(ticks / round(cfg.sim.whole_body_dt_s / dt))
    assert (r.ticks, r.periods, r.fell) == (ticks, periods, False)
    assert list(r.seconds) == [k for k, _ in bench.LAPS]  # every stage, in loop order, nothing else
    assert r.laps == {"set-up": 1, "prepass": 1} | dict.fromkeys(PER_TICK, ticks) | dict.fromkeys(PER_PERIOD, periods)
    assert all(v > 0 for v in r.seconds.values())
    assert r.loop_names() == [k for k, _ in bench.LAPS if k not in bench.FIXED_LAPS]
    # the per-tick costs add up to the loop; the loop and the fixed laps to all the laps
    assert math.isclose(sum(r.per_tick_us().values()) * ticks, 1e6 * r.loop_s, rel_tol=1e-12)
    assert math.isclose(r.loop_s + r.fixed_s, r.laps_s, rel_tol=1e-12)
    for k, us in r.per_lap_us().items():
        assert math.isclose(us * r.laps[k], 1e6 * r.seconds[k], rel_tol=1e-12), k
    # the laps run inside the call: what is left is the result building after the loop
    assert 0 < r.result_s < r.call_s


@pytest.mark.sim
def test_the_clock_changes_nothing(setup):
    cfg, robot, sc = setup
    clock = StageClock()
    clock.restart()
    timed = run_walk(cfg, sc, robot, clock=clock)
    plain = run_walk(cfg, sc, robot)
    assert clock.laps["physics"] == plain.metrics["ticks"]
    for name, col in plain.columns.items():
        np.testing.assert_array_equal(np.asarray(timed.columns[name]), np.asarray(col), err_msg=name)


@pytest.mark.sim
def test_replay_floor_is_the_runs_physics(setup):
    cfg, robot, sc = setup
    servo = bench.capture_ctrl(robot, cfg, sc)
    assert servo.ctrl.shape == (round(DURATION_S / cfg.sim.control_dt_s), robot.mj.model.nu)
    np.testing.assert_array_equal(servo.qpos_end, run_walk(cfg, sc, robot).log.qpos[-1])  # the run itself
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
    assert [r["method"] for r in rows] == list(bench.STREAMING_METHODS)
    for r in rows:
        for key in ("us_per_tick", "first_tick_ms", "batch_us_per_tick"):
            assert r[key] > 0 and math.isfinite(r[key]), (r["method"], key)
    assert rows[0]["window"] == cfg.pattern.n_order + 2
    dt = cfg.sim.control_dt_s
    placo = bench.placo_costs(robot, sc.plan, robot.desc.walk.com_height_m, dt, round(DURATION_S / dt), repeat=1)
    assert placo["replans"] >= 1 and placo["replans_failed"] == 0 and placo["replan_ms_mean"] > 0
    assert placo["replan_ms_max"] >= placo["replan_ms_mean"]


def test_paper_pattern_costs_cover_every_generator(paper_rows):
    rows = paper_rows
    assert [r["method"] for r in rows] == list(LIPM_METHODS)
    for r in rows:
        for key in ("offline_sps", "tick_us", "tick_us_median", "first_ms"):
            assert r[key] > 0 and math.isfinite(r[key]), (r["method"], key)
    assert {r["method"]: r["window"] for r in rows}["pzcsa"] == 322  # N_order 320 + 2


def test_placo_scenario_costs_count_the_scenarios_replans(setup):
    _, robot, _ = setup
    (row,) = bench.placo_scenario_costs(robot, 0.005, scenarios=["sudden-change"])
    sc = load_scenario("sudden-change", robot.desc, 0.005)
    assert row["scenario"] == "sudden-change" and row["steps"] == len(sc.plan.steps)
    assert len(row["replans_ms"]) == len(sc.replans) >= 1
    assert row["plan_ms"] >= row["qp_ms"] > 0 and row["step_us"] > 0


@pytest.mark.sim
def test_sim_costs(setup):
    _, robot, _ = setup
    s = bench.sim_costs(robot, seconds=0.2, repeat=1, number=20)
    assert s["substeps"] == 2 and s["dof"] == len(robot.mj.joint_names)
    assert s["ncon"] >= 4  # standing on both feet
    assert s["raw_rtf"] > 0 and s["stand_rtf"] > 0
    assert all(v > 0 and math.isfinite(v) for v in s["costs"].values())


@pytest.mark.sim
def test_report_has_a_section_per_part(paper_rows):
    r = bench.bench_robot("talos", duration_s=0.5, repeat=1, profile=False, whole_run=False, all_methods=False,
                          sim_calls=20, placo_scenarios=["forward"])
    assert r.loop.replay_matches
    text = bench.markdown(bench.Bench(parts=bench.PARTS, robots=[r], paper_patterns=paper_rows,
                                      command="humanoid-walk bench --duration 0.5", cpu=None, seconds=1.0))
    headings = [ln for ln in text.splitlines() if ln.startswith("## ")]
    assert headings == ["## Whole run against the physics floor", "## Per control tick, by stage (microseconds)",
                        "## Where the time goes", "## Simulation layer: standing against the raw physics",
                        "## Pattern generators", "## PlaCo's walk pattern generator", "## Targets"]
    for _, label in bench.LAPS:  # a row per stage
        assert f"| {label}" in text, label
    stage = re.search(r"\| \*\*loop: sum of the stages\*\* \| (\d+) ticks \| \*\*([\d.]+)\*\*", text)
    assert stage and int(stage[1]) == 100 and math.isclose(float(stage[2]), r.loop.stages.loop_us, abs_tol=0.05)
    assert "Replay ends in the run's state: yes" in text and "advanced PZCSA streaming" in text
    assert "nan" not in text.lower() and "issue" not in text.lower()
    # one part alone: only its section
    loop_only = dataclasses.replace(r, sim=None, patterns=None, placo=None, placo_scenarios=None)
    text = bench.markdown(bench.Bench(parts=("loop",), robots=[loop_only], paper_patterns=None, command="x",
                                      cpu=None, seconds=1.0))
    assert "## Simulation layer" not in text and "## Pattern generators" not in text and "## Targets" in text


@pytest.mark.parametrize("args", [["--part", "physics"], ["--repeat", "0"], ["--duration", "-1"],
                                  ["--robot", "asimo"]])
def test_cli_refuses_bad_options(args, capsys):
    assert cli_main(["bench", *args]) == 2
    assert "error" in capsys.readouterr().err


def test_a_run_stopped_in_its_prepass_has_no_cost_per_tick():
    """A run whose pre-pass fails (Romeo with ZPETC) has no tick: its per-tick figures are NaN,
    not a division by zero that would lose the whole report."""
    run = bench.StageRun(robot="romeo", method="zpetc", ticks=0, sim_time_s=0.0,
                         seconds={"set-up": 0.01, "prepass": 0.2}, laps={"set-up": 1, "prepass": 1},
                         call_s=0.25, fell=False)
    assert math.isnan(run.loop_us) and run.per_tick_us() == {}
    assert run.fixed_s == pytest.approx(0.21)
