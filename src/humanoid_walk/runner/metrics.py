"""The metrics of a walking run (metrics.json): tracking of the reference ZMP by the measured one,
margins, placement, CoM error and smoothness, computed from the time-series columns.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from humanoid_walk.config import RunConfig
    from humanoid_walk.plan.footsteps import FootstepPlan
    from humanoid_walk.plan.scenarios import Scenario
    from humanoid_walk.robot.robot import Robot


def jerk_rms(ts: Mapping[str, np.ndarray], dt: float, every: int = 1) -> float | None:
    """RMS of the third derivative of the commanded CoM (m/s^3), a smoothness figure, sampled at
    the whole-body solves (every `every` ticks, from the period's last tick): between them the
    stabilizer's offset is linear, and its kinks would measure the period, not the motion."""
    x, y = ts["com_cmd_x"][every - 1::every], ts["com_cmd_y"][every - 1::every]
    if len(x) < 4:
        return None
    j = np.hypot(np.diff(x, 3), np.diff(y, 3)) / (every * dt) ** 3
    return float(np.sqrt(np.mean(j ** 2)))


def walking_metrics(cfg: RunConfig, scenario: Scenario, robot: Robot, ts: Mapping[str, np.ndarray],
                    single: np.ndarray, plan: FootstepPlan, steps_completed: int, placement_err: list[float],
                    fell_reason: str | None, failure: str | None, sim_time: float, wall: float,
                    fall_time_s: float | None) -> dict:
    """metrics.json of a walk, from its columns `ts`: `single` (n) bool marks the planned single
    support ticks, `plan` is the final footstep plan, `placement_err` the landed feet's distances
    to their plan (m), `sim_time` / `wall` the simulated and the wall seconds of the run,
    `fall_time_s` the simulated time of the fall (if it fell). NaN
    figures are written as None."""
    zx, zy = ts["zmp_measured_x"], ts["zmp_measured_y"]
    contact = np.isfinite(zx) & np.isfinite(zy)
    err = np.hypot(zx - ts["zmp_ref_x"], zy - ts["zmp_ref_y"])[contact]
    err_cmd = np.hypot(zx - ts["zmp_cmd_x"], zy - ts["zmp_cmd_y"])[contact] if "zmp_cmd_x" in ts else err[:0]
    dcm_err = (np.hypot(ts["dcm_measured_x"] - ts["dcm_ref_x"], ts["dcm_measured_y"] - ts["dcm_ref_y"])
               if "dcm_ref_x" in ts else np.zeros(0))
    margin = ts["zmp_margin_m"]
    single_c = single & np.isfinite(margin)
    com_err = np.hypot(ts["com_x"] - ts["com_ref_x"], ts["com_y"] - ts["com_ref_y"])
    left = np.array([ts["left_sole_x"], ts["left_sole_y"]]).T
    right = np.array([ts["right_sole_x"], ts["right_sole_y"]]).T
    mid = (left + right) / 2 if len(left) else np.zeros((0, 2))
    distance = float(np.hypot(*(mid[-1] - mid[0]))) if len(mid) > 1 else 0.0

    def fin(x):
        return float(x) if x is not None and np.isfinite(x) else None

    return {
        "robot": robot.desc.name,
        "scenario": scenario.name,
        "method": cfg.pattern.method,
        "stabilizer": "on" if cfg.stabilizer.enabled else "off",
        "fell": fell_reason is not None,
        "fall_time_s": fall_time_s if fell_reason is not None else None,
        "fall_reason": fell_reason,
        "failed": failure is not None,
        "failure": failure,
        "sim_time_s": sim_time,
        "wall_time_s": wall,
        "real_time_factor": sim_time / wall if wall > 0 else None,
        "steps_planned": len(plan.steps),
        "steps_completed": steps_completed,
        "distance_m": distance,
        "foot_placement_error_max_m": max(placement_err) if placement_err else None,
        "zmp_error_rms_m": fin(np.sqrt(np.mean(err ** 2))) if err.size else None,
        "zmp_error_max_m": fin(err.max()) if err.size else None,
        "zmp_error_cmd_rms_m": fin(np.sqrt(np.mean(err_cmd ** 2))) if err_cmd.size else None,
        "zmp_error_cmd_max_m": fin(err_cmd.max()) if err_cmd.size else None,
        "dcm_error_rms_m": fin(np.sqrt(np.mean(dcm_err ** 2))) if dcm_err.size else None,
        "dcm_error_max_m": fin(dcm_err.max()) if dcm_err.size else None,
        "zmp_inside_fraction": fin(np.mean(margin[contact] > 0)) if contact.any() else None,
        "zmp_inside_fraction_single_support": fin(np.mean(margin[single_c] > 0)) if single_c.any() else None,
        "zmp_margin_min_single_support_m": fin(margin[single_c].min()) if single_c.any() else None,
        "zmp_margin_min_m": fin(np.nanmin(margin)) if np.isfinite(margin).any() else None,
        "com_error_rms_m": fin(np.sqrt(np.mean(com_err ** 2))) if com_err.size else None,
        "com_jerk_rms_mps3": jerk_rms(ts, cfg.sim.control_dt_s,
                                      int(round(cfg.sim.whole_body_dt_s / cfg.sim.control_dt_s))),
        "ticks": int(len(ts["t"])),
        "wall_per_tick_us": 1e6 * wall / len(ts["t"]) if len(ts["t"]) else None,
        "parameters": cfg.to_dict(),
    }
