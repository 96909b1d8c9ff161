"""PlaCo q <-> MuJoCo qpos/ctrl by joint name: same CoM and sole poses in both engines."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot import placo_model
from humanoid_walk.robot.joint_map import QMap
from humanoid_walk.robot.robot import build_robot


@pytest.fixture(scope="module", params=["talos", "g1"])
def pair(request):
    robot = build_robot(request.param)
    return robot, robot.make_placo()


def _random_q(rng, nominal, model):
    q = nominal.copy()
    q[0:3] += rng.normal(scale=0.2, size=3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)  # xyzw
    lo = model.lowerPositionLimit[7:]
    hi = model.upperPositionLimit[7:]
    q[7:] = rng.uniform(lo, hi)
    return q


def test_joint_orders_differ_and_the_map_is_by_name(pair):
    robot, placo_robot = pair
    qm = robot.qmap
    assert tuple(placo_robot.joint_names()) == qm.placo_joint_names
    assert qm.mj_joint_names == robot.mj.joint_names
    if robot.desc.name == "talos":  # pinocchio visits the legs first, MuJoCo keeps the file order
        assert qm.placo_joint_names != qm.mj_joint_names
    for i, name in enumerate(qm.mj_joint_names):
        assert qm.placo_joint_names[qm.mj_from_placo[i]] == name


def test_same_configuration_same_com_and_soles(pair):
    robot, placo_robot = pair
    mj = robot.mj
    m = mj.model
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    for _ in range(25):
        q = _random_q(rng, robot.nominal_q_placo, placo_robot.model)
        placo_robot.state.q = q
        placo_robot.update_kinematics()
        d.qpos[:] = robot.qmap.placo_to_qpos(q)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        assert np.abs(placo_robot.com_world() - d.subtree_com[mj.root_body]).max() < 1e-6
        for frame, site in zip((placo_model.LEFT_FOOT, placo_model.RIGHT_FOOT), mj.sole_sites):
            T = placo_robot.get_T_world_frame(frame)
            assert np.abs(T[:3, 3] - d.site_xpos[site]).max() < 1e-6
            assert np.abs(T[:3, :3] - d.site_xmat[site].reshape(3, 3)).max() < 1e-9
        T = placo_robot.get_T_world_frame(placo_model.TRUNK)
        assert np.abs(T[:3, :3] - d.site_xmat[mj.trunk_site].reshape(3, 3)).max() < 1e-9
        # round trips
        assert np.allclose(robot.qmap.qpos_to_placo(d.qpos), q, atol=1e-15)
        assert np.array_equal(robot.qmap.placo_to_ctrl(q), d.qpos[mj.qpos_adr])
        assert np.array_equal(robot.qmap.ctrl_to_placo(robot.qmap.placo_to_ctrl(q)), q[7:])


def test_velocity_map_gives_the_same_com_velocity(pair):
    pin = placo_model._import("pinocchio")
    robot, placo_robot = pair
    mj = robot.mj
    m = mj.model
    d = mujoco.MjData(m)
    rng = np.random.default_rng(4)
    data = placo_robot.model.createData()
    for _ in range(10):
        q = _random_q(rng, robot.nominal_q_placo, placo_robot.model)
        v = rng.normal(size=placo_robot.model.nv)
        d.qpos[:] = robot.qmap.placo_to_qpos(q)
        d.qvel[:] = robot.qmap.placo_to_qvel(q, v)
        mujoco.mj_forward(m, d)
        mujoco.mj_subtreeVel(m, d)
        pin.centerOfMass(placo_robot.model, data, q, v)
        assert np.abs(data.vcom[0] - d.subtree_linvel[mj.root_body]).max() < 1e-9
        assert np.allclose(robot.qmap.qvel_to_placo(d.qpos, d.qvel), v, atol=1e-12)


def test_nominal_configuration_is_the_stand_keyframe(pair):
    robot, _ = pair
    fresh = robot.make_placo()
    assert np.abs(robot.qmap.placo_to_qpos(fresh.state.q) - robot.mj.nominal_qpos).max() < 1e-12
    assert np.abs(fresh.state.q - robot.nominal_q_placo).max() < 1e-12


def test_mismatched_names_are_rejected():
    with pytest.raises(UserError, match="differ"):
        QMap.from_names(["a", "b"], ["a", "c"])
