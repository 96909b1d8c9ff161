"""The per-call micro-benchmarks run on a robot standing on both feet, every call in the table."""

from __future__ import annotations

import math

import pytest

from humanoid_walk.experiments.bench_micro import best_us, call_costs


def test_best_us_is_per_call():
    calls = []
    us = best_us(lambda: calls.append(1), number=10, repeat=3)
    assert len(calls) == 30 and us > 0 and math.isfinite(us)


@pytest.mark.sim
def test_call_costs(talos_forward):
    cfg, robot, _ = talos_forward
    c = call_costs(robot, cfg.sim.control_dt_s, number=20)
    assert c.substeps == 2
    assert c.ncon >= 4  # standing on both feet
    assert list(c.costs_us)[:3] == ["mj_step (one physics step)", "mj_forward",
                                    "Simulation.advance (one control tick, the loop's path)"]
    assert len(c.costs_us) == 7  # the per-tick SimState readout and measure_zmp are gone with that path
    assert "trace_tick_contacts (the loop's feedback: forces, CoPs, ZMP)" in c.costs_us
    assert all(v > 0 and math.isfinite(v) for v in c.costs_us.values())
