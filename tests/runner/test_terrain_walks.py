"""Walks on terrain, simulated: the measured ZMP of a stance across a step, a short stair climb
on Talos and G1 (every step, no fall, the feet on their treads), and the built-in terrain
scenarios in full under the slow marker."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.measure.contact import measure_trace
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.description import load_robot
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.runner.one_run import run_scenario
from humanoid_walk.runner.walk import run_walk, set_up, walk_periods
from humanoid_walk.stage_clock import NO_CLOCK

pytestmark = pytest.mark.sim

ACROSS = """description = "stand with the left foot on a 0.10 m step"
[generator]
kind = "stand"
duration_s = 2.5
[[terrain.box]]
center_xy_m = [0.0, 0.21]
size_xy_m = [0.6, 0.4]
top_z_m = 0.10
"""

CLIMB = """description = "two risers, step-to"
[generator]
kind = "straight"
n_steps = {n}
step_length_m = {step}
single_support_s = 1.0
double_support_s = 0.3
gait = "step-to"
[[terrain.stairs]]
start_x_m = {start}
rise_m = {rise}
tread_m = {tread}
count = 2
landing_m = 1.0
"""


def _load(tmp_path, text: str, robot: str):
    path = tmp_path / "terrain.toml"
    path.write_text(text)
    desc = load_robot(robot)
    sc = load_scenario(path, desc)
    return sc, build_robot(desc, RunConfig(robot=robot), world=sc.world)


def test_the_zmp_of_a_stance_across_a_step_is_the_coms_projection(tmp_path):
    """Talos standing with one foot 0.10 m higher: the ZMP from the contact wrenches lies under
    the CoM (static: the total ground force is vertical through it) on every horizontal plane,
    the run's own plane (the feet's mean height) and the floor and the step's alike."""
    sc, robot = _load(tmp_path, ACROSS, "talos")
    assert (sc.plan.left_start.z_m, sc.plan.right_start.z_m) == (0.10, 0.0)
    w = set_up(RunConfig(robot="talos"), sc, robot)
    assert walk_periods(w, None, NO_CLOCK).fell_reason is None
    rows = slice(w.trace.n - 200, w.trace.n)  # the last second, at rest
    com = w.trace.com_m[rows, :2]
    for plane in (0.0, 0.05, 0.10):
        z = measure_trace(w.trace, robot.desc.foot, plane_z_m=plane)
        assert np.abs(z.zmp_xy_m[rows] - com).max() < 2e-3
    fz = w.trace.wrench[w.trace.n - 1, :, 3]  # both feet carry the robot
    assert fz.min() > 0.3 * fz.sum()


@pytest.mark.parametrize("robot, step, start, rise, tread", [
    ("talos", 0.2, 0.45, 0.15, 0.30),
    ("g1", 0.12, 0.35, 0.10, 0.25),
])
def test_a_short_step_to_climb(tmp_path, robot, step, start, rise, tread):
    """Two risers step-to onto a landing: every planned step, no fall, each sole within 1 cm of its
    tread's footstep and 5 mm of its height, and the CoM ends its walking height z_c above the
    landing."""
    sc, built = _load(tmp_path, CLIMB.format(n=8, step=step, start=start, rise=rise, tread=tread), robot)
    assert [round(s.pose.z_m, 3) for s in sc.plan.steps][-1] == round(2 * rise, 3)
    cfg = RunConfig(robot=robot)
    result = run_scenario(built, cfg, sc)
    m = result.metrics
    assert m["status"] in ("ok", "zmp_outside"), m.get("status")
    assert m["steps_completed"] == m["steps_planned"] == 8 and not m["fell"]
    assert m["foot_placement_error_max_m"] < 0.01 and m["foot_height_error_max_m"] < 0.005
    c = result.columns
    assert c["com_z"][-1] - 2 * rise == pytest.approx(built.desc.walk.com_height_m, abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["stairs-tall", "slope-up", "slope-down", "stepping-stones"])
@pytest.mark.parametrize("robot", ["talos", "g1"])
def test_terrain_scenarios_walk_to_the_end(robot, scenario):
    desc = load_robot(robot)
    sc = load_scenario(scenario, desc)
    cfg = RunConfig(robot=robot)
    m = run_walk(cfg, sc, build_robot(desc, cfg, world=sc.world)).metrics
    assert not m["fell"] and m["failure"] is None
    assert m["steps_completed"] == m["steps_planned"]


def test_footstep_adaptation_on_terrain_is_refused_before_anything_runs():
    from humanoid_walk.config import config_with
    from humanoid_walk.errors import UserError

    cfg = config_with({"robot": "talos", "stepping.enabled": True})
    sc = load_scenario("slope-up", load_robot("talos"))
    with pytest.raises(UserError, match=r"^scenario 'slope-up': footstep adaptation \(\[stepping\]\) moves"):
        run_walk(cfg, sc, None)
