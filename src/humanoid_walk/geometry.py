"""Plane and 3-D geometry that several stages share: angle wrapping, the mean of two angles, pose
matrices, the 3-vector cross product, and standard gravity.
"""

from __future__ import annotations

import math

import numpy as np


def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi), radians."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def mean_angle(a: float, b: float) -> float:
    return math.atan2(math.sin(a) + math.sin(b), math.cos(a) + math.cos(b))


def yaw_rotation(yaw_rad: float) -> np.ndarray:
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pose_matrix(x_m: float, y_m: float, z_m: float, yaw_rad: float) -> np.ndarray:
    """Homogeneous transform of a frame at (x, y, z) with yaw only."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s, 0.0, x_m], [s, c, 0.0, y_m], [0.0, 0.0, 1.0, z_m], [0.0, 0.0, 0.0, 1.0]])


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b along the last axis (np.cross costs ~15 us per call on this machine, this ~3 us)."""
    out = np.empty(np.broadcast_shapes(np.shape(a), np.shape(b)))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out
