"""The plan's ZMP plane and CoM base: zeros on the floor, the support sole's height in single
support, continuous and smooth over a stair climb."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.surface_heights import surface_heights
from humanoid_walk.plan.timeline import SINGLE, PlanTimeline

DT = 0.005


def _climb(rise: float = 0.15) -> FootstepPlan:
    """Step-over up two treads, then the right foot joins the left (step-to) on the second."""
    steps = [Footstep("left", ContactPose(0.3, 0.1, z_m=rise), 0.7, 0.1),
             Footstep("right", ContactPose(0.6, -0.1, z_m=2 * rise), 0.7, 0.1),
             Footstep("left", ContactPose(0.6, 0.1, z_m=2 * rise), 0.7, 0.1)]
    return FootstepPlan(ContactPose(0.0, 0.1), ContactPose(0.0, -0.1), steps)


def test_flat_plan_gives_exact_zeros():
    steps = [Footstep("left", ContactPose(0.2, 0.1), 0.7, 0.1), Footstep("right", ContactPose(0.4, -0.1), 0.7, 0.1)]
    h = surface_heights(PlanTimeline(FootstepPlan(ContactPose(0, 0.1), ContactPose(0, -0.1), steps), DT))
    assert h.flat
    assert not h.zmp_plane_z_m.any() and not h.com_base_z_m.any()


def test_zmp_plane_is_the_support_sole_in_single_support():
    plan = _climb()
    tl = PlanTimeline(plan, DT)
    h = surface_heights(tl)
    for i in range(len(plan.steps)):
        single = (tl.phase_code == SINGLE) & (tl.step_index == i)
        assert np.all(h.zmp_plane_z_m[single] == plan.support_pose(i).z_m)
    assert h.zmp_plane_z_m[0] == 0.0
    assert h.zmp_plane_z_m[-1] == pytest.approx(0.30)  # the final feet's mean


def test_heights_are_continuous_and_the_com_base_smooth():
    plan = _climb()
    tl = PlanTimeline(plan, DT)
    h = surface_heights(tl)
    # the plane moves 0.15 m over a 0.1 s double support: 7.5 mm per 5 ms tick at most
    assert np.abs(np.diff(h.zmp_plane_z_m)).max() == pytest.approx(0.15 * DT / 0.1, rel=1e-6)
    # the base follows the lower foot over each 0.8 s step, min-jerk: peak speed 1.875 x the change
    # (0.15 m: each step raises the lower foot by one tread)
    speed = np.abs(np.diff(h.com_base_z_m)) / DT
    assert speed.max() == pytest.approx(1.875 * 0.15 / 0.8, rel=0.01)
    assert h.com_base_z_m[0] == 0.0 and h.com_base_z_m[-1] == pytest.approx(0.30)


def test_com_base_is_the_lower_foot_between_steps():
    plan = _climb()
    tl = PlanTimeline(plan, DT)
    h = surface_heights(tl)
    for i in range(len(plan.steps) + 1):
        left, right = plan.feet_before(i)
        k = tl.index(plan.segment_edges_s()[2 * i + 1])  # the start of step i's double support (or the end)
        assert h.com_base_z_m[k] == pytest.approx(min(left.z_m, right.z_m), abs=1e-9)
