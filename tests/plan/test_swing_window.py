"""Swings that clear the terrain: the widest horizontal window the ground between allows, the
safe window when nothing is known, today's swing where nothing is in the way."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.swing import HEEL_LIFT_END, SwingTrajectory
from humanoid_walk.plan.swing_window import HEEL_LIFTS_RAD, clear_swing, worst_gap
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.world.terrain import Stairs, Terrain
from tests.plan.talos_like import FOOT as TL_FOOT

FOOT = FootGeometry(0.205, 0.122)  # Talos's sole
STAIRS = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=4),))
HEIGHT, CLEARANCE = 0.05, 0.02


def _swing(x0: float, z0: float, x1: float, z1: float) -> SwingTrajectory:
    return clear_swing(ContactPose(x0, 0.0, z_m=z0), ContactPose(x1, 0.0, z_m=z1), 0.0, 1.0, HEIGHT, CLEARANCE,
                       FOOT, STAIRS)


def test_a_step_up_far_from_the_riser_moves_at_once():
    """Toe 14 cm behind the riser, onto the first tread: the plain swing (0, 1) clears it."""
    tr = _swing(0.2, 0.0, 0.6, 0.15)
    assert tr.horizontal_window == (0.0, 1.0)
    assert worst_gap(tr, FOOT, STAIRS, CLEARANCE) is None


def test_a_step_up_against_the_riser_waits_only_as_long_as_it_must():
    """Toe 1 cm behind the riser: the plain swing would hit it, the chosen one clears it by 2 cm
    and starts moving earlier than the safe swing (which waits for the full height)."""
    start, end = ContactPose(0.337, 0.0), ContactPose(0.6, 0.0, z_m=0.15)
    plain = SwingTrajectory(start, end, 0.0, 1.0, HEIGHT, CLEARANCE, (0.0, 1.0))
    gap = worst_gap(plain, FOOT, STAIRS, CLEARANCE)
    assert gap is not None and gap[2] == "stairs[0].tread[0]"
    safe = SwingTrajectory(start, end, 0.0, 1.0, HEIGHT, CLEARANCE)
    tr = _swing(0.337, 0.0, 0.6, 0.15)
    assert worst_gap(tr, FOOT, STAIRS, CLEARANCE) is None
    assert 0.0 < tr.horizontal_window[0] < safe.horizontal_window[0]


def test_step_over_two_treads_clears_the_tread_between():
    tr = _swing(0.337, 0.0, 0.9, 0.30)  # from the floor over tread 0 onto tread 1
    assert worst_gap(tr, FOOT, STAIRS, CLEARANCE) is None
    # every sampled sole point over tread 0 keeps the clearance above it
    for k in range(1, 100):
        p = tr.pose(k / 100)
        toe, heel = p.x_m + FOOT.length_m / 2, p.x_m - FOOT.length_m / 2
        if heel < 0.75 and toe > 0.45:  # part of the sole over tread 0 (0.45-0.75 m, 0.15 m)
            assert p.z_m >= 0.15 + CLEARANCE - 1e-9


def test_no_terrain_gives_the_safe_swing_and_a_level_step_todays():
    start, end = ContactPose(0.0, 0.0), ContactPose(0.3, 0.0, z_m=0.15)
    safe = SwingTrajectory(start, end, 0.0, 1.0, HEIGHT, CLEARANCE)
    assert clear_swing(start, end, 0.0, 1.0, HEIGHT, CLEARANCE, FOOT, None).horizontal_window == \
        safe.horizontal_window
    level = clear_swing(ContactPose(0.0, 0.0), ContactPose(0.3, 0.0), 0.0, 1.0, HEIGHT, CLEARANCE, FOOT, Terrain())
    old = SwingTrajectory(ContactPose(0.0, 0.0), ContactPose(0.3, 0.0), 0.0, 1.0, HEIGHT)
    for k in range(11):
        assert level.pose(k / 10) == old.pose(k / 10)


def test_a_window_must_lie_in_the_swing():
    with pytest.raises(Exception, match="window"):
        SwingTrajectory(ContactPose(0.0, 0.0), ContactPose(0.3, 0.0), 0.0, 1.0, HEIGHT, CLEARANCE, (0.6, 0.4))


# ---- step-over: the window's two ends and the heel lift ----

STAIRS_6 = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
TOE = TL_FOOT.length_m / 2


def _climb(x0, z0, x1, z1, support_z=None):
    return clear_swing(ContactPose(x0, -0.085, 0.0, z_m=z0), ContactPose(x1, -0.085, 0.0, z_m=z1), 0.0, 1.0,
                       HEIGHT, CLEARANCE, TL_FOOT, STAIRS_6, support_z)


def _toe(pose):
    return pose.point(TOE, 0.0), pose.z_m - TOE * math.sin(pose.pitch_rad)


def test_a_level_swing_on_the_flat_part_is_the_plain_swing():
    sw = _climb(-0.4, 0.0, -0.1, 0.0)
    assert sw.horizontal_window == (0.0, 1.0) and sw.heel_lift_rad == 0.0
    assert sw.pose(0.5) == SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE).pose(0.5)


def test_onto_the_landing_the_window_starts_early_though_it_must_end_early():
    # from the last tread but one (z 0.60, centre 1.50) onto the landing (z 0.90), the heel landing
    # 1 cm past the last riser (1.95): the descent waits for the heel, the start need not
    sw = _climb(1.5, 0.60, 1.95 + 0.01 + TOE, 0.90, 0.75)  # step-over: the support on the last tread
    ua, ub = sw.horizontal_window
    safe = SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE).horizontal_window
    assert ub < 1.0 and ub >= safe[1]
    assert ua < 0.05 < safe[0]
    assert worst_gap(sw, TL_FOOT, STAIRS_6, CLEARANCE) is None
    # not a step-over climb (no support between): the two ends move together, the start waits
    together = _climb(1.5, 0.60, 1.95 + 0.01 + TOE, 0.90)
    (ta, tb), f = together.horizontal_window, together.horizontal_window[0] / safe[0]
    assert ta > 0.1 and tb == pytest.approx(1.0 - f * (1.0 - safe[1]))
    assert worst_gap(together, TL_FOOT, STAIRS_6, CLEARANCE) is None


def test_a_climbing_swing_lifts_the_heel_about_the_toe():
    sw = _climb(0.30, 0.0, 0.90, 0.30, 0.15)  # from the floor over the support's tread onto the next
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
    assert worst_gap(sw, TL_FOOT, STAIRS_6, CLEARANCE) is None


@pytest.mark.parametrize("start, end, support", [
    ((0.30, 0.0), (0.60, 0.15), 0.0),  # step-to: the leading foot from the support's tread
    ((0.34, 0.0), (0.60, 0.15), 0.15),  # step-to: the trailing foot joins the support
    ((0.30, 0.0), (0.90, 0.30), None),  # no support given
    ((0.30, 0.0), (0.90, 0.30), 0.26),  # the support nearer the end than the swing height
])
def test_only_a_step_over_lifts_the_heel(start, end, support):
    sw = _climb(*start, *end, support)
    assert sw.heel_lift_rad == 0.0
    assert all(sw.pose(u).pitch_rad == 0.0 for u in np.linspace(0.0, 1.0, 11))


def test_a_step_over_descent_lifts_the_heel_and_moves_both_window_ends_together():
    sw = _climb(1.20, 0.45, 0.60, 0.15, 0.30)  # backward down: over the support's tread
    assert sw.heel_lift_rad > 0.0
    safe = SwingTrajectory(sw.start, sw.end, 0.0, 1.0, HEIGHT, CLEARANCE).horizontal_window
    (_, ub), f = sw.horizontal_window, sw.horizontal_window[0] / safe[0]
    assert ub == pytest.approx(1.0 - f * (1.0 - safe[1]))
    assert worst_gap(sw, TL_FOOT, STAIRS_6, CLEARANCE) is None
