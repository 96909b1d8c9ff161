"""What the controller reads back from the robot each whole-body period: the measured state."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Feedback:
    """The latest simulated tick as the whole-body stage and the stabilizer see it: the measured
    ZMP (NaN without contact) and the sole poses."""

    zmp_xy_m: np.ndarray
    """(2,) measured ZMP, world frame."""
    sole_pos_m: np.ndarray
    """(2, 3) sole positions [left, right], world frame."""
    sole_yaw_rad: np.ndarray
    """(2,) sole yaws."""
