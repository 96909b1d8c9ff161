"""The walking loop: footsteps -> desired ZMP -> pattern (CoM) -> swing feet -> PlaCo IK ->
MuJoCo -> measured ZMP, once per control tick, buffered for the outputs and the recording.

`run_walk(cfg, scenario, robot)` runs one experiment and returns a `ticks.RunResult` (time
series, metrics, the buffered `record.RunLog` for Rerun). It does no file I/O.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from . import __version__
from .config import RunConfig
from .errors import RunFailed
from .dynamics_filter import DynamicsFilter
from .footsteps import replace_steps_after
from .kinematics import BodyTargets, WholeBodyIK, pose_matrix
from .lipm import LipmParams
from .measure import measure_zmp
from .pattern import make_streaming
from .scenarios import Scenario
from .sim import Robot
from .stabilizer import FootAnchor, Stabilizer
from .targets import PlanState, com_target, feet_targets, mean_angle
from .ticks import RunResult, TickLog

PUSH_DIRECTIONS = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}
IK_WARM_TICKS = 20
"""IK solves on the t = 0 targets before the run; the simulation starts from their configuration."""
EXTRA_COLUMNS = (
    "zmp_desired_x", "zmp_desired_y", "zmp_ref_x", "zmp_ref_y", "com_ref_x", "com_ref_y", "com_ref_z",
    "com_cmd_x", "com_cmd_y",
    "left_sole_planned_x", "left_sole_planned_y", "left_sole_planned_z", "left_sole_planned_yaw",
    "right_sole_planned_x", "right_sole_planned_y", "right_sole_planned_z", "right_sole_planned_yaw",
    "f_left_x", "f_left_y", "f_left_z", "f_right_x", "f_right_y", "f_right_z", "zmp_error_m")
"""Columns of timeseries.parquet that walking adds to the common ones of `ticks.TickLog`."""


def planned_duration(cfg: RunConfig, scenario: Scenario) -> float:
    """Simulated seconds of a run: --duration, or the plan (after its replans) plus the settle time."""
    if cfg.sim.duration_s is not None:
        return float(cfg.sim.duration_s)
    return scenario.duration_hint_s + cfg.sim.settle_s


def run_walk(cfg: RunConfig, scenario: Scenario, robot: Robot,
             progress: Callable[[float], None] | None = None) -> RunResult:
    """Simulate `scenario` on `robot` with the parameters of `cfg` (see module docstring)."""
    from .record import FootstepMark, RunLog

    cfg.validate()
    wall0 = time.perf_counter()  # the run's cost: set-up, pre-pass and the loop
    desc = robot.desc
    foot = desc.foot
    dt = cfg.sim.control_dt_s
    z_c = cfg.pattern.com_height_m or desc.walk.com_height_m
    lipm = LipmParams(com_height_m=z_c * cfg.model_error.com_height_scale, dt_s=dt)
    omega_true = math.sqrt(9.81 / z_c)

    cur = PlanState(scenario.plan, foot, dt, desc.walk.step_height_m)
    replans = list(scenario.replans)
    push = scenario.push if scenario.push is not None else (cfg.push if cfg.push.force_n > 0 else None)
    duration = planned_duration(cfg, scenario)
    n_ticks = int(round(duration / dt))

    def streaming():
        return make_streaming(cfg.pattern.method, lipm, n_order=cfg.pattern.n_order, poles=cfg.pattern.poles,
                              preview_qe=cfg.pattern.preview_qe, preview_r=cfg.pattern.preview_r)

    if cfg.pattern.method == "placo":
        from .placo_wpg import PlacoPattern

        pattern = PlacoPattern(robot, cur.plan, cur.timeline, z_c, dt)
    else:
        pattern = streaming()
    L = pattern.window_length

    def make_ik():
        return WholeBodyIK(robot.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, dt)

    ik = make_ik()
    placo_robot = ik.robot
    com0 = np.array(placo_robot.com_world())
    qmap = robot.qmap
    # settle the IK on the t = 0 targets (its first solves move the posture) and start the
    # simulation from that configuration, at rest
    (lp0, rp0), sup0, _ = feet_targets(cur, cur.timeline.sample(0), 0.0)
    for _ in range(IK_WARM_TICKS):
        q0 = ik.solve(BodyTargets(com_m=com0.copy(), left_foot=pose_matrix(*lp0), right_foot=pose_matrix(*rp0),
                                  trunk_yaw_rad=mean_angle(lp0[3], rp0[3]), support=sup0))
    placo_robot.state.qd[:] = 0.0
    sim = robot.simulation(dt)
    state = sim.reset(qpos=qmap.placo_to_qpos(q0))

    scfg = cfg.stabilizer
    on = scfg.enabled
    stab = Stabilizer(scfg, omega_true, dt)
    anchor = FootAnchor(scfg.foot_anchor_s if on else 0.0, dt)
    gains = (scfg.feedforward_gain_x, scfg.feedforward_gain_y)
    dyn = None
    if on and any(gains) and cfg.pattern.method != "placo":  # placo's trajectory cannot be copied
        dyn = DynamicsFilter(make_ik, streaming(), gains, n_ticks, com0, z_c, dt)
        dyn.compute(cur, pattern, 0)
    velocity_scale = scfg.velocity_ff_scale if on else 1.0

    ticks = TickLog(n_ticks, robot.mj.model.nq)
    cols = {name: np.full(n_ticks, np.nan) for name in EXTRA_COLUMNS}
    support_planned = [""] * n_ticks
    single_planned = np.zeros(n_ticks, bool)
    polygons: list[np.ndarray] = []
    events: list[tuple[float, str, str]] = []
    landed: dict[int, tuple[str, np.ndarray]] = {}  # step -> (side, planned xy) awaiting measurement
    placement_err: list[float] = []
    steps_completed = 0
    last_phase_key = None
    q_prev = qmap.placo_to_ctrl(q0)
    qd_ik_prev = None
    zmp_prev = np.full(2, np.nan)
    replanned_steps: set[int] = set()
    fell_reason = None
    failure = None
    k_done = 0

    try:
        for k in range(n_ticks):
            t = k * dt
            # -- plan: replans learnt only at their time (the paper's sudden change, Fig. 10) ----------
            while replans and t >= replans[0][0] - 1e-9:
                t_re, new_steps = replans.pop(0)
                new_plan = replace_steps_after(cur.plan, t_re, list(new_steps), dt)
                first_new = sum(1 for a, b in zip(cur.plan.steps, new_plan.steps) if a == b)  # steps kept
                cur = PlanState(new_plan, foot, dt, desc.walk.step_height_m)
                replanned_steps.update(range(first_new, len(new_plan.steps)))
                if hasattr(pattern, "replan"):
                    pattern.replan(cur.plan, cur.timeline, t)
                if dyn is not None:
                    dyn.compute(cur, pattern, k)
                events.append((t, "replan", f"steps {first_new}.. replaced ({len(new_plan.steps) - first_new} new)"))
            kk = min(k, cur.n - 1)
            ph = cur.timeline.sample(kk)

            # -- pattern generator: one tick with the window of forthcoming desired ZMP ---------------
            window = cur.zmp.zmp_xy_m[kk:kk + L]
            s = pattern.step(window)

            com_ref = s.com_m if dyn is None else s.com_m + dyn.com_correction(k)

            # -- feet (anchored at the simulated soles when the stabilizer is on) --------------------
            poses, ik_support, swing_u = feet_targets(cur, ph, t)
            lpose, rpose = (anchor.apply(j, poses[j], swing_u[j], state.sole_pos_m[j], state.sole_yaw_rad[j])
                            for j in (0, 1))
            phase_key = (ph.step_index, ph.kind)
            if phase_key != last_phase_key:
                if ph.kind == "single" and ph.swing_side is not None:
                    events.append((t, "liftoff", f"step {ph.step_index}: {ph.swing_side} foot lifts off"))
                if last_phase_key is not None and last_phase_key[1] == "single" and 0 <= last_phase_key[0] < len(cur.plan.steps):
                    i = last_phase_key[0]
                    st = cur.plan.steps[i]
                    events.append((t, "touchdown", f"step {i}: {st.side} foot touches down"))
                    steps_completed += 1
                    landed[i] = (st.side, np.array([st.pose.x_m, st.pose.y_m]))
                last_phase_key = phase_key

            # -- CoM target: pattern (+ dynamics filter) + stabilizer offset, blended in at the start --
            offset = stab.update(s.zmp_ref_m, zmp_prev)
            com_cmd = com_target(com_ref + offset, t, com0, z_c)
            com_xy = com_cmd[:2]
            targets = BodyTargets(com_m=com_cmd, left_foot=pose_matrix(*lpose), right_foot=pose_matrix(*rpose),
                                  trunk_yaw_rad=mean_angle(lpose[3], rpose[3]), support=ik_support)
            q = ik.solve(targets)
            ctrl = qmap.placo_to_ctrl(q)
            # weight share of the left foot: from the desired ZMP between the two sole centres
            if ik_support == "double":
                a = np.array(lpose[:2]); b = np.array(rpose[:2])
                ab = b - a
                left_share = 1.0 - min(1.0, max(0.0, float(np.dot(s.zmp_ref_m - a, ab) / max(np.dot(ab, ab), 1e-9))))
            else:
                left_share = 1.0 if ik_support == "left" else 0.0
            qd_ik = np.array(placo_robot.state.qd)
            qdd_ik = None if qd_ik_prev is None else (qd_ik - qd_ik_prev) / dt
            qd_ik_prev = qd_ik
            tau_ff = qmap.placo_to_ctrl(np.concatenate([np.zeros(7), ik.feedforward_torques(qdd_ik, left_share)]))
            qd = (ctrl - q_prev) / dt
            q_prev = ctrl

            # -- physics and measurement ------------------------------------------------------------
            if push is not None and abs(t - push.time_s) < dt / 2:
                dx, dy = PUSH_DIRECTIONS[push.direction]
                sim.apply_external_force(robot.mj.model.body(robot.mj.trunk_body).name,
                                         (push.force_n * dx, push.force_n * dy, 0.0), t + push.duration_s)
                events.append((t, "push", f"{push.force_n:g} N {push.direction} for {push.duration_s:g} s"))
            state = sim.step(ctrl, velocity_scale * qd, tau_ff)
            m = measure_zmp(state, foot)
            zmp_prev = m.zmp_xy_m

            # -- buffer ------------------------------------------------------------------------------
            ticks.add(state, m)
            c = cols
            c["zmp_desired_x"][k], c["zmp_desired_y"][k] = cur.zmp.zmp_xy_m[kk]
            c["zmp_ref_x"][k], c["zmp_ref_y"][k] = s.zmp_ref_m
            c["com_ref_x"][k], c["com_ref_y"][k], c["com_ref_z"][k] = s.com_m[0], s.com_m[1], z_c
            c["com_cmd_x"][k], c["com_cmd_y"][k] = com_xy
            (c["left_sole_planned_x"][k], c["left_sole_planned_y"][k], c["left_sole_planned_z"][k],
             c["left_sole_planned_yaw"][k]) = poses[0]
            (c["right_sole_planned_x"][k], c["right_sole_planned_y"][k], c["right_sole_planned_z"][k],
             c["right_sole_planned_yaw"][k]) = poses[1]
            c["f_left_x"][k], c["f_left_y"][k], c["f_left_z"][k] = state.foot_force_N[0]
            c["f_right_x"][k], c["f_right_y"][k], c["f_right_z"][k] = state.foot_force_N[1]
            c["zmp_error_m"][k] = float(np.hypot(*(m.zmp_xy_m - s.zmp_ref_m)))
            support_planned[k] = ph.support_label
            single_planned[k] = ph.kind == "single" and ph.swing_side is not None
            polygons.append(m.polygon_xy_m)
            # a landed foot is measured once it is the support foot again (or at the end)
            for i in [i for i, (side, _) in landed.items() if ph.kind == "single" and ph.support_side == side]:
                side, xy = landed.pop(i)
                j = 0 if side == "left" else 1
                placement_err.append(float(np.hypot(*(state.sole_pos_m[j, :2] - xy))))
            k_done = k + 1
            if progress is not None and k % 50 == 0:
                progress(state.t_s)
            if state.fall is not None:
                fell_reason = state.fall
                events.append((state.t_s, "fall", state.fall))
                break
    except RunFailed as exc:
        failure = str(exc)
        events.append((k_done * dt, "failure", failure))
    wall = time.perf_counter() - wall0
    if progress is not None:
        progress(k_done * dt)

    n = k_done
    ts = ticks.columns()
    ts.update({k_: v[:n] for k_, v in cols.items()})
    ts["support_planned"] = support_planned[:n]
    # feet that landed but were not yet measured: measure at the last tick
    if n and fell_reason is None:
        for side, xy in landed.values():
            last = np.array([ts[f"{side}_sole_x"][-1], ts[f"{side}_sole_y"][-1]])
            placement_err.append(float(np.hypot(*(last - xy))))
    metrics = _metrics(cfg, scenario, robot, ts, single_planned[:n], cur.plan, steps_completed,
                       placement_err, fell_reason, failure, n * dt, wall, sim)
    marks = [FootstepMark(side=s_.side, x_m=cx, y_m=cy, yaw_rad=s_.pose.yaw_rad, length_m=foot.length_m,
                          width_m=foot.width_m, t_land_s=float(cur.timeline.single_end_s[i]),
                          replanned=i in replanned_steps)
             for i, s_ in enumerate(cur.plan.steps) for cx, cy in [s_.pose.sole_centre(foot)]]
    log = RunLog(t_s=ts["t"], qpos=ticks.qpos(), series=ts, footsteps=marks,
                 support_polygons=polygons[:n], events=events,
                 metadata={"robot": desc.name, "scenario": scenario.name, "method": cfg.pattern.method,
                           "stabilizer": "on" if cfg.stabilizer.enabled else "off",
                           "package_version": __version__, "config": cfg.to_dict()})
    return RunResult(columns=ts, metrics=metrics, fell=fell_reason is not None, failure=failure, log=log,
                     mj_model=robot.mj.model)


def _jerk_rms(ts, dt: float) -> float | None:
    """RMS of the third derivative of the commanded CoM (m/s^3), a smoothness figure."""
    x, y = ts["com_cmd_x"], ts["com_cmd_y"]
    if len(x) < 4:
        return None
    j = np.hypot(np.diff(x, 3), np.diff(y, 3)) / dt ** 3
    return float(np.sqrt(np.mean(j ** 2)))


def _metrics(cfg, scenario, robot, ts, single, plan, steps_completed, placement_err, fell_reason,
             failure, sim_time, wall, sim) -> dict:
    zx, zy = ts["zmp_measured_x"], ts["zmp_measured_y"]
    contact = np.isfinite(zx) & np.isfinite(zy)
    err = np.hypot(zx - ts["zmp_ref_x"], zy - ts["zmp_ref_y"])[contact]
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
        "fall_time_s": sim.fall_time_s if fell_reason is not None else None,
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
        "zmp_inside_fraction": fin(np.mean(margin[contact] > 0)) if contact.any() else None,
        "zmp_inside_fraction_single_support": fin(np.mean(margin[single_c] > 0)) if single_c.any() else None,
        "zmp_margin_min_single_support_m": fin(margin[single_c].min()) if single_c.any() else None,
        "zmp_margin_min_m": fin(np.nanmin(margin)) if np.isfinite(margin).any() else None,
        "com_error_rms_m": fin(np.sqrt(np.mean(com_err ** 2))) if com_err.size else None,
        "com_jerk_rms_mps3": _jerk_rms(ts, cfg.sim.control_dt_s),
        "ticks": int(len(ts["t"])),
        "wall_per_tick_us": 1e6 * wall / len(ts["t"]) if len(ts["t"]) else None,
        "parameters": cfg.to_dict(),
    }
