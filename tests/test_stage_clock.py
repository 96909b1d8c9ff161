"""The walking loop's timing points: a StageClock books the time between laps to the stage that
ends; NO_CLOCK, every run's default but the benchmark's, books nothing."""

from __future__ import annotations

import inspect
from types import SimpleNamespace

import pytest

from humanoid_walk import stage_clock
from humanoid_walk.runner.walk import run_walk
from humanoid_walk.stage_clock import NO_CLOCK, NoClock, StageClock


@pytest.fixture
def fake_time(monkeypatch):
    """perf_counter returns the values the test pushes, in order."""
    times: list[float] = []
    monkeypatch.setattr(stage_clock, "time", SimpleNamespace(perf_counter=lambda: times.pop(0)))
    return times


def test_laps_accumulate_per_stage_and_tile_the_time(fake_time):
    fake_time += [10.0, 10.5, 10.75, 11.75, 12.0]
    clock = StageClock()          # 10.0
    clock.lap("plan")             # 10.5: 0.5 s of plan
    clock.lap("physics")          # 10.75
    clock.lap("plan")             # 11.75: 1.0 s more
    clock.lap("trace")            # 12.0
    assert clock.seconds == {"plan": 1.5, "physics": 0.25, "trace": 0.25}
    assert clock.laps == {"plan": 2, "physics": 1, "trace": 1}
    assert sum(clock.seconds.values()) == 12.0 - 10.0  # nothing falls between the laps


def test_restart_books_the_time_since_the_last_lap_nowhere(fake_time):
    fake_time += [0.0, 1.0, 5.0, 5.5]
    clock = StageClock()
    clock.lap("set-up")           # 1.0
    clock.restart()               # 5.0: 4 s outside the loop
    clock.lap("plan")             # 5.5
    assert clock.seconds == {"set-up": 1.0, "plan": 0.5}
    assert clock.laps == {"set-up": 1, "plan": 1}


def test_no_clock_does_nothing_and_is_the_default():
    assert NO_CLOCK.lap("physics") is None
    assert isinstance(NO_CLOCK, NoClock) and vars(NO_CLOCK) == {}  # no state to book into
    assert inspect.signature(run_walk).parameters["clock"].default is NO_CLOCK

