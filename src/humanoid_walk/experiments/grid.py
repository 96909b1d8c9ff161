"""Grids of runs (scenario x robot x method x stabilizer ...) in worker processes, for tables.

Each worker builds a robot once and runs `walk.run_walk` without recording; a row is the run's
metrics (a fall or a failure is a row too, never an exception).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from humanoid_walk.config import RunConfig

_ROBOTS: dict = {}


def run_one(spec: dict) -> dict:
    """Run one configuration: spec has robot, scenario, method, stabilizer (bool) and optional
    `overrides` {section: {key: value}}. Returns the metrics without the parameter block."""
    from humanoid_walk.errors import RunFailed, UserError
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.run.walk import run_walk

    cfg = RunConfig(robot=spec["robot"], scenario=spec["scenario"])
    cfg.pattern.method = spec.get("method", "pzcsa")
    cfg.stabilizer.enabled = bool(spec.get("stabilizer", True))
    for section, values in spec.get("overrides", {}).items():
        target = getattr(cfg, section)
        for key, value in values.items():
            setattr(target, key, value)
    key = (cfg.robot, cfg.sim.timestep_s, cfg.model_error.mass_scale)
    try:
        if key not in _ROBOTS:
            _ROBOTS[key] = build_robot(cfg.robot, cfg)
        robot = _ROBOTS[key]
        sc = load_scenario(cfg.scenario, robot.desc, cfg.sim.control_dt_s)
        if spec.get("push") is not None:
            base = sc.push or cfg.push
            sc = dataclasses.replace(sc, push=dataclasses.replace(base, **spec["push"]))
        m = run_walk(cfg, sc, robot).metrics
    except (UserError, RunFailed) as exc:
        m = {"robot": cfg.robot, "scenario": cfg.scenario, "method": cfg.pattern.method,
             "stabilizer": "on" if cfg.stabilizer.enabled else "off", "error": str(exc)}
    m = {k: v for k, v in m.items() if k != "parameters"}
    m["spec"] = {k: v for k, v in spec.items()}
    return m


def run_grid(specs: Iterable[dict], processes: int | None = None, progress: bool = True) -> list[dict]:
    """Run every spec (in `processes` worker processes; default: the CPU count) in order."""
    specs = list(specs)
    processes = processes or os.cpu_count() or 1
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(specs), unit="run", leave=False)
    rows: list[dict] = []
    if processes == 1:
        for s in specs:
            rows.append(run_one(s))
            if bar is not None:
                bar.update()
    else:
        with ProcessPoolExecutor(processes) as pool:
            for row in pool.map(run_one, specs):
                rows.append(row)
                if bar is not None:
                    bar.update()
    if bar is not None:
        bar.close()
    return rows


def fmt_mm(v: float | None) -> str:
    return "-" if v is None else f"{1000 * v:.1f}"


def markdown_table(rows: list[dict], columns: list[tuple[str, str, Callable[[Any], str]]]) -> str:
    """A markdown table: columns are (header, metrics key, formatter)."""
    head = "| " + " | ".join(h for h, _, _ in columns) + " |"
    sep = "|" + "|".join("---" for _ in columns) + "|"
    body = ["| " + " | ".join(f(r.get(k)) for _, k, f in columns) + " |" for r in rows]
    return "\n".join([head, sep, *body])


def stopped(row: dict) -> bool:
    """The run did not walk to its end: it fell, or it failed (infeasible IK, numerical failure)."""
    return bool(row.get("fell") or row.get("failed"))


def outcome(row: dict) -> str:
    """'no', '**fell**' or '**failed**' (markdown), '-' without metrics."""
    if row.get("failed"):
        return "**failed**"
    if row.get("fell") is None:
        return "-"
    return "**fell**" if row["fell"] else "no"
