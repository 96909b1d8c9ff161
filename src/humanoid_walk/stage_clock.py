"""Explicit timing points of the walking loop: the loop calls `lap(stage)` at the end of each
stage, and a `StageClock` books the time since the previous lap to that stage.

The benchmark passes a `StageClock`; every other run passes nothing and gets `NO_CLOCK`, whose
`lap` does nothing. The laps tile the loop: their sum is the loop's wall time, so no stage's
cost hides in a remainder, and renaming or moving code cannot silently drop a timer.
"""

from __future__ import annotations

import time
from typing import Protocol


class Clock(Protocol):
    """What the walking loop's stages call: `lap(stage)` ends that stage's share of time."""

    def lap(self, stage: str) -> None: ...


class NoClock:
    """A clock that times nothing (the default for every run but the benchmark's)."""

    def lap(self, stage: str) -> None:
        return None


NO_CLOCK = NoClock()


class StageClock:
    """Wall time per stage (seconds, summed over laps) and lap counts, from `time.perf_counter`."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}
        self.laps: dict[str, int] = {}
        self._last = time.perf_counter()

    def restart(self) -> None:
        """Start the next lap now (what happened since the last lap is booked nowhere)."""
        self._last = time.perf_counter()

    def lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.seconds[stage] = self.seconds.get(stage, 0.0) + (now - self._last)
        self.laps[stage] = self.laps.get(stage, 0) + 1
        self._last = now
