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
from humanoid_walk.control.dynamics_filter import DynamicsFilter
from humanoid_walk.control.foot_anchor import FootAnchor
from humanoid_walk.control.references import com_target, feet_targets
from humanoid_walk.control.stabilizer import Stabilizer
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.errors import RunFailed
from humanoid_walk.geometry import mean_angle, pose_matrix
from humanoid_walk.measure.zmp import measure_zmp_series, zmp_from_wrenches
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.scenarios import Scenario
from humanoid_walk.plan.timeline import SINGLE
from humanoid_walk.robot.robot import Robot
from humanoid_walk.run.columns import EXTRA_COLUMNS, _fill_commands, _trace_columns
from humanoid_walk.run.metrics import _metrics
from humanoid_walk.run.result import RunResult
from humanoid_walk.sim.trace import Trace

PUSH_DIRECTIONS = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}


IK_WARM_TICKS = 20


"""IK solves on the t = 0 targets before the run; the simulation starts from their configuration."""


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
    from humanoid_walk.output.run_log import FootstepMark, RunLog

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
        from humanoid_walk.pattern.placo_adapter import PlacoPattern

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
