"""The array shapes the recording's columns are built from: finite rows, points, closed outlines."""

from __future__ import annotations

import numpy as np

from humanoid_walk.output.rerun_columns import closed, finite_rows, with_z, xyz


def test_a_row_is_finite_only_when_all_its_values_are():
    a = np.array([[[0.0, 1.0]], [[np.nan, 1.0]], [[2.0, np.inf]]])
    assert finite_rows(a).tolist() == [True, False, False]


def test_points_from_columns_with_a_constant_or_a_column_height():
    series = {"com_x": np.array([0.1, 0.2]), "com_y": np.array([0.0, -0.1]), "com_z": np.array([0.9, 0.8])}
    np.testing.assert_array_equal(xyz(series, "com", z=0.004), [[0.1, 0.0, 0.004], [0.2, -0.1, 0.004]])
    np.testing.assert_array_equal(xyz(series, "com", z="com_z"), [[0.1, 0.0, 0.9], [0.2, -0.1, 0.8]])
    assert xyz(series, "com", z="com_w") is None and xyz(series, "zmp") is None


def test_closed_outlines_lifted_off_the_ground():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    ring = with_z(closed(square), 0.003)
    assert ring.shape == (5, 3)
    np.testing.assert_array_equal(ring[4], [0.0, 0.0, 0.003])
    per_tick = closed(np.stack([square, 2 * square]))  # (T, K, 2) closes each polygon
    assert per_tick.shape == (2, 5, 2) and per_tick[1, 4].tolist() == [0.0, 0.0]
