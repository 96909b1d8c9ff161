"""Which columns the recording plots, and the fixed y ranges that keep legends off the data."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.output.plot_series import PLOTS, Plot, PlotLine, plot_lines, support_centre, y_range
from humanoid_walk.runner.columns import EXTRA_COLUMNS, TRACE_COLUMNS


def test_every_walking_column_has_a_plot_or_a_3d_view():
    """No column of timeseries.parquet falls into the catch-all plot: each one is plotted, derived
    from, or shown in the 3D views."""
    n = 5
    series = {c: np.linspace(0, 1, n) for c in TRACE_COLUMNS + EXTRA_COLUMNS if c != "support"}
    series["support"] = ["left"] * n
    series["support_planned"] = ["left"] * n
    lines = plot_lines(series)
    assert lines and not [ln.path for ln in lines if ln.plot == "other"]
    assert {ln.plot for ln in lines} == set(PLOTS) - {"other"}
    assert all(ln.plot in PLOTS for ln in lines)


def test_an_unknown_numeric_column_goes_to_the_other_plot():
    lines = plot_lines({"my gain": np.arange(3.0), "label": np.array(["a", "b", "c"])})
    assert [(ln.path, ln.name) for ln in lines] == [("other/sim/my_gain", "my gain")]


def test_the_capture_point_margin_is_plotted_in_mm_only_where_the_check_ran():
    margin = np.array([np.nan, 0.02, -0.005])
    (line,) = plot_lines({"cp_margin_m": margin, "dcm_x": np.zeros(3), "cp_check_x": np.zeros(3)})
    assert (line.path, line.plot) == ("cp_margin/sim/margin", "cp_margin") and PLOTS["cp_margin"].zero_line
    np.testing.assert_array_equal(line.values, [np.nan, 20.0, -5.0])
    assert plot_lines({"cp_margin_m": np.full(3, np.nan)}) == []  # no check ran (stepping off): no plot


def test_support_centre_follows_the_planned_phase():
    series = {"left_sole_x": np.array([0.0, 0.0, 0.0]), "left_sole_y": np.array([0.1, 0.1, 0.1]),
              "right_sole_x": np.array([0.2, 0.2, 0.2]), "right_sole_y": np.array([-0.1, -0.1, -0.1]),
              "support_planned": ["left", "double", "right"], "support": ["double"] * 3}
    cx, cy, yaw = support_centre(series, (0.01, 0.0))
    np.testing.assert_allclose(cx, [0.01, 0.11, 0.21])
    np.testing.assert_allclose(cy, [0.1, 0.0, -0.1])
    np.testing.assert_allclose(yaw, 0.0)
    assert support_centre({"left_sole_x": np.zeros(3)}) is None


def test_y_range_leaves_room_for_the_legend_and_reaches_zero_when_asked():
    line = PlotLine("margin/sim/margin", np.array([40.0, 60.0, np.nan, 100.0]), "margin", (0, 0, 0))
    lo, hi = y_range([line], Plot("margin", "m", zero_line=True), legend_rows=2)
    assert lo < 0.0 and hi > 100.0
    share = (hi - 100.0) / (hi - lo)
    assert share > 0.25  # two legend rows fit above the data
    _, hi3 = y_range([line], Plot("margin", "m", zero_line=True), legend_rows=3)
    assert hi3 > hi  # more rows, more room
    lo, _ = y_range([line], Plot("x", "x"), legend_rows=1)
    assert lo == pytest.approx(40.0 - 0.05 * 60.0)
    assert y_range([line], Plot("x", "x", headroom=False), 1) is None
    assert y_range([PlotLine("x/a", np.full(3, np.nan), "a", (0, 0, 0))], Plot("x", "x"), 1) is None


def test_y_range_holds_two_round_values_for_the_axis_labels():
    """The viewer labels a plot's axis at multiples of a power of ten at least a seventh of the plot
    apart: a range holding one such multiple (zero) would show no scale."""
    for values in ([-40.0, 35.0], [-30.0, 45.0], [0.84, 0.88], [0.0, 900.0], [-80.0, 190.0]):
        line = PlotLine("zmp_error/sim/x", np.array(values), "x", (0, 0, 0))
        lo, hi = y_range([line], Plot("zmp_error", "e"), legend_rows=2)
        step = 10.0 ** np.ceil(np.log10((hi - lo) / 7))
        assert np.floor(hi / step) - np.ceil(lo / step) >= 1, values
        assert hi - max(values) < 0.9 * (hi - lo), values  # the data keep a fair share of the height
