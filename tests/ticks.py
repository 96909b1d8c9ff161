"""A Simulation driven the way the run loops drive it (servo targets, `advance`, each tick copied
into a `Trace`, the fall check), with the per-row readouts the tests check."""

from __future__ import annotations

import numpy as np

from humanoid_walk.measure.contact import TickContacts, trace_tick_contacts
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace


class Ticks:
    """Row 0 is the simulation's state when made; `step` adds one row per control tick."""

    def __init__(self, sim: Simulation, capacity: int = 4001) -> None:
        self.sim = sim
        self.trace = Trace(sim, capacity)
        self.trace.add()
        self.fall = sim.check_fall()

    def step(self, q: np.ndarray, qd: np.ndarray | None = None, tau: np.ndarray | None = None) -> int:
        """One control tick with joint targets q (rad), velocities qd and torques tau; its row."""
        zero = np.zeros_like(q)
        self.sim.advance(self.sim.servo_ctrl(q, zero if qd is None else qd, zero if tau is None else tau))
        row = self.trace.add()
        self.fall = self.sim.check_fall()
        return row

    @property
    def last(self) -> int:
        return self.trace.n - 1

    def force(self, row: int) -> np.ndarray:
        """(2, 3) ground force on each foot."""
        return self.trace.contact_row(row)[:, 1:4]

    def contact_count(self, row: int) -> list[int]:
        return self.trace.contact_row(row)[:, 0].astype(int).tolist()

    def contacts(self, row: int) -> TickContacts:
        return trace_tick_contacts(self.trace, row)
