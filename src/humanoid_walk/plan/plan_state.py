"""The plan in force and everything derived from it (timeline, desired ZMP, swing trajectories),
rebuilt on a replan.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.surface_heights import surface_heights
from humanoid_walk.plan.swing import DEFAULT_CLEARANCE_M, swing_for_step
from humanoid_walk.plan.swing_window import clear_swing
from humanoid_walk.plan.timeline import PlanTimeline

if TYPE_CHECKING:
    from humanoid_walk.plan.footsteps import FootstepPlan
    from humanoid_walk.plan.retarget import Swing
    from humanoid_walk.plan.surface import Surface
    from humanoid_walk.robot.description import FootGeometry


class PlanState:
    """The current plan and everything derived from it (rebuilt on a replan)."""

    def __init__(self, plan: FootstepPlan, foot: FootGeometry, dt_s: float, step_height_m: float,
                 swings: Mapping[int, Swing] | None = None, clearance_m: float = DEFAULT_CLEARANCE_M,
                 terrain: Surface | None = None) -> None:
        """`swings` replaces the planned swing of some steps (a swing re-aimed in flight);
        `clearance_m`: the swings' clearance between two heights (`WalkParams.swing_clearance_m`);
        `terrain`: the ground the swings clear (`swing_window.clear_swing`; None: the safe swings)."""
        self.plan = plan
        self.timeline = PlanTimeline(plan, dt_s)
        self.zmp = plan_to_zmp(plan, foot, dt_s)
        given = swings or {}
        self.terrain = terrain
        self.clearance_m = float(clearance_m)
        self.swings: list[Swing] = [given[i] if i in given else self._swing(i, foot, step_height_m, clearance_m)
                                    for i in range(len(plan.steps))]
        self.n = len(self.zmp.t_s)
        self.heights = surface_heights(self.timeline)
        """The ZMP plane and the CoM base per sample (zeros on a flat floor)."""

    def _swing(self, i: int, foot: FootGeometry, height_m: float, clearance_m: float) -> Swing:
        """Step i's swing over its single support (`swing_for_step`), clear of the terrain."""
        if self.terrain is None:
            return swing_for_step(self.timeline, i, height_m, clearance_m)
        step = self.plan.steps[i]
        left, right = self.plan.feet_before(i)
        start, support = (left, right) if step.side == "left" else (right, left)
        tl = self.timeline
        return clear_swing(start, step.pose, float(tl.single_start_s[i]), float(tl.single_end_s[i]), height_m,
                           clearance_m, foot.on(step.side), self.terrain, support.z_m)
