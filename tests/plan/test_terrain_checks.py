"""Plan checks on terrain: the whole sole supported, the rise within step_height_max_m, the
swing clear of every edge, each error with its numbers."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.plan_file import plan_from_dict
from humanoid_walk.plan.surface import plan_on_surface
from humanoid_walk.plan.terrain_checks import check_support, gaps_m
from humanoid_walk.robot.description import load_robot
from humanoid_walk.world.terrain import Box, Slope, Stairs, Terrain

TALOS = load_robot("talos")
WALK, FOOT = TALOS.walk, TALOS.foot
STAIRS = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=6),))


def _plan(data, terrain):
    return plan_from_dict(data, WALK, FOOT, terrain=terrain)


@pytest.mark.parametrize("data, terrain, message", [
    ({"left_start": {"x_m": 0.33, "y_m": 0.085}, "right_start": {"x_m": 0.33, "y_m": -0.085},
      "steps": [{"side": "left", "x_m": 0.6, "y_m": 0.085}, {"side": "right", "x_m": 0.75, "y_m": -0.085}]}, STAIRS,
     r"^plan: step 2: the right sole spans stairs\[0\].tread\[0\] and stairs\[0\].tread\[1\] \(a point of it "
     r"0.15 m above stairs\[0\].tread\[0\]\)$"),
    ({"left_start": {"x_m": 0.4, "y_m": 0.085}, "right_start": {"x_m": 0.4, "y_m": -0.085}, "steps": []}, STAIRS,
     r"^plan: left_start: the left sole spans floor and stairs\[0\].tread\[0\] \(a point of it 0.15 m below "
     r"stairs\[0\].tread\[0\]\)$"),
    ({"steps": [{"side": "left", "x_m": 0.25, "y_m": 0.085}]},
     Terrain(slopes=(Slope(start_x_m=0.3, length_m=2.0, angle_deg=10.0),)),
     r"^plan: step 1: the left sole spans floor and slope\[0\]"),
])
def test_a_sole_not_resting_whole_on_one_plane_is_an_error_naming_the_patches(data, terrain, message):
    with pytest.raises(UserError, match=message):
        _plan(data, terrain)


def test_adjacent_patches_in_one_plane_support_a_sole_together():
    two = Terrain(boxes=(Box((0.2, 0.0), (0.2, 0.4), 0.05), Box((0.4, 0.0), (0.2, 0.4), 0.05)))
    pose = plan_on_surface(FootstepPlan(ContactPose(0.3, 0.085), ContactPose(0.0, -0.085), []), FOOT, two).left_start
    assert pose.z_m == 0.05 and two.sole_patches(pose, FOOT) == {"box[0]", "box[1]"}
    check_support("left_start", "left", pose, FOOT, two)  # no error
    assert max(abs(g) for g, _ in gaps_m(pose, FOOT, two)) == 0.0


def test_a_rise_or_drop_beyond_step_height_max_is_an_error():
    tall = Terrain(stairs=(Stairs(0.45, 0.25, 0.30, 2, landing_m=0.7), Stairs(1.45, -0.25, 0.30, 2)))
    with pytest.raises(UserError, match=r"^plan: step 2: the right sole lands 0.25 m above the support sole, "
                                        r"beyond step_height_max_m 0.203$"):
        _plan({"left_start": {"x_m": 0.1, "y_m": 0.085}, "right_start": {"x_m": 0.1, "y_m": -0.085},
               "steps": [{"side": "left", "x_m": 0.3375, "y_m": 0.085},
                         {"side": "right", "x_m": 0.6, "y_m": -0.085}]}, tall)
    with pytest.raises(UserError, match=r"^plan: step 1: the left sole lands 0.25 m below the support sole"):
        _plan({"left_start": {"x_m": 1.3, "y_m": 0.085}, "right_start": {"x_m": 1.3, "y_m": -0.085},
               "steps": [{"side": "left", "x_m": 1.6, "y_m": 0.085}]}, tall)
    # 0.15 m risers are within Talos's 0.203 m
    _plan({"left_start": {"x_m": 0.1, "y_m": 0.085}, "right_start": {"x_m": 0.1, "y_m": -0.085},
           "steps": [{"side": "left", "x_m": 0.3375, "y_m": 0.085}, {"side": "right", "x_m": 0.6, "y_m": -0.085}]},
          STAIRS)


@pytest.mark.parametrize("top_m, message", [
    (0.04, r"^plan: step 1: the left swing passes 0.543 cm above box\[0\] at 38% of the swing, under "
           r"swing_clearance_m 0.02$"),
    (0.035, r"^plan: step 1: the left swing passes 1.38 cm above box\[0\] at 57% of the swing"),
])
def test_a_swing_too_close_to_an_edge_it_passes_is_an_error(top_m, message):
    obstacle = Terrain(boxes=(Box(center_xy_m=(0.15, 0.085), size_xy_m=(0.06, 0.3), top_z_m=top_m),))
    start = {"x_m": -0.2, "y_m": 0.085} if top_m < 0.04 else {"x_m": 0.0, "y_m": 0.085}
    with pytest.raises(UserError, match=message):
        _plan({"left_start": start, "steps": [{"side": "left", "x_m": 0.3, "y_m": 0.085}]}, obstacle)
    # from stone to stone over the floor between them: no edge above the stones
    stones = Terrain(boxes=(Box((-0.2, 0.085), (0.22, 0.14), 0.05), Box((0.3, 0.085), (0.22, 0.14), 0.05),
                                Box((0.0, -0.085), (0.22, 0.14), 0.05)))
    plan = _plan({"left_start": {"x_m": -0.2, "y_m": 0.085}, "steps": [{"side": "left", "x_m": 0.3, "y_m": 0.085}]},
                 stones)
    assert plan.steps[0].pose.z_m == 0.05 and plan.left_start.z_m == 0.05


def test_the_checks_run_only_on_a_terrain():
    # a step onto the stairs' riser passes on the flat: nothing to stand on or clear there
    plan = FootstepPlan(ContactPose(0.0, 0.085), ContactPose(0.0, -0.085),
                        [Footstep("left", ContactPose(0.45, 0.085), 0.7, 0.1)])
    with pytest.raises(UserError, match="step length 0.45 m"):
        check_plan(plan, WALK, FOOT)
    short = FootstepPlan(ContactPose(0.0, 0.085), ContactPose(0.2, -0.085),
                         [Footstep("left", ContactPose(0.45, 0.085), 0.7, 0.1)])
    check_plan(short, WALK, FOOT)
    check_plan(short, WALK, FOOT, Terrain())
    with pytest.raises(UserError, match=r"step 1: the left sole spans"):
        check_plan(plan_on_surface(short, FOOT, STAIRS), WALK, FOOT, STAIRS)
