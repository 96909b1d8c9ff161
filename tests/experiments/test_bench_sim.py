"""The sim part: standing against the raw physics, and the per-call table beside it."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments.bench_sim import sim_costs


@pytest.mark.sim
def test_sim_costs(talos_forward):
    _, robot, _ = talos_forward
    s = sim_costs(robot, seconds=0.2, repeat=1, number=20)
    assert s["seconds"] == 0.2 and s["substeps"] == 2 and s["dof"] == len(robot.mj.joint_names)
    assert s["raw_rtf"] > 0 and s["stand_rtf"] > 0 and s["placo_ms"] > 0
    assert s["timestep_s"] == robot.mj.model.opt.timestep and s["mass_kg"] == robot.mj.mass_kg
    assert len(s["costs"]) == 7 and s["ncon"] >= 4  # the per-call table of `bench_micro.call_costs`
