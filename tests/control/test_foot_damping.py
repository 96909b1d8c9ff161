"""Foot damping: the feet targets' tilts from each loaded foot's CoP error, and the desired CoPs
(no simulation; the signs are checked in simulation in tests/runner/test_tracking_parts.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.control.foot_damping import FootDamping, FootDampingGains, desired_cops

GAINS = FootDampingGains(rate_per_s=5.0, leak_s=1.0, unloaded_leak_s=0.05, max_rad=0.05,
                         ankle_stiffness_Nm_per_rad=5000.0)
DT = 0.02
CENTRES = np.array([[0.0, 0.1], [0.2, -0.1]])


def test_one_loaded_foot_takes_the_commanded_zmp():
    d = desired_cops(np.array([0.05, 0.12]), CENTRES, np.array([True, False]))
    assert d[0] == pytest.approx([0.05, 0.12]) and np.all(np.isnan(d[1]))


def test_two_loaded_feet_take_their_centres_shifted_off_the_segment():
    on_segment = desired_cops(np.array([0.1, 0.0]), CENTRES, np.array([True, True]))
    assert on_segment == pytest.approx(CENTRES)
    off = desired_cops(np.array([0.12, 0.02]), CENTRES, np.array([True, True]))  # (0.02, 0.02) off the midpoint
    assert off == pytest.approx(CENTRES + 0.02)


def test_a_cop_ahead_of_its_target_tilts_the_toe_up_and_one_to_the_left_lifts_the_left_edge():
    fd = FootDamping(GAINS, DT)
    cop = np.array([[0.01, 0.1], [0.2, -0.1 + 0.004]])  # left 10 mm ahead; right 4 mm to its left
    tilt = fd.update(cop, CENTRES, np.array([450.0, 450.0]), np.zeros(2))
    k = 5.0 * 450.0 / 5000.0 * DT
    assert tilt[0] == pytest.approx([0.0, -k * 0.01])  # pitch < 0: toe up
    assert tilt[1] == pytest.approx([k * 0.004, 0.0])  # roll > 0: the +y edge up


def test_the_error_is_taken_in_the_sole_frame():
    fd = FootDamping(GAINS, DT)
    cop = np.array([[0.0, 0.11], [np.nan, np.nan]])  # 10 mm along world y: along the sole x of a foot turned 90 deg
    tilt = fd.update(cop, CENTRES, np.array([900.0, 0.0]), np.array([math.pi / 2, 0.0]))
    assert tilt[0, 1] == pytest.approx(-5.0 * 900.0 / 5000.0 * DT * 0.01) and abs(tilt[0, 0]) < 1e-15


def test_an_unloaded_foot_levels_quickly_and_tilts_stay_bounded():
    fd = FootDamping(GAINS, DT)
    fd.tilt_rad[1] = (0.01, -0.02)
    fd.update(np.full((2, 2), np.nan), np.full((2, 2), np.nan), np.zeros(2), np.zeros(2))
    assert fd.tilt_rad[1] == pytest.approx(np.array([0.01, -0.02]) * (1 - DT / 0.05))
    for _ in range(1000):
        fd.update(np.array([[1.0, 1.0], [np.nan, np.nan]]), np.array([[0.0, 0.0], [np.nan, np.nan]]),
                  np.array([900.0, 0.0]), np.zeros(2))
    assert np.abs(fd.tilt_rad[0]) == pytest.approx([0.05, 0.05])


def test_which_feet_are_loaded():
    fd = FootDamping(GAINS, DT)
    assert fd.loaded(np.array([850.0, 50.0])).tolist() == [True, False]
    assert fd.loaded(np.array([500.0, 400.0])).tolist() == [True, True]
    assert fd.loaded(np.zeros(2)).tolist() == [False, False]
