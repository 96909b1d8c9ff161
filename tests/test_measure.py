"""The measured ZMP: geometry, static standing, two independent cross-checks, CoM over one foot."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from conftest import ROLL, sway_targets
from humanoid_walk.measure.cross_checks import foot_wrenches_from_contacts, momentum, zmp_from_momentum
from humanoid_walk.measure.support_polygon import convex_hull, signed_margin, support_polygon
from humanoid_walk.measure.zmp import cop_from_wrench, measure_zmp
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.robot.mujoco_model import build_mj_model
from humanoid_walk.sim.simulation import SimState, Simulation


@pytest.fixture(scope="module", params=["talos", "g1"])
def mj(request):
    return build_mj_model(robots.load_robot(request.param))


def _rot_z(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


# ---- geometry ----------------------------------------------------------------------------------

def test_cop_of_a_known_wrench_includes_tangential_forces():
    f = np.array([30.0, -20.0, 500.0])
    for p in (np.array([0.1, -0.05, 0.0]), np.array([0.1, -0.05, 0.02])):
        moment = np.cross(p, f) + np.array([0, 0, 3.0])  # a yaw torque does not move the CoP
        cop = cop_from_wrench(f, moment)
        # the line of action pierces z = 0 at p - p_z f / f_z
        assert cop == pytest.approx(p[:2] - p[2] * f[:2] / f[2], abs=1e-12)
    assert np.isnan(cop_from_wrench(np.array([1.0, 0, 0]), np.zeros(3))).all()


def test_convex_hull_and_signed_margin():
    square = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [0, 0.5]], dtype=float)
    hull = convex_hull(square)
    assert len(hull) == 4
    area = 0.5 * np.sum(hull[:, 0] * np.roll(hull[:, 1], -1) - np.roll(hull[:, 0], -1) * hull[:, 1])
    assert area == pytest.approx(4.0)  # counter-clockwise
    assert signed_margin(np.array([0.0, 0.0]), hull) == pytest.approx(1.0)
    assert signed_margin(np.array([0.75, 0.0]), hull) == pytest.approx(0.25)
    assert signed_margin(np.array([1.0, 0.3]), hull) == pytest.approx(0.0, abs=1e-15)
    assert signed_margin(np.array([1.5, 0.0]), hull) == pytest.approx(-0.5)
    assert signed_margin(np.array([2.0, 2.0]), hull) == pytest.approx(-np.sqrt(2))  # to the corner
    xs = np.linspace(0.5, 1.5, 11)
    margins = [signed_margin(np.array([x, 0.2]), hull) for x in xs]
    assert np.allclose(margins, 1.0 - xs)
    assert np.isnan(signed_margin(np.array([np.nan, 0]), hull))


def test_support_polygon_of_two_yawed_feet():
    foot = FootGeometry(length_m=0.2, width_m=0.1, offset_x_m=0.02)
    pos = np.array([[0.0, 0.1, 0.0], [0.3, -0.1, 0.0]])
    rot = np.stack([_rot_z(0.0), _rot_z(np.pi / 2)])
    left = support_polygon(pos, rot, foot, [True, False])
    assert sorted(map(tuple, np.round(left, 12))) == sorted(
        [(0.12, 0.15), (-0.08, 0.15), (-0.08, 0.05), (0.12, 0.05)])
    right = support_polygon(pos, rot, foot, [False, True])
    # rotated 90 degrees: the length lies along y, the offset moves the rectangle to +y
    assert right[:, 0].min() == pytest.approx(0.25) and right[:, 0].max() == pytest.approx(0.35)
    assert right[:, 1].min() == pytest.approx(-0.18) and right[:, 1].max() == pytest.approx(0.02)
    both = support_polygon(pos, rot, foot, [True, True])
    assert len(both) in (5, 6, 7, 8)
    for corner in np.vstack([left, right]):  # the hull holds both feet
        assert signed_margin(corner, both) >= -1e-12
    assert support_polygon(pos, rot, foot, [False, False]).shape == (0, 2)


def _synthetic_state(force, moment, pos, rot) -> SimState:
    z = np.zeros(3)
    return SimState(t_s=0.0, qpos=np.zeros(7), qvel=np.zeros(6), ctrl=np.zeros(0), base_pos_m=z,
                    base_quat_wxyz=np.array([1.0, 0, 0, 0]), com_m=z, com_vel_m_s=z, sole_pos_m=pos,
                    sole_rot=rot, sole_yaw_rad=np.zeros(2), foot_force_N=force, foot_moment_Nm=moment,
                    foot_contacts=np.array([4, 4]), trunk_tilt_rad=0.0)


def test_margin_changes_sign_when_the_zmp_leaves_the_polygon():
    foot = FootGeometry(length_m=0.2, width_m=0.1)
    pos = np.array([[0.0, 0.1, 0.0], [0.0, -0.1, 0.0]])
    rot = np.stack([np.eye(3), np.eye(3)])
    margins, labels = [], []
    for x in np.linspace(0.0, 0.2, 21):  # move the left foot's CoP forward past its toe
        f = np.array([[0, 0, 400.0], [0, 0, 0.0]])
        p = np.array([x, 0.1, 0.0])
        m = np.stack([np.cross(p, f[0]), np.zeros(3)])
        z = measure_zmp(_synthetic_state(f, m, pos, rot), foot)
        assert z.zmp_xy_m == pytest.approx([x, 0.1])
        margins.append(z.margin_m)
        labels.append(z.support)
    assert set(labels) == {"left"}
    margins = np.array(margins)
    assert margins[0] == pytest.approx(0.05) and margins[-1] == pytest.approx(-0.1)
    assert np.all(np.diff(margins[5:]) < 0)
    assert margins[9] > 0 > margins[11] and abs(margins[10]) < 1e-12  # the toe is at x = 0.1
    none = measure_zmp(_synthetic_state(np.zeros((2, 3)), np.zeros((2, 3)), pos, rot), foot)
    assert none.support == "none" and np.isnan(none.zmp_xy_m).all() and np.isnan(none.margin_m)


# ---- simulation --------------------------------------------------------------------------------

def test_standing_still_zmp_is_the_com_projection(mj):
    sim = Simulation(mj, 0.005)
    hold = sim.data.ctrl.copy()
    for _ in range(400):
        st = sim.step(hold)
    for _ in range(200):  # t in [2, 3] s
        st = sim.step(hold)
        z = measure_zmp(st, mj.desc.foot)
        assert np.abs(z.zmp_xy_m - st.com_m[:2]).max() < 0.002
        assert (z.fz_left_N + z.fz_right_N) == pytest.approx(mj.mass_kg * 9.81, rel=0.005)
        assert z.support == "double" and z.margin_m > 0.02
        for i in (0, 1):  # each foot's CoP lies on its own sole
            own = support_polygon(st.sole_pos_m, st.sole_rot, mj.desc.foot, [i == 0, i == 1])
            assert signed_margin(z.cop_xy_m[i], own) > 0


def _cross_check_during_sway(mj, seconds=3.0, amplitude=None):
    """Per tick: ZMP from the contact sensors, from the contact loop, and from the rate of change
    of the robot's momentum over the next physics step. Returns the largest differences."""
    name = "talos" if mj.desc.name.startswith("talos") else mj.desc.name
    amplitude = amplitude or {"talos": 0.06, "g1": 0.1}[name]
    sim = Simulation(mj, 0.005)
    m, d = sim.model, sim.data
    hips, ankles = ROLL[name]
    ih, ia = mj.joint_index(hips), mj.joint_index(ankles)
    q0 = sim.data.ctrl.copy()
    trial = mujoco.MjData(m)
    loop_err, mom_err, zmps, torques = 0.0, 0.0, [], 0.0
    for k in range(int(round(seconds / 0.005))):
        t = (k + 1) * 0.005
        q = sway_targets(q0, ih, ia, t, amplitude)
        sim.step(q)
        mujoco.mj_forward(m, d)  # contacts and forces of this instant, for all three methods
        st = sim.state()
        z = measure_zmp(st, mj.desc.foot)
        force, moment, count = foot_wrenches_from_contacts(mj, d)
        zl = cop_from_wrench(force.sum(axis=0), moment.sum(axis=0))
        loop_err = max(loop_err, np.abs(force - st.foot_force_N).max(), np.abs(zl - z.zmp_xy_m).max())
        assert count.tolist() == st.foot_contacts.tolist()
        before = momentum(mj, d)
        mujoco.mj_copyData(trial, m, d)
        mujoco.mj_step(m, trial)
        mujoco.mj_forward(m, trial)
        zm, fm, _ = zmp_from_momentum(before, momentum(mj, trial), m.opt.timestep, m.opt.gravity)
        mom_err = max(mom_err, np.abs(zm - z.zmp_xy_m).max())
        zmps.append(z.zmp_xy_m)
        f6 = np.zeros(6)
        for i in range(d.ncon):
            mujoco.mj_contactForce(m, d, i, f6)
            torques = max(torques, np.abs(f6[3:]).max())
    return loop_err, mom_err, np.array(zmps), torques


def test_cross_checks_agree_within_a_millimetre_during_sway(mj):
    loop_err, mom_err, zmps, _ = _cross_check_during_sway(mj)
    assert np.ptp(zmps[:, 1]) > 0.1  # a real sway: the ZMP travels more than 10 cm
    assert loop_err < 1e-9  # contact loop against contact sensors (same forces, other code path)
    assert mom_err < 0.001  # Newton-Euler on the whole robot (other physics path)


def test_contact_torques_enter_the_wrench():
    """With condim 6 the contacts carry torsional and rolling torques; the three ways still agree."""
    desc = robots.load_robot("talos")
    desc = dataclasses.replace(desc, name="talos-condim6",
                               contact=dataclasses.replace(desc.contact, condim=6, friction=(1.0, 0.05, 0.01)))
    loop_err, mom_err, _, torques = _cross_check_during_sway(build_mj_model(desc), seconds=2.0)
    assert torques > 1e-3
    assert loop_err < 1e-9 and mom_err < 0.001


def test_shifting_the_com_over_one_foot_moves_the_zmp_there(mj):
    """Roll hips and ankles until the simulated CoM is over the left foot (closed loop on the
    measured CoM, slowly), hold, and check the measured ZMP: on the left sole, under the CoM;
    its margin to the left foot's rectangle goes from negative (between the feet) to positive."""
    sim = Simulation(mj, 0.005)
    foot = mj.desc.foot
    hips, ankles = ROLL[mj.desc.name]
    ih, ia = mj.joint_index(hips), mj.joint_index(ankles)
    hold = sim.data.ctrl.copy()
    for _ in range(200):
        st = sim.step(hold)

    def left_margin(state, z):
        return signed_margin(z.zmp_xy_m, support_polygon(state.sole_pos_m, state.sole_rot, foot, [True, False]))

    z = measure_zmp(st, foot)
    start_margin = left_margin(st, z)
    inside = {"talos": 0.03, "g1": 0.015}[mj.desc.name]
    target = st.sole_pos_m[0, 1] - foot.width_m / 2 + inside
    delta, margins = 0.0, [start_margin]
    while st.com_m[1] < target and st.t_s < 8.0:
        delta -= 0.0004  # rad per tick
        q = hold.copy()
        q[ih] += delta
        q[ia] -= delta
        st = sim.step(q)
        margins.append(left_margin(st, measure_zmp(st, foot)))
    assert st.com_m[1] >= target
    for _ in range(400):  # hold 2 s
        st = sim.step(q)
    z = measure_zmp(st, foot)
    assert st.fall is None
    assert start_margin < -0.01 < 0.005 < left_margin(st, z)
    assert np.abs(z.zmp_xy_m - st.com_m[:2]).max() < 0.002
    assert z.fz_left_N > 1.3 * z.fz_right_N  # (the split between two flat feet is not the lever rule)
    margins = np.array(margins)
    crossing = np.flatnonzero(np.diff(np.sign(margins)) > 0)
    assert len(crossing) >= 1  # the sign change is observed on the way
