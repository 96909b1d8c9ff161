"""A run's log made ready for the recording, in the process that has the MuJoCo model: the log
checked against the model, and the world poses of the drawn bodies at the ticks with a finite
qpos (the recording child has neither mujoco nor the model)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk.output.lazy_modules import mujoco
from humanoid_walk.output.rerun_columns import finite_rows
from humanoid_walk.output.robot_scene import RobotScene, log_body_poses
from humanoid_walk.output.run_log import RunLog


@dataclass
class BodyPoses:
    """The poses of a `RobotScene`'s bodies: `rows` (N,) the ticks with a finite qpos, `pos_m`
    (N, B, 3) world positions, m, `quat_wxyz` (N, B, 4) world orientations at those ticks."""

    rows: np.ndarray
    pos_m: np.ndarray
    quat_wxyz: np.ndarray


def check_run_log(model: mujoco.MjModel, log: RunLog) -> None:
    """ValueError naming the field when `log` does not fit `model` or its own tick count."""
    t_s = np.asarray(log.t_s, dtype=float).reshape(-1)
    n = len(t_s)
    if np.asarray(log.qpos).shape != (n, model.nq):
        raise ValueError(f"RunLog.qpos has shape {np.asarray(log.qpos).shape}, expected ({n}, {model.nq})")
    for name, col in log.series.items():
        if len(col) != n:
            raise ValueError(f"RunLog.series[{name!r}] has {len(col)} rows, expected {n}")
    if log.support_polygons and len(log.support_polygons) != n:
        raise ValueError(f"RunLog.support_polygons has {len(log.support_polygons)} entries, expected {n}")
    regions = log.capture_regions_xy_m
    if regions is not None and np.shape(regions) != (n, 4, 2):
        raise ValueError(f"RunLog.capture_regions_xy_m has shape {np.shape(regions)}, expected ({n}, 4, 2)")
    if n and not np.all(np.diff(t_s) >= 0):
        raise ValueError("RunLog.t_s is not non-decreasing")


def recorded_body_poses(model: mujoco.MjModel, log: RunLog, scene: RobotScene) -> BodyPoses:
    """`log` checked (`check_run_log`), and the poses of `scene`'s bodies at its ticks with a
    finite qpos (the log's own body poses when it has them, see `log_body_poses`)."""
    check_run_log(model, log)
    qpos = np.asarray(log.qpos, dtype=float)
    rows = np.flatnonzero(finite_rows(qpos)) if len(qpos) else np.zeros(0, dtype=int)
    pos, quat = log_body_poses(model, log, rows, scene.bodies)
    return BodyPoses(rows, pos, quat)
