"""The events in a recording: the TextLog, the markers on the force plot, text columns."""

from __future__ import annotations

import numpy as np
import pytest
import rerun as rr

from humanoid_walk.output.plot_series import MAGENTA
from humanoid_walk.output.recorded_events import event_kinds
from humanoid_walk.output.recording import write_recording
from tests.output.small_scene import fabricated_log, read_entities, rgba_u32, small_model


@pytest.mark.sim
def test_adapt_events_are_logged_and_marked_as_the_other_events_are(stepped):
    _, _, ents = stepped
    texts = [t[0] for t in ents["/events"]["TextLog:text"]]
    levels = [lv[0] for lv in ents["/events"]["TextLog:level"]]
    i = texts.index("adapt: step 2 moved (20, 100) mm: capture point 4 mm outside the left sole")
    assert levels[i] == "WARN" and texts[i - 1].startswith("replan")  # in time order
    marker = ents["/plots/forces/events/adapt"]
    assert marker["Scalars:scalars"] == [[0.0]] and marker["SeriesPoints:names"] == [["adapt"]]
    assert marker["SeriesPoints:colors"] == [[rgba_u32(MAGENTA)]]  # the adapted footsteps' colour
    markers = {ents[f"/plots/forces/events/{k}"]["SeriesPoints:markers"][0][0] for k in ("adapt", "replan", "liftoff")}
    assert rr.components.MarkerShape.Square.value in markers and len(markers) == 3  # a marker of its own


def test_events_are_a_text_log_in_time_order_with_a_marker_per_kind(recorded):
    _, _, _, ents = recorded
    texts = [t[0] for t in ents["/events"]["TextLog:text"]]
    assert texts == ["liftoff: right", "touchdown: right", "replan: push at 0.9 s"]
    assert [lv[0] for lv in ents["/events"]["TextLog:level"]] == ["INFO", "INFO", "WARN"]
    assert ents["/plots/forces/events/touchdown"]["sim_time"] == [800_000_000]
    assert event_kinds([(0.9, "replan", ""), (0.5, "liftoff", "right"), (0.8, "liftoff", "left")]) == ["liftoff",
                                                                                                      "replan"]


def test_a_text_column_is_logged_where_it_changes(tmp_path):
    model = small_model()
    log = fabricated_log(model, n=20)
    log.series["mode"] = np.array(["walk"] * 5 + ["stop"] * 10 + ["walk"] * 5)
    path = tmp_path / "text.rrd"
    write_recording(path, model, log)
    ents = read_entities(path)
    assert [t[0] for t in ents["/events/mode"]["TextLog:text"]] == ["mode: walk", "mode: stop", "mode: walk"]
    assert ents["/events/mode"]["sim_time"] == [0, 25_000_000, 75_000_000]
    assert "/events/support" not in ents  # the support phases are plotted, not logged as text
