"""PlaCo's own `WalkPatternGenerator` as a pattern generator (`--method placo`, the outside baseline).

PlaCo plans the horizontal CoM as a QP over piecewise-constant CoM jerk on a coarse grid per
support (LIPM, `lipm_dt_s`), with the ZMP (c - c''/omega^2) held inside each support polygon by
hard constraints at the grid knots, a soft pull towards the support's centre, and the CoM at
rest over the final support's centre at the end. It is not the paper's method: it sees the whole
plan, not a ZMP window (the walking loop's window is ignored, `window_length` is 1).

Our plan -> PlaCo supports. PlaCo's list of footsteps is [first swinging foot's start pose, the
other start pose, step 0, step 1, ...] (the feet must alternate); `make_supports` turns it into
[start double, (single, double) per step without the last double, end double]. So PlaCo's start
support is our start hold + the double support before step 0, and its end support our final
transfer + final hold; every other phase is one support. Each support's duration is set through
its `time_ratio` (duration = default duration x time_ratio; the number of QP steps stays the
default's), so per-step phase times (scenario `phase-times`) are expressed exactly, not refused.
The defaults are the plan's longest single / double / start-end supports, so a scaled support's
QP step is at most `lipm_dt_s`. Footstep frames are put at the sole *centres* (origin + the
description's foot offset, with yaw), so PlaCo's support rectangles are our feet.

The samples are PlaCo's trajectory at t = k dt (k counts `step` calls), clamped to its end (at
rest). The reference ZMP returned is c - c''/omega^2 with the project's omega^2 = GRAVITY_MPS2 / z_c
(9.81);
PlaCo's own model uses g = 9.80665 (`LIPM::compute_omega`; its CoM height is kept at z_c), a
difference of c'' z_c (1/9.80665 - 1/9.81), at most 34 um on Talos `forward`.

PlaCo's ZMP constraints hold at the QP knots t_start + j * lipm_dt, j >= 1, of each support, and
its soft ZMP target in a double support is the middle of the feet: at lift-off the reference ZMP
is still there (outside the support foot) and reaches the foot within the first QP step of the
single support (Talos: 24 mm beyond the sole edge at lift-off, inside after 15 ms at lipm_dt
0.05 s). That is PlaCo's method, kept as it is (the phase times match ours exactly).

Cost: `humanoid-walk bench --part placo` measures plan, replan and per-tick costs.

Replanning (`replan`): the new plan's supports from the one under way at t (its `elapsed_ratio`
set to the part already done), passed to `WalkPatternGenerator.replan`, which starts from the old
trajectory's CoM position, velocity and acceleration at t: the CoM stays C2-continuous.
"""

from __future__ import annotations

import math
import time

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose, mean_angle
from humanoid_walk.geometry import GRAVITY_MPS2
from humanoid_walk.pattern.streaming import PatternSample
from humanoid_walk.plan.footsteps import FootstepPlan
from humanoid_walk.plan.timeline import PlanTimeline
from humanoid_walk.robot.description import FootGeometry

G_PLACO_MPS2 = 9.80665
"""PlaCo's gravity (`LIPM::compute_omega`)."""


DEFAULT_LIPM_DT_S = 0.05


DEFAULT_ZMP_MARGIN_M = 0.01


TIME_TOL_S = 1e-9


def _import_placo():
    from humanoid_walk.robot.placo_model import _import

    return _import("placo")


def placo_support_durations_s(plan: FootstepPlan) -> np.ndarray:
    """Durations of PlaCo's supports for `plan` (seconds): [start hold + Td_0, Ts_0, Td_1, Ts_1,
    ..., Ts_{n-1}, final transfer + final hold]; a plan without steps is one support."""
    n = len(plan.steps)
    if n == 0:
        return np.array([plan.duration_s])
    d = [plan.start_hold_s + plan.steps[0].double_support_s]
    for i, st in enumerate(plan.steps):
        if i > 0:
            d.append(st.double_support_s)
        d.append(st.single_support_s)
    d.append(plan.end_double_support_s + plan.end_hold_s)
    return np.asarray(d, dtype=float)


def placo_support_kinds(plan: FootstepPlan) -> list[str]:
    """'start', 'single', 'double' or 'end' for each of PlaCo's supports (as the durations)."""
    n = len(plan.steps)
    if n == 0:
        return ["end"]
    return ["start"] + ["single", "double"] * (n - 1) + ["single", "end"]


def check_alternating(plan: FootstepPlan) -> None:
    """PlaCo's footstep list alternates feet; a plan that moves one foot twice is refused."""
    for i in range(1, len(plan.steps)):
        if plan.steps[i].side == plan.steps[i - 1].side:
            raise UserError(f"method placo needs steps that alternate feet: step {i + 1} moves the "
                            f"{plan.steps[i].side} foot again (after step {i})")


def _frame(pose: ContactPose, foot: FootGeometry) -> np.ndarray:
    """4x4 world frame at the sole centre of `pose`, with its orientation (`foot` that side's)."""
    return pose.offset(foot.offset_x_m, foot.offset_y_m).transform()


class PlacoPattern:
    """PlaCo's WalkPatternGenerator behind the streaming-pattern interface of the walking loop.

    `step(window)` returns sample k (t = k dt) of PlaCo's CoM trajectory and advances; the window
    is ignored. `replan(plan, timeline, t)` replans from the trajectory's state at t.
    Costs (seconds): `plan_cost_s` (the constructor: PlaCo robot, supports and plan),
    `qp_plan_cost_s` (`WalkPatternGenerator.plan` alone) and `replan_costs_s` (each `replan`).
    """

    window_length: int = 1

    def __init__(self, robot, plan: FootstepPlan, timeline: PlanTimeline, com_height_m: float,
                 dt_s: float, *, lipm_dt_s: float = DEFAULT_LIPM_DT_S,
                 zmp_margin_m: float = DEFAULT_ZMP_MARGIN_M):
        if not (com_height_m > 0 and math.isfinite(com_height_m)):
            raise UserError(f"method placo: com_height_m must be > 0, got {com_height_m}")
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise UserError(f"method placo: dt must be > 0, got {dt_s}")
        if not (lipm_dt_s > 0 and math.isfinite(lipm_dt_s)):
            raise UserError(f"method placo: lipm_dt_s must be > 0, got {lipm_dt_s}")
        if not (zmp_margin_m >= 0 and math.isfinite(zmp_margin_m)):
            raise UserError(f"method placo: zmp_margin_m must be >= 0, got {zmp_margin_m}")
        self._placo = _import_placo()
        self.desc = robot.desc
        self.foot: FootGeometry = robot.desc.foot
        self.com_height_m = float(com_height_m)
        self.dt_s = float(dt_s)
        self.lipm_dt_s = float(lipm_dt_s)
        self.zmp_margin_m = float(zmp_margin_m)
        self.omega = math.sqrt(GRAVITY_MPS2 / self.com_height_m)
        self.k = 0
        self.plan_cost_s = 0.0
        self.replan_costs_s: list[float] = []
        self.replan_success: list[bool] = []

        t0 = time.perf_counter()
        self._robot = robot.make_placo()  # held: the generator keeps a C++ reference to it
        com0 = np.asarray(self._robot.com_world(), dtype=float)
        self._check(plan, timeline)
        self.params = self._parameters(plan)
        self.wpg = self._placo.WalkPatternGenerator(self._robot, self.params)
        self.initial_com_m = self._initial_com(plan, com0[:2])
        supports = self._supports(plan)
        t1 = time.perf_counter()
        try:
            traj = self.wpg.plan(supports, np.array([*self.initial_com_m, self.com_height_m]), 0.0)
        except RuntimeError as exc:
            raise UserError(f"method placo: PlaCo cannot plan the CoM for this plan ({exc})") from None
        t2 = time.perf_counter()
        self.plan_cost_s = t2 - t0
        self.qp_plan_cost_s = t2 - t1
        self.plan = plan
        self.timeline = timeline
        self._trajs: list[tuple[float, object]] = [(0.0, traj)]

    # ---- set-up ------------------------------------------------------------------------------------
    def _check(self, plan: FootstepPlan, timeline: PlanTimeline) -> None:
        check_alternating(plan)
        if abs(timeline.dt_s - self.dt_s) > 1e-12:
            raise UserError(f"method placo: timeline dt {timeline.dt_s} differs from dt {self.dt_s}")
        if abs(timeline.duration_s - plan.duration_s) > TIME_TOL_S:
            raise UserError("method placo: the timeline is not the plan's")

    def _parameters(self, plan: FootstepPlan):
        """HumanoidParameters whose default supports are the plan's longest ones (exact for a
        uniform plan: time_ratio 1 for every single support), QP step <= lipm_dt_s."""
        p = self._placo.HumanoidParameters()
        d = placo_support_durations_s(plan)
        kinds = placo_support_kinds(plan)
        ts = max((x for x, k in zip(d, kinds) if k == "single"), default=self.desc.walk.single_support_s)
        td = max((x for x, k in zip(d, kinds) if k == "double"), default=self.desc.walk.double_support_s)
        tse = max(x for x, k in zip(d, kinds) if k in ("start", "end"))
        n_ss = max(1, math.ceil(ts / self.lipm_dt_s - 1e-9))
        p.single_support_duration = float(ts)
        p.single_support_timesteps = int(n_ss)
        lipm_dt = ts / n_ss
        # timesteps = round(ratio * n_ss): pick the ratio that gives ceil(T / lipm_dt) steps
        p.double_support_ratio = max(1, math.ceil(td / lipm_dt - 1e-9)) / n_ss
        p.startend_double_support_ratio = max(1, math.ceil(tse / lipm_dt - 1e-9)) / n_ss
        p.walk_com_height = self.com_height_m
        p.foot_length = self.foot.length_m
        p.foot_width = self.foot.width_m
        p.feet_spacing = self.desc.walk.foot_spacing_m
        p.zmp_margin = self.zmp_margin_m
        p.walk_foot_height = self.desc.walk.step_height_m
        p.walk_trunk_pitch = 0.0
        p.foot_zmp_target_x = 0.0
        p.foot_zmp_target_y = 0.0
        return p

    def _initial_com(self, plan: FootstepPlan, com0_xy: np.ndarray) -> np.ndarray:
        """The robot's standing CoM (nominal posture, soles' midpoint at the origin, yaw 0) moved
        to the plan's start stance (midpoint of the start sole frames, mean yaw)."""
        left, right = plan.left_start, plan.right_start
        yaw = mean_angle(left.yaw_rad, right.yaw_rad)
        mid = ContactPose((left.x_m + right.x_m) / 2, (left.y_m + right.y_m) / 2, yaw)
        return np.array(mid.point(float(com0_xy[0]), float(com0_xy[1])))

    def _footstep(self, side: str, pose: ContactPose):
        placo = self._placo
        f = placo.Footstep(self.foot.width_m, self.foot.length_m)
        f.side = placo.HumanoidRobot_Side.left if side == "left" else placo.HumanoidRobot_Side.right
        f.frame = _frame(pose, self.foot.on(side))
        return f

    def _supports(self, plan: FootstepPlan):
        """PlaCo supports of `plan` with their durations set (time_ratio), t_start 0."""
        placo = self._placo
        fs = placo.Footsteps()
        first = plan.steps[0].side if plan.steps else "left"
        second = "right" if first == "left" else "left"
        start = {"left": plan.left_start, "right": plan.right_start}
        fs.append(self._footstep(first, start[first]))
        fs.append(self._footstep(second, start[second]))
        for st in plan.steps:
            fs.append(self._footstep(st.side, st.pose))
        supports = placo.FootstepsPlanner.make_supports(fs, 0.0, True, True, True)
        durations = placo_support_durations_s(plan)
        if len(supports) != len(durations):
            raise UserError(f"method placo: PlaCo made {len(supports)} supports for "
                            f"{len(durations)} phases")
        for i, d in enumerate(durations):
            s = supports[i]
            s.time_ratio = float(d) / self.wpg.support_default_duration(s)
        return supports

    # ---- queries -----------------------------------------------------------------------------------
    def _traj_at(self, t_s: float):
        for t_from, traj in reversed(self._trajs):
            if t_s >= t_from - TIME_TOL_S:
                return traj
        return self._trajs[0][1]

    @property
    def trajectory(self):
        """The current (latest) placo.WPGTrajectory."""
        return self._trajs[-1][1]

    def sample_at(self, t_s: float) -> PatternSample:
        """The reference at time t (clamped to the trajectory's span; at rest after its end)."""
        traj = self._traj_at(t_s)
        t = min(max(t_s, traj.t_start), traj.t_end)
        c = np.asarray(traj.get_p_world_CoM(t))[:2]
        v = np.asarray(traj.get_v_world_CoM(t))[:2]
        a = np.asarray(traj.get_a_world_CoM(t))[:2]
        if t_s > traj.t_end:
            v, a = np.zeros(2), np.zeros(2)
        return PatternSample(c, v, a, c - a / (self.omega * self.omega))

    def step(self, zmp_window_xy_m=None) -> PatternSample:
        """Sample k (t = k dt) of PlaCo's trajectory; then k += 1. The window is ignored."""
        s = self.sample_at(self.k * self.dt_s)
        self.k += 1
        return s

    def run_profile(self, profile_xy_m=None, k_from: int = 0, k_to: int = 0, first_row: int = 0):
        """`step` for samples k_from .. k_to - 1 (the profile is ignored, as `step` ignores its
        window): CoM (K, 2), reference ZMP (K, 2) and, as states, the CoM velocity and
        acceleration (K, 2, 2)."""
        self.k = int(k_from)
        samples = [self.step(None) for _ in range(int(k_to) - int(k_from))]
        com = np.array([s.com_m for s in samples]).reshape(-1, 2)
        zmp = np.array([s.zmp_ref_m for s in samples]).reshape(-1, 2)
        states = np.array([[s.com_vel_mps, s.com_acc_mps2] for s in samples]).reshape(-1, 2, 2)
        return com, zmp, states

    def part_times_s(self) -> np.ndarray:
        """(m, 2) start and end of each of PlaCo's supports in the current trajectory, seconds,
        read back from the trajectory (at each support's midpoint by our durations)."""
        traj = self.trajectory
        edges = np.concatenate([[0.0], np.cumsum(placo_support_durations_s(self.plan))])
        mids = (edges[:-1] + edges[1:]) / 2
        out = [(traj.get_part_t_start(m), traj.get_part_t_end(m)) for m in mids if m >= traj.t_start]
        return np.asarray(out, dtype=float).reshape(-1, 2)

    # ---- replanning ----------------------------------------------------------------------------------
    def replan(self, plan: FootstepPlan, timeline: PlanTimeline, t_s: float) -> None:
        """The steps ahead changed at t_s: replan PlaCo's trajectory from its state at t_s."""
        if not math.isfinite(t_s) or t_s < 0:
            raise UserError(f"method placo: replan time {t_s} is not a finite time >= 0")
        t0 = time.perf_counter()
        self._check(plan, timeline)
        old = self._traj_at(t_s)
        durations = placo_support_durations_s(plan)
        edges = np.concatenate([[0.0], np.cumsum(durations)])
        if t_s >= min(edges[-1], old.t_end) - TIME_TOL_S:
            raise UserError(f"method placo: replan at t={t_s:g} s is after the plan's end "
                            f"({edges[-1]:g} s)")
        j = int(np.searchsorted(edges, t_s + TIME_TOL_S, side="right") - 1)
        supports = self._supports(plan)
        rest = self._placo.Supports()
        for i in range(j, len(supports)):
            rest.append(supports[i])
        first = rest[0]
        first.t_start = float(edges[j])
        first.elapsed_ratio = max(0.0, (t_s - edges[j]) / (edges[j + 1] - edges[j]))
        try:
            traj = self.wpg.replan(rest, old, float(t_s))
        except RuntimeError as exc:
            raise UserError(f"method placo: PlaCo cannot replan at t={t_s:g} s ({exc})") from None
        self.replan_costs_s.append(time.perf_counter() - t0)
        self.replan_success.append(bool(traj.replan_success))
        self._trajs = [(a, b) for a, b in self._trajs if a < t_s - TIME_TOL_S] + [(float(t_s), traj)]
        self.plan, self.timeline = plan, timeline
