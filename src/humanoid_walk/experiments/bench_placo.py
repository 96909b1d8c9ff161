"""The placo part: PlaCo's `WalkPatternGenerator` planned (a QP), replanned and sampled per tick,
on the loop's scenario with a replan at every lift-off, and on every built-in scenario with the
scenario's own replans.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class _ReplanPass:
    """One pass over the ticks with a replan one tick into every single support PlaCo allows."""

    total_s: float
    replans_s: list[float]
    failed: int


def _sampling_pass(robot, plan, tl, z_c: float, dt: float, n: int) -> tuple[float, float]:
    """(QP plan seconds, sampling seconds per tick) of a fresh PlacoPattern over `n` ticks."""
    from humanoid_walk.pattern.placo_adapter import PlacoPattern

    pat = PlacoPattern(robot, plan, tl, z_c, dt)
    t0 = time.perf_counter()
    for _k in range(n):
        pat.step(None)
    return pat.qp_plan_cost_s, (time.perf_counter() - t0) / n


def _replan_pass(robot, plan, tl, z_c: float, dt: float, n: int, lift: set[int]) -> _ReplanPass:
    """A fresh PlacoPattern over `n` ticks, replanned (same plan, from the current CoM state) at
    every tick of `lift` where PlaCo can replan."""
    from humanoid_walk.pattern.placo_adapter import PlacoPattern

    pat = PlacoPattern(robot, plan, tl, z_c, dt)
    costs = []
    t0 = time.perf_counter()
    for k in range(n):
        if k in lift and pat.wpg.can_replan_supports(pat.trajectory, k * dt):
            t1 = time.perf_counter()
            pat.replan(plan, tl, k * dt)
            costs.append(time.perf_counter() - t1)
        pat.step(None)
    total = time.perf_counter() - t0
    return _ReplanPass(total_s=total, replans_s=costs, failed=sum(1 for ok in pat.replan_success if not ok))


def placo_costs(robot, plan, z_c: float, dt: float, n: int, repeat: int) -> dict:
    """PlaCo's WalkPatternGenerator on `plan`: planned once then sampled for `n` ticks; and the
    same with a replan (same plan, from the current CoM state) one tick into every single support
    PlaCo allows, as an online controller would run it."""
    from humanoid_walk.plan.timeline import PlanTimeline

    tl = PlanTimeline(plan, dt)
    # one tick into each single support (PlaCo replans only from a single support that is not
    # followed by the end support: `WalkPatternGenerator.can_replan_supports`)
    lift = {round(t / dt) + 1 for t in tl.single_start_s}
    best_plan, best_step = math.inf, math.inf
    best: _ReplanPass | None = None
    for _ in range(repeat):
        plan_s, step_s = _sampling_pass(robot, plan, tl, z_c, dt, n)
        best_plan, best_step = min(best_plan, plan_s), min(best_step, step_s)
        run = _replan_pass(robot, plan, tl, z_c, dt, n, lift)
        if best is None or run.total_s < best.total_s:
            best = run
    costs = best.replans_s
    return {"method": "placo", "us_per_tick": 1e6 * best_step, "plan_ms": 1e3 * best_plan,
            "replan_ms_mean": 1e3 * float(np.mean(costs)) if costs else None,
            "replan_ms_max": 1e3 * float(np.max(costs)) if costs else None,
            "replans": len(costs), "replans_failed": best.failed, "us_per_tick_replanning": 1e6 * best.total_s / n}


def _scenario_pass(robot, name: str, sc, dt: float, n: int) -> tuple[float, dict]:
    """(whole seconds, row) of PlaCo's generator on scenario `sc` (called `name` in the row) for
    `n` ticks, the scenario's replans applied at their times."""
    from humanoid_walk.pattern.placo_adapter import PlacoPattern
    from humanoid_walk.plan.replan import replace_steps_after
    from humanoid_walk.plan.timeline import PlanTimeline

    plan = sc.plan
    t_start = time.perf_counter()
    pat = PlacoPattern(robot, plan, PlanTimeline(plan, dt), robot.desc.walk.com_height_m, dt)
    replans = list(sc.replans)
    tick = 0.0
    for k in range(n):
        t = k * dt
        while replans and t >= replans[0][0] - 1e-9:
            t_re, steps = replans.pop(0)
            plan = replace_steps_after(plan, t_re, list(steps), dt)
            pat.replan(plan, PlanTimeline(plan, dt), t)
        t0 = time.perf_counter()
        pat.step(None)
        tick += time.perf_counter() - t0
    total = time.perf_counter() - t_start
    return total, {"scenario": name, "steps": len(sc.plan.steps), "plan_ms": 1e3 * pat.plan_cost_s,
                   "qp_ms": 1e3 * pat.qp_plan_cost_s, "replans_ms": [1e3 * c for c in pat.replan_costs_s],
                   "step_us": 1e6 * tick / n}


def placo_scenario_costs(robot, dt: float, repeat: int = 1, scenarios: list[str] | None = None) -> list[dict]:
    """PlaCo's generator on each built-in scenario (or `scenarios`) with the scenario's own
    replans, sampled over its planned duration; best of `repeat` (by the whole run's cost).

    Rows: scenario, steps, plan_ms (constructor: PlaCo robot, supports, plan), qp_ms (the plan's
    QP), replans_ms (each replan), step_us (sampling, per tick).
    """
    from humanoid_walk.plan.scenarios import load_scenario, scenario_names

    rows = []
    for name in scenarios or scenario_names():
        sc = load_scenario(name, robot.desc, dt)
        n = round(sc.duration_hint_s / dt) + 1
        rows.append(min((_scenario_pass(robot, name, sc, dt, n) for _ in range(repeat)), key=lambda run: run[0])[1])
    return rows
