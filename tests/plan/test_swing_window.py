"""Swings that clear the terrain: the widest horizontal window the ground between allows, the
safe window when nothing is known, today's swing where nothing is in the way."""

from __future__ import annotations

import pytest

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.swing import SwingTrajectory
from humanoid_walk.plan.swing_window import clear_swing, worst_gap
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.world.terrain import Stairs, Terrain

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
