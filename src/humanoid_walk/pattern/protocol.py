"""What the walking loop needs of a pattern generator, whichever it is.

`StreamingPattern` (the paper's advanced PZCSA, PZCSA, preview control, ZPETC: a window of
forthcoming desired-ZMP samples per tick) and `PlacoPattern` (PlaCo's QP over the footsteps)
both implement `PatternGenerator`, so the loop never asks which one it has.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from humanoid_walk.pattern.streaming import PatternSample
from humanoid_walk.plan.footsteps import FootstepPlan
from humanoid_walk.plan.timeline import PlanTimeline


class PatternGenerator(Protocol):
    """A pattern generator ticked once per control tick."""

    window_length: int
    """Forthcoming desired-ZMP samples `step` reads (1 for a generator that ignores them)."""

    def step(self, zmp_window_xy_m: np.ndarray) -> PatternSample:
        """Sample k from the window of desired ZMP (window_length, 2) starting at k; then k += 1."""
        ...

    def run_profile(self, profile_xy_m: np.ndarray, k_from: int, k_to: int,
                    first_row: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`step` for samples k_from .. k_to - 1 on windows cut from a known (N, 2) profile:
        CoM (K, 2), reference ZMP (K, 2) and the generator's states before each sample."""
        ...

    def replan(self, plan: FootstepPlan, timeline: PlanTimeline, t_s: float) -> None:
        """The footsteps after t_s changed (the paper's Fig. 10): continue on the new plan."""
        ...
