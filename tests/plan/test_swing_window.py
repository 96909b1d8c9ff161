"""Swings that clear the terrain: the horizontal window (its start and end apart on a step-over
climb), and the heel lift of a step-over climb about the toe."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.swing import HEEL_LIFT_END, SwingTrajectory
from humanoid_walk.plan.swing_window import HEEL_LIFTS_RAD, clear_swing, worst_gap
from tests.plan.fake_terrain import FakeTerrain, Stairs
from tests.plan.talos_like import FOOT

STAIRS = FakeTerrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
HEIGHT, CLEARANCE = 0.05, 0.02
TOE = FOOT.length_m / 2


def _swing(x0, z0, x1, z1, support_z=None):
    return clear_swing(ContactPose(x0, -0.085, 0.0, z_m=z0), ContactPose(x1, -0.085, 0.0, z_m=z1), 0.0, 1.0,
                       HEIGHT, CLEARANCE, FOOT, STAIRS, support_z)


def _toe(pose):
    return pose.point(TOE, 0.0), pose.z_m - TOE * math.sin(pose.pitch_rad)


def test_a_level_swing_on_the_flat_part_is_the_plain_swing():
    sw = _swing(-0.4, 0.0, -0.1, 0.0)
    assert sw.horizontal_window == (0.0, 1.0) and sw.heel_lift_rad == 0.0
    assert sw.pose(0.5) == SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE).pose(0.5)


def test_onto_the_landing_the_window_starts_early_though_it_must_end_early():
    # from the last tread but one (z 0.60, centre 1.50) onto the landing (z 0.90), the heel landing
    # 1 cm past the last riser (1.95): the descent waits for the heel, the start need not
    sw = _swing(1.5, 0.60, 1.95 + 0.01 + TOE, 0.90, 0.75)  # step-over: the support on the last tread
    ua, ub = sw.horizontal_window
    safe = SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE).horizontal_window
    assert ub < 1.0 and ub >= safe[1]
    assert ua < 0.05 < safe[0]
    assert worst_gap(sw, FOOT, STAIRS, CLEARANCE) is None
    # not a step-over climb (no support between): the two ends move together, the start waits
    together = _swing(1.5, 0.60, 1.95 + 0.01 + TOE, 0.90)
    (ta, tb), f = together.horizontal_window, together.horizontal_window[0] / safe[0]
    assert ta > 0.1 and tb == pytest.approx(1.0 - f * (1.0 - safe[1]))
    assert worst_gap(together, FOOT, STAIRS, CLEARANCE) is None


def test_a_climbing_swing_lifts_the_heel_about_the_toe():
    sw = _swing(0.30, 0.0, 0.90, 0.30, 0.15)  # from the floor over the support's tread onto the next
    assert sw.heel_lift_rad == max(HEEL_LIFTS_RAD)
    plain = SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE, sw.horizontal_window)
    pitches = []
    for u in np.linspace(0.0, 1.0, 41):
        lifted, level = sw.pose(u), plain.pose(u)
        (tx, ty), tz = _toe(lifted)
        (lx, ly), lz = _toe(level)
        assert (tx, ty, tz) == pytest.approx((lx, ly, lz), abs=1e-9)  # the toe keeps the plain path
        assert lifted.z_m >= level.z_m - 1e-12  # the rest of the sole is raised
        if u >= HEEL_LIFT_END or u == 0.0:
            assert lifted == level
        pitches.append(lifted.pitch_rad)
    assert max(pitches) == pytest.approx(sw.heel_lift_rad, rel=1e-2)  # at HEEL_LIFT_END / 2
    assert worst_gap(sw, FOOT, STAIRS, CLEARANCE) is None


@pytest.mark.parametrize("start, end, support", [
    ((0.30, 0.0), (0.60, 0.15), 0.0),  # step-to: the leading foot from the support's tread
    ((0.34, 0.0), (0.60, 0.15), 0.15),  # step-to: the trailing foot joins the support
    ((0.30, 0.0), (0.90, 0.30), None),  # no support given
    ((0.30, 0.0), (0.90, 0.30), 0.26),  # the support nearer the end than the swing height
])
def test_only_a_step_over_lifts_the_heel(start, end, support):
    sw = _swing(*start, *end, support)
    assert sw.heel_lift_rad == 0.0
    assert all(sw.pose(u).pitch_rad == 0.0 for u in np.linspace(0.0, 1.0, 11))


def test_a_step_over_descent_lifts_the_heel_and_moves_both_window_ends_together():
    sw = _swing(1.20, 0.45, 0.60, 0.15, 0.30)  # backward down: over the support's tread
    assert sw.heel_lift_rad > 0.0
    safe = SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE).horizontal_window
    (_, ub), f = sw.horizontal_window, sw.horizontal_window[0] / safe[0]
    assert ub == pytest.approx(1.0 - f * (1.0 - safe[1]))
    assert worst_gap(sw, FOOT, STAIRS, CLEARANCE) is None
