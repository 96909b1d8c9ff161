"""The IK's foot targets anchored at the simulated soles: the support foot's error low-passed, the
swing from where the foot lifted off to exactly the planned landing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.control.foot_anchor import FootAnchor
from humanoid_walk.frames import ContactPose

TAU = 0.2
DT = 0.02
PLAN = ContactPose(0.2, 0.085, 0.1)  # the planned support pose
ERR = np.array([0.01, -0.004, 0.02])  # the sole's (x, y, yaw) minus the plan


def _support(anchor: FootAnchor, j: int, plan=PLAN, err=ERR):
    """One support tick of foot j with the sole at plan + err; the (x, y, z, yaw) target."""
    sole = np.array([plan.x_m + err[0], plan.y_m + err[1], 0.0])
    t = anchor.apply(j, plan, None, sole, plan.yaw_rad + err[2])
    return t.x_m, t.y_m, t.z_m, t.yaw_rad


@pytest.mark.parametrize("tau", [0.0, -1.0])
def test_off_returns_the_plan(tau):
    a = FootAnchor(tau, DT)
    assert a.apply(0, PLAN, None, np.array([5.0, 5.0, 0.0]), 2.0) == PLAN
    assert a.apply(1, PLAN, 0.4, np.array([5.0, 5.0, 0.0]), 2.0) == PLAN


def test_a_constant_support_error_is_low_passed_with_the_time_constant():
    """correction(n) = err (1 - (1 - dt / tau)^n); after tau it is about 1 - 1/e of the error."""
    a = FootAnchor(TAU, DT)
    k = DT / TAU
    for n in range(1, 31):
        x, y, z, yaw = _support(a, 0)
        got = np.array([x - PLAN.x_m, y - PLAN.y_m, yaw - PLAN.yaw_rad])
        np.testing.assert_allclose(got, ERR * (1 - (1 - k) ** n), rtol=1e-9, atol=1e-15)
        assert z == PLAN.z_m
        if n == round(TAU / DT):
            np.testing.assert_allclose(got, ERR * (1 - math.exp(-1)), rtol=0.06)
    np.testing.assert_allclose(got, ERR, rtol=0.05)  # after 3 tau: nearly all of it


def test_the_feet_are_filtered_independently():
    a = FootAnchor(TAU, DT)
    for _ in range(10):
        _support(a, 0)
    right = _support(a, 1, err=np.zeros(3))
    assert right == pytest.approx((PLAN.x_m, PLAN.y_m, PLAN.z_m, PLAN.yaw_rad), abs=1e-15)


def test_the_yaw_error_is_the_short_way_round():
    a = FootAnchor(TAU, DT)
    plan = ContactPose(0.0, 0.0, 3.13)
    yaw = a.apply(0, plan, None, np.array([0.0, 0.0, 0.0]), -3.13).yaw_rad  # 0.0232 rad past +pi
    assert yaw - plan.yaw_rad == pytest.approx(DT / TAU * (2 * math.pi - 6.26), rel=1e-9)


def test_a_swing_starts_at_the_lift_off_error_and_lands_exactly_on_the_plan():
    a = FootAnchor(TAU, DT)
    for _ in range(40):
        _support(a, 0)
    lift = a.err[0].copy()  # the correction when the foot lifts off
    landing = ContactPose(0.4, 0.085, 0.1)
    far = np.array([9.0, 9.0, 0.3])  # the measured sole is ignored during the swing
    for u, share in [(0.0, 1.0), (0.5, 0.5), (0.25, 1 - 0.25 ** 3 * (10 - 15 * 0.25 + 6 * 0.25 ** 2))]:
        t = a.apply(0, landing, u, far, 1.0)
        np.testing.assert_allclose([t.x_m - landing.x_m, t.y_m - landing.y_m, t.yaw_rad - landing.yaw_rad],
                                   share * lift, rtol=1e-12)
        assert t.z_m == 0.0
    assert a.apply(0, landing, 1.0, far, 1.0) == landing  # exactly the plan at u = 1
    assert a.apply(0, landing, 1.3, far, 1.0) == landing  # u clamped
    # back on the ground: the filter restarts from zero at the planned landing
    x, y, _, _ = _support(a, 0, plan=landing)
    np.testing.assert_allclose([x - landing.x_m, y - landing.y_m], DT / TAU * ERR[:2], rtol=1e-12)


def test_the_anchor_moves_x_y_and_yaw_and_keeps_height_and_tilt():
    a = FootAnchor(TAU, DT)
    raised = ContactPose(0.2, 0.085, 0.1, z_m=0.07, roll_rad=0.02, pitch_rad=-0.03)
    t = a.apply(0, raised, None, np.array([0.21, 0.08, 0.07]), 0.12)
    assert (t.z_m, t.roll_rad, t.pitch_rad) == (0.07, 0.02, -0.03)
    assert (t.x_m, t.y_m, t.yaw_rad) == pytest.approx((0.2 + 0.001, 0.085 - 0.0005, 0.1 + 0.002), abs=1e-15)
