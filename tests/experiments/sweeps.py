"""Shared test data of the sweep tests: a small sweep of short runs, and a runner whose worker dies
on one case."""

from __future__ import annotations

import os

SHORT_SWEEP = """
[base]
"sim.duration_s" = 1.5
[grid]
robot = ["talos", "g1"]
"pattern.method" = ["pzcsa", "preview"]
"""
"""Four cases of 300 ticks each (the standing start of `forward`)."""

TIMING = {"wall_time_s", "loop_wall_time_s", "real_time_factor", "wall_per_tick_us", "execute_wall_time_s"}
"""The metrics that measure the computer, not the walk."""


def crashing_runner(task, robots):
    """`case_run.run_case`, except that the worker process dies on G1 with preview control."""
    from humanoid_walk.experiments.case_run import run_case

    if task.config["robot"] == "g1" and task.config["pattern"]["method"] == "preview":
        os._exit(7)
    return run_case(task, robots)


def without_timing(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]
