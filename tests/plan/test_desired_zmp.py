import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.plan.desired_zmp import desired_zmp

DT = 0.005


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
