"""One robot's benchmark on short runs: every part measured, and a report section per part.
Nothing here checks how fast anything is: timings depend on the machine."""

from __future__ import annotations

import dataclasses
import math
import re

import pytest

from humanoid_walk.experiments import bench
from humanoid_walk.experiments.bench_patterns import paper_pattern_costs
from humanoid_walk.experiments.bench_report import markdown
from humanoid_walk.experiments.bench_results import Bench
from humanoid_walk.experiments.bench_stages import LAPS


@pytest.mark.sim
def test_report_has_a_section_per_part():
    paper_rows = paper_pattern_costs(n_offline=5000, n_ticks=200, repeat=1)
    r = bench.bench_robot("talos", duration_s=0.5, repeat=1, profile=False, whole_run=False, all_methods=False,
                          sim_calls=20, placo_scenarios=["forward"])
    assert r.loop.replay_matches
    text = markdown(Bench(parts=bench.PARTS, robots=[r], paper_patterns=paper_rows,
                          command="humanoid-walk bench --duration 0.5", cpu=None, seconds=1.0))
    headings = [ln for ln in text.splitlines() if ln.startswith("## ")]
    assert headings == ["## Whole run against the physics floor", "## Per control tick, by stage (microseconds)",
                        "## Where the time goes", "## Simulation layer: standing against the raw physics",
                        "## Pattern generators", "## PlaCo's walk pattern generator", "## Targets"]
    for _, label in LAPS:  # a row per stage
        assert f"| {label}" in text, label
    stage = re.search(r"\| \*\*loop: sum of the stages\*\* \| (\d+) ticks \| \*\*([\d.]+)\*\*", text)
    assert stage and int(stage[1]) == 100 and math.isclose(float(stage[2]), r.loop.stages.loop_us, abs_tol=0.05)
    assert "Replay ends in the run's state: yes" in text and "advanced PZCSA streaming" in text
    assert "nan" not in text.lower() and "issue" not in text.lower()
    # one part alone: only its section
    loop_only = dataclasses.replace(r, sim=None, patterns=None, placo=None, placo_scenarios=None)
    text = markdown(Bench(parts=("loop",), robots=[loop_only], paper_patterns=None, command="x",
                          cpu=None, seconds=1.0))
    assert "## Simulation layer" not in text and "## Pattern generators" not in text and "## Targets" in text
