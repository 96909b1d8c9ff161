"""Pushes on the trunk during a walk: each applied at its tick as a world-frame force held for its
duration (`Simulation.apply_external_force`), with an event for the recording.
"""

from __future__ import annotations

from humanoid_walk.config import PushConfig
from humanoid_walk.sim.simulation import Simulation

PUSH_DIRECTIONS = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}
"""Unit vectors (x, y) in the world frame of the named push directions."""


class PushSchedule:
    """The pushes of one run, by control tick."""

    def __init__(self, pushes: list[PushConfig], body: str, dt_s: float):
        self.body = body
        self.dt_s = float(dt_s)
        self._by_tick = {int(round(p.time_s / dt_s)): p for p in pushes}

    def apply_due(self, k: int, sim: Simulation, events: list[tuple[float, str, str]]) -> None:
        """Start the push of tick k, if there is one (before that tick's physics)."""
        push = self._by_tick.get(k)
        if push is None:
            return
        dx, dy = PUSH_DIRECTIONS[push.direction]
        t = k * self.dt_s
        sim.apply_external_force(self.body, (push.force_n * dx, push.force_n * dy, 0.0), t + push.duration_s)
        events.append((t, "push", f"{push.force_n:g} N {push.direction} for {push.duration_s:g} s"))
