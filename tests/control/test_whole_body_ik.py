"""The whole-body IK: the predicted linearisation at the whole-body period, the closed-form base wrench."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.robot.robot import build_robot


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
