"""hold_forward: a check's values held over its whole-body period in the per-tick columns."""

from __future__ import annotations

import numpy as np

from humanoid_walk.runner.columns import hold_forward

nan = np.nan


def test_hold_forward_holds_each_value_for_max_rows_minus_one_rows():
    v = np.array([nan, 1.0, nan, nan, nan, nan, 2.0, nan, 3.0, nan, nan, nan])
    np.testing.assert_array_equal(hold_forward(v, 3),
                                  [nan, 1.0, 1.0, 1.0, nan, nan, 2.0, 2.0, 3.0, 3.0, 3.0, nan])
    np.testing.assert_array_equal(hold_forward(v, 1), v)  # only the rows given
    np.testing.assert_array_equal(hold_forward(v, 100),
                                  [nan, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 3.0, 3.0])
    # every 4th row given, max_rows 4 (the walking loop's case): no gap
    w = np.full(12, nan)
    w[::4] = [0.5, -0.25, 7.0]
    np.testing.assert_array_equal(hold_forward(w, 4), np.repeat([0.5, -0.25, 7.0], 4))
    np.testing.assert_array_equal(v[1], 1.0)  # the input is not changed
    assert np.isnan(v[2])


def test_hold_forward_of_rows():
    v = np.array([[1.0, 2.0], [nan, nan], [nan, nan], [3.0, 4.0], [nan, nan], [nan, nan], [nan, nan]])
    got = hold_forward(v, 3)
    assert got.shape == (7, 2)
    np.testing.assert_array_equal(got, [[1, 2], [1, 2], [1, 2], [3, 4], [3, 4], [3, 4], [nan, nan]])
    # a row with a NaN is not a given row: the previous one is held over it, whole
    part = np.array([[1.0, 2.0], [5.0, nan], [nan, nan]])
    np.testing.assert_array_equal(hold_forward(part, 3), [[1, 2], [1, 2], [1, 2]])


def test_hold_forward_of_nothing():
    for v in (np.zeros(0), np.zeros((0, 2))):
        got = hold_forward(v, 4)
        assert got.shape == v.shape and got is not v
    np.testing.assert_array_equal(hold_forward(np.full(5, nan), 4), np.full(5, nan))
