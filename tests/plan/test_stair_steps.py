"""The straight generator on stairs: where the approach to the first tread puts the feet."""

from __future__ import annotations

import pytest

from humanoid_walk.plan.stair_steps import SOLE_MARGIN_M, straight_on
from tests.plan.fake_terrain import FakeTerrain, Stairs
from tests.plan.talos_like import FOOT, WALK

STAIRS = FakeTerrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))
"""Six risers of 0.15 m on 0.30 m treads from x 0.45: the first tread's centre is at x 0.60."""


def _xs(plan):
    return [round(st.pose.x_m, 4) for st in plan.steps]


def test_step_over_approach_leaves_the_trailing_foot_room_behind_the_first_riser():
    plan = straight_on(10, 0.2, WALK, FOOT, STAIRS)
    xs = _xs(plan)
    # left 0.2, then the right stops step_length_max_m (0.3) short of the first tread's centre
    # rather than at the last place before the riser (0.45 - 0.01 - 0.1025 = 0.3375)
    assert xs[:4] == [0.2, 0.3, 0.6, 0.9]
    assert 0.45 - (xs[1] + FOOT.length_m / 2) == pytest.approx(0.0475)
    assert [st.pose.z_m for st in plan.steps[:4]] == pytest.approx([0.0, 0.0, 0.15, 0.30])
    assert xs[2] - xs[1] == pytest.approx(WALK.step_length_max_m)


def test_step_to_approach_keeps_the_last_place_before_the_riser():
    plan = straight_on(13, 0.2, WALK, FOOT, STAIRS, gait="step-to")
    xs = _xs(plan)
    assert xs[:4] == [0.2, pytest.approx(0.45 - SOLE_MARGIN_M - FOOT.length_m / 2), 0.6, 0.6]


def test_an_approach_already_within_reach_steps_onto_the_tread():
    near = FakeTerrain(stairs=(Stairs(start_x_m=0.30, rise_m=0.15, tread_m=0.30, count=3),))
    xs = _xs(straight_on(6, 0.2, WALK, FOOT, near))
    # tread centre 0.45: 0.45 from the start, beyond reach; then 0.15 short of it, then onto it
    assert xs[:3] == [0.15, 0.45, 0.75]


def test_down_a_staircase_the_approach_keeps_the_last_place_before_the_edge():
    from tests.plan.fake_terrain import Box

    down = FakeTerrain(boxes=(Box(center_xy_m=(-0.55, 0.0), size_xy_m=(2.0, 2.0), top_z_m=0.9),),
                       stairs=(Stairs(start_x_m=0.45, rise_m=-0.15, tread_m=0.30, count=6),))
    xs = _xs(straight_on(10, 0.2, WALK, FOOT, down))
    assert xs[:3] == [0.2, pytest.approx(0.45 - SOLE_MARGIN_M - FOOT.length_m / 2), 0.6]
