"""The desired ZMP: holds and transfers between points, and a footstep plan's ZMP at known times."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.desired_zmp import desired_zmp, plan_to_zmp
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.generators import straight
from humanoid_walk.robot.description import FootGeometry
from tests.plan.talos_like import DT, FOOT, WALK


def test_holds_and_linear_transfers():
    pts = [[0.0, 0.0], [0.1, 0.1], [0.2, -0.1]]
    d = desired_zmp(pts, [1.0, 0.8, 0.5], [0.2, 0.1], DT)
    assert len(d.t_s) == int(round(2.6 / DT)) + 1
    assert d.t_s[-1] == pytest.approx(2.6)
    z = d.zmp_xy_m
    k = lambda t: int(round(t / DT))  # noqa: E731
    assert np.allclose(z[: k(1.0) + 1], [0.0, 0.0])
    assert np.allclose(z[k(1.1)], [0.05, 0.05])  # middle of the first transfer
    assert np.allclose(z[k(1.2) : k(2.0) + 1], [0.1, 0.1])
    assert np.allclose(z[k(2.05)], [0.15, 0.0])
    assert np.allclose(z[k(2.1) :], [0.2, -0.1])
    # linear: constant increments over a transfer
    inc = np.diff(z[k(1.0) : k(1.2) + 1, 1])
    assert np.allclose(inc, 0.1 / 40)


def test_single_support_flags():
    d = desired_zmp([[0, 0], [0.1, 0.1], [0.2, -0.1], [0.2, 0]], [1.0, 0.8, 0.5, 1.0], [0.2, 0.1, 0.1], DT)
    k = lambda t: int(round(t / DT))  # noqa: E731
    flag = d.single_support
    assert not flag[: k(1.2)].any()           # first hold (standing) and first transfer
    assert flag[k(1.2) : k(2.0)].all()        # hold on point 1
    assert not flag[k(2.0) : k(2.1)].any()    # transfer
    assert flag[k(2.1) : k(2.6)].all()        # hold on point 2
    assert not flag[k(2.6) :].any()           # transfer and final standing
    assert flag.sum() == k(0.8) + k(0.5)
    custom = desired_zmp([[0, 0], [1, 0]], [0.1, 0.1], [0.1], DT, single_support=[True, False])
    assert custom.single_support[: k(0.1)].all() and not custom.single_support[k(0.1) :].any()


def test_zero_length_transfer_is_a_step_on_the_sample_grid():
    # Bug fixed in zmp_plan: the value at the step sample used to depend on whether k * dt rounded
    # below the cumulative sum of durations: a hold of 0.030000000000000002 s (as np.arange or
    # 0.01 + 0.02 produce) gave the old point at sample 6 while flagging it as the new hold.
    for hold in np.arange(DT, 2.0, DT):
        d = desired_zmp([[0, 0], [1, 1]], [hold, 0.5], [0.0], DT, single_support=[False, True])
        k = int(round(hold / DT))
        assert d.zmp_xy_m[k - 1, 0] == 0.0, hold
        assert d.zmp_xy_m[k, 0] == 1.0, hold
        assert d.single_support[k] and not d.single_support[k - 1], hold


def test_zero_length_hold_passes_through_the_point():
    d = desired_zmp([[0, 0], [1, 0], [1, 1]], [0.1, 0.0, 0.1], [0.1, 0.1], DT)
    k = int(round(0.2 / DT))
    assert np.allclose(d.zmp_xy_m[k], [1.0, 0.0])
    assert np.allclose(d.zmp_xy_m[-1], [1.0, 1.0])


def test_single_point_is_a_hold():
    d = desired_zmp([[0.3, -0.2]], [0.5], [], DT)
    assert d.zmp_xy_m.shape == (101, 2) and np.allclose(d.zmp_xy_m, [0.3, -0.2])
    assert not d.single_support.any()


@pytest.mark.parametrize("args,match", [
    (([[0, 0, 0]], [1.0], []), "shape"),
    (([[0, 0], [1, 1]], [1.0], [0.1]), "2 support points need 2 holds"),
    (([[0, 0], [1, 1]], [1.0, 1.0], [-0.1]), ">= 0"),
    (([[0, np.nan], [1, 1]], [1.0, 1.0], [0.1]), "not finite"),
    (([[0, 0], [1, 1]], [1.0, np.inf], [0.1]), "not finite"),
])
def test_bad_input(args, match):
    with pytest.raises(UserError, match=match):
        desired_zmp(*args, DT)


def test_bad_dt_and_flags():
    with pytest.raises(UserError, match="dt"):
        desired_zmp([[0, 0]], [1.0], [], 0.0)
    with pytest.raises(UserError, match="flags"):
        desired_zmp([[0, 0], [1, 0]], [1.0, 1.0], [0.1], DT, single_support=[True])


def zmp_at(dz, t):
    return dz.zmp_xy_m[int(round(t / dz.dt_s))]


def test_plan_to_zmp_values_at_known_times():
    plan = straight(4, 0.2, WALK)  # left 0.2, right 0.4, left 0.6, right closes at 0.6
    dz = plan_to_zmp(plan, FOOT, DT)
    assert dz.t_s[-1] == pytest.approx(1.0 + 4 * 0.8 + 0.1 + 1.0)
    np.testing.assert_allclose(zmp_at(dz, 0.5), [0.0, 0.0], atol=1e-12)  # start hold: middle
    np.testing.assert_allclose(zmp_at(dz, 1.05), [0.0, -0.0425], atol=1e-12)  # half-way to right
    np.testing.assert_allclose(zmp_at(dz, 1.1), [0.0, -0.085], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 1.5), [0.0, -0.085], atol=1e-12)  # step 0: right supports
    np.testing.assert_allclose(zmp_at(dz, 1.85), [0.1, 0.0], atol=1e-12)  # transfer to left (0.2)
    np.testing.assert_allclose(zmp_at(dz, 2.3), [0.2, 0.085], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 3.1), [0.4, -0.085], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 3.9), [0.6, 0.085], atol=1e-12)  # step 3: left supports
    np.testing.assert_allclose(zmp_at(dz, 4.6), [0.6, 0.0], atol=1e-12)  # final middle
    np.testing.assert_allclose(dz.zmp_xy_m[-1], [0.6, 0.0], atol=1e-12)
    assert dz.single_support[int(round(1.5 / DT))] and not dz.single_support[int(round(1.05 / DT))]


def test_zmp_uses_sole_centre_offset_rotated_by_yaw():
    foot = FootGeometry(0.205, 0.122, offset_x_m=0.02, offset_y_m=0.0)
    # facing +y, the right foot is on the +x side; step the left foot 0.2 m ahead (+y)
    left, right = ContactPose(-0.1, 0.0, math.pi / 2), ContactPose(0.1, 0.0, math.pi / 2)
    plan = FootstepPlan(left, right, [Footstep("left", ContactPose(-0.1, 0.2, math.pi / 2), 0.7, 0.1)])
    dz = plan_to_zmp(plan, foot, DT)
    np.testing.assert_allclose(zmp_at(dz, 0.5), [0.0, 0.02], atol=1e-12)
    np.testing.assert_allclose(zmp_at(dz, 1.4), [0.1, 0.02], atol=1e-12)  # right sole centre
    np.testing.assert_allclose(dz.zmp_xy_m[-1], [0.0, 0.12], atol=1e-12)


def test_the_desired_zmp_holds_on_each_sole_centre_with_the_offset_mirrored():
    """offset_y_m = 0.01 is the left foot's: the left sole's centre 1 cm to its left, the right
    sole's 1 cm to its right; the start and end middles are unchanged by the mirror."""
    from humanoid_walk.plan.desired_zmp import zmp_support_points
    from humanoid_walk.robot.description import WalkParams

    walk = WalkParams(com_height_m=0.87, foot_spacing_m=0.17, step_height_m=0.05, single_support_s=0.7,
                      double_support_s=0.1, step_length_max_m=0.3, step_width_min_m=0.12, step_width_max_m=0.4,
                      step_yaw_max_rad=0.5)
    foot = FootGeometry(0.2, 0.1, 0.0, 0.01)
    assert foot.on("left") is foot and foot.on("right") == FootGeometry(0.2, 0.1, 0.0, -0.01)
    pts = zmp_support_points(straight(2, 0.2, walk), foot)  # step 1 left (right supports), step 2 right
    np.testing.assert_allclose(pts, [[0.0, 0.0], [0.0, -0.085 - 0.01], [0.2, 0.085 + 0.01], [0.2, 0.0]],
                               atol=1e-12)
