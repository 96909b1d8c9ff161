"""What the controller reads back from the robot each whole-body period: the measured state."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Feedback:
    """The latest simulated tick as the whole-body stage and the stabilizer see it: the measured
    ZMP (NaN without contact), each foot's ground force and CoP, the sole poses and the CoM."""

    zmp_xy_m: np.ndarray
    """(2,) measured ZMP, world frame."""
    sole_pos_m: np.ndarray
    """(2, 3) sole positions [left, right], world frame."""
    sole_yaw_rad: np.ndarray
    """(2,) sole yaws."""
    foot_force_N: np.ndarray = field(default_factory=lambda: np.zeros((2, 3)))
    """(2, 3) ground force on each foot [left, right], world frame."""
    cop_xy_m: np.ndarray = field(default_factory=lambda: np.full((2, 2), np.nan))
    """(2, 2) each foot's CoP on the ZMP plane, world frame (NaN for a foot not in contact)."""
    sole_tilt_rad: np.ndarray = field(default_factory=lambda: np.zeros((2, 2)))
    """(2, 2) sole (roll, pitch) [left, right], rad."""
    com_m: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    """(3,) measured centre of mass, world frame (NaN before the first tick)."""
    com_vel_mps: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    """(3,) its velocity, m/s."""
