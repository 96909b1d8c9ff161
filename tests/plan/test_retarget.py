"""A swing re-aimed in flight: continuous up to the acceleration where it leaves the planned swing,
at rest on the new footstep at touch-down, the short way round in yaw; the quintic behind it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose, wrap_angle
from humanoid_walk.plan.retarget import RetargetedSwing, quintic_coefficients
from humanoid_walk.plan.swing import SwingTrajectory

# a 0.4 m swing with a 0.2 rad turn over 1.0 - 1.7 s, re-aimed at u = 0.21 (near the peak of the
# minimum-jerk acceleration, 5.77 h / T^2 = 4.7 m/s^2 along x) to 0.1 m further and 35 mm out
BASE = SwingTrajectory(ContactPose(0.4, -0.085, 0.0), ContactPose(0.8, -0.085, 0.2), 1.0, 1.7, 0.05)
T_FROM, TARGET = 1.15, ContactPose(0.9, -0.12, 0.3)
EPS = 1e-5


def _acc(swing, t, side):
    """One-sided finite difference of the sampled velocity (and yaw rate) at t: (3,) and scalar."""
    a, b = (t - EPS, t) if side < 0 else (t, t + EPS)
    (_, va, _, ra), (_, vb, _, rb) = swing.sample(a), swing.sample(b)
    return (vb - va) / EPS, (rb - ra) / EPS


def test_quintic_coefficients_meet_the_six_boundary_conditions():
    rng = np.random.default_rng(7)
    for _ in range(200):
        p0, v0, a0, p1 = rng.uniform(-2, 2, 4) * (1.0, 3.0, 20.0, 1.0)
        T = rng.uniform(0.02, 2.0)
        c = quintic_coefficients(p0, v0, a0, p1, T)
        d1, d2 = P.polyder(c), P.polyder(c, 2)
        scale = 1.0 + abs(p0) + abs(p1) + abs(v0) * T + abs(a0) * T * T
        np.testing.assert_allclose([P.polyval(0.0, c), P.polyval(0.0, d1), P.polyval(0.0, d2)], [p0, v0, a0],
                                   atol=1e-12 * scale)
        np.testing.assert_allclose([P.polyval(T, c), P.polyval(T, d1) * T, P.polyval(T, d2) * T * T],
                                   [p1, 0.0, 0.0], atol=1e-9 * scale)


def test_before_the_re_aim_it_is_the_planned_swing():
    re = RetargetedSwing(BASE, TARGET, T_FROM, BASE.t_end_s)
    assert re.t_start_s == BASE.t_start_s == 1.0 and re.t_end_s == 1.7
    for t in np.r_[np.linspace(0.8, T_FROM, 41), T_FROM]:
        for got, want in zip(re.sample(t), BASE.sample(t)):
            np.testing.assert_array_equal(got, want)


def test_re_aim_is_continuous_in_position_velocity_and_acceleration():
    re = RetargetedSwing(BASE, TARGET, T_FROM, BASE.t_end_s)
    p_before, v_before, yaw_before, rate_before = re.sample(T_FROM - EPS)
    p_after, v_after, yaw_after, rate_after = re.sample(T_FROM + EPS)
    np.testing.assert_allclose(p_after, p_before, atol=2 * EPS * 1.5)  # |v| < 1.5 m/s
    np.testing.assert_allclose(v_after, v_before, atol=1e-3)
    assert abs(yaw_after - yaw_before) < 2 * EPS and abs(rate_after - rate_before) < 1e-3
    acc_before, yaw_acc_before = _acc(re, T_FROM, -1)
    acc_after, yaw_acc_after = _acc(re, T_FROM, +1)
    assert abs(acc_before[0]) > 4.0 and abs(yaw_acc_before) > 2.0  # a jump would show
    np.testing.assert_allclose(acc_after, acc_before, atol=0.02)
    assert yaw_acc_after == pytest.approx(yaw_acc_before, abs=0.02)
    # and it does leave the planned swing: 0.1 m further at touch-down
    assert re.sample(1.6)[0][0] > BASE.sample(1.6)[0][0] + 0.05


def test_re_aimed_swing_lands_on_the_target_at_rest():
    re = RetargetedSwing(BASE, TARGET, T_FROM, BASE.t_end_s)
    for t in (re.t_end_s, re.t_end_s + 0.3):
        pos, vel, yaw, rate = re.sample(t)
        np.testing.assert_allclose(pos, [0.9, -0.12, 0.0], atol=1e-12)
        np.testing.assert_array_equal(vel, np.zeros(3))
        assert yaw == pytest.approx(0.3, abs=1e-12) and rate == 0.0
    # it comes to rest continuously (zero velocity and acceleration at the end)
    _, vel, _, rate = re.sample(re.t_end_s - 1e-3)
    assert np.linalg.norm(vel) < 1e-4 and abs(rate) < 1e-4


def test_re_aimed_swing_keeps_the_planned_height_profile():
    re = RetargetedSwing(BASE, TARGET, T_FROM, BASE.t_end_s)
    assert re.keeps_height
    for t in np.linspace(T_FROM, BASE.t_end_s, 57):
        (p, v, _, _), (pb, vb, _, _) = re.sample(t), BASE.sample(t)
        assert p[2] == pb[2] and v[2] == vb[2]
    assert BASE.sample(1.35)[0][2] == pytest.approx(0.05)  # the apex


def test_re_aimed_swing_with_another_touch_down_time_lands_at_rest_on_the_floor():
    re = RetargetedSwing(BASE, TARGET, T_FROM, 1.5)
    assert not re.keeps_height
    p0, v0, _, _ = BASE.sample(T_FROM)
    p1, v1, _, _ = re.sample(T_FROM + EPS)
    assert abs(p1[2] - p0[2]) < 2 * EPS and abs(v1[2] - v0[2]) < 1e-3
    pos, vel, yaw, _ = re.sample(1.5)
    np.testing.assert_allclose(pos, [0.9, -0.12, 0.0], atol=1e-12)
    np.testing.assert_array_equal(vel, np.zeros(3))
    assert BASE.sample(1.5)[0][2] > 0.025  # the planned swing is still in the air then
    z = [re.sample(t)[0][2] for t in np.linspace(T_FROM, 1.5, 201)]
    assert min(z) >= -1e-12  # not into the floor


def test_re_aimed_yaw_takes_the_short_way_across_pi():
    # planned: 3.0 rad to -3.0 rad the short way (through pi, to 3.283); re-aimed to -2.9 (= 3.383)
    base = SwingTrajectory(ContactPose(0.0, 0.0, 3.0), ContactPose(-0.3, 0.0, -3.0), 0.0, 0.7, 0.05)
    re = RetargetedSwing(base, ContactPose(-0.35, 0.02, -2.9), 0.2, 0.7)
    yaws = np.array([re.sample(t)[2] for t in np.linspace(0.0, 0.7, 141)])
    assert yaws.min() >= 3.0 - 1e-12 and yaws.max() <= 2 * math.pi - 2.9 + 1e-9
    assert wrap_angle(yaws[-1] - (-2.9)) == pytest.approx(0.0, abs=1e-12)
    # and the other way round: from -3.0 turning to 3.0 goes down through -pi
    base = SwingTrajectory(ContactPose(0.0, 0.0, -3.0), ContactPose(0.3, 0.0, -3.1), 0.0, 0.7, 0.05)
    re = RetargetedSwing(base, ContactPose(0.3, 0.0, 3.0), 0.3, 0.7)
    yaws = np.array([re.sample(t)[2] for t in np.linspace(0.3, 0.7, 81)])
    assert yaws.max() <= -3.0 + 1e-12 and yaws.min() >= 3.0 - 2 * math.pi - 1e-9


def test_re_aim_of_a_re_aimed_swing_is_continuous():
    first = RetargetedSwing(BASE, TARGET, T_FROM, BASE.t_end_s)
    second = RetargetedSwing(first, ContactPose(0.95, -0.14, 0.25), 1.3, BASE.t_end_s)
    for got, want in zip(second.sample(1.25), first.sample(1.25)):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_allclose(_acc(second, 1.3, +1)[0], _acc(second, 1.3, -1)[0], atol=0.02)
    np.testing.assert_allclose(second.sample(1.7)[0], [0.95, -0.14, 0.0], atol=1e-12)


@pytest.mark.parametrize("t_from, t_end, target, message", [
    (1.2, 1.2, TARGET, "t_from < t_end"),
    (1.3, 1.2, TARGET, "t_from < t_end"),
    (math.nan, 1.7, TARGET, "t_from < t_end"),
    (1.2, 1.7, ContactPose(math.inf, 0.0), "not finite"),
])
def test_re_aimed_swing_rejects_bad_times_and_targets(t_from, t_end, target, message):
    with pytest.raises(UserError, match=message):
        RetargetedSwing(BASE, target, t_from, t_end)


def test_re_aim_to_a_raised_tilted_footstep_lands_on_its_height_and_tilt():
    """Another sole height: the height cannot follow the planned profile (which lands at 0) and is
    a quintic to the target's z; roll and pitch go from the planned swing's to the target's."""
    target = ContactPose(0.9, -0.12, 0.3, z_m=0.04, roll_rad=0.03, pitch_rad=-0.06)
    re = RetargetedSwing(BASE, target, T_FROM, 1.7)
    assert not re.keeps_height
    assert RetargetedSwing(BASE, TARGET, T_FROM, 1.7).keeps_height  # same landing time and height
    landed = re.pose(1.7)
    assert landed.as_tuple() == pytest.approx(target.as_tuple(), abs=1e-12)
    assert re.pose(T_FROM).is_level  # the planned swing is level until the re-aim
    assert re.pose(T_FROM + 1e-6).pitch_rad == pytest.approx(0.0, abs=1e-12)  # no jump in tilt
    mid = re.pose((T_FROM + 1.7) / 2)
    assert (mid.roll_rad, mid.pitch_rad) == pytest.approx((0.015, -0.03), abs=1e-15)
    _, vel, _, _ = re.sample(1.7 - 1e-4)
    assert abs(vel[2]) < 1e-3  # at rest on the raised sole
