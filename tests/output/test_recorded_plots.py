"""The time plots in a recording: values, draw order, widths, zero lines, y ranges."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.output.plot_series import plot_lines
from humanoid_walk.output.recorded_plots import plot_layout
from tests.output.small_scene import fabricated_log, in_view, read_blueprint, small_model, views


def test_zmp_error_is_measured_minus_reference_in_mm(recorded):
    _, log, _, ents = recorded
    for axis in "xy":
        got = np.array([row[0] for row in ents[f"/plots/zmp_error/sim/{axis}"]["Scalars:scalars"]], dtype=float)
        want = 1e3 * (log.series[f"zmp_measured_{axis}"] - log.series[f"zmp_ref_{axis}"])
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
        assert np.nanmax(np.abs(got - want)) < 1e-9


def test_zmp_x_in_the_stance_foot_in_single_support(recorded):
    _, log, _, ents = recorded
    s = log.series
    got = np.array([row[0] for row in ents["/plots/zmp_x_foot/plan/reference"]["Scalars:scalars"]], dtype=float)
    for i in (120, 180):  # planned left, right support
        left = np.array([s["left_sole_x"][i] + 0.02 * np.cos(0.2), s["left_sole_y"][i] + 0.02 * np.sin(0.2)])
        right = np.array([s["right_sole_x"][i] + 0.02, s["right_sole_y"][i]])
        phase = s["support_planned"][i]
        centre, yaw = {"left": (left, 0.2), "right": (right, 0.0)}[phase]
        rel = np.array([s["zmp_ref_x"][i], s["zmp_ref_y"][i]]) - centre
        assert got[i] == pytest.approx(1e3 * (np.cos(yaw) * rel[0] + np.sin(yaw) * rel[1]), abs=1e-9), phase
    double = np.array(s["support_planned"]) == "double"
    assert np.isnan(got[double]).all() and np.isfinite(got[~double]).all()


def test_measured_lines_are_drawn_last_and_planned_ones_thinner(recorded):
    _, _, _, ents = recorded
    for plot in ("zmp_y", "zmp_x", "zmp_x_foot"):
        lines = sorted(e for e in ents if e.startswith(f"/plots/{plot}/"))  # the viewer's draw order
        kinds = ["plan/reference", "sim/measured"] if plot == "zmp_x_foot" else ["plan/desired", "plan/reference",
                                                                               "sim/measured"]
        assert lines == [f"/plots/{plot}/{k}" for k in kinds]
        widths = [ents[e]["SeriesLines:widths"][0][0] for e in lines]
        assert widths == sorted(widths) and widths[0] < widths[-1]
    kinds = ("plan/desired", "plan/reference", "sim/measured")
    colors = {ents[f"/plots/zmp_y/{k}"]["SeriesLines:colors"][0][0] for k in kinds}
    assert len(colors) == 3


def test_margin_plot_has_zero_in_range_and_a_zero_line(recorded):
    _, log, path, ents = recorded
    (margin,) = [x for x in views(read_blueprint(path)).values() if x["origin"] == "plots/margin"]
    lo, hi = margin["y_range"]
    values = 1e3 * log.series["zmp_margin_m"]
    assert lo < 0 < hi and lo <= values.min() and hi > values.max()
    assert ents["/plots/margin/axis/zero"]["Scalars:scalars"] == [[0.0], [0.0]]
    assert min(e for e in ents if e.startswith("/plots/margin/")) == "/plots/margin/axis/zero"  # drawn first


def test_legends_sit_above_the_data(recorded):
    """Each main plot's fixed y range leaves room above its data, where its legend (top corner) goes."""
    _, _, path, ents = recorded
    for view in views(read_blueprint(path)).values():
        if view["class"] != "TimeSeries" or view["y_range"] is None:
            continue
        values = [v[0] for e, c in ents.items() if in_view(e, view) for v in c.get("Scalars:scalars", []) if v]
        values = np.array(values, dtype=float)
        lo, hi = view["y_range"]
        top = np.nanmax(values)
        assert lo <= np.nanmin(values) and (hi - top) > 0.2 * (hi - lo), view["origin"]


def test_measured_zmp_series_and_time_match_input(recorded):
    _, log, _, ents = recorded
    for axis in "xy":
        col = ents[f"/plots/zmp_{axis}/sim/measured"]
        got = np.array([row[0] for row in col["Scalars:scalars"]], dtype=float)
        want = log.series[f"zmp_measured_{axis}"]
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
        assert np.nanmax(np.abs(got - want)) < 1e-9
        t_ns = np.array(col["sim_time"], dtype=np.int64)
        np.testing.assert_array_equal(t_ns, np.round(log.t_s * 1e9).astype(np.int64))


def test_the_layout_has_the_plots_with_lines_and_room_for_the_event_markers():
    log = fabricated_log(small_model())
    lines = plot_lines(log.series, log.foot_offset_xy_m)
    plots, ranges = plot_layout(lines, log.events)
    assert plots[:3] == ["zmp_error", "zmp_x_foot", "zmp_y"] and "cp_margin" not in plots
    assert ranges["zmp_x"] is None  # autoscaled
    _, without_events = plot_layout(lines)
    lo, hi = ranges["forces"]
    assert lo == without_events["forces"][0] and hi > without_events["forces"][1]  # three legend rows more
