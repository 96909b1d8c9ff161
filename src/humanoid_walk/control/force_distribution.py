"""How the vertical ground force is split between the two feet (the torque feedforward's
ground wrenches, `WholeBodyIK.feedforward_torques`).
"""

from __future__ import annotations

import numpy as np

from humanoid_walk.frames import ContactPose


def left_share(support: str, left_pose: ContactPose, right_pose: ContactPose, zmp_ref_xy: np.ndarray) -> float:
    """Share of the weight on the left foot: 1 or 0 in single support; in double support, from
    where the reference ZMP projects (on the ground plane) onto the segment between the two sole
    origins."""
    if support != "double":
        return 1.0 if support == "left" else 0.0
    ax, ay = left_pose.x_m, left_pose.y_m
    abx, aby = right_pose.x_m - ax, right_pose.y_m - ay
    u = ((zmp_ref_xy[0] - ax) * abx + (zmp_ref_xy[1] - ay) * aby) / max(abx * abx + aby * aby, 1e-9)
    return 1.0 - min(1.0, max(0.0, u))
