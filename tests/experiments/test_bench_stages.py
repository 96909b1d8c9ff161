"""The loop's laps tile the run (every stage, one lap per tick or per whole-body period, adding up
to the loop) and the clock leaves the run unchanged. Nothing here checks how fast anything is:
timings depend on the machine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.experiments.bench_stages import FIXED_LAPS, LAPS, StageRun, time_stages
from humanoid_walk.runner.walk import run_walk
from humanoid_walk.stage_clock import StageClock

PER_TICK = ("physics", "trace")
PER_PERIOD = ("plan", "stabilizer", "feet", "ik", "feedforward", "servo ramp", "events", "feedback", "stepping")


def test_lap_names_are_the_loops_stages():
    names = [k for k, _ in LAPS]
    assert len(set(names)) == len(names)
    assert set(names) == set(FIXED_LAPS) | set(PER_TICK) | set(PER_PERIOD)


@pytest.mark.sim
def test_laps_tile_the_run(talos_forward):
    cfg, robot, sc = talos_forward
    r = time_stages(robot, cfg, sc)
    dt = cfg.sim.control_dt_s
    ticks = round(cfg.sim.duration_s / dt)
    periods = math.ceil(ticks / round(cfg.sim.whole_body_dt_s / dt))
    assert (r.ticks, r.periods, r.fell) == (ticks, periods, False)
    assert list(r.seconds) == [k for k, _ in LAPS]  # every stage, in loop order, nothing else
    assert r.laps == {"set-up": 1, "prepass": 1} | dict.fromkeys(PER_TICK, ticks) | dict.fromkeys(PER_PERIOD, periods)
    assert all(v > 0 for v in r.seconds.values())
    assert r.loop_names() == [k for k, _ in LAPS if k not in FIXED_LAPS]
    # the per-tick costs add up to the loop; the loop and the fixed laps to all the laps
    assert math.isclose(sum(r.per_tick_us().values()) * ticks, 1e6 * r.loop_s, rel_tol=1e-12)
    assert math.isclose(r.loop_s + r.fixed_s, r.laps_s, rel_tol=1e-12)
    for k, us in r.per_lap_us().items():
        assert math.isclose(us * r.laps[k], 1e6 * r.seconds[k], rel_tol=1e-12), k
    # the laps run inside the call: what is left is the result building after the loop
    assert 0 < r.result_s < r.call_s


@pytest.mark.sim
def test_the_clock_changes_nothing(talos_forward):
    cfg, robot, sc = talos_forward
    clock = StageClock()
    clock.restart()
    timed = run_walk(cfg, sc, robot, clock=clock)
    plain = run_walk(cfg, sc, robot)
    assert clock.laps["physics"] == plain.metrics["ticks"]
    for name, col in plain.columns.items():
        np.testing.assert_array_equal(np.asarray(timed.columns[name]), np.asarray(col), err_msg=name)


def test_a_run_stopped_in_its_prepass_has_no_cost_per_tick():
    """A run whose pre-pass fails (Romeo with ZPETC) has no tick: its per-tick figures are NaN,
    not a division by zero that would lose the whole report."""
    run = StageRun(robot="romeo", method="zpetc", ticks=0, sim_time_s=0.0,
                   seconds={"set-up": 0.01, "prepass": 0.2}, laps={"set-up": 1, "prepass": 1},
                   call_s=0.25, fell=False)
    assert math.isnan(run.loop_us) and run.per_tick_us() == {}
    assert run.fixed_s == pytest.approx(0.21)
