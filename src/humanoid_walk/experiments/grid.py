"""Grids of runs given as specs, for the studies that search (robustness's push bisection) or
compare against a snapshot (metrics_snapshot): the sweep engine's warm workers under a spec form.

A spec is {robot, scenario, method, stabilizer (bool), overrides {section: {key: value}}, push
{force_n, duration_s, time_s, direction | direction_deg}, pushes [{...}, ...]}: `push` (keys on
top of the scenario's first push, or of the configuration's) replaces all of the scenario's pushes
with one, and `pushes` (each on top of the configuration's push) with any number, which a
configuration key cannot do; a `direction` given without `direction_deg` drops the base's angle.
A spec's push is read by `PushConfig.from_dict` with the run configuration's rule (force_n >= 0;
0 is no push), since it lies on top of one.
A row is the run's metrics without the parameter block, plus the spec; a fall, a failure or an
error is a row too, never an exception.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from typing import Any

from humanoid_walk.config import PushConfig, RunConfig, config_with
from humanoid_walk.errors import RunFailed, UserError
from humanoid_walk.experiments.case_run import CaseOutcome, CaseTask
from humanoid_walk.validators import table


def spec_config(spec: dict[str, Any]) -> RunConfig:
    """The validated configuration of a spec (UserError naming a bad key or value)."""
    options: dict[str, Any] = {"robot": spec["robot"], "scenario": spec["scenario"],
                               "pattern.method": spec.get("method", "pzcsa"),
                               "stabilizer.enabled": bool(spec.get("stabilizer", True))}
    options.update(spec.get("overrides", {}))
    return config_with(options, where=f"spec {spec}")


def spec_pushes(spec: dict[str, Any], own: tuple[PushConfig, ...], cfg_push: PushConfig) -> tuple[PushConfig, ...]:
    """The pushes of a spec's run: `own` (the scenario's) unless the spec has `push` or `pushes`."""
    where = f"spec {spec}"
    one, many = spec.get("push"), spec.get("pushes")
    if one is not None and many is not None:
        raise UserError(f"{where}: give push or pushes, not both")
    if one is not None:
        return (_spec_push(one, own[0] if own else cfg_push, f"{where}: push"),)
    if many is None:
        return own
    if not isinstance(many, (list, tuple)):
        raise UserError(f"{where}: pushes must be a list of tables, got {many!r}")
    return tuple(_spec_push(d, cfg_push, f"{where}: pushes[{i}]") for i, d in enumerate(many))


def _spec_push(keys: Any, base: PushConfig, where: str) -> PushConfig:
    """`base` with the spec's `keys` on top, validated."""
    table(keys, where)
    data = {k: v for k, v in dataclasses.asdict(base).items() if v is not None}
    if "direction" in keys and "direction_deg" not in keys:
        data.pop("direction_deg", None)
    return PushConfig.from_dict({**data, **keys}, where)


def run_one(spec: dict[str, Any], robots: Any = None) -> dict[str, Any]:
    """Run one spec (in this process; `robots` a `runner.one_run.Robots` kept between calls)."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.description import load_robot
    from humanoid_walk.runner.one_run import Robots
    from humanoid_walk.runner.status import run_status
    from humanoid_walk.runner.walk import run_walk

    cfg = None
    try:
        cfg = spec_config(spec)
        sc = load_scenario(cfg.scenario, load_robot(cfg.robot), cfg.sim.control_dt_s)
        robot = (robots or Robots()).get(cfg, sc.world)
        sc = dataclasses.replace(sc, pushes=spec_pushes(spec, sc.pushes, cfg.push))
        m = run_walk(cfg, sc, robot).metrics
        m["status"] = run_status(m)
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
