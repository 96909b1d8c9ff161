"""The weight split between the soles (`force_distribution.left_share`), which the torque
feedforward uses to share the ground wrench."""

from __future__ import annotations

import pytest

from humanoid_walk.control.force_distribution import left_share
from humanoid_walk.frames import ContactPose
from humanoid_walk.robot.description import FootGeometry

# the sole frames (the sole centres too: no sole offset), the left foot a step behind the right one
LEFT = ContactPose(0.1, 0.1)
RIGHT = ContactPose(0.3, -0.1)
CENTRED = FootGeometry(length_m=0.2, width_m=0.1)


@pytest.mark.parametrize("support, share", [("left", 1.0), ("right", 0.0)])
def test_single_support_puts_all_the_weight_on_the_support_foot(support, share):
    for zmp in ((0.1, 0.1), (0.3, -0.1), (5.0, -5.0)):
        assert left_share(support, LEFT, RIGHT, zmp, (CENTRED, CENTRED)) == share


@pytest.mark.parametrize("zmp, share", [
    ((0.1, 0.1), 1.0),            # on the left sole
    ((0.3, -0.1), 0.0),           # on the right sole
    ((0.2, 0.0), 0.5),            # midway
    ((0.15, 0.05), 0.75),         # a quarter of the way to the right foot
    ((0.25, 0.05), 0.5),          # beside the midpoint: only the projection on the segment counts
    ((0.0, 0.2), 1.0),            # beyond the left foot: clamped
    ((0.5, -0.3), 0.0),           # beyond the right foot
])
def test_double_support_shares_by_where_the_zmp_projects_between_the_soles(zmp, share):
    assert left_share("double", LEFT, RIGHT, zmp, (CENTRED, CENTRED)) == pytest.approx(share, abs=1e-12)


def test_coincident_feet_give_a_finite_share():
    assert left_share("double", LEFT, LEFT, (0.2, 0.0), (CENTRED, CENTRED)) == 1.0


def test_the_split_runs_between_the_sole_centres_not_the_sole_origins():
    """A sole whose rectangle sits 4 cm ahead of its frame origin (G1's, iCub's): the desired ZMP
    moves between the centres, so the ZMP on a centre puts all the weight on that foot, and the
    midpoint of the centres splits it evenly, wherever the origins are."""
    ahead = FootGeometry(length_m=0.2, width_m=0.1, offset_x_m=0.04)
    left, right = ContactPose(0.0, 0.1), ContactPose(0.2, -0.1, 0.5)  # the right foot turned 0.5 rad
    feet = (ahead, ahead.on("right"))
    (lx, ly), (rx, ry) = left.sole_centre(ahead), right.sole_centre(ahead)
    assert left_share("double", left, right, (lx, ly), feet) == pytest.approx(1.0)
    assert left_share("double", left, right, (rx, ry), feet) == pytest.approx(0.0)
    assert left_share("double", left, right, ((lx + rx) / 2, (ly + ry) / 2), feet) == pytest.approx(0.5)
    # by the origins, the left centre would have put a tenth of the weight on the right foot
    assert left_share("double", left, right, (lx, ly), (CENTRED, CENTRED)) == pytest.approx(0.9)
