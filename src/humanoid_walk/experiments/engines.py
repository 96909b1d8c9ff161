"""The sweep engines by name: `local` (worker processes on this machine) and `ray` (actors on a
local or a remote Ray cluster, an optional dependency)."""

from __future__ import annotations

import os

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.sweep import Engine

ENGINES = ("local", "ray")


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def make_engine(name: str, workers: int | None = None, address: str | None = None,
                keep_open: bool = False) -> Engine:
    """The engine `name` with `workers` workers (default: the cores); `address` is a Ray cluster's
    (default: $RAY_ADDRESS, else a local Ray); `keep_open`: a Ray engine keeps its Ray between
    runs until its `close()` (a tuning study's trials)."""
    if workers is not None and workers < 1:
        raise UserError(f"--workers must be >= 1, got {workers}")
    if name == "local":
        if address:
            raise UserError("--address is for --engine ray")
        from humanoid_walk.experiments.local_engine import LocalEngine

        return LocalEngine(workers or default_workers())
    if name == "ray":
        from humanoid_walk.experiments.ray_engine import RayEngine

        return RayEngine(workers or default_workers(), address or os.environ.get("RAY_ADDRESS") or None,
                         keep_open=keep_open)
    raise UserError(f"unknown engine {name!r} (choose from {', '.join(ENGINES)})")
