"""The stabilizer's interface: from the reference and the measured state, what the whole-body
stage changes in its targets.

A stabilizer closes the loop of a stiff position-controlled humanoid on its measured state
(lipm_walking_controller's stabilizer; Kajita et al. 2010). Every whole-body period the stage
calls `update(reference, feedback)` with the reference of the tick the feedback measured; the
`StabilizerOutput` moves the CoM target (an offset and its velocity) and may set each foot's
CoP target and the vertical force split between the feet, which a stabilizer that does not
control them leaves None (the stage then splits the weight by the reference ZMP,
`force_distribution`).

Adding a stabilizer: one module with a class that has `update` and `output` (constructed as
`Cls(cfg, omega_rad_s, period_s)`), and its entry in `stabilizer_selection.STABILIZERS` under a
name of `config.STABILIZER_KINDS`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:
    from humanoid_walk.control.feedback import Feedback
    from humanoid_walk.control.reference_stream import ReferenceSample


@dataclass(frozen=True)
class StabilizerOutput:
    """What a stabilizer commands for the next whole-body period."""

    com_offset_m: np.ndarray
    """(2,) added to the reference CoM (x, y), world frame, metres."""
    com_offset_vel_mps: np.ndarray
    """(2,) the offset's velocity, m/s (what footstep adaptation adds to the commanded DCM)."""
    cop_targets_xy_m: np.ndarray | None = None
    """(2, 2) CoP target of [left, right], world frame, metres; None: not controlled."""
    left_share: float | None = None
    """Share of the vertical force on the left foot in [0, 1]; None: from the reference ZMP."""
    zmp_offset_m: np.ndarray = field(default_factory=lambda: np.zeros(2))
    """(2,) the ZMP the stabilizer commands minus the reference ZMP, metres (the ZMP of its CoM
    offset as a LIPM): the measured ZMP's target is the reference plus it."""


def zero_output() -> StabilizerOutput:
    """No correction: the pattern's CoM as it is."""
    return StabilizerOutput(com_offset_m=np.zeros(2), com_offset_vel_mps=np.zeros(2))


class Stabilizer(Protocol):
    """A stabilizer of the walking loop (see the module docstring)."""

    def update(self, reference: ReferenceSample, feedback: Feedback) -> StabilizerOutput:
        """Advance one whole-body period: `reference` is the reference of the tick `feedback` measured."""
        ...

    def output(self) -> StabilizerOutput:
        """The latest output (before the first update: no correction)."""
        ...


class NoStabilizer:
    """The stabilizer of a run with `[stabilizer] feedback` off: no correction, ever."""

    def __init__(self) -> None:
        self._out = zero_output()

    def update(self, reference: ReferenceSample, feedback: Feedback) -> StabilizerOutput:
        return self._out

    def output(self) -> StabilizerOutput:
        return self._out
