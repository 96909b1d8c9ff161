"""The support polygon: convex hull, signed margin, the rectangles of two yawed feet."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.measure.support_polygon import convex_hull, signed_margin, support_polygon
from humanoid_walk.robot.description import FootGeometry


def _rot_z(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def test_convex_hull_and_signed_margin():
    square = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [0, 0.5]], dtype=float)
    hull = convex_hull(square)
    assert len(hull) == 4
    area = 0.5 * np.sum(hull[:, 0] * np.roll(hull[:, 1], -1) - np.roll(hull[:, 0], -1) * hull[:, 1])
    assert area == pytest.approx(4.0)  # counter-clockwise
    assert signed_margin(np.array([0.0, 0.0]), hull) == pytest.approx(1.0)
    assert signed_margin(np.array([0.75, 0.0]), hull) == pytest.approx(0.25)
    assert signed_margin(np.array([1.0, 0.3]), hull) == pytest.approx(0.0, abs=1e-15)
    assert signed_margin(np.array([1.5, 0.0]), hull) == pytest.approx(-0.5)
    assert signed_margin(np.array([2.0, 2.0]), hull) == pytest.approx(-np.sqrt(2))  # to the corner
    xs = np.linspace(0.5, 1.5, 11)
    margins = [signed_margin(np.array([x, 0.2]), hull) for x in xs]
    assert np.allclose(margins, 1.0 - xs)
    assert np.isnan(signed_margin(np.array([np.nan, 0]), hull))


def test_support_polygon_of_two_yawed_feet():
    foot = FootGeometry(length_m=0.2, width_m=0.1, offset_x_m=0.02)
    pos = np.array([[0.0, 0.1, 0.0], [0.3, -0.1, 0.0]])
    rot = np.stack([_rot_z(0.0), _rot_z(np.pi / 2)])
    left = support_polygon(pos, rot, foot, [True, False])
    assert sorted(map(tuple, np.round(left, 12))) == sorted(
        [(0.12, 0.15), (-0.08, 0.15), (-0.08, 0.05), (0.12, 0.05)])
    right = support_polygon(pos, rot, foot, [False, True])
    # rotated 90 degrees: the length lies along y, the offset moves the rectangle to +y
    assert right[:, 0].min() == pytest.approx(0.25) and right[:, 0].max() == pytest.approx(0.35)
    assert right[:, 1].min() == pytest.approx(-0.18) and right[:, 1].max() == pytest.approx(0.02)
    both = support_polygon(pos, rot, foot, [True, True])
    assert len(both) in (5, 6, 7, 8)
    for corner in np.vstack([left, right]):  # the hull holds both feet
        assert signed_margin(corner, both) >= -1e-12
    assert support_polygon(pos, rot, foot, [False, False]).shape == (0, 2)
