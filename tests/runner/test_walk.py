"""Stability tests on the measured ZMP: short walks of Talos and G1 in MuJoCo.

Each test runs the whole pipeline (footsteps -> advanced PZCSA -> swing feet -> PlaCo IK ->
MuJoCo -> ZMP from contact forces) for a few steps and asserts on what the physics measured.
Long versions of every built-in scenario run under the `slow` marker.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.plan.generators import lateral, straight, turn
from humanoid_walk.plan.scenarios import Scenario, load_scenario, scenario_names
from humanoid_walk.robot.description import load_robot
from humanoid_walk.runner.walk import run_walk

pytestmark = pytest.mark.sim

# What a short walk must achieve to count as stable.
INSIDE_MIN = 0.99
ZMP_RMS_MAX_M = 0.03
PLACEMENT_MAX_M = 0.02


@pytest.fixture(scope="module")
def talos(robots):
    return robots("talos")


def short_plan(kind: str, desc):
    w = desc.walk
    if kind == "forward":
        return straight(4, 0.6 * w.step_length_max_m, w, start_hold_s=1.0)
    if kind == "lateral":
        return lateral(4, 0.5 * (w.step_width_max_m - w.foot_spacing_m), w, start_hold_s=1.0)
    if kind == "turn":
        return turn(math.radians(45), w, start_hold_s=1.0)
    raise ValueError(kind)


def walk(robot, kind: str, **overrides):
    cfg = RunConfig(robot=robot.desc.name, scenario=kind)
    for section, values in overrides.items():
        for key, value in values.items():
            setattr(getattr(cfg, section), key, value)
    plan = short_plan(kind, robot.desc)
    sc = Scenario(name=f"short-{kind}", description="", plan=plan, replans=(), pushes=(),
                  duration_hint_s=plan.duration_s, final_plan=plan, path=None)
    return run_walk(cfg, sc, robot)


def assert_stable(m):
    assert not m["fell"], f"fell at {m['fall_time_s']} s: {m['fall_reason']}"
    assert m["failure"] is None
    assert m["steps_completed"] == m["steps_planned"]
    assert m["zmp_inside_fraction_single_support"] >= INSIDE_MIN
    assert m["zmp_error_rms_m"] <= ZMP_RMS_MAX_M
    assert m["foot_placement_error_max_m"] <= PLACEMENT_MAX_M


@pytest.mark.parametrize("kind", ["forward", "lateral", "turn"])
def test_talos_short_walk_is_stable(robots, kind):
    r = walk(robots("talos"), kind)
    assert_stable(r.metrics)


@pytest.mark.parametrize("kind", ["forward", "lateral", "turn"])
def test_g1_short_walk_is_stable(robots, kind):
    r = walk(robots("g1"), kind)
    assert_stable(r.metrics)


def test_walk_goes_where_planned(robots):
    """The simulated feet end on the plan's final footsteps; the CoM follows its reference."""
    robot = robots("talos")
    r = walk(robot, "forward")
    ts = r.columns
    plan = short_plan("forward", robot.desc)
    left, right = plan.final_feet
    assert ts["left_sole_x"][-1] == pytest.approx(left.x_m, abs=PLACEMENT_MAX_M)
    assert ts["right_sole_x"][-1] == pytest.approx(right.x_m, abs=PLACEMENT_MAX_M)
    assert r.metrics["distance_m"] == pytest.approx(plan.distance_m(), abs=0.03)
    assert r.metrics["com_error_rms_m"] < 0.02


def test_measured_zmp_is_the_physics(robots):
    """The measured ZMP is a consequence of the contact forces: total fz = m g on average, and in
    single support the ZMP lies on the support foot (not on the swing foot)."""
    robot = robots("talos")
    r = walk(robot, "forward")
    ts = r.columns
    mg = robot.mj.mass_kg * 9.81
    fz = ts["fz_left"] + ts["fz_right"]
    assert np.mean(fz) == pytest.approx(mg, rel=0.01)
    single = np.array([s in ("left", "right") for s in ts["support"]])
    left_support = np.array([s == "left" for s in ts["support"]])
    # in left support the ZMP is nearer the left sole than the right one
    dl = np.hypot(ts["zmp_measured_x"] - ts["left_sole_x"], ts["zmp_measured_y"] - ts["left_sole_y"])
    dr = np.hypot(ts["zmp_measured_x"] - ts["right_sole_x"], ts["zmp_measured_y"] - ts["right_sole_y"])
    assert single.sum() > 200
    assert np.all(dl[left_support] < dr[left_support])


def test_replanning_keeps_the_commanded_joints_continuous(robots, sent_ctrl):
    """Sudden change (Fig. 10's idea): the steps ahead are replaced at 3.4 s. The joint targets
    sent to the servos do not jump at the replan: their largest per-tick change around it is
    no larger than during ordinary walking, and neither are the commanded CoM's."""
    robot = robots("talos")
    sent = sent_ctrl
    cfg = RunConfig()
    sc = load_scenario("sudden-change", robot.desc, cfg.sim.control_dt_s)
    r = run_walk(cfg, sc, robot)
    assert not r.metrics["fell"] and r.metrics["steps_completed"] == r.metrics["steps_planned"]
    t_replan = sc.replans[0][0]
    assert any(kind == "replan" and abs(t - t_replan) < 0.006 for t, kind, _ in r.log.events)
    step = np.abs(np.diff(np.array(sent), axis=0)).max(axis=1)  # rad per tick
    k = int(round(t_replan / cfg.sim.control_dt_s))
    around = step[k - 5:k + 5].max()
    assert around <= np.percentile(step[200:], 99.5)
    ts = r.columns
    com_step = np.hypot(np.diff(ts["com_cmd_x"]), np.diff(ts["com_cmd_y"]))
    assert com_step[k - 5:k + 5].max() <= max(np.percentile(com_step[200:], 99.5), 0.0025)
    # and the path did change: the final feet are the replanned ones, 0.24 m to the left
    left, right = sc.final_plan.final_feet
    assert ts["left_sole_y"][-1] == pytest.approx(left.y_m, abs=PLACEMENT_MAX_M)
    assert left.y_m - sc.plan.final_feet[0].y_m == pytest.approx(0.24, abs=0.01)


def test_a_scenario_s_two_pushes_each_act_and_record_an_event(robots, tmp_path):
    """A `[[push]]` array: both pushes start at their ticks (one at an angle), one event each."""
    robot = robots("talos")
    path = tmp_path / "two-pushes.toml"
    path.write_text('[generator]\nkind = "straight"\nstart_hold_s = 1.0\nn_steps = 2\nstep_length_m = 0.1\n'
                    "[[push]]\nforce_n = 30\nduration_s = 0.1\ntime_s = 1.2\ndirection_deg = 135\n"
                    '[[push]]\nforce_n = 20\nduration_s = 0.1\ntime_s = 1.5\ndirection = "right"\n')
    cfg = RunConfig()
    sc = load_scenario(path, robot.desc, cfg.sim.control_dt_s)
    r = run_walk(cfg, sc, robot)
    assert [e for e in r.log.events if e[1] == "push"] == [
        (pytest.approx(1.2), "push", "30 N at 135 deg for 0.1 s"), (pytest.approx(1.5), "push", "20 N right for 0.1 s")]
    assert not r.fell


# ---- tests of the tests: the checks above do fail when the walk is unstable ---------------------

def test_too_short_phase_times_make_the_check_fail(robots):
    """Talos stepping with 0.25 s single support and no double support: the stability check
    must fail (it falls or its ZMP leaves the polygon)."""
    robot = robots("talos")
    w = dataclasses.replace(robot.desc.walk, single_support_s=0.25, double_support_s=0.0)
    plan = straight(6, 0.9 * w.step_length_max_m, w, start_hold_s=1.0)
    sc = Scenario(name="too-fast", description="", plan=plan, replans=(), pushes=(),
                  duration_hint_s=plan.duration_s, final_plan=plan, path=None)
    r = run_walk(RunConfig(), sc, robot)
    with pytest.raises(AssertionError):
        assert_stable(r.metrics)


def test_a_hard_push_without_stabilizer_makes_the_check_fail(robots):
    robot = robots("talos")
    cfg = RunConfig()
    cfg.stabilizer.enabled = False
    sc = load_scenario("push", robot.desc, cfg.sim.control_dt_s)
    sc = dataclasses.replace(sc, pushes=(dataclasses.replace(sc.pushes[0], force_n=400.0),))
    r = run_walk(cfg, sc, robot)
    assert r.metrics["fell"] or r.metrics["zmp_inside_fraction_single_support"] < INSIDE_MIN
    with pytest.raises(AssertionError):
        assert_stable(r.metrics)


def test_stabilizer_off_runs_the_pattern_open_loop(robots):
    """With the stabilizer off the commanded CoM is the generator's reference, sample by sample."""
    robot = robots("talos")
    r = walk(robot, "forward", stabilizer={"enabled": False})
    ts = r.columns
    late = ts["t"] > 0.6  # after the blend-in from the standing CoM
    np.testing.assert_array_equal(ts["com_cmd_x"][late], ts["com_ref_x"][late])
    np.testing.assert_array_equal(ts["com_cmd_y"][late], ts["com_ref_y"][late])


def test_same_configuration_gives_identical_metrics(robots):
    """Every metric but those timing the computer, in one process (the CLI's test repeats whole
    runs in fresh processes)."""
    robot = robots("talos")
    a = walk(robot, "turn").metrics
    b = walk(robot, "turn").metrics
    timing = {"wall_time_s", "loop_wall_time_s", "real_time_factor", "wall_per_tick_us"}
    assert timing <= set(a) and set(a) == set(b)
    for key in sorted(set(a) - timing):
        assert a[key] == b[key], key
    assert_stable(a)


@pytest.mark.slow
@pytest.mark.parametrize("robot_name", ["talos", "g1"])
@pytest.mark.parametrize("scenario", [s for s in scenario_names() if s != "stand"])
def test_every_scenario_walks_without_falling(robots, robot_name, scenario):
    robot = robots(robot_name)
    cfg = RunConfig(robot=robot_name, scenario=scenario)
    sc = load_scenario(scenario, load_robot(robot_name), cfg.sim.control_dt_s)
    m = run_walk(cfg, sc, robot).metrics
    assert not m["fell"], f"fell at {m['fall_time_s']} s: {m['fall_reason']}"
    assert m["steps_completed"] == m["steps_planned"]


def test_servo_targets_have_no_step_at_the_solves(talos, sent_ctrl):
    """The servo's ctrl (q + kv/kp qd + tau/kp) changes at a whole-body solve by no more than
    inside a period: the velocity feedforward ramps between solves instead of stepping (a step of
    kv dv every 20 ms rippled the measured ZMP)."""
    from humanoid_walk.runner.walk import run_walk

    sent = sent_ctrl
    cfg = RunConfig()
    cfg.sim.duration_s = 3.0
    sc = load_scenario("forward", talos.desc, cfg.sim.control_dt_s)
    run_walk(cfg, sc, talos)
    legs = talos.mj.joint_index(list(talos.desc.leg_joints))
    step = np.abs(np.diff(np.array(sent)[:, legs], axis=0)).max(axis=1)  # per tick, rad
    every = round(cfg.sim.whole_body_dt_s / cfg.sim.control_dt_s)
    k = np.arange(len(step))
    across = (k + 1) % every == 0  # ctrl of tick k+1 is the first of a new period
    walking = k > 300  # past the first step's lift-off
    assert step[across & walking].max() <= 1.5 * step[~across & walking].max()


@pytest.mark.parametrize("how", ["fall", "failure"])
def test_a_stop_inside_a_period_counts_only_the_simulated_ticks(talos, monkeypatch, how):
    """A fall (or a numerical failure) in the middle of a whole-body period: the touch-downs of
    the period's later ticks, never simulated, are not counted as completed steps."""
    from humanoid_walk.errors import RunFailed
    from humanoid_walk.runner.walk import run_walk
    from humanoid_walk.sim import simulation as sim_module

    cfg = RunConfig()
    cfg.sim.whole_body_dt_s = 0.015  # 3 ticks: Talos' touch-downs (multiples of 0.1 s) fall inside periods
    cfg.sim.duration_s = 4.0
    sc = load_scenario("forward", talos.desc, cfg.sim.control_dt_s)
    full = run_walk(cfg, sc, talos)
    k_td = next(round(t / 0.005) for t, kind, _ in full.log.events if kind == "touchdown" and round(t / 0.005) % 3)
    k_stop = 3 * (k_td // 3)  # the first tick of the period holding that touch-down
    real_fall, real_advance = sim_module.Simulation.check_fall, sim_module.Simulation.advance

    def check_fall(self):
        if how == "fall" and self._ticks - 1 >= k_stop:
            self.fall_reason = self.fall_reason or "forced"
            self.fall_time_s = self.fall_time_s or float(self.data.time)
            return self.fall_reason
        return real_fall(self)

    def advance(self, ctrl, check=True):
        if how == "failure" and self._ticks == k_stop:
            raise RunFailed("forced failure")
        return real_advance(self, ctrl, check)

    monkeypatch.setattr(sim_module.Simulation, "check_fall", check_fall)
    monkeypatch.setattr(sim_module.Simulation, "advance", advance)
    r = run_walk(cfg, sc, talos)
    n = len(r.columns["t"])
    assert n <= k_td
    simulated = sum(1 for t, kind, _ in r.log.events if kind == "touchdown" and round(t / 0.005) < n)
    assert r.metrics["steps_completed"] == simulated
    assert all(round(t / 0.005) <= n for t, kind, _ in r.log.events if kind in ("touchdown", "liftoff"))


def test_the_feedback_carries_each_foot_s_force_and_cop(robots):
    """`latest_feedback` of a standing tick: the feet carry the weight between them, each CoP on
    its own sole, the ZMP between them, as the after-the-loop measurement gives it."""
    from humanoid_walk.measure.contact import measure_trace
    from humanoid_walk.runner.walk import latest_feedback
    from humanoid_walk.sim.simulation import Simulation
    from humanoid_walk.sim.trace import Trace

    robot = robots("talos")
    sim = Simulation(robot.mj, 0.005)
    trace = Trace(sim, 101)
    hold = sim.data.ctrl.copy()
    for _ in range(100):
        sim.advance(hold)
        trace.add()
    fb = latest_feedback(trace)
    z = measure_trace(trace, robot.desc.foot)
    assert fb.foot_force_N.shape == (2, 3) and fb.cop_xy_m.shape == (2, 2)
    assert fb.foot_force_N[:, 2].sum() == pytest.approx(robot.mj.mass_kg * 9.81, rel=5e-3)
    assert np.array_equal(fb.zmp_xy_m, z.zmp_xy_m[-1]) and np.array_equal(fb.cop_xy_m, z.cop_xy_m[-1])
    for j in (0, 1):  # each CoP within 6 cm of its sole (the soles are 20 x 11 cm)
        assert np.hypot(*(fb.cop_xy_m[j] - fb.sole_pos_m[j, :2])) < 0.06
    assert fb.cop_xy_m[0, 1] > fb.zmp_xy_m[1] > fb.cop_xy_m[1, 1]  # left at +y
