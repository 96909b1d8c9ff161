"""The report has the sections of the parts that ran, in the parts' order, and their rows."""

from __future__ import annotations

from humanoid_walk.experiments.bench_report import markdown
from humanoid_walk.experiments.bench_results import Bench, RobotBench

PAPER_ROWS = [{"method": "pzcsa", "window": 322, "offline_sps": 2.5e6, "tick_us": 4.25, "tick_us_median": 4.5,
               "first_ms": 1.5},
              {"method": "zpetc", "window": 3, "offline_sps": 9e6, "tick_us": 1.0, "tick_us_median": 1.25,
               "first_ms": 0.25}]
FOOTSTEP_ROWS = [{"method": "pzcsa", "window": 322, "us_per_tick": 5.0, "first_tick_ms": 2.0,
                  "batch_us_per_tick": 0.5}]
PLACO = {"method": "placo", "us_per_tick": 3.0, "plan_ms": 40.0, "replan_ms_mean": 20.0, "replan_ms_max": 30.0,
         "replans": 4, "replans_failed": 1, "us_per_tick_replanning": 90.0}


def _headings(text: str, level: str = "## ") -> list[str]:
    return [ln for ln in text.splitlines() if ln.startswith(level)]


def test_pattern_part_alone():
    bench = Bench(parts=("pattern",), robots=[RobotBench(robot="g1", patterns=FOOTSTEP_ROWS)],
                  paper_patterns=PAPER_ROWS, command="humanoid-walk bench --part pattern", cpu=0, seconds=3.0)
    text = markdown(bench)
    assert text.startswith("# Benchmark: cost per control tick")
    assert "Command: `humanoid-walk bench --part pattern` (" in text and "parts: pattern." in text
    assert _headings(text) == ["## Pattern generators", "## Targets"]
    assert _headings(text, "### ") == ["### Streaming on the robots' footsteps",
                                       "### The paper's parameters: offline and streaming"]
    assert "| g1 | pzcsa | 322 | 5.00 | 2.00 | 0.50 |" in text
    assert "| advanced PZCSA (`pzcsa`) | 322 | 2.5e+06 | 4.25 (4.50) | 1.50 |" in text
    assert "| ZPETC (`zpetc`) | 3 | 9e+06 | 1.00 (1.25) | 0.25 |" in text
    assert text.endswith("\n") and not text.endswith("\n\n")


def test_placo_part_alone():
    scenarios = [{"scenario": "forward", "steps": 8, "plan_ms": 50.0, "qp_ms": 40.0, "replans_ms": [],
                  "step_us": 2.0},
                 {"scenario": "sudden-change", "steps": 9, "plan_ms": 55.0, "qp_ms": 45.0, "replans_ms": [21.0, 22.5],
                  "step_us": 2.5}]
    bench = Bench(parts=("placo",), robots=[RobotBench(robot="talos", placo=PLACO, placo_scenarios=scenarios)],
                  paper_patterns=None, command="x", cpu=None, seconds=1.0)
    text = markdown(bench)
    assert _headings(text) == ["## PlaCo's walk pattern generator"]
    assert "| talos | 40.0 | 3.00 | 20.0 / 30.0 (4 replans, 1 failed) | 90.0 |" in text
    assert "| talos | forward | 8 | 50.0 | 40.0 | - | 2.0 |" in text
    assert "| talos | sudden-change | 9 | 55.0 | 45.0 | 21.0, 22.5 | 2.5 |" in text
