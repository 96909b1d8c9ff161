"""Pushes on the trunk: each started at its control tick as a world-frame force held for its duration."""

from __future__ import annotations

import pytest

from humanoid_walk.config import PushConfig
from humanoid_walk.run.push_schedule import PushSchedule

DT = 0.005


class FakeSimulation:
    """Records apply_external_force calls (the only part of Simulation a PushSchedule uses)."""

    def __init__(self):
        self.calls = []

    def apply_external_force(self, body, force, until_time_s):
        self.calls.append((body, tuple(force), until_time_s))


def _run(pushes, n_ticks=1000):
    sim, events = FakeSimulation(), []
    schedule = PushSchedule(pushes, "torso", DT)
    ticks = []
    for k in range(n_ticks):
        before = len(sim.calls)
        schedule.apply_due(k, sim, events)
        ticks += [k] * (len(sim.calls) - before)
    return sim.calls, events, ticks


def test_a_push_starts_at_its_tick_with_the_force_along_its_direction():
    calls, events, ticks = _run([PushConfig(force_n=120.0, duration_s=0.2, time_s=2.0, direction="left")])
    assert ticks == [400]
    assert calls == [("torso", (0.0, 120.0, 0.0), pytest.approx(2.2))]
    assert events == [(2.0, "push", "120 N left for 0.2 s")]


@pytest.mark.parametrize("direction, force", [("forward", (80.0, 0.0, 0.0)), ("backward", (-80.0, 0.0, 0.0)),
                                              ("left", (0.0, 80.0, 0.0)), ("right", (0.0, -80.0, 0.0))])
def test_each_direction_is_a_world_frame_unit_vector(direction, force):
    calls, _, _ = _run([PushConfig(force_n=80.0, duration_s=0.1, time_s=1.0, direction=direction)])
    assert calls == [("torso", force, pytest.approx(1.1))]


def test_a_push_between_ticks_starts_at_the_nearest_and_lasts_its_duration_from_there():
    calls, events, ticks = _run([PushConfig(force_n=50.0, duration_s=0.1, time_s=1.0026, direction="backward"),
                                 PushConfig(force_n=30.0, duration_s=0.05, time_s=3.5, direction="forward")])
    assert ticks == [201, 700]
    assert [c[2] for c in calls] == pytest.approx([201 * DT + 0.1, 3.55])
    assert [e[0] for e in events] == pytest.approx([1.005, 3.5])


def test_no_push_no_call():
    calls, events, _ = _run([])
    assert calls == [] and events == []
