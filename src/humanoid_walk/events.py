"""A run's events: what happened when, for the recording's Events view and the run's story.

Every stage that has something to tell (the step events, the plan feed's replans and
adaptations, the pushes, the loop's fall or failure) adds to one `EventLog`; the outputs read
its `Event`s, which are plain (t_s, kind, text) tuples.
"""

from __future__ import annotations

from typing import Literal, NamedTuple, get_args

EventKind = Literal["liftoff", "touchdown", "replan", "adapt", "push", "fall", "failure"]
EVENT_KINDS: tuple[str, ...] = get_args(EventKind)


class Event(NamedTuple):
    """One event: its simulated time (s), its kind and a sentence for a person."""

    t_s: float
    kind: EventKind
    text: str


class EventLog:
    """The events of one run, in the order they were added."""

    def __init__(self) -> None:
        self._events: list[Event] = []

    def add(self, t_s: float, kind: EventKind, text: str) -> None:
        if kind not in EVENT_KINDS:
            raise ValueError(f"unknown event kind {kind!r} (known: {', '.join(EVENT_KINDS)})")
        self._events.append(Event(float(t_s), kind, str(text)))

    def __iter__(self):
        return iter(self._events)

    def __len__(self) -> int:
        return len(self._events)

    def of_kind(self, kind: EventKind) -> list[Event]:
        return [e for e in self._events if e.kind == kind]

    def as_list(self) -> list[Event]:
        """A copy of the events, for the run's log."""
        return list(self._events)
