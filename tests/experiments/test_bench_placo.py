"""PlaCo's generator is costed with its replans: one at every lift-off on the loop's scenario,
the scenario's own on every built-in one."""

from __future__ import annotations

from humanoid_walk.experiments.bench_placo import placo_costs, placo_scenario_costs
from humanoid_walk.plan.scenarios import load_scenario


def test_placo_costs_replan_at_the_lift_offs(talos_forward):
    cfg, robot, sc = talos_forward
    dt = cfg.sim.control_dt_s
    placo = placo_costs(robot, sc.plan, robot.desc.walk.com_height_m, dt, round(cfg.sim.duration_s / dt), repeat=1)
    assert placo["replans"] >= 1 and placo["replans_failed"] == 0 and placo["replan_ms_mean"] > 0
    assert placo["replan_ms_max"] >= placo["replan_ms_mean"]
    assert placo["us_per_tick"] > 0 and placo["plan_ms"] > 0


def test_placo_scenario_costs_count_the_scenarios_replans(talos_forward):
    _, robot, _ = talos_forward
    (row,) = placo_scenario_costs(robot, 0.005, scenarios=["sudden-change"])
    sc = load_scenario("sudden-change", robot.desc, 0.005)
    assert row["scenario"] == "sudden-change" and row["steps"] == len(sc.plan.steps)
    assert len(row["replans_ms"]) == len(sc.replans) >= 1
    assert row["plan_ms"] >= row["qp_ms"] > 0 and row["step_us"] > 0
