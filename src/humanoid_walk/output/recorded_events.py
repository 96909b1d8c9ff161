"""The run's events in the recording: a TextLog at `events` (levels by kind), a marker per event
at zero on the force plot (`plots/forces/events/<kind>`, one shape and colour per kind), and the
changes of the text columns (`events/<column>`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk.output.entity_paths import path_part
from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.plot_series import BLACK, GREY, MAGENTA
from humanoid_walk.output.rerun_columns import time_column

Event = tuple[float, str, str]
"""(t_s, kind, text), as `RunLog.events` holds them."""

_EVENT_MARKERS = {"liftoff": "Up", "touchdown": "Down", "replan": "Diamond", "adapt": "Square", "fall": "Cross"}


_EVENT_LEVELS = {"liftoff": "INFO", "touchdown": "INFO", "replan": "WARN", "adapt": "WARN", "fall": "ERROR"}


_EVENT_COLORS = {"liftoff": (90, 90, 90), "touchdown": BLACK, "replan": (230, 120, 0), "adapt": MAGENTA,
                 "fall": (220, 0, 0)}
"""Greys for the step events (the force lines are blue and purple), colours for the rare ones (an
adaptation's, the adapted footsteps' colour)."""

TEXT_COLUMNS_PLOTTED = ("support", "support_planned")
"""Text columns the plots show as codes (see `plot_series.SUPPORT_CODES`), not logged as text."""


def event_kinds(events: Sequence[Event]) -> list[str]:
    """The kinds of `events`, sorted: one marker series each on the force plot."""
    return sorted({str(e[1]) for e in events})


def log_events(rec: rr.RecordingStream, events: Sequence[Event]) -> None:
    """The events in time order as a TextLog, and a marker series per kind on the force plot."""
    if not events:
        return
    ev = sorted(events, key=lambda e: float(e[0]))
    times = np.array([float(e[0]) for e in ev])
    rec.send_columns("events", indexes=[time_column(times)],
                     columns=rr.TextLog.columns(text=[f"{kind}: {text}" if text else kind for _, kind, text in ev],
                                                level=[_EVENT_LEVELS.get(kind, "INFO") for _, kind, _ in ev]))
    for kind in event_kinds(ev):
        sel = np.array([e[1] == kind for e in ev])
        path = f"plots/forces/events/{path_part(kind)}"
        rec.send_columns(path, indexes=[time_column(times[sel])],
                         columns=rr.Scalars.columns(scalars=np.zeros(sel.sum())))
        rec.log(path, rr.SeriesPoints(names=[kind], markers=[_EVENT_MARKERS.get(kind, "Circle")],
                                      colors=[_EVENT_COLORS.get(kind, GREY)], marker_sizes=[5.0]), static=True)


def log_text_columns(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray]) -> None:
    """Each text column of `series` (but the support phases) as a TextLog of its changes."""
    for column, values in series.items():
        arr = np.asarray(values)
        if arr.dtype.kind in "fiub" or column in TEXT_COLUMNS_PLOTTED:
            continue
        text = [str(v) for v in arr]
        rows = [i for i in range(len(text)) if i == 0 or text[i] != text[i - 1]]
        rec.send_columns(f"events/{path_part(column)}", indexes=[time_column(t_s[rows])],
                         columns=rr.TextLog.columns(text=[f"{column}: {text[i]}" for i in rows],
                                                    level=["DEBUG"] * len(rows)))
