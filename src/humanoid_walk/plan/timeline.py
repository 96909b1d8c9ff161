"""The plan's timeline: its phases (start hold, double and single supports, end hold) and, per
control tick, the phase, the step, the support side and the segment it belongs to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import FootstepPlan, other_side

DOUBLE, SINGLE = 0, 1
"""Phase codes of `PlanTimeline.phase_code`."""


@dataclass(frozen=True, slots=True)
class Phase:
    """One segment of a plan, as the walking loop needs it (precomputed, shared by its ticks)."""

    segment: int
    kind: str
    """'double' or 'single'."""
    start_s: float
    end_s: float
    step_index: int
    """-1 in the start hold, i for step i's double and single support, n after the last step."""
    support_side: str | None
    """Side that supports in step i's single support (also during its double support); None in
    the start and final holds/transfer."""
    swing_side: str | None
    """The `side` of step i (swinging in 'single', about to swing in 'double'); None otherwise."""
    left_start: ContactPose
    """Left foot pose at the start of this step (before it)."""
    right_start: ContactPose
    target: ContactPose | None
    """Step i's landing pose, None outside steps."""
    support_label: str
    """'double', 'left' or 'right' (the supporting foot in single support)."""

    @property
    def support_pose(self) -> ContactPose | None:
        if self.support_side is None:
            return None
        return self.left_start if self.support_side == "left" else self.right_start

    @property
    def swing_start(self) -> ContactPose | None:
        if self.swing_side is None:
            return None
        return self.left_start if self.swing_side == "left" else self.right_start


class PlanTimeline:
    """Per-sample phase information of a plan on the grid t = k dt (same grid and segment
    rounding as `plan_to_zmp`). Per tick: `at(t)` or `sample(k)` is an index and a list lookup."""

    def __init__(self, plan: FootstepPlan, dt_s: float):
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise UserError(f"dt must be > 0, got {dt_s}")
        self.plan, self.dt_s = plan, float(dt_s)
        n = len(plan.steps)
        edges = plan.segment_edges_s()
        self.n_samples = int(round(edges[-1] / dt_s)) + 1
        self.t_s = np.arange(self.n_samples) * dt_s
        k_edges = np.round(edges / dt_s)
        seg = np.searchsorted(k_edges, np.arange(self.n_samples), side="right") - 1
        self.segment = np.clip(seg, 0, 2 * n + 2).astype(np.int32)
        """(N,) segment index of each sample."""
        phases = []
        for s in range(2 * n + 3):
            if s == 0:
                i, kind = -1, "double"
            elif s >= 2 * n + 1:
                i, kind = n, "double"
            else:
                i, kind = (s - 1) // 2, ("double" if s % 2 == 1 else "single")
            left, right = plan.feet_before(max(i, 0))
            if 0 <= i < n:
                st = plan.steps[i]
                swing, support, target = st.side, other_side(st.side), st.pose
            else:
                swing = support = target = None
            label = support if kind == "single" else "double"
            phases.append(Phase(s, kind, float(edges[s]), float(edges[s + 1]), i, support, swing,
                                left, right, target, label))
        self.phases: tuple[Phase, ...] = tuple(phases)
        seg_code = np.array([SINGLE if p.kind == "single" else DOUBLE for p in phases], np.int8)
        self.phase_code = seg_code[self.segment]
        """(N,) DOUBLE (0) or SINGLE (1)."""
        self.step_index = np.array([p.step_index for p in phases], np.int32)[self.segment]
        """(N,) current step index (-1 start hold, n after the last step)."""
        self.support_planned = np.array([p.support_label for p in phases])[self.segment]
        """(N,) 'double' | 'left' | 'right' (the supporting foot)."""
        self.single_start_s = edges[2:2 * n + 2:2].copy()
        """(n,) start of each step's single support (lift-off), seconds."""
        self.single_end_s = edges[3:2 * n + 3:2].copy()
        """(n,) end of each step's single support (touch-down), seconds."""

    @property
    def duration_s(self) -> float:
        return float(self.plan.segment_edges_s()[-1])

    def index(self, t_s: float) -> int:
        """Sample index of time t (nearest tick, clamped to the plan)."""
        k = int(round(t_s / self.dt_s))
        return 0 if k < 0 else (self.n_samples - 1 if k >= self.n_samples else k)

    def sample(self, k: int) -> Phase:
        return self.phases[self.segment[k]]

    def at(self, t_s: float) -> Phase:
        return self.phases[self.segment[self.index(t_s)]]

    def step_phase(self, i: int) -> tuple[Phase, Phase]:
        """(double, single) phases of step i."""
        return self.phases[2 * i + 1], self.phases[2 * i + 2]
