"""Pushes on the trunk during a walk: each applied at its tick as a world-frame force held for its
duration (`Simulation.apply_external_force`, which adds up the forces that overlap), with an event
for the recording.
"""

from __future__ import annotations

from humanoid_walk.config import PushConfig
from humanoid_walk.events import EventLog
from humanoid_walk.sim.simulation import Simulation


class PushSchedule:
    """The pushes of one run, by control tick (any number; several may start at one tick)."""

    def __init__(self, pushes: list[PushConfig], body: str, dt_s: float):
        self.body = body
        self.dt_s = float(dt_s)
        self._by_tick: dict[int, list[PushConfig]] = {}
        for p in pushes:
            self._by_tick.setdefault(int(round(p.time_s / dt_s)), []).append(p)

    def apply_due(self, k: int, sim: Simulation, events: EventLog) -> None:
        """Start the pushes of tick k, in the order given (before that tick's physics)."""
        for push in self._by_tick.get(k, ()):
            dx, dy = push.unit_xy()
            t = k * self.dt_s
            sim.apply_external_force(self.body, (push.force_n * dx, push.force_n * dy, 0.0), t + push.duration_s)
            events.add(t, "push", push.describe())
