"""The `stand` scenario: hold the nominal posture under the servos (no IK) and measure every tick."""

from __future__ import annotations

import math
import time

import numpy as np

from humanoid_walk import __version__
from humanoid_walk.config import RunConfig
from humanoid_walk.errors import RunFailed
from humanoid_walk.measure.zmp import measure_zmp
from humanoid_walk.robot.robot import Robot
from humanoid_walk.run.result import RunResult, TickLog
from humanoid_walk.sim.simulation import Simulation

DEFAULT_STAND_DURATION_S = 10.0


SETTLE_S = 1.0
"""Metrics of the standing still are taken after this time (the servos settle the posture)."""


def stand_duration(cfg: RunConfig) -> float:
    return DEFAULT_STAND_DURATION_S if cfg.sim.duration_s is None else float(cfg.sim.duration_s)


def run_stand(robot: Robot, cfg: RunConfig, progress=None) -> RunResult:
    """Simulate `stand_duration(cfg)` seconds holding the nominal posture.

    Stops at a fall (SimState.fall) or a numerical failure; both still give a RunResult.
    progress: optional callable(t_s) called every 100 ticks.
    """
    sim = Simulation(robot.mj, cfg.sim.control_dt_s)
    duration = stand_duration(cfg)
    n_ticks = int(round(duration / sim.control_dt_s))
    log = TickLog(n_ticks + 1, robot.mj.model.nq)
    foot = robot.desc.foot
    targets = sim.data.ctrl.copy()
    st = sim.state()
    z = measure_zmp(st, foot)
    log.add(st, z)
    polygons = [z.polygon_xy_m]
    failure = None
    t0 = time.perf_counter()
    try:
        for k in range(n_ticks):
            st = sim.step(targets)
            z = measure_zmp(st, foot)
            log.add(st, z)
            polygons.append(z.polygon_xy_m)
            if st.fall is not None:
                break
            if progress is not None and k % 100 == 99:
                progress(st.t_s)
    except RunFailed as exc:
        failure = str(exc)
    wall = time.perf_counter() - t0
    cols = log.columns()
    metrics = _stand_metrics(robot, cfg, cols, sim, wall, failure)
    from humanoid_walk.output.run_log import RunLog

    events = [(sim.fall_time_s, "fall", sim.fall_reason)] if sim.fall_time_s is not None else []
    run_log = RunLog(t_s=cols["t"], qpos=log.qpos(), series=cols, support_polygons=polygons, events=events,
                     metadata={"robot": robot.desc.name, "scenario": "stand", "package_version": __version__,
                               "config": cfg.to_dict()},
                     foot_offset_xy_m=(foot.offset_x_m, foot.offset_y_m))
    return RunResult(columns=cols, metrics=metrics, fell=sim.fall_time_s is not None, failure=failure,
                     log=run_log, mj_model=robot.mj.model)


def _stand_metrics(robot: Robot, cfg: RunConfig, cols: dict, sim, wall_s: float, failure: str | None) -> dict:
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
