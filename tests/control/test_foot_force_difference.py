"""Foot force difference control: the feet targets' height difference dz from the measured
vertical forces against the commanded split (no simulation)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.control.foot_force_difference import FootForceDifference, ForceDifferenceGains

GAINS = ForceDifferenceGains(gain_m_per_Ns=1e-5, leak_s=0.1, max_m=0.01)
DT = 0.02


def test_the_foot_carrying_more_than_its_share_is_raised():
    c = FootForceDifference(GAINS, DT)
    dz = c.update(True, 0.5, np.array([600.0, 300.0]))  # an even split asked, the left carries 2/3
    assert dz == pytest.approx(1e-5 * 300.0 * DT)
    left, right = c.offsets_m()
    assert left == pytest.approx(dz / 2) and right == pytest.approx(-dz / 2)
    c2 = FootForceDifference(GAINS, DT)
    assert c2.update(True, 0.5, np.array([300.0, 600.0])) < 0  # the right one raised instead


def test_forces_that_follow_the_split_leave_dz_at_zero():
    c = FootForceDifference(GAINS, DT)
    for _ in range(10):
        assert c.update(True, 0.25, np.array([225.0, 675.0])) == pytest.approx(0.0, abs=1e-15)


def test_in_single_support_the_loop_is_open_and_dz_leaks_back_to_zero():
    c = FootForceDifference(GAINS, DT)
    c.dz_m = 0.004
    for _ in range(5):
        c.update(False, 1.0, np.array([900.0, 0.0]))
    assert c.dz_m == pytest.approx(0.004 * (1 - DT / 0.1) ** 5)


def test_dz_settles_where_the_leak_balances_the_error_within_its_bound():
    c = FootForceDifference(GAINS, DT)
    for _ in range(1000):  # all on the right asked, all on the left measured: error 1800 N
        c.update(True, 0.0, np.array([900.0, 0.0]))
    assert c.dz_m == pytest.approx(1e-5 * 1800.0 * 0.1)  # k_f error T
    slow_leak = FootForceDifference(ForceDifferenceGains(1e-5, 10.0, 0.01), DT)
    for _ in range(1000):
        slow_leak.update(True, 0.0, np.array([900.0, 0.0]))
    assert slow_leak.dz_m == pytest.approx(0.01)


def test_the_controller_is_off_at_zero_gain():
    assert not FootForceDifference(ForceDifferenceGains(0.0, 0.1, 0.01), DT).active
    assert math.isclose(FootForceDifference(GAINS, DT).update(True, 0.5, np.zeros(2)), 0.0)  # no load: nothing
