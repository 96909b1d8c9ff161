"""The targets section says met or NOT met from the numbers, and is left out when no part with a
target ran."""

from __future__ import annotations

from humanoid_walk.experiments.bench_results import Bench, RobotBench
from humanoid_walk.experiments.bench_targets import TARGET_OFFLINE_SPS, TARGET_PZCSA_US, targets_markdown


def _paper_row(tick_us: float, offline_sps: float) -> dict:
    return {"method": "pzcsa", "window": 322, "offline_sps": offline_sps, "tick_us": tick_us,
            "tick_us_median": tick_us, "first_ms": 1.0}


def _bench(robots: list[RobotBench], paper: list[dict] | None) -> Bench:
    return Bench(parts=("pattern",), robots=robots, paper_patterns=paper, command="x", cpu=None, seconds=1.0)


def test_paper_targets_met_and_not_met():
    fast = targets_markdown(_bench([], [_paper_row(0.5 * TARGET_PZCSA_US, 2 * TARGET_OFFLINE_SPS)]))
    assert fast[:2] == ["## Targets", ""] and len(fast) == 3
    assert "(<= 10 us: met)" in fast[2] and "(>= 1e+06: met)" in fast[2]
    slow = targets_markdown(_bench([], [_paper_row(2 * TARGET_PZCSA_US, 0.5 * TARGET_OFFLINE_SPS)]))
    assert "(<= 10 us: NOT met)" in slow[2] and "(>= 1e+06: NOT met)" in slow[2]


def test_robot_pattern_target():
    rows = [{"method": "pzcsa", "window": 322, "us_per_tick": 12.5, "first_tick_ms": 1.0, "batch_us_per_tick": 1.0}]
    lines = targets_markdown(_bench([RobotBench(robot="g1", patterns=rows)], None))
    assert lines[2].startswith("- g1: advanced PZCSA streaming on its footsteps **12.50 us** per tick")
    assert "(<= 10 us: NOT met)" in lines[2]


def test_no_target_no_section():
    assert targets_markdown(_bench([RobotBench(robot="talos")], None)) == []
