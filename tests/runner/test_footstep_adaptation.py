"""Footstep adaptation in MuJoCo: a push that fells the robot on its fixed footsteps is survived
by stepping, the walk's remaining (shifted) footsteps are completed and it stands 3 s after its
end; an unpushed walk is the same with stepping on or off.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from humanoid_walk.config import PushConfig, RunConfig
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.runner.walk import run_walk

pytestmark = pytest.mark.sim

PUSHES = {  # robot: (impulse N s, heading deg, time s) of a push that fells it on fixed footsteps
    "talos": (26.7, 0.0, 6.6),  # forward, at the start of a double support
    "g1": (7.5, 180.0, 6.46),  # backward, late in a single support
}


def pushed_walk(robot, stepping: bool, settle_s: float = 3.0):
    impulse, heading, t = PUSHES[robot.desc.name]
    cfg = RunConfig(robot=robot.desc.name, scenario="forward")
    cfg.stepping.enabled = stepping
    cfg.sim.settle_s = settle_s
    sc = load_scenario("forward", robot.desc)
    push = PushConfig(force_n=impulse / 0.1, duration_s=0.1, time_s=t, direction_deg=heading)
    return run_walk(cfg, dataclasses.replace(sc, pushes=(push,)), robot), sc


def final_plan(result, sc, robot) -> FootstepPlan:
    """The run's final plan from its recorded footsteps (sole centres back to sole origins)."""
    foot = robot.desc.foot
    steps = []
    for mark, st in zip(result.log.footsteps, sc.plan.steps):
        origin = mark.pose.offset(-foot.offset_x_m, -foot.offset_y_m)
        steps.append(Footstep(mark.side, origin, st.single_support_s, st.double_support_s))
    return FootstepPlan(sc.plan.left_start, sc.plan.right_start, steps)


@pytest.mark.parametrize("name", sorted(PUSHES))
def test_a_push_that_fells_the_robot_without_stepping_is_survived_with_it(robots, name):
    robot = robots(name)
    without, _ = pushed_walk(robot, stepping=False, settle_s=1.0)
    assert without.fell and without.metrics["steps_adapted"] == 0
    with_, sc = pushed_walk(robot, stepping=True)
    m = with_.metrics
    assert not with_.fell and not with_.failure
    assert m["steps_completed"] == m["steps_planned"] == len(sc.plan.steps)  # the whole (shifted) walk
    assert_adapted_within_limits(with_, sc, robot)


def assert_adapted_within_limits(result, sc, robot) -> None:
    """Steps were adapted, the recording has both footstep sets, the final plan passes the limit
    checks."""
    m = result.metrics
    assert m["steps_adapted"] >= 1 and m["step_displacement_max_m"] > 0.02
    assert m["cp_margin_min_m"] < 0  # the check saw the capture point leave the support
    assert any(kind == "adapt" for _, kind, _ in result.log.events)
    assert len(result.log.original_footsteps) == len(result.log.footsteps)
    log = result.log
    moved = [np.hypot(a.pose.x_m - b.pose.x_m, a.pose.y_m - b.pose.y_m)
             for a, b in zip(log.footsteps, log.original_footsteps)]
    assert max(moved) == pytest.approx(m["step_displacement_max_m"], abs=1e-9)
    check_plan(final_plan(result, sc, robot), robot.desc.walk, robot.desc.foot)  # every limit kept


@pytest.mark.parametrize("name", sorted(PUSHES))
def test_the_swing_targets_stay_continuous_through_the_adaptations(robots, name):
    result, _ = pushed_walk(robots(name), stepping=True, settle_s=0.5)
    cols = result.columns
    dt = cols["t"][1] - cols["t"][0]
    for side in ("left", "right"):
        xy = np.c_[cols[f"{side}_sole_planned_x"], cols[f"{side}_sole_planned_y"]]
        speed = np.hypot(*np.diff(xy, axis=0).T) / dt
        assert speed.max() < 3.0, f"{side} planned sole jumps at {speed.max():.1f} m/s"


def test_an_unpushed_walk_is_the_same_with_stepping_on_or_off(robots):
    robot = robots("g1")
    cfg = RunConfig(robot="g1", scenario="forward")
    sc = load_scenario("forward", robot.desc)
    cfg.stepping.enabled = True
    on = run_walk(cfg, sc, robot)
    cfg.stepping.enabled = False
    off = run_walk(cfg, sc, robot)
    assert on.metrics["steps_adapted"] == 0 and on.metrics["cp_margin_min_m"] > 0.01
    for key in ("zmp_error_rms_m", "zmp_margin_min_single_support_m", "steps_completed", "com_error_rms_m"):
        assert on.metrics[key] == off.metrics[key], key
    np.testing.assert_array_equal(on.columns["zmp_measured_x"], off.columns["zmp_measured_x"])
    assert np.isnan(off.columns["cp_margin_m"]).all() and np.isfinite(on.columns["cp_margin_m"]).any()
