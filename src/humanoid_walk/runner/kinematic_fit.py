"""Whether a robot's joints can follow a plan at all: the kinematic pre-pass, before any physics.

The plan checks (`plan.limits`, `plan.terrain_checks`) bound a plan by the robot file's step
limits, which say nothing of joint ranges. A stance the feet and the CoM height ask for may lie
outside them: Romeo's ankle pitch has 10 degrees of dorsiflexion left at its nominal posture, so
its soles cannot rest on a 10 degree slope under an upright body, whatever the controller does.
Such a plan is found by the same whole-body IK the walk solves, run over the plan without the
simulation (the dynamics filter's pre-pass, `control.dynamics_filter`): an IK that turns
infeasible on the plan's own targets, with every joint limit a hard constraint, cannot be
walked, so the plan does not fit the robot. A plan that passes can still fail in the
simulation: the pre-pass follows the plan exactly, and the stabilizer's corrections need room
beyond it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from humanoid_walk.config import RunConfig
from humanoid_walk.errors import RunFailed

if TYPE_CHECKING:
    from humanoid_walk.plan.scenarios import Scenario
    from humanoid_walk.robot.description import RobotDescription
    from humanoid_walk.runner.one_run import Robots


def scenario_fit(name: str, robot: str, desc: RobotDescription,
                 robots: Robots) -> tuple[Scenario | None, str | None]:
    """(the scenario `name` as planned for `robot`, None) when it fits, else (None, why not): the
    plan check's message (`plan.scenarios.load_scenario`), or the IK's (`kinematic_misfit`).
    `desc` is `robot`'s description, loaded once by the caller."""
    from humanoid_walk.errors import UserError
    from humanoid_walk.plan.scenarios import load_scenario

    try:
        sc = load_scenario(name, desc)
    except UserError as exc:
        return None, str(exc)
    why = kinematic_misfit(robot, sc, robots)
    return (sc, None) if why is None else (None, why)


def kinematic_misfit(robot: str, scenario: Scenario, robots: Robots) -> str | None:
    """None when the whole-body IK follows `scenario`'s plan on `robot` (a name or a description
    TOML) from start to end, else why not (the IK's message: the time and the joints at their
    limits). The plan's CoM is the default run's (advanced PZCSA, the robot's own height and
    gains). A scenario with its own runner (standing) has no plan to follow: None."""
    from humanoid_walk.runner.one_run import is_own_runner
    from humanoid_walk.runner.walk import set_up

    if is_own_runner(scenario):
        return None
    cfg = RunConfig(robot=robot)
    try:
        set_up(cfg, scenario, robots.get(cfg, scenario.world))
    except RunFailed as exc:  # the solver's own words after the joints add nothing
        return f"the whole-body IK cannot follow its plan: {str(exc).split(': QPError')[0]}"
    return None
