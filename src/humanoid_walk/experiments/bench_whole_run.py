"""Whole runs timed from outside: `run_folder.execute` (what `humanoid-walk run` does after
parsing), the CLI as a fresh process, and the same walk with more steps (a scenario file written
for it), which separates a run's fixed cost from its cost per simulated second.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from humanoid_walk.config import RunConfig
from humanoid_walk.robot.description import RobotDescription


def time_execute(cfg: RunConfig, out_dir: Path, repeat: int) -> dict:
    """Best of `repeat` `run_folder.execute` calls (what `humanoid-walk run` does after parsing:
    model build, run_walk, parquet + metrics, recording through the recording process)."""
    import resource

    from humanoid_walk.runner.run_folder import execute

    def cpu(who):
        r = resource.getrusage(who)
        return r.ru_utime + r.ru_stime

    best = None
    for i in range(repeat):
        c0, k0 = cpu(resource.RUSAGE_SELF), cpu(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        m = execute(cfg, out_dir / f"execute-{i}")
        wall = time.perf_counter() - t0
        c1, k1 = cpu(resource.RUSAGE_SELF), cpu(resource.RUSAGE_CHILDREN)
        if best is None or wall < best["wall_s"]:
            best = {"wall_s": wall, "loop_wall_s": m["loop_wall_time_s"], "record_s": m.get("record_wall_time_s", 0.0),
                    "sim_time_s": m["sim_time_s"], "ticks": int(m["ticks"]), "run_walk_s": m["wall_time_s"],
                    "cpu_s": c1 - c0, "child_cpu_s": k1 - k0}
    return best


def long_scenario(out_dir: Path, name: str = "forward", factor: int = 4,
                  robot: RobotDescription | None = None) -> Path:
    """A copy of a built-in straight-walk scenario with `factor` times its steps (a scenario file
    in `out_dir`), to separate the run's fixed cost from its cost per simulated second. For a
    robot the scenario has no table for, the copy is scaled as the built-in one would be (a file
    outside the built-in folder is taken as written)."""
    import tomli_w

    from humanoid_walk.paths import models_dir
    from humanoid_walk.plan.scenario_scaling import Scaling, has_lengths, scale_scenario
    from humanoid_walk.robot.body_size import REFERENCE_ROBOT
    from humanoid_walk.toml_tables import read_toml

    data = read_toml(models_dir() / "scenarios" / f"{name}.toml", "scenario file")
    if robot is not None and robot.name != REFERENCE_ROBOT and robot.name not in data.get("robot", {}) \
            and has_lengths(data):
        data = scale_scenario(data, Scaling.for_robot(robot))
    data["generator"]["n_steps"] = int(data["generator"]["n_steps"]) * factor
    data["description"] = f"{name} with {factor}x the steps (benchmark)"
    path = out_dir / f"{name}-x{factor}.toml"
    path.write_bytes(tomli_w.dumps(data).encode())
    return path


def time_cli(robot: str, out_dir: Path) -> float:
    """Wall time of `humanoid-walk run --robot R --quiet --out DIR` as a fresh process (includes
    interpreter start and imports), seconds."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "humanoid_walk.cli", "run", "--robot", robot, "--quiet",
                    "--out", str(out_dir / "cli")], check=False, capture_output=True)
    return time.perf_counter() - t0
