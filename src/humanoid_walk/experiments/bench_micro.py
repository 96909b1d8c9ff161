"""Micro-benchmarks: the cost of one call of each simulation and measurement function on a
standing robot (the sim part's per-call table). Every call the benchmark times one by one is
here, so that a change to those functions touches this module alone.
"""

from __future__ import annotations

import timeit
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from humanoid_walk.sim.trace import Trace

SETTLE_TICKS = 400
"""Control ticks the robot stands, its targets held, before the calls are timed."""


@dataclass(frozen=True)
class CallCosts:
    """Microseconds per call, by label (in the report's order), and the simulation they ran on."""

    costs_us: dict[str, float]
    ncon: int
    """MuJoCo contacts once every call was timed."""
    substeps: int
    """Physics steps per control tick."""


def best_us(fn: Callable[[], object], number: int = 2000, repeat: int = 5) -> float:
    """Best microseconds per call of `fn()` over `repeat` batches of `number` calls."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def _add_one_tick(trace: Trace) -> None:
    """One `Trace.add` into a one-row trace (its row rewritten at every call)."""
    trace.n = 0
    trace.add()


def call_costs(robot, control_dt_s: float, number: int = 2000) -> CallCosts:
    """Each call's best cost over batches of `number` calls, on a fresh simulation of `robot`
    standing (SETTLE_TICKS ticks, targets held); the calls run in the table's order on the one
    simulation, so that each finds the state the previous ones left."""
    import mujoco

    from humanoid_walk.measure.contact import trace_tick_contacts
    from humanoid_walk.measure.cross_checks import foot_wrenches_from_contacts
    from humanoid_walk.sim.simulation import Simulation
    from humanoid_walk.sim.trace import Trace

    m = robot.mj.model
    sim = Simulation(robot.mj, control_dt_s)
    hold = sim.data.ctrl.copy()
    for _ in range(SETTLE_TICKS):
        sim.advance(hold)
    d = sim.data
    mujoco.mj_forward(m, d)
    adr = list(robot.mj.contact_sensor_adr)
    trace = Trace(sim, 1)
    costs = {
        "mj_step (one physics step)": best_us(lambda: mujoco.mj_step(m, d), number),
        "mj_forward": best_us(lambda: mujoco.mj_forward(m, d), number),
        "Simulation.advance (one control tick, the loop's path)": best_us(lambda: sim.advance(hold), number),
        "Trace.add (raw copies of one tick)": best_us(lambda: _add_one_tick(trace), number),
        "trace_tick_contacts (the loop's feedback: forces, CoPs, ZMP)": best_us(
            lambda: trace_tick_contacts(trace, 0), number),
        "contact sensors: read both feet's sensordata": best_us(
            lambda: (d.sensordata[adr[0]:adr[0] + 10].copy(), d.sensordata[adr[1]:adr[1] + 10].copy()), number),
        "contact loop: foot_wrenches_from_contacts": best_us(lambda: foot_wrenches_from_contacts(robot.mj, d), number),
    }
    return CallCosts(costs_us=costs, ncon=int(d.ncon), substeps=sim.n_substeps)
