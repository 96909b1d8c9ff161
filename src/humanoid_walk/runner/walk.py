"""The walking loop: footsteps -> desired ZMP -> pattern (CoM) -> whole body (stabilizer, feet,
IK, torque feedforward) -> servo ramp -> MuJoCo -> measured ZMP, and back to the stabilizer.

Two rates. Every whole-body period (`sim.whole_body_dt_s`, n control ticks) the whole-body stage
solves for the servo targets of the period's last tick, from the plan, the pattern's reference
and the latest measurement; every control tick (`sim.control_dt_s`, the LIPM's T) the servo
targets move one step of their ramp and MuJoCo advances. The pattern samples of a known plan are
computed ahead by the dynamics filter, restarting at each replan. The measurement of the whole
run (ZMP, CoPs, support polygon, margin) is computed once after the loop from the raw trace,
except the latest ZMP and sole poses, which the stabilizer and the foot anchor read at each solve,
and the latest CoM, which footstep adaptation (`[stepping]`, after each period) checks the
capture point of: an adaptation replans the footsteps from the next tick, like a sudden change.

`run_walk(cfg, scenario, robot)` runs one experiment and returns a `RunResult` (time series,
metrics, the `RunLog` for the recording). It does no file I/O.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import RunConfig
from humanoid_walk.control.dynamics_filter import DynamicsFilter
from humanoid_walk.control.feedback import Feedback
from humanoid_walk.control.foot_anchor import FootAnchor
from humanoid_walk.control.foot_damping import FootDamping, FootDampingGains
from humanoid_walk.control.foot_force_difference import FootForceDifference, ForceDifferenceGains
from humanoid_walk.control.reference_stream import ReferenceStream
from humanoid_walk.control.references import feet_targets
from humanoid_walk.control.servo_ramp import ServoRamp
from humanoid_walk.control.stabilizer import StabilizerOutput, zero_output
from humanoid_walk.control.stabilizer_selection import make_stabilizer
from humanoid_walk.control.step_adaptation import StepAdapter
from humanoid_walk.control.swing_compensation import SwingCompensationGains, SwingFootCompensation
from humanoid_walk.control.whole_body import WholeBodyStage
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK, make_whole_body_ik
from humanoid_walk.errors import RunFailed, UserError
from humanoid_walk.events import EventLog
from humanoid_walk.frames import ContactPose, mean_angle
from humanoid_walk.measure.contact import trace_tick_contacts
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.selection import make_pattern, make_streaming_pattern
from humanoid_walk.pattern.streaming import StreamingPattern
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.scenarios import Scenario
from humanoid_walk.robot.robot import Robot
from humanoid_walk.robot.servos import servo_for
from humanoid_walk.runner.footstep_adaptation import CaptureLog, check_and_adapt
from humanoid_walk.runner.plan_feed import PlanFeed
from humanoid_walk.runner.push_schedule import PushSchedule
from humanoid_walk.runner.result import RunResult
from humanoid_walk.runner.step_events import StepEvents
from humanoid_walk.runner.walk_record import LoopOutcome, PlannedSeries, SolveLog, WalkRecord
from humanoid_walk.runner.walk_result import walk_result
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace
from humanoid_walk.stage_clock import NO_CLOCK, Clock

if TYPE_CHECKING:
    from humanoid_walk.pattern.protocol import PatternGenerator

IK_WARM_TICKS = 20
"""IK solves on the t = 0 targets before the run; the simulation starts from their configuration."""


def planned_duration(cfg: RunConfig, scenario: Scenario) -> float:
    """Simulated seconds of a run: --duration, or the plan (after its replans) plus the settle time."""
    if cfg.sim.duration_s is not None:
        return float(cfg.sim.duration_s)
    return scenario.duration_hint_s + cfg.sim.settle_s


@dataclass
class Walk:
    """The stages of one walk, what the loop hands between them, and what it records."""

    n_ticks: int
    every: int
    """Control ticks per whole-body period."""
    dt_s: float
    feed: PlanFeed
    whole_body: WholeBodyStage
    ramp: ServoRamp
    sim: Simulation
    trace: Trace
    pushes: PushSchedule
    steps: StepEvents
    events: EventLog
    feedback: Feedback
    """The latest simulated tick, for the next solve."""
    stabilizer: StabilizerOutput
    """The stabilizer's latest output, for footstep adaptation."""
    adapter: StepAdapter | None
    """Footstep adaptation (None: not active, `RunConfig.stepping_active`)."""
    capture: CaptureLog
    solves: SolveLog
    com0_m: np.ndarray
    """The standing CoM the CoM target blends in from."""
    com_height_m: float

    def record(self, outcome: LoopOutcome) -> WalkRecord:
        """What the result is built from, once the loop has ended."""
        feed, ref = self.feed, self.feed.reference
        planned = PlannedSeries(zmp_desired_xy_m=feed.zmp_desired_xy, zmp_ref_xy_m=ref.zmp_ref_xy_m,
                                com_ref_xy_m=ref.com_ref_xy_m, com_correction_xy_m=ref.correction_xy_m,
                                support_planned=feed.support_planned, single_planned=feed.single_planned,
                                zmp_plane_z_m=feed.zmp_plane_z_m, com_base_z_m=feed.com_base_z_m)
        return WalkRecord(
            n_ticks=self.n_ticks, every=self.every, dt_s=self.dt_s, com0_m=self.com0_m,
            com_height_m=self.com_height_m, trace=self.trace, outcome=outcome,
            fall_time_s=self.sim.fall_time_s, planned=planned, solves=self.solves, steps=self.steps,
            final_plan=feed.cur, unadapted_plan=feed.unadapted, replanned_steps=frozenset(feed.replanned_steps),
            stepping=self.adapter is not None, capture=self.capture,
            moved_steps=dict(self.adapter.moved) if self.adapter is not None else {},
            events=self.events.as_list())


def run_walk(cfg: RunConfig, scenario: Scenario, robot: Robot,
             progress: Callable[[float], None] | None = None, clock: Clock = NO_CLOCK) -> RunResult:
    """Simulate `scenario` on `robot` with the parameters of `cfg` (see the module docstring).

    `progress(t_s)` is called every 10 whole-body periods; `clock.lap(stage)` marks the end of
    each stage (the benchmark's timing points).
    """
    cfg.validate()
    if cfg.stepping_active and not scenario.world.terrain.is_flat:
        raise UserError(f"scenario {scenario.name!r}: footstep adaptation ([stepping]) moves footsteps on a flat "
                        "floor only; it would keep a moved step's height, whatever the terrain under it: "
                        "run it with --stepping off")
    cfg = cfg.for_robot(robot.desc.stabilizer)
    wall0 = time.perf_counter()  # the run's cost: set-up, pre-pass and the loop
    try:
        walk = set_up(cfg, scenario, robot, clock)
        outcome = walk_periods(walk, progress, clock)
    except RunFailed as exc:  # before the loop (the IK settling, the pre-pass): no tick simulated
        walk = set_up(cfg, scenario, robot, clock, prepass=False, settle=False)
        walk.events.add(0.0, "failure", str(exc))
        outcome = LoopOutcome(failure=str(exc))
    wall_loop = time.perf_counter()
    if progress is not None:
        progress(walk.trace.n * walk.dt_s)
    return walk_result(cfg, scenario, robot, walk.record(outcome), wall0, wall_loop)


def walk_periods(w: Walk, progress: Callable[[float], None] | None, clock: Clock) -> LoopOutcome:
    """The loop, one whole-body period at a time, until the run's end, a fall or a failure."""
    k = 0
    try:
        while k < w.n_ticks:
            kc = min(k + w.every - 1, w.n_ticks - 1)  # the period's last tick: the solve's target
            w.feed.feed(kc)
            clock.lap("plan")
            ref = w.feed.reference
            cmd = w.whole_body.solve(w.feed.cur, w.feed.phase_at(kc), kc * w.dt_s, ref.sample(kc),
                                     ref.sample(max(k - 1, 0)), w.feedback, clock)
            w.solves.book(kc, cmd.planned_poses, cmd.stabilizer.com_offset_m, cmd.stabilizer.zmp_offset_m)
            w.stabilizer = cmd.stabilizer
            ctrl = w.sim.servo_ctrl(*w.ramp.ramp(cmd.q_ctrl, cmd.tau_ctrl, kc - k + 1))
            clock.lap("servo ramp")
            fell = simulate_period(w, k, ctrl, clock)
            w.steps.book(k, w.trace.n - 1, w.feed)
            clock.lap("events")
            if fell is not None:
                w.events.add(w.sim.time_s, "fall", fell)
                return LoopOutcome(fell_reason=fell)
            w.feedback = latest_feedback(w.trace, float(w.feed.zmp_plane_z_m[w.trace.n - 1]))
            clock.lap("feedback")
            if w.adapter is not None:
                check_and_adapt(w.adapter, w.feed, w.trace, w.stabilizer, w.capture)
            clock.lap("stepping")
            if progress is not None and (k // w.every) % 10 == 0:
                progress(w.trace.t_s[w.trace.n - 1])
            k = kc + 1
    except RunFailed as exc:
        if w.trace.n > k:
            w.steps.book(k, w.trace.n - 1, w.feed)
        w.events.add(w.trace.n * w.dt_s, "failure", str(exc))
        return LoopOutcome(failure=str(exc))
    return LoopOutcome()


def simulate_period(w: Walk, k: int, ctrl: np.ndarray, clock: Clock) -> str | None:
    """MuJoCo through the period's ticks k, k + 1, ... with the servo targets `ctrl` (one row per
    tick), traced tick by tick; returns why the robot fell, if it did (the period ends there)."""
    last = len(ctrl) - 1
    for i, row in enumerate(ctrl):
        w.pushes.apply_due(k + i, w.sim, w.events)
        w.sim.advance(row, check=i == last)
        clock.lap("physics")
        w.trace.add()
        clock.lap("trace")
        fell = w.sim.check_fall()
        if fell is not None:
            return fell
    return None


def latest_feedback(trace: Trace, plane_z_m: float = 0.0) -> Feedback:
    """The measured ZMP (on the plane z = `plane_z_m`), the feet's forces and CoPs, the sole poses and
    the CoM of the trace's last row."""
    row = trace.n - 1
    sole_pos, sole_yaw = trace.sole_pose(row)
    c = trace_tick_contacts(trace, row, plane_z_m=plane_z_m)
    return Feedback(zmp_xy_m=c.zmp_xy_m, sole_pos_m=sole_pos, sole_yaw_rad=sole_yaw, foot_force_N=c.force_N,
                    cop_xy_m=c.cop_xy_m, sole_tilt_rad=trace.sole_tilt(row), com_m=trace.com_m[row].copy(),
                    com_vel_mps=trace.com_vel_m_s[row].copy())


def set_up(cfg: RunConfig, scenario: Scenario, robot: Robot, clock: Clock = NO_CLOCK, *,
           prepass: bool = True, settle: bool = True) -> Walk:
    """Every stage of the walk, with the IK settled on the t = 0 targets and the simulation
    started from that configuration, at rest; the dynamics filter's pre-pass done.

    `settle=False` starts from the nominal configuration and `prepass=False` leaves the filter
    out: the stages of a run that failed before its loop, so that it still has a result."""
    desc = robot.desc
    cfg = cfg.for_robot(desc.stabilizer)
    dt = cfg.sim.control_dt_s
    every = int(round(cfg.sim.whole_body_dt_s / dt))
    z_c = cfg.pattern.com_height_m or desc.walk.com_height_m
    lipm = LipmParams(com_height_m=z_c * cfg.model_error.com_height_scale, dt_s=dt)
    terrain = None if scenario.world.terrain.is_flat else scenario.world.terrain
    cur = PlanState(scenario.plan, desc.foot, dt, desc.walk.step_height_m, clearance_m=desc.walk.swing_clearance_m,
                    terrain=terrain)
    n_ticks = int(round(planned_duration(cfg, scenario) / dt))
    pattern = make_pattern(cfg.pattern, lipm, robot, cur, z_c)
    stance = (scenario.plan.left_start, scenario.plan.right_start)
    ik = make_whole_body_ik(robot, every * dt, stance)
    com0 = np.array(ik.robot.com_world())
    q0 = _settle_ik(ik, cur, com0) if settle else robot.nominal_q_placo.copy()
    sim = Simulation(robot.mj, dt)
    sim.reset(qpos=robot.qmap.placo_to_qpos(q0))
    sole_pos0, sole_yaw0 = sim.sole_pose()
    parts = cfg.stabilizer.parts()
    omega = LipmParams(com_height_m=z_c, dt_s=dt).omega  # the robot's own LIPM, without model error
    period = every * dt
    whole_body = WholeBodyStage(ik, make_stabilizer(cfg.stabilizer, omega, period),
                                FootAnchor(parts.foot_anchor_s, period), robot.qmap, com0, z_c, period, desc.foot,
                                force_difference(cfg, period), swing_compensation(cfg, period),
                                foot_damping(cfg, robot, period))
    clock.lap("set-up")
    dyn = _dynamics_filter(cfg, robot, pattern, lipm, cur, n_ticks, com0, z_c, stance) if prepass else None
    clock.lap("prepass")
    events = EventLog()
    reference = ReferenceStream(pattern, dyn, n_ticks, dt, z_c)
    return Walk(
        n_ticks=n_ticks, every=every, dt_s=dt,
        feed=PlanFeed(cur, scenario.replans, reference, n_ticks, desc.foot, desc.walk.step_height_m, dt, events),
        whole_body=whole_body, ramp=ServoRamp(robot.qmap.placo_to_ctrl(q0), parts.velocity_ff_scale, dt),
        sim=sim, trace=Trace(sim, n_ticks), pushes=_push_schedule(cfg, scenario, robot, dt),
        steps=StepEvents(events, dt), events=events,
        feedback=Feedback(zmp_xy_m=np.array([math.nan, math.nan]), sole_pos_m=sole_pos0, sole_yaw_rad=sole_yaw0),
        stabilizer=zero_output(),
        adapter=StepAdapter(cfg.stepping, desc.walk, desc.foot, omega, period) if cfg.stepping_active else None,
        capture=CaptureLog(n_ticks), solves=SolveLog(n_ticks), com0_m=com0, com_height_m=z_c)


def force_difference(cfg: RunConfig, period_s: float) -> FootForceDifference:
    """Foot force difference control of the run's `[stabilizer]` (inactive at zero gain)."""
    s = cfg.stabilizer
    gains = ForceDifferenceGains(s.parts().force_difference_gain, s.force_difference_leak_s, s.force_difference_max_m)
    return FootForceDifference(gains, period_s)


def swing_compensation(cfg: RunConfig, period_s: float) -> SwingFootCompensation:
    """The swing-foot compensation of the run's `[stabilizer]` (inactive when off)."""
    s, parts = cfg.stabilizer, cfg.stabilizer.parts()
    gains = SwingCompensationGains(parts.swing_height_s, parts.swing_tilt_s, s.swing_fade_s, s.swing_height_max_m,
                                   s.swing_tilt_max_rad)
    return SwingFootCompensation(gains, period_s)


def foot_damping(cfg: RunConfig, robot: Robot, period_s: float) -> FootDamping:
    """Foot damping of the run's `[stabilizer]` (inactive when off), at the stiffness of the servo
    of the robot's last left leg joint (the ankle's)."""
    s, legs = cfg.stabilizer, robot.desc.leg_joints
    gains = FootDampingGains(s.parts().foot_damping_rate, s.foot_damping_leak_s, 0.05, s.foot_damping_max_rad,
                             servo_for(robot.desc, legs[len(legs) // 2 - 1]).kp, s.foot_damping_filter_s)
    return FootDamping(gains, period_s)


def _push_schedule(cfg: RunConfig, scenario: Scenario, robot: Robot, dt_s: float) -> PushSchedule:
    """The scenario's pushes, or the configuration's push when the scenario has none."""
    pushes = list(scenario.pushes) or ([cfg.push] if cfg.push.force_n > 0 else [])
    return PushSchedule(pushes, robot.mj.model.body(robot.mj.trunk_body).name, dt_s)


def _settle_ik(ik: WholeBodyIK, cur: PlanState, com0: np.ndarray) -> np.ndarray:
    """IK solves on the t = 0 targets (its first solves move the posture); its q, at rest."""
    (lp0, rp0), sup0, _ = feet_targets(cur, cur.timeline.sample(0), 0.0)
    for _ in range(IK_WARM_TICKS):
        q0 = ik.solve(BodyTargets(com_m=com0.copy(), left_foot=lp0.transform(), right_foot=rp0.transform(),
                                  trunk_yaw_rad=mean_angle(lp0.yaw_rad, rp0.yaw_rad), support=sup0, time_s=0.0))
    ik.robot.state.qd[:] = 0.0
    return q0


def _dynamics_filter(cfg: RunConfig, robot: Robot, pattern: PatternGenerator, lipm: LipmParams, cur: PlanState,
                     n_ticks: int, com0: np.ndarray, z_c: float,
                     stance: tuple[ContactPose, ContactPose]) -> DynamicsFilter | None:
    """The dynamics filter with its pre-pass done, when the stabilizer's feedforward is on (only
    for the streaming generators: PlaCo's trajectory cannot be copied into a second stage)."""
    s = cfg.stabilizer
    gains = (s.feedforward_gain_x, s.feedforward_gain_y)
    if not s.parts().feedforward or not isinstance(pattern, StreamingPattern):
        return None
    dt = cfg.sim.control_dt_s
    dyn = DynamicsFilter(functools.partial(make_whole_body_ik, robot, stance=stance), pattern,
                         make_streaming_pattern(cfg.pattern, lipm), gains, n_ticks, com0, z_c, dt,
                         int(round(s.prepass_dt_s / dt)))
    dyn.compute(cur, 0)
    return dyn
