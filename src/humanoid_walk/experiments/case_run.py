"""One sweep case in a worker: its run, what it keeps on disk, and its outcome as a results row.

Runs in the workers of every engine: a task is plain data (the case's config as a table), the
worker keeps its built robots between tasks, and anything a run raises becomes an `error` outcome
(the sweep goes on).
"""

from __future__ import annotations

import contextlib
import os
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_walk.runner.status import STATUSES, run_status, status_reason

__all__ = ["STATUSES", "CaseOutcome", "CaseTask", "outcome", "run_case"]

SAVE_CHOICES = ("metrics", "timeseries", "all")
"""What each run keeps in DIR/runs/<case_id>/: metrics.json and config.toml; and
timeseries.parquet; or the whole run folder with its recording."""


THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                    "NUMEXPR_NUM_THREADS", "VECLIB_MAXIMUM_THREADS")


@dataclass(frozen=True)
class CaseTask:
    case_id: str
    config: dict[str, Any]
    """The case's RunConfig as a table (`RunConfig.to_dict`)."""
    save: str = "metrics"
    runs_dir: str | None = None
    """DIR/runs, where the case's folder goes (None: nothing on disk)."""


@dataclass(frozen=True)
class CaseOutcome:
    case_id: str
    status: str
    """One of STATUSES (`runner.status`): ok, zmp_outside, incomplete, fell, failed, or error
    (raised, or its worker died)."""
    error: str | None = None
    metrics: dict[str, Any] = field(default_factory=dict)


@contextlib.contextmanager
def one_thread_environment() -> Iterator[None]:
    """The thread variables at 1 in this process's environment while the block starts worker
    processes (which inherit it before any import of theirs), then as they were."""
    old = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    os.environ.update({name: "1" for name in THREAD_VARIABLES})
    try:
        yield
    finally:
        for name, value in old.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def pin_threads() -> None:
    """One BLAS/OpenMP thread per worker (the workers are the parallelism); before numpy loads."""
    for name in THREAD_VARIABLES:
        os.environ[name] = "1"
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return
    threadpool_limits(1)


def run_case(task: CaseTask, robots: Any) -> CaseOutcome:
    """Run one case with the worker's `robots` (a `runner.one_run.Robots`); never raises an Exception."""
    try:
        return _run(task, robots)
    except Exception as exc:  # noqa: BLE001 - any failure of one case is that case's outcome
        last = traceback.extract_tb(exc.__traceback__)[-1:]
        where = f" at {Path(last[0].filename).name}:{last[0].lineno}" if last else ""
        return CaseOutcome(task.case_id, "error", f"{type(exc).__name__}: {exc}{where}")


def _run(task: CaseTask, robots: Any) -> CaseOutcome:
    from humanoid_walk.config import RunConfig
    from humanoid_walk.output.files import _jsonable

    cfg = RunConfig.from_dict(task.config, where=f"case {task.case_id}")
    folder = Path(task.runs_dir) / task.case_id if task.runs_dir else None
    if folder is not None and task.save == "all":
        from humanoid_walk.runner.run_folder import execute

        metrics = execute(cfg, folder)
    else:
        from humanoid_walk.runner.one_run import simulate

        result = simulate(cfg, robots)
        metrics = _jsonable(result.metrics)
        if folder is not None:
            _keep(folder, cfg, metrics, result.columns if task.save == "timeseries" else None)
    return outcome(task.case_id, metrics)


def outcome(case_id: str, metrics: dict[str, Any]) -> CaseOutcome:
    """The outcome of a finished run: its metrics' status (`runner.status.run_status`, the one
    that metrics.json carries) and, when not ok, why."""
    status = metrics.get("status") or run_status(metrics)
    if status == "failed":
        return CaseOutcome(case_id, status, str(metrics.get("failure")), metrics)
    if status == "fell":
        return CaseOutcome(case_id, status, str(metrics.get("fall_reason")), metrics)
    return CaseOutcome(case_id, status, None if status == "ok" else status_reason(metrics), metrics)


def _keep(folder: Path, cfg: Any, metrics: dict, columns: dict | None) -> None:
    from humanoid_walk.output.files import atomic_dir, write_json, write_parquet

    with atomic_dir(folder) as tmp:
        write_json(tmp / "metrics.json", metrics)
        (tmp / "config.toml").write_text(cfg.to_toml())
        if columns is not None:
            write_parquet(tmp / "timeseries.parquet", columns)
