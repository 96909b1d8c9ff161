"""The time plots in the recording: every `plot_series.PlotLine` as a Scalars column on the
`sim_time` timeline (`plots/<plot>/{plan,sim}/<line>`), styled once with SeriesLines; grey zero
lines (`plots/<plot>/axis/zero`); which plots have lines and their fixed y ranges."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.plot_series import GREY, PLANNED_WIDTH, PLOTS, PlotLine, y_range
from humanoid_walk.output.recorded_events import Event, event_kinds
from humanoid_walk.output.rerun_columns import time_column


def _legend_rows(lines: Sequence[PlotLine], events: Sequence[Event]) -> dict[str, int]:
    """Legend entries per plot that has lines: its lines, its zero line, and on the force plot one
    per event kind (the event markers)."""
    rows: dict[str, int] = {}
    for line in lines:
        rows[line.plot] = rows.get(line.plot, 0) + 1
    for key in rows:
        rows[key] += int(PLOTS[key].zero_line) + (len(event_kinds(events)) if key == "forces" else 0)
    return rows


def plot_layout(lines: Sequence[PlotLine], events: Sequence[Event] = ()
                ) -> tuple[list[str], dict[str, tuple[float, float] | None]]:
    """The plots that have lines and their fixed y ranges (room for the legend above the data)."""
    rows = _legend_rows(lines, events)
    ranges = {key: y_range([ln for ln in lines if ln.plot == key], PLOTS[key], n) for key, n in rows.items()}
    return list(rows), ranges


def log_plots(rec: rr.RecordingStream, t_s: np.ndarray, lines: Sequence[PlotLine]) -> None:
    """Every line's values at the times `t_s` (T,), s, and its style; then the zero lines."""
    tcol = time_column(t_s)
    for line in lines:
        path = f"plots/{line.path}"
        rec.send_columns(path, indexes=[tcol], columns=rr.Scalars.columns(scalars=line.values))
        style = {"interpolation_mode": rr.components.InterpolationMode.StepAfter} if line.step else {}
        rec.log(path, rr.SeriesLines(colors=[line.color], names=[line.name], widths=[line.width], **style),
                static=True)
    if len(t_s):
        _log_zero_lines(rec, (float(t_s[0]), float(t_s[-1])), {line.plot for line in lines})


def _log_zero_lines(rec: rr.RecordingStream, span_s: tuple[float, float], plots: set[str]) -> None:
    """A grey line at zero over the run's time span, s, in each of `plots` that has one."""
    ends = time_column(np.array(span_s))
    for key in sorted(k for k in plots if PLOTS[k].zero_line):
        rec.send_columns(f"plots/{key}/axis/zero", indexes=[ends], columns=rr.Scalars.columns(scalars=[0.0, 0.0]))
        rec.log(f"plots/{key}/axis/zero", rr.SeriesLines(colors=[GREY], names=[PLOTS[key].zero_name],
                                                         widths=[PLANNED_WIDTH]), static=True)
