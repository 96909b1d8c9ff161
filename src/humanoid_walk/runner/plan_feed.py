"""The plan's side of the walking loop: per-tick planned values and pattern samples, and replans.

`PlanFeed.feed(k)` makes sure every tick up to k has its desired ZMP, planned support, phase
segment and its reference (`control.reference_stream`); a replan whose time has come is applied
first: the new plan goes to the reference stream (the pattern generator and the dynamics
filter), which restarts from that tick (the paper's sudden change of footsteps, Fig. 10).
The plan's samples do not depend on the robot, so they are filled a plan at a time.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk.control.reference_stream import ReferenceStream
from humanoid_walk.events import EventLog
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.retarget import Swing
from humanoid_walk.plan.timeline import SINGLE, Phase, PlanTimeline
from humanoid_walk.robot.description import FootGeometry

Replan = tuple[float, Sequence[Footstep]]
"""(time s, the new steps after it)."""


class PlanFeed:
    """Planned values per tick for `n_ticks` ticks, the plan in force (`cur`) and its replans."""

    def __init__(self, cur: PlanState, replans: Sequence[Replan], reference: ReferenceStream, n_ticks: int,
                 foot: FootGeometry, step_height_m: float, dt_s: float, events: EventLog) -> None:
        self.cur = cur
        self.replans = list(replans)
        self.reference = reference
        self.n_ticks = int(n_ticks)
        self.foot = foot
        self.step_height_m = float(step_height_m)
        self.dt_s = float(dt_s)
        self.events = events
        n = self.n_ticks
        self.zmp_desired_xy = np.full((n, 2), np.nan)
        """(n, 2) desired ZMP from the footsteps, metres."""
        self.support_planned = np.full(n, "", dtype="<U6")
        self.single_planned = np.zeros(n, bool)
        """(n,) the tick is in the single support of a planned step."""
        self.zmp_plane_z_m = np.zeros(n)
        """(n,) height of the ZMP plane of the plan in force (`plan.surface_heights`), metres."""
        self.com_base_z_m = np.zeros(n)
        """(n,) height the CoM target stands z_c above, metres."""
        self.segment = np.zeros(n, np.int32)
        """(n,) the phase segment of each tick, in the timeline `timelines[timeline_of[k]]`."""
        self.timeline_of = np.zeros(n, np.int32)
        self.timelines: list[PlanTimeline] = []
        self.replanned_steps: set[int] = set()
        self.unadapted: PlanState | None = None
        """The plan in force before the first footstep adaptation (None: no adaptation)."""
        self.k_fed = 0
        """Ticks before this one have their planned values."""

    def feed(self, k_end: int) -> None:
        """Planned values (and the replans due by then) for every tick up to k_end at least."""
        while self.k_fed <= k_end:
            t = self.k_fed * self.dt_s
            while self.replans and t >= self.replans[0][0] - 1e-9:
                self._replan(*self.replans.pop(0), t)
            k1 = min(self.n_ticks, k_end + 1)  # up to k_end, or to the next replan on this plan
            if self.replans:
                k1 = min(k1, max(self.k_fed + 1, int(math.ceil((self.replans[0][0] - 1e-9) / self.dt_s))))
            self._fill(self.k_fed, k1)
            self.k_fed = k1

    def phase_at(self, k: int) -> Phase:
        """The planned phase of tick k (held at the plan's end)."""
        return self.cur.timeline.sample(min(k, self.cur.n - 1))

    def _replan(self, t_re: float, new_steps: Sequence[Footstep], t: float) -> None:
        cur = self.cur
        new_plan = replace_steps_after(cur.plan, t_re, list(new_steps), self.dt_s)
        first_new = kept_steps(cur.plan.steps, new_plan.steps)
        self.cur = self._plan_state(new_plan)
        self.replanned_steps.update(range(first_new, len(new_plan.steps)))
        self.reference.replan(self.cur, t)
        self.reference.recompute(self.cur, self.k_fed)
        self.events.add(t, "replan", f"steps {first_new}.. replaced ({len(new_plan.steps) - first_new} new)")

    def adapt(self, plan: FootstepPlan, swings: Mapping[int, Swing], first_new: int, why: str) -> None:
        """The footstep adaptation's new plan (steps from `first_new` on replaced, `swings` re-aimed
        in flight), in force from the next tick to fill: as a replan, the pattern generator and
        the dynamics filter restart from that tick on the new desired ZMP. A generator that cannot
        replan there raises UserError and the plan stays as it was."""
        t = self.k_fed * self.dt_s
        new = self._plan_state(plan, swings)
        self.reference.replan(new, t)  # may refuse (UserError): nothing changed then
        if self.unadapted is None:
            self.unadapted = self.cur
            self.reference.keep_unadapted()
        self.cur = new
        self.replanned_steps.update(range(first_new, len(plan.steps)))
        self.reference.recompute(self.cur, self.k_fed)
        self.events.add(t, "adapt", why)

    def _plan_state(self, plan: FootstepPlan, swings: Mapping[int, Swing] | None = None) -> PlanState:
        """A new plan in force, with the swing height, clearance and terrain of the one it replaces."""
        cur = self.cur
        return PlanState(plan, self.foot, self.dt_s, self.step_height_m, swings, cur.clearance_m, cur.terrain)

    def _fill(self, k0: int, k1: int) -> None:
        cur = self.cur
        tl = cur.timeline
        idx = np.minimum(np.arange(k0, k1), cur.n - 1)
        self.zmp_desired_xy[k0:k1] = cur.zmp.zmp_xy_m[idx]
        self.support_planned[k0:k1] = tl.support_planned[idx]
        step = tl.step_index[idx]
        self.single_planned[k0:k1] = (tl.phase_code[idx] == SINGLE) & (step >= 0) & (step < len(cur.plan.steps))
        self.segment[k0:k1] = tl.segment[idx]
        self.zmp_plane_z_m[k0:k1] = cur.heights.zmp_plane_z_m[idx]
        self.com_base_z_m[k0:k1] = cur.heights.com_base_z_m[idx]
        if not self.timelines or self.timelines[-1] is not tl:
            self.timelines.append(tl)
        self.timeline_of[k0:k1] = len(self.timelines) - 1
        self.reference.fill(cur, k0, k1)


def kept_steps(old: Sequence[Footstep], new: Sequence[Footstep]) -> int:
    """How many steps at the start of the new plan are the old plan's (the rest are replanned);
    a new step that happens to equal a later old one is still a new step."""
    n = 0
    for a, b in zip(old, new):
        if a != b:
            break
        n += 1
    return n
