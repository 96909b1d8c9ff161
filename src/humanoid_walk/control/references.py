"""Per-tick targets of the whole body from the plan: the feet (planned) and the CoM target.

Shared by the walking loop and the kinematic pre-pass of the dynamics filter, so both command
the same motion.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.plan_state import PlanState

if TYPE_CHECKING:
    from humanoid_walk.plan.timeline import Phase

COM_FADE_S = 0.5
"""The CoM target blends from the robot's standing CoM into the pattern over this time (s)."""


def feet_targets(cur: PlanState, ph: Phase, t_s: float) -> tuple[list[ContactPose], str, list[float | None]]:
    """Planned poses of [left, right] at time t (the phase's, with their height and tilt; the
    swing's in flight), the IK support label ('double', 'left', 'right') and each foot's
    normalised swing time (None on the ground)."""
    poses = [ph.left_start, ph.right_start]
    swing_u: list[float | None] = [None, None]
    if ph.kind == "single" and ph.swing_side is not None:
        sw = cur.swings[ph.step_index]
        j = 0 if ph.swing_side == "left" else 1
        poses[j] = sw.pose(t_s)
        swing_u[j] = (t_s - sw.t_start_s) / (sw.t_end_s - sw.t_start_s)
        return poses, ph.support_side, swing_u
    return poses, "double", swing_u


def com_target(com_ref_xy_m: np.ndarray, t_s: float, com0_m: np.ndarray, z_c_m: float) -> np.ndarray:
    """(3,) CoM target: the reference at height z_c, blended in from the standing CoM com0 over
    the first COM_FADE_S seconds (smoothstep)."""
    fade = max(0.0, 1.0 - t_s / COM_FADE_S)
    fade = fade * fade * (3 - 2 * fade)
    xy = np.asarray(com_ref_xy_m) + fade * (com0_m[:2] - np.asarray(com_ref_xy_m))
    return np.array([xy[0], xy[1], z_c_m + fade * (com0_m[2] - z_c_m)])


def com_targets(com_ref_xy_m: np.ndarray, t_s: np.ndarray, com0_m: np.ndarray, z_c_m: float) -> np.ndarray:
    """`com_target` for (n, 2) references at times (n,): (n, 3)."""
    fade = np.clip(1.0 - np.asarray(t_s, dtype=float) / COM_FADE_S, 0.0, None)
    fade = fade * fade * (3 - 2 * fade)
    ref = np.asarray(com_ref_xy_m, dtype=float)
    xy = ref + fade[:, None] * (np.asarray(com0_m)[:2] - ref)
    return np.c_[xy, z_c_m + fade * (com0_m[2] - z_c_m)]
