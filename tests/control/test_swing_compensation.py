"""Swing-foot compensation: the integral of the swing foot's height and tilt errors while it
swings, faded once it is down (no simulation)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.control.swing_compensation import SwingCompensationGains, SwingFootCompensation

GAINS = SwingCompensationGains(height_tau_s=0.2, tilt_tau_s=0.1, fade_s=0.1, height_max_m=0.01, tilt_max_rad=0.05)
DT = 0.02
LEVEL_AT_3CM = (0.03, 0.0, 0.0)


def test_a_foot_running_below_and_tilted_from_its_plan_is_raised_and_counter_tilted():
    c = SwingFootCompensation(GAINS, DT)
    c.update(0, True, LEVEL_AT_3CM, LEVEL_AT_3CM)  # the first solve only stores the plan to compare against
    for _ in range(10):  # 2 mm low, toe 4 mrad up (pitch -0.004), outer edge 2 mrad down (roll -0.002)
        out = c.update(0, True, LEVEL_AT_3CM, (0.028, -0.002, -0.004))
    assert out == pytest.approx([10 * DT / 0.2 * 0.002, 10 * DT / 0.1 * 0.002, 10 * DT / 0.1 * 0.004])
    assert np.all(c.c[1] == 0.0)  # the other foot is untouched


def test_once_down_the_compensation_fades_exponentially():
    c = SwingFootCompensation(GAINS, DT)
    c.c[1] = (0.002, 0.001, -0.003)
    for _ in range(5):
        out = c.update(1, False, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert out == pytest.approx(np.array([0.002, 0.001, -0.003]) * math.exp(-5 * DT / 0.1))


def test_the_compensation_is_bounded_and_each_part_can_be_off():
    c = SwingFootCompensation(GAINS, DT)
    for _ in range(1000):
        c.update(0, True, (0.05, 0.0, 0.0), (0.0, 1.0, -1.0))
    assert c.c[0] == pytest.approx([0.01, -0.05, 0.05])
    height_only = SwingFootCompensation(SwingCompensationGains(0.2, 0.0, 0.1, 0.01, 0.05), DT)
    height_only.update(0, True, LEVEL_AT_3CM, LEVEL_AT_3CM)
    assert height_only.update(0, True, LEVEL_AT_3CM, (0.02, 0.1, 0.1)) == pytest.approx([0.001, 0, 0])
    assert not SwingFootCompensation(SwingCompensationGains(0.0, 0.0, 0.1, 0.01, 0.05), DT).active
