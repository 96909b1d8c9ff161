"""The run's event log: typed events in the order added, plain (t, kind, text) tuples to read."""

from __future__ import annotations

import pytest

from humanoid_walk.events import EVENT_KINDS, Event, EventLog


def test_events_keep_their_order_and_read_as_tuples():
    log = EventLog()
    log.add(1.1, "liftoff", "step 1: left foot lifts off")
    log.add(0.5, "push", "80 N left for 0.1 s")  # added later, kept later: the log does not sort
    assert len(log) == 2
    (t, kind, text), second = log.as_list()
    assert (t, kind, text) == (1.1, "liftoff", "step 1: left foot lifts off")
    assert second == Event(0.5, "push", "80 N left for 0.1 s") and second.kind == "push"
    assert log.of_kind("push") == [second]
    assert [e.t_s for e in log] == [1.1, 0.5]


def test_an_unknown_kind_is_a_programming_error():
    with pytest.raises(ValueError, match="unknown event kind 'jump'"):
        EventLog().add(0.0, "jump", "?")  # type: ignore[arg-type]
    assert set(EVENT_KINDS) == {"liftoff", "touchdown", "replan", "adapt", "push", "fall", "failure"}
