"""One configuration simulated in memory (no file written), with the robots a process keeps warm.

The sweep workers and the Python API run through `simulate`; `run_folder.execute` adds the
recording and the run folder around the same stages.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from humanoid_walk.config import RunConfig

if TYPE_CHECKING:
    from humanoid_walk.robot.robot import Robot
    from humanoid_walk.run.result import RunResult


@dataclass
class Robots:
    """Built robots by what their MuJoCo model depends on (description, physics step, mass scale),
    so that the runs of one process pay the model's compilation once per robot."""

    built: dict[tuple[str, float, float], Robot] = field(default_factory=dict)

    def get(self, cfg: RunConfig) -> Robot:
        from humanoid_walk.robot.robot import build_robot

        key = (cfg.robot, cfg.sim.timestep_s, cfg.model_error.mass_scale)
        if key not in self.built:
            self.built[key] = build_robot(cfg.robot, cfg)
        return self.built[key]


def simulate(cfg: RunConfig, robots: Robots | None = None) -> RunResult:
    """Run `cfg` (standing or walking, as `run_folder.execute` decides) and return its result; a
    fall or a failed IK is a result, a bad robot or scenario a UserError."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.description import load_robot
    from humanoid_walk.run.run_folder import SCENARIOS
    from humanoid_walk.run.walk import run_walk

    desc = load_robot(cfg.robot)
    scenario = load_scenario(cfg.scenario, desc, cfg.sim.control_dt_s)
    robot = (robots or Robots()).get(cfg)
    if scenario.name in SCENARIOS and not scenario.plan.steps:
        return SCENARIOS[scenario.name](robot, cfg, scenario, None)
    return run_walk(cfg, scenario, robot)
