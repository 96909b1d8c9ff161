"""The stabilizer a run's `[stabilizer]` table names (`kind`), behind the `Stabilizer` protocol."""

from __future__ import annotations

from collections.abc import Callable

from humanoid_walk.config import StabilizerConfig
from humanoid_walk.control.dcm_feedback import DcmFeedbackStabilizer
from humanoid_walk.control.stabilizer import NoStabilizer, Stabilizer
from humanoid_walk.control.zmp_feedback import ZmpFeedbackStabilizer

STABILIZERS: dict[str, Callable[[StabilizerConfig, float, float], Stabilizer]] = {
    "zmp-feedback": ZmpFeedbackStabilizer,
    "dcm-feedback": DcmFeedbackStabilizer,
}
"""kind -> constructor (cfg, omega rad/s, whole-body period s); the keys are STABILIZER_KINDS."""


def make_stabilizer(cfg: StabilizerConfig, omega_rad_s: float, period_s: float) -> Stabilizer:
    """The stabilizer of `cfg.kind`, or no correction when its feedback is off (`cfg.parts()`)."""
    if not cfg.parts().feedback:
        return NoStabilizer()
    return STABILIZERS[cfg.kind](cfg, omega_rad_s, period_s)
