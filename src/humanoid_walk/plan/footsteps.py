"""Footstep plans: poses in the world frame, phase timing, generators, limits, TOML, replanning.

A plan starts in double support with the ZMP between the two sole centres (`start_hold_s`). Each
footstep then has a double support of `double_support_s` that transfers the ZMP onto the support
foot (the other side's current pose), and a single support of `single_support_s` with the ZMP held
on the support foot while the `side` foot swings to `pose`. After the last step the ZMP moves to the
middle of the final feet in `end_double_support_s` and stays there for `end_hold_s`. This is the
paper's desired ZMP (Sec. II), built in the world frame from the poses' ground points and yaws, so
any walking direction and turning work. Poses are `frames.ContactPose`s: a flat plan's have z = 0
and level soles.

Segment numbering (shared with `zmp_plan.desired_zmp`): 0 start hold; 2i+1 double support before
step i; 2i+2 single support of step i; 2n+1 final transfer; 2n+2 final hold (n steps).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose

SIDES = ("left", "right")


DEFAULT_START_HOLD_S = 1.0


DEFAULT_END_HOLD_S = 1.0


def other_side(side: str) -> str:
    return "right" if side == "left" else "left"


# ---- data ------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Footstep:
    """The `side` foot swings to `pose` during `single_support_s`, after a double support of
    `double_support_s` (which comes *before* this step's single support)."""

    side: str
    pose: ContactPose
    single_support_s: float
    double_support_s: float

    def __post_init__(self):
        if self.side not in SIDES:
            raise UserError(f"footstep side {self.side!r} is not 'left' or 'right'")


@dataclass(frozen=True)
class FootstepPlan:
    """Start feet, footsteps in order (any sequence, stored as a tuple), and the start hold, final
    transfer and final hold durations (seconds). Immutable: replanning builds a new plan."""

    left_start: ContactPose
    right_start: ContactPose
    steps: tuple[Footstep, ...]
    start_hold_s: float = DEFAULT_START_HOLD_S
    end_double_support_s: float = 0.1
    end_hold_s: float = DEFAULT_END_HOLD_S
    _stances: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "steps", tuple(self.steps))
        left, right = self.left_start, self.right_start
        stances = [(left, right)]
        for st in self.steps:
            if st.side == "left":
                left = st.pose
            else:
                right = st.pose
            stances.append((left, right))
        object.__setattr__(self, "_stances", tuple(stances))

    def feet_before(self, i: int) -> tuple[ContactPose, ContactPose]:
        """(left, right) poses before step i; i = len(steps) gives the final feet."""
        return self._stances[i]

    @property
    def final_feet(self) -> tuple[ContactPose, ContactPose]:
        return self._stances[-1]

    def support_pose(self, i: int) -> ContactPose:
        """The support foot of step i (the other side's current pose)."""
        left, right = self._stances[i]
        return right if self.steps[i].side == "left" else left

    def segment_durations_s(self) -> np.ndarray:
        """(2n+3,) durations: start hold, (double, single) per step, final transfer, final hold."""
        d = [self.start_hold_s]
        for st in self.steps:
            d += [st.double_support_s, st.single_support_s]
        d += [self.end_double_support_s, self.end_hold_s]
        return np.asarray(d, dtype=float)

    @property
    def duration_s(self) -> float:
        return float(self.segment_durations_s().sum())

    def segment_edges_s(self) -> np.ndarray:
        """(2n+4,) segment boundaries, seconds (computed as in `zmp_plan.desired_zmp`)."""
        return np.concatenate([[0.0], np.cumsum(self.segment_durations_s())])

    def distance_m(self) -> float:
        """Distance between the start and final mid-feet points."""
        (l0, r0), (l1, r1) = self._stances[0], self._stances[-1]
        return math.hypot((l1.x_m + r1.x_m - l0.x_m - r0.x_m) / 2, (l1.y_m + r1.y_m - l0.y_m - r0.y_m) / 2)


def transform_steps(steps: Sequence[Footstep], frame: ContactPose) -> list[Footstep]:
    """Steps given in `frame` (a world pose), expressed in the world frame."""
    return [Footstep(st.side, frame.compose(st.pose), st.single_support_s, st.double_support_s)
            for st in steps]


def transform_plan(plan: FootstepPlan, frame: ContactPose) -> FootstepPlan:
    """A plan written about the origin, moved to `frame` (e.g. the robot's initial mid-feet pose).
    Apply the same `frame` to replanned steps (`transform_steps`)."""
    return FootstepPlan(frame.compose(plan.left_start), frame.compose(plan.right_start),
                        transform_steps(plan.steps, frame), plan.start_hold_s,
                        plan.end_double_support_s, plan.end_hold_s)
