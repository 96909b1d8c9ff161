"""How the vertical ground force is split between the two feet (the torque feedforward's
ground wrenches, `WholeBodyIK.feedforward_torques`).
"""

from __future__ import annotations

import numpy as np

from humanoid_walk.frames import ContactPose, SoleOffset


def left_share(support: str, left_pose: ContactPose, right_pose: ContactPose, zmp_ref_xy: np.ndarray,
               feet: tuple[SoleOffset, SoleOffset]) -> float:
    """Share of the weight on the left foot: 1 or 0 in single support; in double support, from
    where the reference ZMP projects (on the ground plane) onto the segment between the two sole
    centres (each rectangle's centre in its sole frame, `feet` = [left, right]), the points the desired ZMP moves
    between (`plan.desired_zmp`): the ZMP at a sole centre puts all the weight on that foot."""
    if support != "double":
        return 1.0 if support == "left" else 0.0
    ax, ay = left_pose.sole_centre(feet[0])
    bx, by = right_pose.sole_centre(feet[1])
    abx, aby = bx - ax, by - ay
    u = ((zmp_ref_xy[0] - ax) * abx + (zmp_ref_xy[1] - ay) * aby) / max(abx * abx + aby * aby, 1e-9)
    return 1.0 - min(1.0, max(0.0, u))
