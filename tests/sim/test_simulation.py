"""The Simulation: standing under the servos, tick timing, falls, pushes, numerical failures."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from humanoid_walk.errors import RunFailed, UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.mj_options import MjOptions
from humanoid_walk.robot.mujoco_model import build_mj_model
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.world.world import World
from tests.ticks import Ticks

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module", params=["talos", "g1"])
def robot(request):
    return build_robot(request.param)


def test_stands_ten_seconds_with_the_com_still(robot):
    sim = Simulation(robot.mj, 0.005)
    hold = sim.data.ctrl.copy()
    ticks = Ticks(sim)
    for _ in range(2000):
        ticks.step(hold)
        assert ticks.fall is None
    tr = ticks.trace
    assert tr.t_s[tr.n - 1] == pytest.approx(10.0, abs=1e-9)
    after = tr.com_m[200:tr.n]  # from t = 1 s
    assert np.linalg.norm(after - after[0], axis=1).max() < 0.005
    mg = robot.mj.mass_kg * 9.81
    fz = tr.foot_force_N()[:, :, 2].sum(axis=1)
    assert np.abs(fz[200:] / mg - 1).max() < 0.005
    assert ticks.contact_count(tr.n - 1) == [4, 4]
    assert sim.fall_time_s is None


def test_state_kinematics_belong_to_the_reported_qpos(robot):
    """FIELD-NOTES: after mj_step, xpos / subtree_com lag one step behind qpos. The tick uses
    mj_step2 + mj_step1, so the state's CoM, soles and trunk are those of its qpos."""
    sim = Simulation(robot.mj, 0.005)
    m = sim.model
    q = sim.data.ctrl.copy()
    q[robot.mj.joint_index(robot.desc.leg_joints[:1])] += 0.05  # move, so that lagging shows
    ticks = Ticks(sim)
    for _ in range(5):
        row = ticks.step(q)
    tr = ticks.trace
    check = mujoco.MjData(m)
    check.qpos[:] = tr.qpos[row]
    mujoco.mj_kinematics(m, check)
    mujoco.mj_comPos(m, check)
    assert np.abs(check.subtree_com[robot.mj.root_body] - tr.com_m[row]).max() < 1e-12
    assert np.abs(check.site_xpos[list(robot.mj.sole_sites)] - tr.sole_pos_m[row]).max() < 1e-12
    # a plain mj_step leaves them one step behind
    d = sim.data
    mujoco.mj_step(m, d)
    check.qpos[:] = d.qpos
    mujoco.mj_kinematics(m, check)
    mujoco.mj_comPos(m, check)
    assert np.abs(check.subtree_com[robot.mj.root_body] - d.subtree_com[robot.mj.root_body]).max() > 1e-7


def test_tick_timing_and_determinism(robot):
    sim = Simulation(robot.mj, 0.005)
    assert sim.n_substeps == 2
    q = sim.data.ctrl.copy()
    a = Ticks(sim)
    for _ in range(50):
        a.step(q)
    assert sim.time_s == pytest.approx(0.25, abs=1e-12)
    sim.reset()
    assert sim.time_s == 0.0
    b = Ticks(sim)
    for _ in range(50):
        b.step(q)
    assert np.array_equal(a.trace.qpos[:51], b.trace.qpos[:51])
    with pytest.raises(UserError, match="whole multiple"):
        Simulation(robot.mj, 0.004)


def test_reset_to_a_given_configuration(robot):
    sim = Simulation(robot.mj, 0.005)
    qpos = robot.mj.nominal_qpos
    qpos[0] += 0.3
    sim.reset(qpos)
    assert sim.data.qpos[0] == pytest.approx(qpos[0])
    assert np.array_equal(sim.data.ctrl, qpos[robot.mj.qpos_adr])
    sole_pos, sole_yaw = sim.sole_pose()
    assert sole_pos[:, 0] == pytest.approx([0.3, 0.3], abs=1e-12)
    assert sole_yaw == pytest.approx([0.0, 0.0], abs=0.01)
    with pytest.raises(UserError, match="qpos"):
        sim.reset(np.zeros(3))


def test_velocity_and_torque_feedforward_enter_the_servo_target(robot):
    sim = Simulation(robot.mj, 0.005)
    n = len(robot.mj.joint_names)
    q = sim.data.ctrl.copy()
    qd = np.linspace(-0.1, 0.1, n)
    tau = np.linspace(1.0, 2.0, n)
    Ticks(sim).step(q, qd, tau)
    kp = sim.model.actuator_gainprm[:, 0]
    kv = -sim.model.actuator_biasprm[:, 2]
    assert np.allclose(sim.data.ctrl, q + kv / kp * qd + tau / kp, rtol=0, atol=1e-15)
    named = sim.targets_from({robot.desc.leg_joints[0]: 0.1})
    assert named[robot.mj.joint_names.index(robot.desc.leg_joints[0])] == 0.1


def test_vertical_force_on_the_root_unloads_the_feet(robot):
    sim = Simulation(robot.mj, 0.005)
    hold = sim.data.ctrl.copy()
    ticks = Ticks(sim)
    for _ in range(200):
        ticks.step(hold)
    lift = 0.1 * robot.mj.mass_kg * 9.81
    sim.apply_external_force(robot.desc.root_link, [0, 0, lift], until_time_s=2.0)
    for _ in range(150):
        row = ticks.step(hold)
    assert ticks.force(row)[:, 2].sum() == pytest.approx(0.9 * robot.mj.mass_kg * 9.81, rel=2e-3)
    for _ in range(150):  # the force has ended at t = 2 s
        row = ticks.step(hold)
    assert ticks.force(row)[:, 2].sum() == pytest.approx(robot.mj.mass_kg * 9.81, rel=2e-3)
    with pytest.raises(UserError, match="unknown body"):
        sim.apply_external_force("no_body", [1, 0, 0], 3.0)


def test_a_hard_push_makes_it_fall_and_the_fall_is_timed(robot):
    sim = Simulation(robot.mj, 0.005)
    hold = sim.data.ctrl.copy()
    ticks = Ticks(sim)
    for _ in range(100):
        ticks.step(hold)
    trunk = robot.mj.model.body(robot.mj.trunk_body).name
    push = 3.0 * robot.mj.mass_kg * 9.81  # N, forward, for 0.3 s
    sim.apply_external_force(trunk, [push, 0, 0], until_time_s=0.8)
    row = None
    for _ in range(600):
        k = ticks.step(hold)
        if ticks.fall is not None:
            row = k
            break
    assert row is not None, "the robot should fall"
    fall = ticks.fall
    tr = ticks.trace
    assert 0.5 < sim.fall_time_s == tr.t_s[row] < 3.5
    assert ("base height" in fall) or ("trunk tilt" in fall)
    bounds = robot.desc.fall
    tilt = np.arccos(np.clip(tr.trunk_z_axis_z[row], -1, 1))
    assert tr.qpos[row, 2] < bounds.base_height_min_m or tilt > bounds.trunk_tilt_max_rad
    ticks.step(hold)
    assert ticks.fall == fall  # stays fallen


def test_non_finite_target_is_a_clean_failure(robot):
    sim = Simulation(robot.mj, 0.005)
    q = sim.data.ctrl.copy()
    q[3] = math.nan
    with pytest.raises(RunFailed, match=f"non-finite joint target for '{robot.mj.joint_names[3]}'"):
        Ticks(sim).step(q)


def test_divergence_is_a_clean_failure():
    """Explicit Euler with a 20 ms step cannot hold the stiff servos: MuJoCo flags bad
    accelerations and resets its data; the simulation turns that into RunFailed."""
    mj = build_mj_model(robots.load_robot("g1"), MjOptions(timestep_s=0.02, integrator="euler"))
    sim = Simulation(mj, 0.02)
    q = sim.data.ctrl.copy()
    with pytest.raises(RunFailed, match="numerical failure in the simulation near t = "):
        for _ in range(500):
            q[0] += 0.05
            sim.advance(q)


def test_the_fall_check_measures_the_base_height_above_the_ground():
    """On a floor 0.8 m below z = 0 Talos stands with its base at about 0.2 m, below the 0.6 m
    bound if it were measured from z = 0: no fall, since it is measured from the ground."""
    desc = robots.load_robot("talos")
    mj = build_mj_model(desc, world=World(floor_height_m=-0.8))
    sim = Simulation(mj, 0.005)
    soles, _ = sim.sole_pose()
    assert soles[:, 2].min() == pytest.approx(-0.8, abs=1e-12)  # the stand keyframe is on the ground
    assert sim.data.qpos[2] < desc.fall.base_height_min_m < sim.data.qpos[2] + 0.8
    ticks = Ticks(sim)
    hold = sim.data.ctrl.copy()
    for _ in range(200):
        row = ticks.step(hold)
        assert ticks.fall is None
    assert ticks.force(row)[:, 2].sum() == pytest.approx(mj.mass_kg * 9.81, rel=5e-3)
