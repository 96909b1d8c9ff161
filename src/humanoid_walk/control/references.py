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


def standing_weight(t_s: float | np.ndarray) -> float | np.ndarray:
    """Weight of the standing CoM in the CoM target at time t (s): 1 at t = 0, 0 from
    COM_FADE_S on, a smoothstep between (the target blends from the robot's standing CoM into
    the pattern's). A float for one time (the loop's per-solve call stays cheap), an array for
    an array of times."""
    if np.ndim(t_s) == 0:
        fade = max(0.0, 1.0 - float(t_s) / COM_FADE_S)
    else:
        fade = np.clip(1.0 - np.asarray(t_s, dtype=float) / COM_FADE_S, 0.0, None)
    return fade * fade * (3 - 2 * fade)


def com_targets(com_xy_m: np.ndarray, t_s: float | np.ndarray, com0_m: np.ndarray, z_c_m: float,
                base_z_m: float | np.ndarray = 0.0) -> np.ndarray:
    """CoM target(s): the CoM (x, y) at height z_c above the CoM base `base_z_m` (the plan's
    `surface_heights`; 0 on a flat floor), blended in from the standing CoM com0 by
    `standing_weight`; (2,) at one time gives (3,), (n, 2) at times (n,) give (n, 3). The one
    place the fade-in is written: the whole-body stage, the dynamics filter's pre-pass and the
    run's com_cmd columns all call it."""
    w = standing_weight(t_s)
    ref = np.asarray(com_xy_m, dtype=float)
    out = np.empty(ref.shape[:-1] + (3,))
    out[..., :2] = ref + (w if np.ndim(w) == 0 else w[..., None]) * (com0_m[:2] - ref)
    z = z_c_m + base_z_m
    out[..., 2] = z + w * (com0_m[2] - z)
    return out
