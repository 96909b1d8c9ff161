"""Step events of a walk: lift-off and touch-down from the planned phases of the simulated ticks,
the count of completed steps, and each landed foot's planned position, measured once that foot
is the support foot again (or at the run's end) for the foot-placement error.
"""

from __future__ import annotations

import numpy as np

from humanoid_walk.events import EventLog
from humanoid_walk.runner.plan_feed import PlanFeed


class StepEvents:
    """Phase changes of the simulated ticks, booked period by period."""

    def __init__(self, events: EventLog, dt_s: float):
        self.events = events
        self.dt_s = float(dt_s)
        self.steps_completed = 0
        self.placements: list[tuple[int, int, np.ndarray]] = []
        """(tick, side index, planned xyz) of each landed foot, measured at that tick."""
        self.landed: dict[int, tuple[str, np.ndarray]] = {}
        """step -> (side, planned xyz) of feet landed but not yet measured."""
        self._last_phase: tuple[int, str] | None = None

    def book(self, k_from: int, k_to: int, feed: PlanFeed) -> None:
        """Events of the simulated ticks k_from..k_to, looked at only where the phase changes."""
        tl_of, seg = feed.timeline_of, feed.segment
        if tl_of[k_from] != tl_of[k_to] or seg[k_from] != seg[k_to] or k_from == 0 \
                or seg[k_from] != seg[k_from - 1] or tl_of[k_from] != tl_of[k_from - 1]:
            for k in range(k_from, k_to + 1):
                self._tick(k, feed)

    def placement_errors(self, sole_xy_m: np.ndarray, fell: bool) -> list[float]:
        """Distances (m) of each landed sole (sole_xy_m (n, 2, 2) per tick and side) to its plan;
        feet not yet measured are measured at the last tick unless the robot fell."""
        n = len(sole_xy_m)
        err = [float(np.hypot(*(sole_xy_m[k, j] - p[:2]))) for k, j, p in self.placements if k < n]
        if n and not fell:
            for side, p in self.landed.values():
                err.append(float(np.hypot(*(sole_xy_m[-1, 0 if side == "left" else 1] - p[:2]))))
        return err

    def height_errors(self, sole_z_m: np.ndarray, fell: bool) -> list[float]:
        """|measured - planned| sole height (m) of each landed foot (sole_z_m (n, 2) per tick and
        side), measured as `placement_errors` measures the horizontal distance."""
        n = len(sole_z_m)
        err = [abs(float(sole_z_m[k, j] - p[2])) for k, j, p in self.placements if k < n]
        if n and not fell:
            err += [abs(float(sole_z_m[-1, 0 if side == "left" else 1] - p[2])) for side, p in self.landed.values()]
        return err

    def _tick(self, k: int, feed: PlanFeed) -> None:
        tl = feed.timelines[feed.timeline_of[k]]
        ph = tl.phases[feed.segment[k]]
        key = (ph.step_index, ph.kind)
        if key == self._last_phase:
            return
        t = k * self.dt_s
        steps = tl.plan.steps
        if ph.kind == "single" and ph.swing_side is not None:
            self.events.add(t, "liftoff", f"step {ph.step_index + 1}: {ph.swing_side} foot lifts off")
        last = self._last_phase
        if last is not None and last[1] == "single" and 0 <= last[0] < len(steps):
            st = steps[last[0]]
            self.events.add(t, "touchdown", f"step {last[0] + 1}: {st.side} foot touches down")
            self.steps_completed += 1
            self.landed[last[0]] = (st.side, np.array([st.pose.x_m, st.pose.y_m, st.pose.z_m]))
        self._last_phase = key
        if ph.kind == "single":
            for i in [i for i, (side, _) in self.landed.items() if ph.support_side == side]:
                side, xy = self.landed.pop(i)
                self.placements.append((k, 0 if side == "left" else 1, xy))
