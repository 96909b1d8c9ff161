"""What a walking run costs, on one core (`humanoid-walk bench`), in four parts:

- *loop*: the walking loop's stages per control tick, from the loop's own timing points
  (`bench_stages`); the plain run (no clock) and its real-time factor; the physics floor
  (`bench_replay`); the whole command (`bench_whole_run`); each pattern generator inside the
  loop; optionally a pyinstrument profile (`bench_profile`).
- *sim*: the simulation layer alone (`bench_sim`): standing against raw `mj_step`, the cost of
  one call of each simulation and measurement function (`bench_micro`).
- *pattern*: each generator streaming on the robot's footsteps as the loop would tick it, and on
  the paper's parameters offline (samples per second) and streaming (microseconds per tick)
  (`bench_patterns`).
- *placo*: PlaCo's `WalkPatternGenerator`: plan, replan and per-tick sampling, on `forward` with
  a replan at every lift-off and on every built-in scenario with its own replans (`bench_placo`).

This module runs the parts for each robot and writes the report (`bench_report`). All timings
are the best of `repeat` (the machine may be shared); `pin_one_core()` restricts the process
(and its children) to one CPU.
"""

from __future__ import annotations

import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np

from humanoid_walk.config import RunConfig
from humanoid_walk.experiments.bench_machine import pin_one_core
from humanoid_walk.experiments.bench_patterns import paper_pattern_costs, pattern_costs
from humanoid_walk.experiments.bench_placo import placo_costs, placo_scenario_costs
from humanoid_walk.experiments.bench_profile import profile_text
from humanoid_walk.experiments.bench_replay import capture_ctrl, raw_physics_s, replay_physics_s
from humanoid_walk.experiments.bench_report import markdown
from humanoid_walk.experiments.bench_results import Bench, LoopBench, RobotBench
from humanoid_walk.experiments.bench_sim import STAND_SECONDS, sim_costs
from humanoid_walk.experiments.bench_stages import StageRun, best_runs, time_stages
from humanoid_walk.experiments.bench_whole_run import long_scenario, time_cli, time_execute

PARTS = ("loop", "sim", "pattern", "placo")
"""The benchmark's parts, in the report's order (`--part all` is every one)."""


def _whole_run(robot, cfg: RunConfig, repeat: int, duration_s: float | None,
               out_dir: Path | None) -> tuple[dict, float | None]:
    """(best `execute`, CLI seconds): at full length (`duration_s` None) also the CLI process and
    the same walk 4x longer (`execute["long"]`): fixed cost and cost per simulated second."""
    cli = None
    with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
        execute = time_execute(cfg, Path(tmp), repeat)
        if duration_s is None:
            cli = time_cli(cfg.robot, Path(tmp))
            long_cfg = dataclasses.replace(cfg, scenario=str(long_scenario(Path(tmp), cfg.scenario,
                                                                           robot=robot.desc)))
            execute["long"] = time_execute(long_cfg, Path(tmp) / "long", max(1, repeat - 1))
    return execute, cli


def _methods_in_loop(robot, cfg: RunConfig, sc, repeat: int) -> list[StageRun]:
    """The best clocked run of each pattern generator in the loop (of `repeat - 1`, at least one)."""
    from humanoid_walk.config import METHODS

    in_loop = []
    for method in METHODS:
        c = dataclasses.replace(cfg, pattern=dataclasses.replace(cfg.pattern, method=method))
        in_loop.append(min((time_stages(robot, c, sc) for _ in range(max(1, repeat - 1))),
                           key=lambda r: r.laps_s))
    return in_loop


def bench_loop(robot, cfg: RunConfig, sc, *, repeat: int, duration_s: float | None, profile: bool,
               whole_run: bool, all_methods: bool, out_dir: Path | None = None) -> LoopBench:
    """The loop part for one robot (`whole_run`: execute() and, at full length, the CLI and a 4x
    longer walk; `all_methods`: every generator in the loop)."""
    stages, plain = best_runs(robot, cfg, sc, repeat)
    n_sub = round(cfg.sim.control_dt_s / cfg.sim.timestep_s)
    n_steps = plain["ticks"] * n_sub
    raw = raw_physics_s(robot, n_steps, repeat)
    servo = capture_ctrl(robot, cfg, sc)
    replay, q_end = replay_physics_s(robot, servo, n_sub, repeat)
    execute, cli = _whole_run(robot, cfg, repeat, duration_s, out_dir) if whole_run else (None, None)
    in_loop = _methods_in_loop(robot, cfg, sc, repeat) if all_methods else []
    tree, flat = profile_text(robot, cfg, sc) if profile else ("", "")
    return LoopBench(scenario=cfg.scenario, method=cfg.pattern.method, stages=stages, plain=plain, execute=execute,
                     cli_s=cli, raw_s=raw, replay_s=replay, replay_matches=bool(np.array_equal(q_end, servo.qpos_end)),
                     n_physics_steps=n_steps, methods_in_loop=in_loop, profile_tree=tree, profile_flat=flat)


def bench_robot(name: str, *, parts: tuple[str, ...] = PARTS, scenario_name: str = "forward",
                duration_s: float | None = None, repeat: int = 3, out_dir: Path | None = None,
                profile: bool = True, whole_run: bool = True, all_methods: bool = True,
                sim_calls: int = 2000, placo_scenarios: list[str] | None = None) -> RobotBench:
    """The `parts` of the benchmark for one robot (default method and scenario; `duration_s`
    shortens the walking runs and the standing one, e.g. for tests; `sim_calls` calls per batch in
    the sim part's per-call costs; `placo_scenarios` limits the placo part's scenarios)."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.runner.walk import planned_duration

    cfg = RunConfig(robot=name, scenario=scenario_name)
    cfg.sim.duration_s = duration_s
    robot = build_robot(name, cfg)
    sc = load_scenario(scenario_name, robot.desc, cfg.sim.control_dt_s)
    out = RobotBench(robot=name)
    if "loop" in parts:
        out.loop = bench_loop(robot, cfg, sc, repeat=repeat, duration_s=duration_s, profile=profile,
                              whole_run=whole_run, all_methods=all_methods, out_dir=out_dir)
    if "sim" in parts:
        out.sim = sim_costs(robot, duration_s or STAND_SECONDS, repeat, sim_calls)
    if "pattern" in parts:
        out.patterns = pattern_costs(robot, cfg, sc, repeat)
    if "placo" in parts:
        dt = cfg.sim.control_dt_s
        z_c = cfg.pattern.com_height_m or robot.desc.walk.com_height_m
        out.placo = placo_costs(robot, sc.plan, z_c, dt, round(planned_duration(cfg, sc) / dt), repeat)
        out.placo_scenarios = placo_scenario_costs(robot, dt, repeat, placo_scenarios)
    return out


def run_bench(robots: list[str], out: Path | None, *, parts: tuple[str, ...] = PARTS, repeat: int = 3,
              duration_s: float | None = None, profile: bool = True,
              command: str = "humanoid-walk bench") -> tuple[Bench, str]:
    """Pin to one core, run the `parts` for each robot, write the markdown to `out` (if given)."""
    from humanoid_walk.output.files import atomic_write_bytes

    cpu = pin_one_core()
    t0 = time.perf_counter()
    results = [bench_robot(name, parts=parts, repeat=repeat, duration_s=duration_s, profile=profile)
               for name in robots]
    paper_rows = paper_pattern_costs(repeat=repeat) if "pattern" in parts else None
    bench = Bench(parts=parts, robots=results, paper_patterns=paper_rows, command=command, cpu=cpu,
                  seconds=time.perf_counter() - t0)
    text = markdown(bench)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(out, text.encode())
    return bench, text
