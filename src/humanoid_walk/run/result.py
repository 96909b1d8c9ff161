"""The result of a run (standing or walking): its columns, metrics and what the outputs need."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class RunResult:
    columns: dict
    metrics: dict
    fell: bool
    failure: str | None = None
    """Why the run could not finish (numerical failure), None otherwise."""
    log: object = None
    """record.RunLog of the run, for the recording and the video (None if not buffered)."""
    mj_model: object = None
    """The simulated mujoco.MjModel (for the recording and the video)."""
