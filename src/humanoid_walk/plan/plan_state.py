"""The plan in force and everything derived from it (timeline, desired ZMP, swing trajectories),
rebuilt on a replan.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.surface_heights import surface_heights
from humanoid_walk.plan.swing import DEFAULT_CLEARANCE_M, swing_for_step
from humanoid_walk.plan.timeline import PlanTimeline

if TYPE_CHECKING:
    from humanoid_walk.plan.footsteps import FootstepPlan
    from humanoid_walk.plan.retarget import Swing
    from humanoid_walk.robot.description import FootGeometry


class PlanState:
    """The current plan and everything derived from it (rebuilt on a replan)."""

    def __init__(self, plan: FootstepPlan, foot: FootGeometry, dt_s: float, step_height_m: float,
                 swings: Mapping[int, Swing] | None = None, clearance_m: float = DEFAULT_CLEARANCE_M) -> None:
        """`swings` replaces the planned swing of some steps (a swing re-aimed in flight);
        `clearance_m`: the swings' clearance between two heights (`WalkParams.swing_clearance_m`)."""
        self.plan = plan
        self.timeline = PlanTimeline(plan, dt_s)
        self.zmp = plan_to_zmp(plan, foot, dt_s)
        given = swings or {}
        self.swings: list[Swing] = [given[i] if i in given else swing_for_step(self.timeline, i, step_height_m,
                                                                                 clearance_m)
                                    for i in range(len(plan.steps))]
        self.n = len(self.zmp.t_s)
        self.heights = surface_heights(self.timeline)
        """The ZMP plane and the CoM base per sample (zeros on a flat floor)."""
