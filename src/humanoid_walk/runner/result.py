"""The result of a run (standing or walking): its columns, metrics and what the outputs need."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import mujoco

    from humanoid_walk.output.run_log import RunLog


@dataclass
class RunResult:
    """What one run gives its caller, with no file written: the columns of timeseries.parquet,
    the metrics of metrics.json and, for the recording and the video, its `RunLog` and the
    simulated model. A fall or a numerical failure is a result too (`fell`, `failure`), not an
    exception, so that the run folder still shows what happened."""

    columns: dict[str, np.ndarray | list[str]]
    """timeseries.parquet's columns, in the file's order (each (T,))."""
    metrics: dict[str, object]
    """metrics.json's figures."""
    fell: bool
    failure: str | None = None
    """Why the run could not finish (numerical failure), None otherwise."""
    log: RunLog | None = None
    """The run's buffered series for the recording and the video (None if not buffered)."""
    mj_model: mujoco.MjModel | None = None
    """The simulated MuJoCo model (for the recording and the video)."""
