"""What a walk gives after its loop: the time-series columns, the metrics and the `RunLog` for the
recording, from the loop's `WalkRecord` (the trace, the planned values and the stages' records).
"""

from __future__ import annotations

import time

import numpy as np

from humanoid_walk import __version__
from humanoid_walk.config import RunConfig
from humanoid_walk.geometry import placed_rectangle_xy
from humanoid_walk.measure.contact import ZmpSeries, measure_trace
from humanoid_walk.output.run_log import FootstepMark, RunLog
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.scenarios import Scenario
from humanoid_walk.robot.robot import Robot
from humanoid_walk.runner.columns import (
    EXTRA_COLUMNS,
    dcm_columns,
    fill_commands,
    hold_forward,
    interpolate_solves,
    trace_columns,
)
from humanoid_walk.runner.footstep_adaptation import CaptureLog
from humanoid_walk.runner.joint_stops import stop_metrics
from humanoid_walk.runner.metrics import walking_metrics
from humanoid_walk.runner.result import RunResult
from humanoid_walk.runner.torque_saturation import saturation_metrics
from humanoid_walk.runner.walk_record import WalkRecord


def walk_result(cfg: RunConfig, scenario: Scenario, robot: Robot, w: WalkRecord, wall0: float,
                wall_loop: float) -> RunResult:
    """The run's columns, metrics and log; `wall0` / `wall_loop` are `time.perf_counter` at the
    run's start and at the loop's end."""
    n = w.trace.n
    trace = w.trace
    outcome = w.outcome
    z = measure_trace(trace, robot.desc.foot, plane_z_m=w.planned.zmp_plane_z_m[:n])
    ts = walking_columns(w, z)
    sole_xy = trace.sole_pos_m[:, :, :2]
    placement_err = w.steps.placement_errors(sole_xy, fell=outcome.fell_reason is not None)
    wall = time.perf_counter() - wall0
    metrics = walking_metrics(cfg, scenario, robot, ts, w.planned.single_planned[:n], w.final_plan.plan,
                              w.steps.steps_completed, placement_err, outcome.fell_reason, outcome.failure,
                              n * w.dt_s, wall, w.fall_time_s)
    metrics["loop_wall_time_s"] = wall_loop - wall0
    if not scenario.world.terrain.is_flat:  # a walk on terrain: the landed soles' heights too
        dz = w.steps.height_errors(trace.sole_pos_m[:n, :, 2], fell=outcome.fell_reason is not None)
        metrics["foot_height_error_max_m"] = max(dz) if dz else None
    metrics.update(stepping_metrics(w.capture, w.moved_steps, ts["cp_margin_m"]))
    metrics.update(saturation_metrics(trace.actuator_force[:n], effort_limits(robot), robot.mj.joint_names,
                                      robot.desc))
    metrics.update(stop_metrics(trace.qpos[:n][:, robot.mj.qpos_adr], joint_ranges(robot), robot.mj.joint_names,
                                robot.desc))
    log = RunLog(t_s=ts["t"], qpos=trace.qpos[:n].copy(), series=ts, footsteps=footstep_marks(w, robot),
                 original_footsteps=original_marks(w, robot) if w.unadapted_plan else [],
                 capture_regions_xy_m=capture_regions(w, robot) if w.stepping else None,
                 support_polygons=[z.polygon(i) for i in range(n)], events=w.events,
                 metadata={"robot": robot.desc.name, "scenario": scenario.name, "method": cfg.pattern.method,
                           "stabilizer": "on" if cfg.stabilizer.enabled else "off",
                           "package_version": __version__, "config": cfg.to_dict()},
                 body_pos_m=trace.body_pos_m[:n], body_quat_wxyz=trace.body_quat_wxyz[:n],
                 foot_offset_xy_m=(robot.desc.foot.offset_x_m, robot.desc.foot.offset_y_m))
    return RunResult(columns=ts, metrics=metrics, fell=outcome.fell_reason is not None, failure=outcome.failure,
                     log=log, mj_model=robot.mj.model)


def effort_limits(robot: Robot) -> np.ndarray:
    """(nu, 2) the effort limits of each servo's joint, N m, as the simulation clamps them."""
    m = robot.mj.model
    return m.jnt_actfrcrange[m.actuator_trnid[:, 0]].copy()


def joint_ranges(robot: Robot) -> np.ndarray:
    """(nu, 2) the position range of each servo's joint, radians, as the simulation limits it
    (a zero range: unlimited)."""
    m = robot.mj.model
    jids = m.actuator_trnid[:, 0]
    return np.where(m.jnt_limited[jids, None].astype(bool), m.jnt_range[jids], 0.0)


def walking_columns(w: WalkRecord, z: ZmpSeries) -> dict:
    """timeseries.parquet's columns of a walk, in the file's order."""
    n = w.trace.n
    planned = w.planned  # the samples the loop read (a replan rewrote only the ticks after it)
    cols = {name: np.full(w.n_ticks, np.nan) for name in EXTRA_COLUMNS}
    for name, xy in (("zmp_desired", planned.zmp_desired_xy_m), ("zmp_ref", planned.zmp_ref_xy_m),
                     ("com_ref", planned.com_ref_xy_m)):
        cols[f"{name}_x"][:], cols[f"{name}_y"][:] = xy.T
    for kc, poses in w.solves.planned_poses.items():
        for side, p in zip(("left", "right"), poses):
            for a, v in (("x", p.x_m), ("y", p.y_m), ("z", p.z_m), ("yaw", p.yaw_rad)):
                cols[f"{side}_sole_planned_{a}"][kc] = v
    ts = trace_columns(w.trace, z)
    ts.update({k: v[:n] for k, v in cols.items()})
    fill_commands(ts, cols, w.solves.offsets_xy_m[:n], planned.com_correction_xy_m[:n], w.com0_m, w.com_height_m,
                  w.dt_s, n)
    f = w.trace.foot_force_N()
    for j, side in enumerate(("left", "right")):
        for a, axis in enumerate("xyz"):
            ts[f"f_{side}_{axis}"] = f[:, j, a].copy()
    ts["zmp_error_m"] = np.hypot(ts["zmp_measured_x"] - ts["zmp_ref_x"], ts["zmp_measured_y"] - ts["zmp_ref_y"])
    c = w.capture
    for name, v in (("dcm", c.dcm_xy_m), ("cp_check", c.point_xy_m)):
        held = hold_forward(v[:n], w.every)
        ts[f"{name}_x"], ts[f"{name}_y"] = held[:, 0].copy(), held[:, 1].copy()
    ts["cp_margin_m"] = hold_forward(c.margin_m[:n], w.every)
    zmp_cmd = np.c_[ts["zmp_ref_x"], ts["zmp_ref_y"]] + interpolate_solves(w.solves.zmp_offsets_xy_m[:n])
    ts["zmp_cmd_x"], ts["zmp_cmd_y"] = zmp_cmd[:, 0].copy(), zmp_cmd[:, 1].copy()
    omega = LipmParams(com_height_m=w.com_height_m, dt_s=w.dt_s).omega
    dcm_columns(ts, planned.com_ref_xy_m[:n] + planned.com_correction_xy_m[:n], omega, w.dt_s)
    ts["support_planned"] = planned.support_planned[:n].tolist()
    return ts


def stepping_metrics(capture: CaptureLog, moved: dict[int, np.ndarray], margin_m: np.ndarray) -> dict:
    """Footstep adaptation's metrics: how many steps an adaptation moved (the later steps move
    with them), how many adaptations, the largest distance of a footstep from where the original
    plan put it (m, later steps included: `moved`), and the capture-point margin's minimum (m,
    None when no check ran)."""
    have = np.isfinite(margin_m)
    far = max((float(np.hypot(*d)) for d in moved.values()), default=0.0)
    return {"steps_adapted": len({a.step_index for a in capture.adaptations}),
            "adaptations": len(capture.adaptations), "step_displacement_max_m": far,
            "cp_margin_min_m": float(margin_m[have].min()) if have.any() else None}


def capture_regions(w: WalkRecord, robot: Robot) -> np.ndarray:
    """(n, 4, 2) the checked support sole's corners per tick (held over each check's period)."""
    n, foot = w.trace.n, robot.desc.foot
    c = w.capture
    centre = hold_forward(c.centre_xy_m[:n], w.every)
    yaw = hold_forward(c.yaw_rad[:n], w.every)
    out = np.full((n, 4, 2), np.nan)
    for k in np.flatnonzero(np.isfinite(yaw)):
        out[k] = placed_rectangle_xy(centre[k, 0], centre[k, 1], yaw[k], foot.length_m, foot.width_m)
    return out


def original_marks(w: WalkRecord, robot: Robot) -> list[FootstepMark]:
    """The footsteps of the plan before any adaptation, for the recording."""
    return plan_marks(w.unadapted_plan or w.final_plan, robot, frozenset())


def footstep_marks(w: WalkRecord, robot: Robot) -> list[FootstepMark]:
    """The final plan's footsteps for the recording (replanned ones flagged)."""
    return plan_marks(w.final_plan, robot, w.replanned_steps)


def plan_marks(state: PlanState, robot: Robot, replanned: frozenset[int]) -> list[FootstepMark]:
    """A plan's footsteps as the recording draws them: sole centres, sizes, landing times."""
    foot = robot.desc.foot
    return [FootstepMark(side=s.side, pose=s.pose.offset(foot.on(s.side).offset_x_m, foot.on(s.side).offset_y_m),
                         length_m=foot.length_m,
                         width_m=foot.width_m, t_land_s=float(state.timeline.single_end_s[i]),
                         replanned=i in replanned)
            for i, s in enumerate(state.plan.steps)]
