"""The `stand` scenario: hold the nominal posture under the servos and measure every tick.

Also the shared per-tick recorder (`TickLog`) whose columns `timeseries.parquet` holds, so the
walking scenarios can write the same columns and add their own.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from . import __version__
from .config import RunConfig
from .errors import RunFailed
from .measure import ZmpMeasurement, measure_zmp
from .sim import Robot, SimState

DEFAULT_STAND_DURATION_S = 10.0
SETTLE_S = 1.0
"""Metrics of the standing still are taken after this time (the servos settle the posture)."""

_FLOAT_COLUMNS = (
    "t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
    "com_x", "com_y", "com_z", "com_vx", "com_vy", "com_vz",
    "zmp_measured_x", "zmp_measured_y", "zmp_margin_m", "fz_left", "fz_right",
    "cop_left_x", "cop_left_y", "cop_right_x", "cop_right_y",
    "left_sole_x", "left_sole_y", "left_sole_z", "left_sole_yaw",
    "right_sole_x", "right_sole_y", "right_sole_z", "right_sole_yaw",
    "trunk_tilt_rad",
)


class TickLog:
    """Preallocated per-tick columns (SI units: s, m, rad, N); `support` is a string column."""

    def __init__(self, capacity: int):
        self._buf = np.full((capacity, len(_FLOAT_COLUMNS)), np.nan)
        self._support: list[str] = []
        self.n = 0

    def add(self, st: SimState, z: ZmpMeasurement) -> None:
        if self.n == len(self._buf):
            self._buf = np.vstack([self._buf, np.full_like(self._buf, np.nan)])
        r = self._buf[self.n]
        r[0] = st.t_s
        r[1:8] = st.qpos[0:7]
        r[8:11] = st.com_m
        r[11:14] = st.com_vel_m_s
        r[14:16] = z.zmp_xy_m
        r[16] = z.margin_m
        r[17] = z.fz_left_N
        r[18] = z.fz_right_N
        r[19:23] = z.cop_xy_m.ravel()
        r[23:26] = st.sole_pos_m[0]
        r[26] = st.sole_yaw_rad[0]
        r[27:30] = st.sole_pos_m[1]
        r[30] = st.sole_yaw_rad[1]
        r[31] = st.trunk_tilt_rad
        self._support.append(z.support)
        self.n += 1

    def columns(self) -> dict[str, np.ndarray | list]:
        out: dict[str, np.ndarray | list] = {k: self._buf[: self.n, i].copy() for i, k in enumerate(_FLOAT_COLUMNS)}
        out["support"] = list(self._support)
        return out


@dataclass
class RunResult:
    columns: dict
    metrics: dict
    fell: bool
    failure: str | None = None
    """Why the run could not finish (numerical failure), None otherwise."""


def stand_duration(cfg: RunConfig) -> float:
    return DEFAULT_STAND_DURATION_S if cfg.sim.duration_s is None else float(cfg.sim.duration_s)


def run_stand(robot: Robot, cfg: RunConfig, progress=None) -> RunResult:
    """Simulate `stand_duration(cfg)` seconds holding the nominal posture.

    Stops at a fall (SimState.fall) or a numerical failure; both still give a RunResult.
    progress: optional callable(t_s) called every 100 ticks.
    """
    sim = robot.simulation(cfg.sim.control_dt_s)
    duration = stand_duration(cfg)
    n_ticks = int(round(duration / sim.control_dt_s))
    log = TickLog(n_ticks + 1)
    foot = robot.desc.foot
    targets = sim.data.ctrl.copy()
    st = sim.state()
    log.add(st, measure_zmp(st, foot))
    failure = None
    t0 = time.perf_counter()
    try:
        for k in range(n_ticks):
            st = sim.step(targets)
            log.add(st, measure_zmp(st, foot))
            if st.fall is not None:
                break
            if progress is not None and k % 100 == 99:
                progress(st.t_s)
    except RunFailed as exc:
        failure = str(exc)
    wall = time.perf_counter() - t0
    cols = log.columns()
    metrics = _stand_metrics(robot, cfg, cols, sim, wall, failure)
    return RunResult(columns=cols, metrics=metrics, fell=sim.fall_time_s is not None, failure=failure)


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
