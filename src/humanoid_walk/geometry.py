"""Geometry that several stages share: foot-rectangle corners, the 3-vector cross product; and
gravity, from this one place (poses, rotations and angles: `frames`).

Frames: world z up, the floor is z = 0; a sole frame has x forward and z up; yaw is about z.
"""

from __future__ import annotations

import math

import numpy as np


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b along the last axis, written out: several times cheaper per call than np.cross."""
    out = np.empty(np.broadcast_shapes(np.shape(a), np.shape(b)))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


GRAVITY_MPS2 = 9.81
"""Standard gravity used by every stage (the LIPM, the multibody ZMP, the momentum check); the
MuJoCo scene's gravity is MuJoCo's default of the same value."""


def rectangle_corners(length_m: float, width_m: float, offset_x_m: float = 0.0,
                      offset_y_m: float = 0.0) -> np.ndarray:
    """(4, 3) corners of a length x width rectangle centred at (offset_x, offset_y) in its own
    frame (z = 0), counter-clockwise seen from above, starting at the front left."""
    hx, hy = length_m / 2, width_m / 2
    c = np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])
    c[:, 0] += offset_x_m
    c[:, 1] += offset_y_m
    return c


def placed_rectangle_xy(centre_x_m: float, centre_y_m: float, yaw_rad: float, length_m: float,
                        width_m: float) -> np.ndarray:
    """(4, 2) ground corners of a length x width rectangle centred at (centre_x, centre_y) and
    turned by yaw, in `rectangle_corners`'s order (a footstep's sole on the floor)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    local = rectangle_corners(length_m, width_m)[:, :2]
    return local @ np.array([[c, s], [-s, c]]) + (centre_x_m, centre_y_m)
