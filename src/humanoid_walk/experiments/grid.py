"""Grids of runs given as specs, for the studies that search (robustness's push bisection) or
compare against a snapshot (metrics_snapshot): the sweep engine's warm workers under a spec form.

A spec is {robot, scenario, method, stabilizer (bool), overrides {section: {key: value}}, push
{force_n, duration_s, time_s, direction}}; `push` replaces the scenario's own push (or the
configuration's), which a configuration key cannot do. A row is the run's metrics without the
parameter block, plus the spec; a fall, a failure or an error is a row too, never an exception.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from typing import Any

from humanoid_walk.config import RunConfig, config_with
from humanoid_walk.errors import RunFailed, UserError
from humanoid_walk.experiments.case_run import CaseOutcome, CaseTask


def spec_config(spec: dict[str, Any]) -> RunConfig:
    """The validated configuration of a spec (UserError naming a bad key or value)."""
    options: dict[str, Any] = {"robot": spec["robot"], "scenario": spec["scenario"],
                               "pattern.method": spec.get("method", "pzcsa"),
                               "stabilizer.enabled": bool(spec.get("stabilizer", True))}
    options.update(spec.get("overrides", {}))
    return config_with(options, where=f"spec {spec}")


def run_one(spec: dict[str, Any], robots: Any = None) -> dict[str, Any]:
    """Run one spec (in this process; `robots` a `run.one_run.Robots` kept between calls)."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.run.one_run import Robots
    from humanoid_walk.run.walk import run_walk

    cfg = None
    try:
        cfg = spec_config(spec)
        robot = (robots or Robots()).get(cfg)
        sc = load_scenario(cfg.scenario, robot.desc, cfg.sim.control_dt_s)
        if spec.get("push") is not None:
            base = sc.pushes[0] if sc.pushes else cfg.push
            sc = dataclasses.replace(sc, pushes=(dataclasses.replace(base, **spec["push"]),))
        m = run_walk(cfg, sc, robot).metrics
    except (UserError, RunFailed) as exc:
        m = {"robot": spec["robot"], "scenario": spec["scenario"], "method": spec.get("method", "pzcsa"),
             "stabilizer": "on" if spec.get("stabilizer", True) else "off", "error": str(exc)}
    m = {k: v for k, v in m.items() if k != "parameters"}
    m["spec"] = dict(spec)
    return m


def _spec_runner(task: CaseTask, robots: Any) -> CaseOutcome:
    try:
        return CaseOutcome(task.case_id, "ok", None, run_one(task.config, robots))
    except Exception as exc:  # noqa: BLE001 - a spec that raises is that spec's row
        return CaseOutcome(task.case_id, "error", f"{type(exc).__name__}: {exc}")


def run_grid(specs: Iterable[dict], processes: int | None = None, progress: bool = True) -> list[dict]:
    """Every spec's row, in the order of `specs`, from `processes` warm workers (default: the cores);
    a worker that dies gives its spec a row with the reason in `error`."""
    from humanoid_walk.experiments.engines import default_workers
    from humanoid_walk.experiments.local_engine import LocalEngine
    from humanoid_walk.experiments.sweep import Progress

    specs = list(specs)
    tasks = [CaseTask(str(i), spec) for i, spec in enumerate(specs)]
    rows: list[dict | None] = [None] * len(specs)
    bar = Progress(len(specs), progress)
    try:
        for out in LocalEngine(processes or default_workers(), runner=_spec_runner).run(tasks):
            i = int(out.case_id)
            rows[i] = out.metrics or {**specs[i], "error": out.error, "spec": dict(specs[i])}
            bar.update("ok" if "error" not in rows[i] else "error")
    finally:
        bar.close()
    return rows  # type: ignore[return-value]
