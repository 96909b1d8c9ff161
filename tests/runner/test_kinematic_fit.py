"""`runner.kinematic_fit`: a plan the robot's joints cannot follow is found before any physics."""

from __future__ import annotations

import pytest

from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.description import load_robot
from humanoid_walk.runner.kinematic_fit import kinematic_misfit
from humanoid_walk.runner.one_run import Robots

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def robots():
    return Robots()


def _misfit(robot: str, scenario: str, robots: Robots) -> str | None:
    return kinematic_misfit(robot, load_scenario(scenario, load_robot(robot)), robots)


def test_a_slope_beyond_the_ankle_range_does_not_fit(robots):
    """Romeo's ankle pitch has 0.175 rad of dorsiflexion left at its nominal posture (-0.349 of
    -0.524): its soles on the 10 degree slope put that joint at its lower limit."""
    why = _misfit("romeo", "slope-up", robots)
    assert why is not None
    assert why.startswith("the whole-body IK cannot follow its plan: whole-body IK infeasible at t = ")
    assert "RAnklePitch (-0.524 at lower -0.524)" in why
    assert "QPError" not in why  # the solver's own words are cut


def test_plans_the_robots_walk_fit(robots):
    """Talos walks the same slope (status ok in results/terrain.md), and Romeo walks forward."""
    assert _misfit("talos", "slope-up", robots) is None
    assert _misfit("romeo", "forward", robots) is None


def test_standing_has_no_plan_to_follow(robots):
    assert _misfit("romeo", "stand", robots) is None
