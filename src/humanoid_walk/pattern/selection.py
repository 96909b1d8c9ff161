"""The pattern generator a run asks for (`pattern.method`), built for its plan and LIPM."""

from __future__ import annotations

from humanoid_walk.config import PatternConfig
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.placo_adapter import PlacoPattern
from humanoid_walk.pattern.protocol import PatternGenerator
from humanoid_walk.pattern.streaming import StreamingPattern, make_streaming
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.robot.robot import Robot


def make_streaming_pattern(cfg: PatternConfig, lipm: LipmParams) -> StreamingPattern:
    """A fresh streaming generator of the configured design (any method but `placo`)."""
    return make_streaming(cfg.method, lipm, n_order=cfg.n_order, poles=cfg.poles,
                          preview_qe=cfg.preview_qe, preview_r=cfg.preview_r)


def make_pattern(cfg: PatternConfig, lipm: LipmParams, robot: Robot, cur: PlanState,
                 com_height_m: float) -> PatternGenerator:
    """The run's generator: PlaCo's on the plan `cur` (at the robot's true CoM height), or a
    streaming one on the LIPM `lipm` (whose height may carry a deliberate model error)."""
    if cfg.method == "placo":
        return PlacoPattern(robot, cur.plan, cur.timeline, com_height_m, lipm.dt_s)
    return make_streaming_pattern(cfg, lipm)
