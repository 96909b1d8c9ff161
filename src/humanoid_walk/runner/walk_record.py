"""What a walk's loop leaves behind for its result: the trace of the simulation, the planned and
commanded values per tick, the plans and the events, and how the loop ended.

The loop (`walk`) fills it; the result builder (`walk_result`) reads it and nothing of the
loop's stages, so the two modules do not import each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from humanoid_walk.events import Event
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.runner.footstep_adaptation import CaptureLog
from humanoid_walk.runner.step_events import StepEvents
from humanoid_walk.sim.trace import Trace


@dataclass(frozen=True)
class LoopOutcome:
    """How the loop ended: at the run's end (both None), at a fall or at a failure."""

    fell_reason: str | None = None
    failure: str | None = None


@dataclass
class SolveLog:
    """The whole-body stage's values at its solve ticks (NaN elsewhere), for the run's columns."""

    n_ticks: int
    planned_poses: dict[int, list] = field(default_factory=dict)
    """Solve tick -> planned [left, right] (x, y, z, yaw)."""
    offsets_xy_m: np.ndarray = field(init=False)
    """(n, 2) the stabilizer's CoM offset at the solve ticks, metres."""
    zmp_offsets_xy_m: np.ndarray = field(init=False)
    """(n, 2) the stabilizer's commanded ZMP offset at the solve ticks, metres."""

    def __post_init__(self) -> None:
        self.offsets_xy_m = np.full((self.n_ticks, 2), np.nan)
        self.zmp_offsets_xy_m = np.full((self.n_ticks, 2), np.nan)

    def book(self, kc: int, planned_poses: list, offset_xy_m: np.ndarray, zmp_offset_xy_m: np.ndarray) -> None:
        self.planned_poses[kc] = planned_poses
        self.offsets_xy_m[kc] = offset_xy_m
        self.zmp_offsets_xy_m[kc] = zmp_offset_xy_m


@dataclass(frozen=True)
class PlannedSeries:
    """The plan's and the reference's per-tick values of a walk (n_ticks rows; world frame, m)."""

    zmp_desired_xy_m: np.ndarray
    """(n, 2) desired ZMP from the footsteps."""
    zmp_ref_xy_m: np.ndarray
    """(n, 2) the pattern's reference ZMP, as the loop read it."""
    com_ref_xy_m: np.ndarray
    """(n, 2) the pattern's CoM."""
    com_correction_xy_m: np.ndarray
    """(n, 2) the dynamics filter's CoM correction (zeros without it)."""
    support_planned: np.ndarray
    """(n,) 'double', 'left', 'right' as planned."""
    single_planned: np.ndarray
    """(n,) bool: the tick is in the single support of a planned step."""
    zmp_plane_z_m: np.ndarray
    """(n,) height of the ZMP plane of the plan in force (`plan.surface_heights`; zeros on a flat floor)."""
    com_base_z_m: np.ndarray
    """(n,) height the CoM target stands z_c above."""


@dataclass(frozen=True)
class WalkRecord:
    """Everything the result of one walk is built from."""

    n_ticks: int
    every: int
    """Control ticks per whole-body period."""
    dt_s: float
    com0_m: np.ndarray
    """(3,) the standing CoM the CoM target blends in from."""
    com_height_m: float
    trace: Trace
    outcome: LoopOutcome
    fall_time_s: float | None
    planned: PlannedSeries
    solves: SolveLog
    steps: StepEvents
    final_plan: PlanState
    unadapted_plan: PlanState | None
    """The plan before the first footstep adaptation (None: nothing adapted)."""
    replanned_steps: frozenset[int]
    stepping: bool
    """Footstep adaptation ran."""
    capture: CaptureLog
    moved_steps: dict[int, np.ndarray]
    """Step -> its displacement from the original plan (m), of the steps adaptation moved."""
    events: list[Event]
