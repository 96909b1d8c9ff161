"""One configuration simulated in memory (no file written), with the robots a process keeps warm.

The sweep workers and the Python API run through `simulate`; `run_folder.execute` adds the
recording and the run folder around the same stages.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from humanoid_walk.config import RunConfig

if TYPE_CHECKING:
    from humanoid_walk.plan.scenarios import Scenario
    from humanoid_walk.robot.robot import Robot
    from humanoid_walk.runner.result import RunResult
    from humanoid_walk.world.world import World


@dataclass
class Robots:
    """Built robots by what their MuJoCo model depends on (description, physics step, mass scale),
    so that the runs of one process pay the model's compilation once per robot."""

    built: dict[tuple, Robot] = field(default_factory=dict)

    def get(self, cfg: RunConfig, world: World | None = None) -> Robot:
        """The robot of `cfg` in `world` (the scenario's; the flat floor by default)."""
        from humanoid_walk.robot.robot import build_robot
        from humanoid_walk.world.world import FLAT_FLOOR

        world = world or FLAT_FLOOR
        key = (cfg.robot, cfg.sim.timestep_s, cfg.model_error.mass_scale, world)
        if key not in self.built:
            self.built[key] = build_robot(cfg.robot, cfg, world=world)
        return self.built[key]


def _run_stand(robot: Robot, cfg: RunConfig, scenario: Scenario | None = None,
               progress: Callable[[float], None] | None = None) -> RunResult:
    from humanoid_walk.runner.standing import run_stand

    return run_stand(robot, cfg, progress=progress, scenario_s=None if scenario is None else scenario.duration_hint_s)


def _run_walk(robot: Robot, cfg: RunConfig, scenario: Scenario,
              progress: Callable[[float], None] | None = None) -> RunResult:
    from humanoid_walk.runner.walk import run_walk

    return run_walk(cfg, scenario, robot, progress=progress)


SCENARIOS = {"stand": _run_stand}
"""Scenarios with a runner of their own (robot, cfg, scenario, progress) -> RunResult; every
other scenario is a footstep plan run by `walk.run_walk`."""


def is_own_runner(scenario: Scenario) -> bool:
    """Whether `scenario` runs through its own runner (`SCENARIOS`: standing) rather than the walk."""
    return scenario.name in SCENARIOS and not scenario.plan.steps


def simulated_duration_s(cfg: RunConfig, scenario: Scenario) -> float:
    """Simulated seconds the run of `scenario` will last (for a progress bar)."""
    if is_own_runner(scenario):
        from humanoid_walk.runner.standing import stand_duration

        return stand_duration(cfg, scenario.duration_hint_s)
    from humanoid_walk.runner.walk import planned_duration

    return planned_duration(cfg, scenario)


def run_scenario(robot: Robot, cfg: RunConfig, scenario: Scenario,
                 progress: Callable[[float], None] | None = None) -> RunResult:
    """The run of `scenario` on `robot`: standing for a scenario with its own runner, else the
    walking loop; its metrics carry the run's `status` (`runner.status`)."""
    from humanoid_walk.runner.status import run_status

    if is_own_runner(scenario):
        result = SCENARIOS[scenario.name](robot, cfg, scenario, progress)
    else:
        result = _run_walk(robot, cfg, scenario, progress)
    result.metrics["status"] = run_status(result.metrics)
    return result


def simulate(cfg: RunConfig, robots: Robots | None = None) -> RunResult:
    """Run `cfg` (standing or walking, as `run_folder.execute` decides) and return its result; a
    fall or a failed IK is a result, a bad robot or scenario a UserError."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.description import load_robot

    desc = load_robot(cfg.robot)
    scenario = load_scenario(cfg.scenario, desc, cfg.sim.control_dt_s)
    robot = (robots or Robots()).get(cfg, scenario.world)
    return run_scenario(robot, cfg, scenario)
