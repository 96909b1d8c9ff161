"""How the vertical ground force is split between the two feet (the torque feedforward's
ground wrenches, `WholeBodyIK.feedforward_torques`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def left_share(support: str, left_pose: Sequence[float], right_pose: Sequence[float], zmp_ref_xy: np.ndarray) -> float:
    """Share of the weight on the left foot: 1 or 0 in single support; in double support, from
    where the reference ZMP projects onto the segment between the two sole origins (x, y first
    in each pose)."""
    if support != "double":
        return 1.0 if support == "left" else 0.0
    ax, ay = left_pose[0], left_pose[1]
    abx, aby = right_pose[0] - ax, right_pose[1] - ay
    u = ((zmp_ref_xy[0] - ax) * abx + (zmp_ref_xy[1] - ay) * aby) / max(abx * abx + aby * aby, 1e-9)
    return 1.0 - min(1.0, max(0.0, u))
