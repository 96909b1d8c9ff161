"""The whole-body IK: the predicted linearisation at the whole-body period, the closed-form base wrench."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.robot.robot import build_robot

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def talos():
    return build_robot("talos")


def test_predicted_ik_step_tracks_a_moving_com_closer(talos):
    """At a 20 ms period, linearising about q + qd dt leaves less CoM tracking error on a
    sinusoidal CoM target than linearising about q."""
    desc = talos.desc
    errs = {}
    for predict in (False, True):
        ik = WholeBodyIK(talos.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, 0.02)
        r = ik.robot
        lf, rf = r.get_T_world_frame(desc.left_sole), r.get_T_world_frame(desc.right_sole)
        c0 = np.array(r.com_world())
        e = []
        for i in range(150):
            t = 0.02 * i
            target = c0 + np.array([0.0, 0.05 * np.sin(2 * np.pi * 0.6 * t), 0.0])
            ik.solve(BodyTargets(target, lf, rf, 0.0, "double"), predict=predict)
            if i > 50:
                e.append(np.linalg.norm(np.array(r.com_world()) - target))
        errs[predict] = float(np.sqrt(np.mean(np.square(e))))
    assert errs[True] < 0.5 * errs[False], errs


def test_closed_form_base_wrench_equals_the_linear_solve(talos):
    """The single-support wrench of the torque feedforward without a linear solve: equal to
    numpy's solve of J_base^T w = b for random configurations and base orientations."""
    from humanoid_walk.control.whole_body_ik import _solve_base_transpose

    desc = talos.desc
    ik = WholeBodyIK(talos.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, 0.02)
    r = ik.robot
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = np.array(r.state.q)
        q[7:] += rng.normal(0, 0.2, len(q) - 7)
        q[:3] += rng.normal(0, 0.3, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        r.state.q = q
        r.update_kinematics()
        for frame in (desc.left_sole, desc.right_sole):
            J = r.frame_jacobian(frame, "local_world_aligned")
            b = rng.normal(size=6) * 100
            np.testing.assert_allclose(_solve_base_transpose(J[:, :6], b), np.linalg.solve(J[:, :6].T, b), atol=1e-9)


def test_an_infeasible_solve_names_the_time_the_phase_and_the_joints_at_limits(talos):
    from humanoid_walk.errors import RunFailed

    desc = talos.desc
    ik = WholeBodyIK(talos.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, 0.02)
    r = ik.robot
    lf, rf = r.get_T_world_frame(desc.left_sole), r.get_T_world_frame(desc.right_sole)
    r.set_joint("leg_left_4_joint", float(r.get_joint_limits("leg_left_4_joint")[0]))  # the knee at its stop
    far = lf.copy()
    far[0, 3] += 2.0  # a hard left foot 2 m ahead of a hard right foot: no configuration reaches both
    with pytest.raises(RunFailed) as err:
        ik.solve(BodyTargets(np.array(r.com_world()), far, rf, 0.0, "double", time_s=2.5))
    message = str(err.value)
    assert message.startswith("whole-body IK infeasible at t = 2.500 s (double support; joints at their limits: "
                              "leg_left_4_joint (0.000 at lower 0.000)")
    assert message.endswith("Infeasible QP (check your hard inequality constraints)")


def test_joints_at_limits_lists_only_those_within_the_margin(talos):
    from humanoid_walk.control.whole_body_ik import joints_at_limits

    r = talos.make_placo()
    rest = talos.desc.posture
    assert joints_at_limits(r, rest) == []
    lower, upper = (float(x) for x in r.get_joint_limits("arm_left_1_joint"))
    r.set_joint("arm_left_1_joint", upper - 5e-4)
    assert joints_at_limits(r, rest) == [f"arm_left_1_joint ({upper - 5e-4:.3f} at upper {upper:.3f})"]
