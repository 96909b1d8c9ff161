"""The sim part: the simulation layer alone. Standing (`run_stand`, what `humanoid-walk run
--scenario stand` simulates) against raw `mj_step` for the same simulated time, a fresh PlaCo
robot, and the per-call costs (`bench_micro`).
"""

from __future__ import annotations

import time

from humanoid_walk.config import RunConfig
from humanoid_walk.experiments.bench_micro import call_costs
from humanoid_walk.experiments.bench_replay import raw_physics_s

STAND_SECONDS = 10.0
"""Simulated seconds of the standing run of the sim part (unless `duration_s` is given)."""


def sim_costs(robot, seconds: float = STAND_SECONDS, repeat: int = 3, number: int = 2000) -> dict:
    """Standing against raw mj_step for `seconds` simulated, and the cost per call of each
    simulation and measurement function on a standing robot. Keys: raw_rtf, stand_rtf, seconds,
    costs (label -> us), placo_ms, ncon, timestep_s, substeps, dof, mass_kg."""
    from humanoid_walk.runner.standing import run_stand

    cfg = RunConfig(robot=robot.desc.name, scenario="stand")
    cfg.sim.duration_s = seconds
    m = robot.mj.model
    raw_rtf = seconds / raw_physics_s(robot, round(seconds / m.opt.timestep), repeat)
    stand_rtf = max(run_stand(robot, cfg).metrics["real_time_factor"] for _ in range(repeat))
    t0 = time.perf_counter()
    robot.make_placo()
    placo_ms = 1e3 * (time.perf_counter() - t0)
    calls = call_costs(robot, cfg.sim.control_dt_s, number)
    return {"raw_rtf": raw_rtf, "stand_rtf": stand_rtf, "seconds": seconds, "costs": calls.costs_us,
            "placo_ms": placo_ms, "ncon": calls.ncon, "timestep_s": float(m.opt.timestep),
            "substeps": calls.substeps, "dof": len(robot.mj.joint_names), "mass_kg": float(robot.mj.mass_kg)}
