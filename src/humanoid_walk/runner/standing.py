"""The `stand` scenario: hold the nominal posture under the servos (no IK) and measure the run.

The same measurement path as walking: the loop only advances MuJoCo and copies its data into a
`Trace`; the ZMP, CoPs, support polygons and margins of the whole run come after the loop from
`measure_trace`, and the columns of timeseries.parquet from `trace_columns`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from humanoid_walk import __version__
from humanoid_walk.config import RunConfig
from humanoid_walk.errors import RunFailed
from humanoid_walk.events import Event
from humanoid_walk.measure.contact import measure_trace
from humanoid_walk.output.run_log import RunLog
from humanoid_walk.robot.robot import Robot
from humanoid_walk.runner.columns import trace_columns
from humanoid_walk.runner.result import RunResult
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace

DEFAULT_STAND_DURATION_S = 10.0


SETTLE_S = 1.0
"""Metrics of the standing still are taken after this time (the servos settle the posture)."""


def stand_duration(cfg: RunConfig, scenario_s: float | None = None) -> float:
    """Simulated seconds of a stand run: --duration, else the scenario's duration (`scenario_s`,
    the stand scenario's `duration_s`), else `DEFAULT_STAND_DURATION_S`."""
    if cfg.sim.duration_s is not None:
        return float(cfg.sim.duration_s)
    return DEFAULT_STAND_DURATION_S if scenario_s is None else float(scenario_s)


def run_stand(robot: Robot, cfg: RunConfig, progress: Callable[[float], None] | None = None,
              scenario_s: float | None = None) -> RunResult:
    """Simulate `stand_duration(cfg, scenario_s)` seconds holding the nominal posture.

    Stops at a fall (`Simulation.check_fall`) or a numerical failure (`RunFailed`, reported in
    the metrics' `failure`); both still give a RunResult with the ticks simulated so far.
    `progress(t_s)` is called every 100 ticks.
    """
    cfg = cfg.for_robot(robot.desc.stabilizer)  # no stabilizer here; its config.toml says the robot's gains
    sim = Simulation(robot.mj, cfg.sim.control_dt_s)  # at the `stand` keyframe; its reset checks the fall
    n_ticks = int(round(stand_duration(cfg, scenario_s) / sim.control_dt_s))
    trace = Trace(sim, n_ticks + 1)
    targets = sim.data.ctrl.copy()  # the keyframe's joint angles: hold still
    trace.add()  # row 0: t = 0
    failure = None
    t0 = time.perf_counter()
    try:
        for k in range(n_ticks):
            sim.advance(targets)
            trace.add()
            if sim.check_fall() is not None:
                break
            if progress is not None and k % 100 == 99:
                progress(sim.time_s)
    except RunFailed as exc:  # the failing tick is not traced: the rows are the ticks that finished
        failure = str(exc)
    n = trace.n
    z = measure_trace(trace, robot.desc.foot)
    cols = trace_columns(trace, z)
    wall = time.perf_counter() - t0
    metrics = _stand_metrics(robot, cfg, cols, sim, wall, failure)
    events = [Event(sim.fall_time_s, "fall", sim.fall_reason)] if sim.fall_time_s is not None else []
    run_log = RunLog(t_s=cols["t"], qpos=trace.qpos[:n].copy(), series=cols,
                     support_polygons=[z.polygon(i) for i in range(n)], events=events,
                     metadata={"robot": robot.desc.name, "scenario": "stand", "package_version": __version__,
                               "config": cfg.to_dict()},
                     body_pos_m=trace.body_pos_m[:n], body_quat_wxyz=trace.body_quat_wxyz[:n],
                     foot_offset_xy_m=(robot.desc.foot.offset_x_m, robot.desc.foot.offset_y_m))
    return RunResult(columns=cols, metrics=metrics, fell=sim.fall_time_s is not None, failure=failure,
                     log=run_log, mj_model=robot.mj.model)


def _stand_metrics(robot: Robot, cfg: RunConfig, cols: dict, sim: Simulation, wall_s: float,
                   failure: str | None) -> dict:
    """metrics.json of a stand run: how still it stood after `SETTLE_S` (CoM drift, ZMP under the
    CoM, total normal force against the weight, ZMP margin)."""
    t = cols["t"]
    sim_time = float(t[-1]) if len(t) else 0.0
    after = t >= SETTLE_S - 1e-9
    com = np.stack([cols["com_x"], cols["com_y"], cols["com_z"]], axis=1)
    zmp = np.stack([cols["zmp_measured_x"], cols["zmp_measured_y"]], axis=1)
    mg = float(robot.mj.mass_kg * -robot.mj.model.opt.gravity[2])
    fz = cols["fz_left"] + cols["fz_right"]

    def finite_max(x):
        x = x[np.isfinite(x)]
        return float(x.max()) if len(x) else None

    def finite_min(x):
        x = x[np.isfinite(x)]
        return float(x.min()) if len(x) else None

    metrics = {
        "robot": robot.desc.name,
        "scenario": "stand",
        "fell": sim.fall_time_s is not None,
        "fall_time_s": sim.fall_time_s,
        "fall_reason": sim.fall_reason,
        "failure": failure,
        "sim_time_s": sim_time,
        "wall_time_s": wall_s,
        "real_time_factor": sim_time / wall_s if wall_s > 0 else None,
        "ticks": int(len(t)),
        "control_dt_s": sim.control_dt_s,
        "timestep_s": float(sim.model.opt.timestep),
        "mass_kg": robot.mj.mass_kg,
        "mass_scale": robot.mj.mass_scale,
        "settle_s": SETTLE_S,
        "com_drift_after_settle_m": None,
        "zmp_com_offset_max_m": None,
        "fz_total_error_max_rel": None,
        "zmp_margin_min_m": finite_min(cols["zmp_margin_m"][after]) if after.any() else None,
        "double_support_fraction": float(np.mean([s == "double" for s in cols["support"]])) if len(t) else None,
        "version": __version__,
    }
    if after.any():
        c = com[after]
        metrics["com_drift_after_settle_m"] = float(np.linalg.norm(c - c[0], axis=1).max())
        metrics["zmp_com_offset_max_m"] = finite_max(np.linalg.norm(zmp[after] - com[after, :2], axis=1))
        metrics["fz_total_error_max_rel"] = finite_max(np.abs(fz[after] / mg - 1.0))
    for k, v in list(metrics.items()):
        if isinstance(v, float) and not math.isfinite(v):
            metrics[k] = None
    return metrics
