"""Pushes on the trunk: each started at its control tick as a world-frame force held for its duration;
any number per run, any direction, several at one tick adding up."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.config import PushConfig
from humanoid_walk.events import EventLog
from humanoid_walk.runner.push_schedule import PushSchedule

DT = 0.005


class FakeSimulation:
    """Records apply_external_force calls (the only part of Simulation a PushSchedule uses)."""

    def __init__(self):
        self.calls = []

    def apply_external_force(self, body, force, until_time_s):
        self.calls.append((body, tuple(force), until_time_s))


def _run(pushes, n_ticks=1000):
    sim, events = FakeSimulation(), EventLog()
    schedule = PushSchedule(pushes, "torso", DT)
    ticks = []
    for k in range(n_ticks):
        before = len(sim.calls)
        schedule.apply_due(k, sim, events)
        ticks += [k] * (len(sim.calls) - before)
    return sim.calls, events.as_list(), ticks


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


def test_two_pushes_at_one_tick_are_both_applied_each_with_its_event():
    pushes = [PushConfig(force_n=100.0, duration_s=0.1, time_s=1.0, direction="forward"),
              PushConfig(force_n=100.0, duration_s=0.2, time_s=1.0, direction_deg=90.0),
              PushConfig(force_n=40.0, duration_s=0.1, time_s=2.0, direction_deg=225.0)]
    calls, events, ticks = _run(pushes)
    assert ticks == [200, 200, 400]
    assert [c[1] for c in calls] == [pytest.approx(f, abs=1e-6) for f in
                                     [(100.0, 0.0, 0.0), (0.0, 100.0, 0.0), (-28.284271, -28.284271, 0.0)]]
    assert [c[2] for c in calls] == pytest.approx([1.1, 1.2, 2.1])
    assert events == [(1.0, "push", "100 N forward for 0.1 s"), (1.0, "push", "100 N at 90 deg for 0.2 s"),
                      (2.0, "push", "40 N at 225 deg for 0.1 s")]


@pytest.mark.sim
def test_overlapping_pushes_add_up_on_the_trunk_and_each_ends_at_its_time():
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.sim.simulation import Simulation

    robot = build_robot("g1")
    sim = Simulation(robot.mj, DT)
    trunk = robot.mj.model.body(robot.mj.trunk_body)
    schedule = PushSchedule([PushConfig(force_n=20.0, duration_s=0.02, time_s=0.05, direction="forward"),
                             PushConfig(force_n=10.0, duration_s=0.04, time_s=0.05, direction_deg=90.0),
                             PushConfig(force_n=5.0, duration_s=0.005, time_s=0.06, direction="backward")],
                            trunk.name, DT)
    hold, events, applied = sim.data.ctrl.copy(), EventLog(), []
    for k in range(30):
        schedule.apply_due(k, sim, events)
        sim.advance(hold)
        applied.append(sim.data.xfrc_applied[trunk.id].copy())  # the force of tick k's last physics step
    applied = np.array(applied)
    assert len(events) == 3
    np.testing.assert_allclose(applied[:, 2:], 0.0)  # horizontal forces, no torque
    expected = {9: (0, 0), 10: (20, 10), 11: (20, 10), 12: (15, 10), 13: (20, 10), 14: (0, 10), 17: (0, 10), 18: (0, 0)}
    for k, force in expected.items():  # the backward push for 0.06-0.065 s, forward 0.05-0.07 s, left 0.05-0.09 s
        np.testing.assert_allclose(applied[k, :2], force, atol=1e-9, err_msg=f"tick {k}")
    np.testing.assert_allclose(applied[18:], 0.0)
