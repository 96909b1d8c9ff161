"""The walking loop: footsteps -> desired ZMP -> pattern (CoM) -> swing feet -> PlaCo IK ->
MuJoCo -> measured ZMP, buffered for the outputs and the recording.

Two rates. Every control tick (`sim.control_dt_s`, 5 ms, the LIPM's T) the pattern generator
gives a sample, the servo targets move one step and MuJoCo advances (two 2.5 ms steps), and the
simulation's data are copied into a `sim.Trace`. Every whole-body period (`sim.whole_body_dt_s`,
20 ms) the stabilizer, the feet targets, the IK and the torque feedforward solve for the targets
of the period's last tick; the servo targets (position, velocity and torque feedforward) ramp
linearly from the previous solution to them. The pattern samples of a known plan are computed
ahead by the dynamics filter (`dynamics_filter`), restarting at each replan. The measurement
(ZMP, CoPs, support polygon, margin) is computed once after the loop (`measure_zmp_series`),
except the latest ZMP, which the stabilizer reads at each solve (`zmp_from_wrenches`).

`run_walk(cfg, scenario, robot)` runs one experiment and returns a `ticks.RunResult` (time
series, metrics, the buffered `record.RunLog` for Rerun). It does no file I/O.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from humanoid_walk import __version__
from humanoid_walk.config import RunConfig
from humanoid_walk.errors import RunFailed
from humanoid_walk.dynamics_filter import DynamicsFilter
from humanoid_walk.footsteps import SINGLE, replace_steps_after
from humanoid_walk.kinematics import BodyTargets, WholeBodyIK, pose_matrix
from humanoid_walk.lipm import LipmParams
from humanoid_walk.measure import measure_zmp_series, zmp_from_wrenches
from humanoid_walk.pattern import make_streaming
from humanoid_walk.scenarios import Scenario
from humanoid_walk.sim import Robot, Trace
from humanoid_walk.stabilizer import FootAnchor, Stabilizer
from humanoid_walk.targets import COM_FADE_S, PlanState, com_target, feet_targets, mean_angle
from humanoid_walk.ticks import RunResult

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
    """Simulate `scenario` on `robot` with the parameters of `cfg` (see module docstring).

    Two rates: every tick (control_dt_s, the LIPM's T) the pattern generator gives a sample, the
    servo targets move and MuJoCo advances; every `whole_body_dt_s` (n ticks) the whole-body stage
    (stabilizer, feet targets, IK, torque feedforward) solves for the targets of the period's
    last tick, and the servo targets ramp linearly from the previous solution to it over the n
    ticks (n = 1: one solve per tick). The measurement is computed after the loop from the raw
    per-tick trace, except the latest ZMP, which the stabilizer reads at each solve (`zmp_from_wrenches`).
    """
    from humanoid_walk.record import FootstepMark, RunLog

    cfg.validate()
    wall0 = time.perf_counter()  # the run's cost: set-up, pre-pass and the loop
    desc = robot.desc
    foot = desc.foot
    dt = cfg.sim.control_dt_s
    every = int(round(cfg.sim.whole_body_dt_s / dt))
    dt_wb = every * dt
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
        from humanoid_walk.placo_wpg import PlacoPattern

        pattern = PlacoPattern(robot, cur.plan, cur.timeline, z_c, dt)
    else:
        pattern = streaming()
    L = pattern.window_length

    def make_ik(ik_dt_s: float = dt_wb):
        return WholeBodyIK(robot.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, ik_dt_s)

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
    stab = Stabilizer(scfg, omega_true, dt_wb)
    anchor = FootAnchor(scfg.foot_anchor_s if on else 0.0, dt_wb)
    gains = (scfg.feedforward_gain_x, scfg.feedforward_gain_y)
    dyn = None
    if on and any(gains) and cfg.pattern.method != "placo":  # placo's trajectory cannot be copied
        dyn = DynamicsFilter(make_ik, pattern, streaming(), gains, n_ticks, com0, z_c, dt,
                             int(round(scfg.prepass_dt_s / dt)))
        dyn.compute(cur, 0)
    velocity_scale = scfg.velocity_ff_scale if on else 1.0

    trace = Trace(sim, n_ticks)
    cols = {name: np.full(n_ticks, np.nan) for name in EXTRA_COLUMNS}
    offset_xy = np.full((n_ticks, 2), np.nan)  # stabilizer offset at the solve ticks
    support_planned = np.full(n_ticks, "", dtype="<U6")
    single_planned = np.zeros(n_ticks, bool)
    segment = np.zeros(n_ticks, np.int32)       # the plan's segment of each tick ...
    timeline_of = np.zeros(n_ticks, np.int32)   # ... in the timeline timelines[timeline_of[k]]
    timelines: list = []
    planned_poses: dict[int, list] = {}         # solve tick -> planned [left, right] (x, y, z, yaw)
    events: list[tuple[float, str, str]] = []
    landed: dict[int, tuple[str, np.ndarray]] = {}  # step -> (side, planned xy) awaiting measurement
    placement_rows: list[tuple[int, int, np.ndarray]] = []  # (tick, side index, planned xy)
    steps_completed = 0
    last_phase_key = None
    q_prev = qmap.placo_to_ctrl(q0)  # servo targets of the last tick of the previous period
    v_from = None  # servo velocity target at the end of the previous period
    tau_prev = None
    qd_ik_prev = None
    replanned_steps: set[int] = set()
    fell_reason = None
    failure = None
    k_done = 0
    k_fed = 0   # ticks whose pattern sample is in `cols`
    sole_pos, sole_yaw = state.sole_pos_m, state.sole_yaw_rad
    zmp_meas = (math.nan, math.nan)
    c_dx, c_dy = cols["zmp_desired_x"], cols["zmp_desired_y"]
    c_rx, c_ry = cols["zmp_ref_x"], cols["zmp_ref_y"]
    c_cx, c_cy = cols["com_ref_x"], cols["com_ref_y"]
    com_corr = np.zeros((n_ticks, 2))

    def feed(k_end: int) -> None:
        """Pattern samples (and the replans learnt by then) for every tick up to k_end at least."""
        nonlocal cur, k_fed
        while k_fed <= k_end:
            t = k_fed * dt
            while replans and t >= replans[0][0] - 1e-9:
                t_re, new_steps = replans.pop(0)
                new_plan = replace_steps_after(cur.plan, t_re, list(new_steps), dt)
                first_new = sum(1 for a, b in zip(cur.plan.steps, new_plan.steps) if a == b)  # steps kept
                cur = PlanState(new_plan, foot, dt, desc.walk.step_height_m)
                replanned_steps.update(range(first_new, len(new_plan.steps)))
                if hasattr(pattern, "replan"):
                    pattern.replan(cur.plan, cur.timeline, t)
                if dyn is not None:
                    dyn.compute(cur, k_fed)
                events.append((t, "replan", f"steps {first_new}.. replaced ({len(new_plan.steps) - first_new} new)"))
            # every tick up to the next replan (or the run's end) on the current plan: the plan's
            # samples do not depend on the robot, so one call per plan
            k1 = n_ticks
            if replans:
                k1 = min(k1, max(k_fed + 1, int(math.ceil((replans[0][0] - 1e-9) / dt))))
            idx = np.minimum(np.arange(k_fed, k1), cur.n - 1)
            c_dx[k_fed:k1], c_dy[k_fed:k1] = cur.zmp.zmp_xy_m[idx].T
            tl = cur.timeline
            support_planned[k_fed:k1] = tl.support_planned[idx]
            single_planned[k_fed:k1] = (tl.phase_code[idx] == SINGLE) & (tl.step_index[idx] >= 0) & \
                (tl.step_index[idx] < len(cur.plan.steps))
            segment[k_fed:k1] = tl.segment[idx]
            timeline_of[k_fed:k1] = len(timelines)
            if not timelines or timelines[-1] is not tl:
                timelines.append(tl)
            else:
                timeline_of[k_fed:k1] -= 1
            if dyn is None:
                for k in range(k_fed, k1):
                    kk = min(k, cur.n - 1)
                    s = pattern.step(cur.zmp.zmp_xy_m[kk:kk + L])
                    c_cx[k], c_cy[k] = s.com_m
                    c_rx[k], c_ry[k] = s.zmp_ref_m
            k_fed = k1

    def phase_events(k_from: int, k_to: int) -> None:
        """Lift-off / touch-down events and the landed feet to measure, for ticks k_from..k_to."""
        nonlocal last_phase_key, steps_completed
        for k in range(k_from, k_to + 1):
            tl = timelines[timeline_of[k]]
            ph = tl.phases[segment[k]]
            phase_key = (ph.step_index, ph.kind)
            if phase_key == last_phase_key:
                continue
            t = k * dt
            plan = tl.plan
            if ph.kind == "single" and ph.swing_side is not None:
                events.append((t, "liftoff", f"step {ph.step_index}: {ph.swing_side} foot lifts off"))
            if last_phase_key is not None and last_phase_key[1] == "single" and 0 <= last_phase_key[0] < len(plan.steps):
                i = last_phase_key[0]
                st = plan.steps[i]
                events.append((t, "touchdown", f"step {i}: {st.side} foot touches down"))
                steps_completed += 1
                landed[i] = (st.side, np.array([st.pose.x_m, st.pose.y_m]))
            last_phase_key = phase_key
            # a landed foot is measured once it is the support foot again (or at the end)
            if ph.kind == "single":
                for i in [i for i, (side, _) in landed.items() if ph.support_side == side]:
                    side, xy = landed.pop(i)
                    placement_rows.append((k, 0 if side == "left" else 1, xy))

    def book_events(k_from: int, k_to: int) -> None:
        """Phase events of the simulated ticks k_from..k_to, looked at only where the phase changes."""
        if timeline_of[k_from] != timeline_of[k_to] or segment[k_from] != segment[k_to] or k_from == 0 \
                or segment[k_from] != segment[k_from - 1] or timeline_of[k_from] != timeline_of[k_from - 1]:
            phase_events(k_from, k_to)

    k_push = None
    if push is not None:
        k_push = int(round(push.time_s / dt))
    trunk_name = robot.mj.model.body(robot.mj.trunk_body).name
    try:
        k = 0
        while k < n_ticks:
            # -- the whole-body stage: targets of tick kc, the last of this period ------------------
            kc = min(k + every - 1, n_ticks - 1)
            tc = kc * dt
            feed(kc)
            kkc = min(kc, cur.n - 1)
            ph = cur.timeline.sample(kkc)
            if dyn is not None:
                zmp_ref_c = dyn.zmp_ref[kc]
                com_ref = dyn.com_ref[kc] + dyn.correction[kc]
                km_ref = dyn.zmp_ref[max(k - 1, 0)]
            else:
                zmp_ref_c = (c_rx[kc], c_ry[kc])
                com_ref = np.array([c_cx[kc], c_cy[kc]])
                km_ref = (c_rx[max(k - 1, 0)], c_ry[max(k - 1, 0)])
            poses, ik_support, swing_u = feet_targets(cur, ph, tc)
            planned_poses[kc] = poses
            lpose, rpose = (anchor.apply(j, poses[j], swing_u[j], sole_pos[j], sole_yaw[j]) for j in (0, 1))
            # the stabilizer compares the latest measured ZMP with the reference of its tick
            offset = stab.update(km_ref, zmp_meas)
            offset_xy[kc] = offset
            com_cmd = com_target(com_ref + offset, tc, com0, z_c)
            q = ik.solve(BodyTargets(com_m=com_cmd, left_foot=pose_matrix(*lpose), right_foot=pose_matrix(*rpose),
                                     trunk_yaw_rad=mean_angle(lpose[3], rpose[3]), support=ik_support),
                         predict=True)
            q_new = qmap.placo_to_ctrl(q)
            # weight share of the left foot: from the reference ZMP between the two sole centres
            if ik_support == "double":
                ax, ay = lpose[0], lpose[1]
                abx, aby = rpose[0] - ax, rpose[1] - ay
                u = ((zmp_ref_c[0] - ax) * abx + (zmp_ref_c[1] - ay) * aby) / max(abx * abx + aby * aby, 1e-9)
                left_share = 1.0 - min(1.0, max(0.0, u))
            else:
                left_share = 1.0 if ik_support == "left" else 0.0
            qd_ik = np.array(placo_robot.state.qd)
            qdd_ik = None if qd_ik_prev is None else (qd_ik - qd_ik_prev) / dt_wb
            qd_ik_prev = qd_ik
            tau_new = qmap.placo_to_ctrl(np.concatenate([np.zeros(7), ik.feedforward_torques(qdd_ik, left_share)]))
            if tau_prev is None:
                tau_prev = tau_new
            # servo targets ramp from the previous period's to these over the period's ticks
            m_ticks = kc - k + 1
            T = m_ticks * dt
            # Positions ramp linearly to q_new; the velocity feedforward ramps from the previous
            # period's mean velocity to this one's, so that the servo torque has no kv * dv step
            # at every solve (a constant velocity per period put a 50 Hz ripple of about 4 mm rms
            # into the measured ZMP; this halves it and widens the single-support margins).
            v_bar = (q_new - q_prev) / T
            if v_from is None:
                v_from = v_bar
            sv = np.arange(1, m_ticks + 1)[:, None] / m_ticks
            ramp = sim.servo_ctrl(q_prev + sv * (q_new - q_prev), velocity_scale * (v_from + sv * (v_bar - v_from)),
                                  tau_prev + sv * (tau_new - tau_prev))
            v_from = v_bar
            q_prev, tau_prev = q_new, tau_new

            # -- physics, tick by tick ---------------------------------------------------------------
            for i in range(1, m_ticks + 1):
                if k_push is not None and k + i - 1 == k_push:
                    dx, dy = PUSH_DIRECTIONS[push.direction]
                    t = k_push * dt
                    sim.apply_external_force(trunk_name, (push.force_n * dx, push.force_n * dy, 0.0),
                                             t + push.duration_s)
                    events.append((t, "push", f"{push.force_n:g} N {push.direction} for {push.duration_s:g} s"))
                sim.advance(ramp[i - 1], check=i == m_ticks)
                trace.add()
                k_done += 1
                fell_reason = sim.check_fall()
                if fell_reason is not None:
                    break
            book_events(k, k_done - 1)  # the ticks simulated (a fall ends the period early)
            if fell_reason is not None:
                events.append((sim.time_s, "fall", fell_reason))
                break
            row = k_done - 1  # what the next solve reads
            zmp_meas = zmp_from_wrenches(*trace.foot_wrench(row))
            sole_pos, sole_yaw = trace.sole_pose(row)
            if progress is not None and (k // every) % 10 == 0:
                progress(trace.t_s[row])
            k = kc + 1
    except RunFailed as exc:
        if k_done > k:
            book_events(k, k_done - 1)
        failure = str(exc)
        events.append((k_done * dt, "failure", failure))
    wall_loop = time.perf_counter()
    if progress is not None:
        progress(k_done * dt)

    n = k_done
    if dyn is not None:  # the samples the loop read (a replan rewrote only the ticks after it)
        c_cx[:], c_cy[:] = dyn.com_ref.T
        c_rx[:], c_ry[:] = dyn.zmp_ref.T
        com_corr[:] = dyn.correction
    for kc_, poses_ in planned_poses.items():
        for side, p_ in zip(("left", "right"), poses_):
            (cols[f"{side}_sole_planned_x"][kc_], cols[f"{side}_sole_planned_y"][kc_],
             cols[f"{side}_sole_planned_z"][kc_], cols[f"{side}_sole_planned_yaw"][kc_]) = p_
    z = measure_zmp_series(trace.foot_force_N(), trace.foot_moment_Nm(), trace.sole_pos_m, trace.sole_rot, foot)
    ts = _trace_columns(trace, z)
    ts.update({k_: v[:n] for k_, v in cols.items()})
    _fill_commands(ts, cols, offset_xy[:n], com_corr[:n], com0, z_c, dt, n)
    f = trace.foot_force_N()
    for j, side in enumerate(("left", "right")):
        for a, axis in enumerate("xyz"):
            ts[f"f_{side}_{axis}"] = f[:, j, a].copy()
    ts["zmp_error_m"] = np.hypot(ts["zmp_measured_x"] - ts["zmp_ref_x"], ts["zmp_measured_y"] - ts["zmp_ref_y"])
    ts["support_planned"] = support_planned[:n].tolist()
    sole_xyz = trace.sole_pos_m
    placement_err = [float(np.hypot(*(sole_xyz[k_, j, :2] - xy))) for k_, j, xy in placement_rows if k_ < n]
    # feet that landed but were not yet measured: measure at the last tick
    if n and fell_reason is None:
        for side, xy in landed.values():
            last = np.array([ts[f"{side}_sole_x"][-1], ts[f"{side}_sole_y"][-1]])
            placement_err.append(float(np.hypot(*(last - xy))))
    wall = time.perf_counter() - wall0
    metrics = _metrics(cfg, scenario, robot, ts, single_planned[:n], cur.plan, steps_completed,
                       placement_err, fell_reason, failure, n * dt, wall, sim)
    metrics["loop_wall_time_s"] = wall_loop - wall0
    marks = [FootstepMark(side=s_.side, x_m=cx, y_m=cy, yaw_rad=s_.pose.yaw_rad, length_m=foot.length_m,
                          width_m=foot.width_m, t_land_s=float(cur.timeline.single_end_s[i]),
                          replanned=i in replanned_steps)
             for i, s_ in enumerate(cur.plan.steps) for cx, cy in [s_.pose.sole_centre(foot)]]
    log = RunLog(t_s=ts["t"], qpos=trace.qpos[:n].copy(), series=ts, footsteps=marks,
                 support_polygons=[z.polygon(i) for i in range(n)], events=events,
                 metadata={"robot": desc.name, "scenario": scenario.name, "method": cfg.pattern.method,
                           "stabilizer": "on" if cfg.stabilizer.enabled else "off",
                           "package_version": __version__, "config": cfg.to_dict()},
                 body_pos_m=trace.body_pos_m[:n], body_quat_wxyz=trace.body_quat_wxyz[:n])
    return RunResult(columns=ts, metrics=metrics, fell=fell_reason is not None, failure=failure, log=log,
                     mj_model=robot.mj.model)


def _trace_columns(trace: Trace, z) -> dict:
    """The common columns of timeseries.parquet (`ticks.FLOAT_COLUMNS`) from the raw trace."""
    n = trace.n
    q = trace.qpos[:n]
    rot = trace.sole_rot[:n]
    yaw = np.arctan2(rot[:, :, 1, 0], rot[:, :, 0, 0])
    sole = trace.sole_pos_m[:n]
    out = {
        "t": trace.t_s[:n].copy(),
        "base_x": q[:, 0], "base_y": q[:, 1], "base_z": q[:, 2],
        "base_qw": q[:, 3], "base_qx": q[:, 4], "base_qy": q[:, 5], "base_qz": q[:, 6],
        "com_x": trace.com_m[:n, 0], "com_y": trace.com_m[:n, 1], "com_z": trace.com_m[:n, 2],
        "com_vx": trace.com_vel_m_s[:n, 0], "com_vy": trace.com_vel_m_s[:n, 1], "com_vz": trace.com_vel_m_s[:n, 2],
        "zmp_measured_x": z.zmp_xy_m[:, 0], "zmp_measured_y": z.zmp_xy_m[:, 1], "zmp_margin_m": z.margin_m,
        "fz_left": z.fz_N[:, 0], "fz_right": z.fz_N[:, 1],
        "cop_left_x": z.cop_xy_m[:, 0, 0], "cop_left_y": z.cop_xy_m[:, 0, 1],
        "cop_right_x": z.cop_xy_m[:, 1, 0], "cop_right_y": z.cop_xy_m[:, 1, 1],
        "left_sole_x": sole[:, 0, 0], "left_sole_y": sole[:, 0, 1], "left_sole_z": sole[:, 0, 2],
        "left_sole_yaw": yaw[:, 0],
        "right_sole_x": sole[:, 1, 0], "right_sole_y": sole[:, 1, 1], "right_sole_z": sole[:, 1, 2],
        "right_sole_yaw": yaw[:, 1],
        "trunk_tilt_rad": np.arccos(np.clip(trace.trunk_z_axis_z[:n], -1.0, 1.0)),
    }
    out = {k: np.array(v, dtype=float) for k, v in out.items()}
    out["support"] = list(z.support)
    return out


def _fill_commands(ts, cols, offset_xy, com_corr, com0, z_c, dt, n) -> None:
    """Per-tick commanded CoM: pattern + second stage + the stabilizer offset (held between its
    solves, as the servo targets ramp), blended in from the standing CoM like `com_target`."""
    have = np.flatnonzero(np.isfinite(offset_xy[:, 0]))
    off = np.zeros((n, 2))
    if len(have):
        t_all = np.arange(n, dtype=float)
        for a in (0, 1):
            off[:, a] = np.interp(t_all, have, offset_xy[have, a], left=0.0)
    ref = np.c_[ts["com_ref_x"], ts["com_ref_y"]] + com_corr + off
    t = np.arange(n) * dt
    fade = np.clip(1.0 - t / COM_FADE_S, 0.0, None)
    fade = fade * fade * (3 - 2 * fade)
    xy = ref + fade[:, None] * (com0[:2] - ref)
    ts["com_cmd_x"], ts["com_cmd_y"] = xy[:, 0].copy(), xy[:, 1].copy()
    ts["com_ref_z"] = np.full(n, z_c)
    # planned sole poses: exact at the solves, linear in between (yaw unwrapped)
    for side in ("left", "right"):
        for a in ("x", "y", "z", "yaw"):
            name = f"{side}_sole_planned_{a}"
            v = cols[name][:n]
            have = np.flatnonzero(np.isfinite(v))
            if len(have) == 0:
                ts[name] = v.copy()
                continue
            known = np.unwrap(v[have]) if a == "yaw" else v[have]
            out = np.interp(np.arange(n, dtype=float), have, known)
            ts[name] = (out + np.pi) % (2 * np.pi) - np.pi if a == "yaw" else out


def _jerk_rms(ts, dt: float, every: int = 1) -> float | None:
    """RMS of the third derivative of the commanded CoM (m/s^3), a smoothness figure, sampled at
    the whole-body solves (every `every` ticks, from the period's last tick): between them the
    stabilizer's offset is linear, and its kinks would measure the period, not the motion."""
    x, y = ts["com_cmd_x"][every - 1::every], ts["com_cmd_y"][every - 1::every]
    if len(x) < 4:
        return None
    j = np.hypot(np.diff(x, 3), np.diff(y, 3)) / (every * dt) ** 3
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
        "com_jerk_rms_mps3": _jerk_rms(ts, cfg.sim.control_dt_s,
                                       int(round(cfg.sim.whole_body_dt_s / cfg.sim.control_dt_s))),
        "ticks": int(len(ts["t"])),
        "wall_per_tick_us": 1e6 * wall / len(ts["t"]) if len(ts["t"]) else None,
        "parameters": cfg.to_dict(),
    }
