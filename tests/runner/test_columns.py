"""The derived per-tick columns: a check's values held over its whole-body period
(hold_forward), the solves' values interpolated between them, the DCM columns."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.runner.columns import dcm_columns, hold_forward, interpolate_solves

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


def test_solve_values_are_linear_between_solves_and_zero_before_the_first():
    v = np.full((7, 2), np.nan)
    v[2], v[5] = (0.3, -0.3), (0.6, 0.0)
    out = interpolate_solves(v)
    assert out[:, 0] == pytest.approx([0.0, 0.0, 0.3, 0.4, 0.5, 0.6, 0.6])
    assert out[:, 1] == pytest.approx([0.0, 0.0, -0.3, -0.2, -0.1, 0.0, 0.0])


def test_the_dcm_columns_add_the_velocity_over_omega():
    n, dt, omega = 5, 0.01, 4.0
    ts = {"com_x": np.full(n, 0.1), "com_y": np.zeros(n), "com_vx": np.full(n, 0.4), "com_vy": np.full(n, -0.8)}
    ref = np.c_[0.2 * np.arange(n) * dt, np.zeros(n)]  # moving at 0.2 m/s along x
    dcm_columns(ts, ref, omega, dt)
    assert ts["dcm_measured_x"] == pytest.approx(np.full(n, 0.2))
    assert ts["dcm_measured_y"] == pytest.approx(np.full(n, -0.2))
    assert ts["dcm_ref_x"][1:] == pytest.approx(ref[1:, 0] + 0.05)  # backward difference: 0.2 / 4
    assert ts["dcm_ref_x"][0] == 0.0 and ts["dcm_ref_y"] == pytest.approx(np.zeros(n))
