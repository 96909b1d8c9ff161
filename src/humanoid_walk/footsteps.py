"""Footstep plans: poses in the world frame, phase timing, generators, limits, TOML, replanning.

A plan starts in double support with the ZMP between the two sole centres (`start_hold_s`). Each
footstep then has a double support of `double_support_s` that transfers the ZMP onto the support
foot (the other side's current pose), and a single support of `single_support_s` with the ZMP held
on the support foot while the `side` foot swings to `pose`. After the last step the ZMP moves to the
middle of the final feet in `end_double_support_s` and stays there for `end_hold_s`. This is the
paper's desired ZMP (Sec. II), built in the world frame from 2D poses with yaw, so any walking
direction and turning work.

Segment numbering (shared with `zmp_plan.desired_zmp`): 0 start hold; 2i+1 double support before
step i; 2i+2 single support of step i; 2n+1 final transfer; 2n+2 final hold (n steps).
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.files import check_keys, read_toml
from humanoid_walk.robots import FootGeometry, WalkParams
from humanoid_walk.zmp_plan import DesiredZmp, desired_zmp

SIDES = ("left", "right")
DOUBLE, SINGLE = 0, 1
"""Phase codes of `PlanTimeline.phase_code`."""
DEFAULT_START_HOLD_S = 1.0
DEFAULT_END_HOLD_S = 1.0


def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi), radians."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def other_side(side: str) -> str:
    return "right" if side == "left" else "left"


# ---- data ------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Pose2D:
    """A sole frame on the floor: position (metres) and yaw (radians) in the world frame."""

    x_m: float
    y_m: float
    yaw_rad: float = 0.0

    def point(self, dx_m: float, dy_m: float) -> tuple[float, float]:
        """World coordinates of the point (dx, dy) given in this frame."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return self.x_m + c * dx_m - s * dy_m, self.y_m + s * dx_m + c * dy_m

    def offset(self, dx_m: float, dy_m: float, dyaw_rad: float = 0.0) -> Pose2D:
        """The pose (dx, dy, dyaw) expressed in this frame, as a world pose."""
        x, y = self.point(dx_m, dy_m)
        return Pose2D(x, y, self.yaw_rad + dyaw_rad)

    def relative_to(self, ref: Pose2D) -> Pose2D:
        """This pose in the frame of `ref` (yaw wrapped to [-pi, pi))."""
        c, s = math.cos(ref.yaw_rad), math.sin(ref.yaw_rad)
        dx, dy = self.x_m - ref.x_m, self.y_m - ref.y_m
        return Pose2D(c * dx + s * dy, -s * dx + c * dy, wrap_angle(self.yaw_rad - ref.yaw_rad))

    def sole_centre(self, foot: FootGeometry) -> tuple[float, float]:
        """Centre of the sole rectangle: origin plus the foot offset rotated by yaw."""
        return self.point(foot.offset_x_m, foot.offset_y_m)

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.x_m, self.y_m, self.yaw_rad)

    def is_finite(self) -> bool:
        return all(math.isfinite(v) for v in (self.x_m, self.y_m, self.yaw_rad))


@dataclass(frozen=True, slots=True)
class Footstep:
    """The `side` foot swings to `pose` during `single_support_s`, after a double support of
    `double_support_s` (which comes *before* this step's single support)."""

    side: str
    pose: Pose2D
    single_support_s: float
    double_support_s: float

    def __post_init__(self):
        if self.side not in SIDES:
            raise UserError(f"footstep side {self.side!r} is not 'left' or 'right'")


@dataclass(frozen=True)
class FootstepPlan:
    """Start feet, footsteps in order (any sequence, stored as a tuple), and the start hold, final
    transfer and final hold durations (seconds). Immutable: replanning builds a new plan."""

    left_start: Pose2D
    right_start: Pose2D
    steps: tuple[Footstep, ...]
    start_hold_s: float = DEFAULT_START_HOLD_S
    end_double_support_s: float = 0.1
    end_hold_s: float = DEFAULT_END_HOLD_S
    _stances: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "steps", tuple(self.steps))
        left, right = self.left_start, self.right_start
        stances = [(left, right)]
        for st in self.steps:
            if st.side == "left":
                left = st.pose
            else:
                right = st.pose
            stances.append((left, right))
        object.__setattr__(self, "_stances", tuple(stances))

    def feet_before(self, i: int) -> tuple[Pose2D, Pose2D]:
        """(left, right) poses before step i; i = len(steps) gives the final feet."""
        return self._stances[i]

    @property
    def final_feet(self) -> tuple[Pose2D, Pose2D]:
        return self._stances[-1]

    def support_pose(self, i: int) -> Pose2D:
        """The support foot of step i (the other side's current pose)."""
        left, right = self._stances[i]
        return right if self.steps[i].side == "left" else left

    def segment_durations_s(self) -> np.ndarray:
        """(2n+3,) durations: start hold, (double, single) per step, final transfer, final hold."""
        d = [self.start_hold_s]
        for st in self.steps:
            d += [st.double_support_s, st.single_support_s]
        d += [self.end_double_support_s, self.end_hold_s]
        return np.asarray(d, dtype=float)

    @property
    def duration_s(self) -> float:
        return float(self.segment_durations_s().sum())

    def segment_edges_s(self) -> np.ndarray:
        """(2n+4,) segment boundaries, seconds (computed as in `zmp_plan.desired_zmp`)."""
        return np.concatenate([[0.0], np.cumsum(self.segment_durations_s())])

    def distance_m(self) -> float:
        """Distance between the start and final mid-feet points."""
        (l0, r0), (l1, r1) = self._stances[0], self._stances[-1]
        return math.hypot((l1.x_m + r1.x_m - l0.x_m - r0.x_m) / 2, (l1.y_m + r1.y_m - l0.y_m - r0.y_m) / 2)


def transform_steps(steps: Sequence[Footstep], frame: Pose2D) -> list[Footstep]:
    """Steps given in `frame` (a world pose), expressed in the world frame."""
    return [Footstep(st.side, frame.offset(*st.pose.as_tuple()), st.single_support_s,
                     st.double_support_s) for st in steps]


def transform_plan(plan: FootstepPlan, frame: Pose2D) -> FootstepPlan:
    """A plan written about the origin, moved to `frame` (e.g. the robot's initial mid-feet pose).
    Apply the same `frame` to replanned steps (`transform_steps`)."""
    return FootstepPlan(frame.offset(*plan.left_start.as_tuple()),
                        frame.offset(*plan.right_start.as_tuple()),
                        transform_steps(plan.steps, frame), plan.start_hold_s,
                        plan.end_double_support_s, plan.end_hold_s)


# ---- desired ZMP and timeline -----------------------------------------------------------------


def _mid(a: Pose2D, b: Pose2D, foot: FootGeometry) -> tuple[float, float]:
    (ax, ay), (bx, by) = a.sole_centre(foot), b.sole_centre(foot)
    return (ax + bx) / 2.0, (ay + by) / 2.0


def zmp_support_points(plan: FootstepPlan, foot: FootGeometry) -> np.ndarray:
    """(n+2, 2) ZMP hold points: start middle, each step's support sole centre, final middle."""
    pts = [_mid(*plan.feet_before(0), foot)]
    pts += [plan.support_pose(i).sole_centre(foot) for i in range(len(plan.steps))]
    pts.append(_mid(*plan.final_feet, foot))
    return np.asarray(pts, dtype=float)


def plan_to_zmp(plan: FootstepPlan, foot: FootGeometry, dt_s: float) -> DesiredZmp:
    """Desired ZMP of a plan, sampled every dt_s (world frame), via `zmp_plan.desired_zmp`."""
    d = plan.segment_durations_s()
    return desired_zmp(zmp_support_points(plan, foot), hold_s=d[0::2], transfer_s=d[1::2], dt_s=dt_s)


@dataclass(frozen=True, slots=True)
class Phase:
    """One segment of a plan, as the walking loop needs it (precomputed, shared by its ticks)."""

    segment: int
    kind: str
    """'double' or 'single'."""
    start_s: float
    end_s: float
    step_index: int
    """-1 in the start hold, i for step i's double and single support, n after the last step."""
    support_side: str | None
    """Side that supports in step i's single support (also during its double support); None in
    the start and final holds/transfer."""
    swing_side: str | None
    """The `side` of step i (swinging in 'single', about to swing in 'double'); None otherwise."""
    left_start: Pose2D
    """Left foot pose at the start of this step (before it)."""
    right_start: Pose2D
    target: Pose2D | None
    """Step i's landing pose, None outside steps."""
    support_label: str
    """'double', 'left' or 'right' (the supporting foot in single support)."""

    @property
    def support_pose(self) -> Pose2D | None:
        if self.support_side is None:
            return None
        return self.left_start if self.support_side == "left" else self.right_start

    @property
    def swing_start(self) -> Pose2D | None:
        if self.swing_side is None:
            return None
        return self.left_start if self.swing_side == "left" else self.right_start


class PlanTimeline:
    """Per-sample phase information of a plan on the grid t = k dt (same grid and segment
    rounding as `plan_to_zmp`). Per tick: `at(t)` or `sample(k)` is an index and a list lookup."""

    def __init__(self, plan: FootstepPlan, dt_s: float):
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise UserError(f"dt must be > 0, got {dt_s}")
        self.plan, self.dt_s = plan, float(dt_s)
        n = len(plan.steps)
        edges = plan.segment_edges_s()
        self.n_samples = int(round(edges[-1] / dt_s)) + 1
        self.t_s = np.arange(self.n_samples) * dt_s
        k_edges = np.round(edges / dt_s)
        seg = np.searchsorted(k_edges, np.arange(self.n_samples), side="right") - 1
        self.segment = np.clip(seg, 0, 2 * n + 2).astype(np.int32)
        """(N,) segment index of each sample."""
        phases = []
        for s in range(2 * n + 3):
            if s == 0:
                i, kind = -1, "double"
            elif s >= 2 * n + 1:
                i, kind = n, "double"
            else:
                i, kind = (s - 1) // 2, ("double" if s % 2 == 1 else "single")
            left, right = plan.feet_before(max(i, 0))
            if 0 <= i < n:
                st = plan.steps[i]
                swing, support, target = st.side, other_side(st.side), st.pose
            else:
                swing = support = target = None
            label = support if kind == "single" else "double"
            phases.append(Phase(s, kind, float(edges[s]), float(edges[s + 1]), i, support, swing,
                                left, right, target, label))
        self.phases: tuple[Phase, ...] = tuple(phases)
        seg_code = np.array([SINGLE if p.kind == "single" else DOUBLE for p in phases], np.int8)
        self.phase_code = seg_code[self.segment]
        """(N,) DOUBLE (0) or SINGLE (1)."""
        self.step_index = np.array([p.step_index for p in phases], np.int32)[self.segment]
        """(N,) current step index (-1 start hold, n after the last step)."""
        self.support_planned = np.array([p.support_label for p in phases])[self.segment]
        """(N,) 'double' | 'left' | 'right' (the supporting foot)."""
        self.single_start_s = edges[2:2 * n + 2:2].copy()
        """(n,) start of each step's single support (lift-off), seconds."""
        self.single_end_s = edges[3:2 * n + 3:2].copy()
        """(n,) end of each step's single support (touch-down), seconds."""

    @property
    def duration_s(self) -> float:
        return float(self.plan.segment_edges_s()[-1])

    def index(self, t_s: float) -> int:
        """Sample index of time t (nearest tick, clamped to the plan)."""
        k = int(round(t_s / self.dt_s))
        return 0 if k < 0 else (self.n_samples - 1 if k >= self.n_samples else k)

    def sample(self, k: int) -> Phase:
        return self.phases[self.segment[k]]

    def at(self, t_s: float) -> Phase:
        return self.phases[self.segment[self.index(t_s)]]

    def step_phase(self, i: int) -> tuple[Phase, Phase]:
        """(double, single) phases of step i."""
        return self.phases[2 * i + 1], self.phases[2 * i + 2]


# ---- generators -------------------------------------------------------------------------------


def _per_step(value, n: int, name: str) -> list[float]:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)] * n
    vals = [float(v) for v in value]
    if len(vals) != n:
        raise UserError(f"{name} lists {len(vals)} values for {n} steps")
    return vals


def _stance(start: Pose2D, spacing_m: float) -> tuple[Pose2D, Pose2D]:
    return start.offset(0.0, spacing_m / 2.0), start.offset(0.0, -spacing_m / 2.0)


def _check_side(side: str) -> str:
    if side not in SIDES:
        raise UserError(f"first_side {side!r} is not 'left' or 'right'")
    return side


def _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s,
               start_hold_s, end_double_support_s, end_hold_s) -> FootstepPlan:
    n = len(sides)
    ss = _per_step(walk.single_support_s if single_support_s is None else single_support_s, n,
                   "single_support_s")
    ds = _per_step(walk.double_support_s if double_support_s is None else double_support_s, n,
                   "double_support_s")
    steps = [Footstep(s, p, a, b) for s, p, a, b in zip(sides, poses, ss, ds)]
    end_ds = walk.double_support_s if end_double_support_s is None else float(end_double_support_s)
    return FootstepPlan(left, right, steps, float(start_hold_s), end_ds, float(end_hold_s))


def stand(duration_s: float, walk: WalkParams, *, start: Pose2D = Pose2D(0.0, 0.0, 0.0),
          foot_spacing_m: float | None = None) -> FootstepPlan:
    """No step: double support with the ZMP between the feet for `duration_s`."""
    td = walk.double_support_s
    if not (duration_s > td and math.isfinite(duration_s)):
        raise UserError(f"stand duration_s must be > {td} s (the final transfer), got {duration_s}")
    left, right = _stance(start, walk.foot_spacing_m if foot_spacing_m is None else foot_spacing_m)
    return FootstepPlan(left, right, [], duration_s - td, td, 0.0)


def straight(n_steps: int, step_length_m, walk: WalkParams, *, foot_spacing_m=None,
             first_side: str = "left", close: bool = True, start: Pose2D = Pose2D(0.0, 0.0, 0.0),
             single_support_s=None, double_support_s=None, start_hold_s: float = DEFAULT_START_HOLD_S,
             end_double_support_s: float | None = None,
             end_hold_s: float = DEFAULT_END_HOLD_S) -> FootstepPlan:
    """Walk along the start heading (negative step_length_m: backward).

    Each footstep lands `step_length_m` ahead of the support foot and `foot_spacing_m` beside it
    (both in the support foot's frame, scalars or one value per step). With a scalar length and
    `close`, the last step lands beside the support foot: the body moves (n_steps - 1) * length.
    The start stance has the robot's nominal foot spacing around `start`.
    """
    n = _count(n_steps)
    side = _check_side(first_side)
    w0 = walk.foot_spacing_m
    scalar = isinstance(step_length_m, (int, float))
    lengths = _per_step(step_length_m, n, "step_length_m")
    if scalar and close:
        lengths[-1] = 0.0
    widths = _per_step(w0 if foot_spacing_m is None else foot_spacing_m, n, "foot_spacing_m")
    left, right = _stance(start, w0)
    feet = {"left": left, "right": right}
    sides, poses = [], []
    for i in range(n):
        support = feet[other_side(side)]
        pose = support.offset(lengths[i], widths[i] if side == "left" else -widths[i])
        feet[side] = pose
        sides.append(side)
        poses.append(pose)
        side = other_side(side)
    return _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s,
                      start_hold_s, end_double_support_s, end_hold_s)


def lateral(n_steps: int, step_width_m: float, walk: WalkParams, *, foot_spacing_m=None,
            start: Pose2D = Pose2D(0.0, 0.0, 0.0), single_support_s=None, double_support_s=None,
            start_hold_s: float = DEFAULT_START_HOLD_S, end_double_support_s: float | None = None,
            end_hold_s: float = DEFAULT_END_HOLD_S) -> FootstepPlan:
    """Side-steps of `step_width_m` (positive: to the left): the leading foot moves out, then the
    other foot follows back to the nominal spacing. n_steps footsteps (even: n_steps/2 pairs)."""
    n = _count(n_steps)
    if n % 2:
        raise UserError(f"lateral n_steps must be even (lead and follow), got {n}")
    d = float(step_width_m)
    if d == 0 or not math.isfinite(d):
        raise UserError(f"lateral step_width_m must be non-zero, got {step_width_m}")
    w = walk.foot_spacing_m if foot_spacing_m is None else float(foot_spacing_m)
    lead = "left" if d > 0 else "right"
    sgn = 1.0 if d > 0 else -1.0
    left, right = _stance(start, w)
    sides, poses = [], []
    for p in range(1, n // 2 + 1):
        centre = start.offset(0.0, d * p)
        sides += [lead, other_side(lead)]
        poses += [centre.offset(0.0, sgn * w / 2), centre.offset(0.0, -sgn * w / 2)]
    return _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s,
                      start_hold_s, end_double_support_s, end_hold_s)


def turn(total_yaw_rad: float, walk: WalkParams, *, yaw_per_step_rad: float | None = None,
         foot_spacing_m=None, start: Pose2D = Pose2D(0.0, 0.0, 0.0), single_support_s=None,
         double_support_s=None, start_hold_s: float = DEFAULT_START_HOLD_S,
         end_double_support_s: float | None = None,
         end_hold_s: float = DEFAULT_END_HOLD_S) -> FootstepPlan:
    """Turn in place about `start`: the feet stay `foot_spacing_m` apart on a circle around it.

    Pairs of steps (the foot on the turning side opens, the other closes), each pair turning by
    total / ceil(|total| / yaw_per_step_rad) (default limit: the robot's step_yaw_max_rad).
    """
    total = float(total_yaw_rad)
    if total == 0 or not math.isfinite(total):
        raise UserError(f"turn total_yaw_rad must be non-zero, got {total_yaw_rad}")
    lim = walk.step_yaw_max_rad if yaw_per_step_rad is None else float(yaw_per_step_rad)
    if not (lim > 0 and math.isfinite(lim)):
        raise UserError(f"turn yaw_per_step_rad must be > 0, got {yaw_per_step_rad}")
    pairs = max(1, math.ceil(abs(total) / lim - 1e-9))
    dyaw = total / pairs
    w = walk.foot_spacing_m if foot_spacing_m is None else float(foot_spacing_m)
    lead = "left" if total > 0 else "right"
    sgn = 1.0 if total > 0 else -1.0
    left, right = _stance(start, w)
    sides, poses = [], []
    for p in range(1, pairs + 1):
        centre = Pose2D(start.x_m, start.y_m, start.yaw_rad + dyaw * p)
        sides += [lead, other_side(lead)]
        poses += [centre.offset(0.0, sgn * w / 2), centre.offset(0.0, -sgn * w / 2)]
    return _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s,
                      start_hold_s, end_double_support_s, end_hold_s)


def curve(n_steps: int, step_length_m: float, walk: WalkParams, *, radius_m: float | None = None,
          yaw_per_step_rad: float | None = None, foot_spacing_m=None, first_side: str = "left",
          start: Pose2D = Pose2D(0.0, 0.0, 0.0), single_support_s=None, double_support_s=None,
          start_hold_s: float = DEFAULT_START_HOLD_S, end_double_support_s: float | None = None,
          end_hold_s: float = DEFAULT_END_HOLD_S) -> FootstepPlan:
    """Walk along a circular arc (positive radius / yaw per step: turning left).

    The mid-feet line advances `step_length_m` of arc per step (yaw per step = length / radius);
    each foot lands `foot_spacing_m / 2` beside the arc, so the left and right poses lie on circles
    of radius R - w/2 and R + w/2 about the centre. The last step closes beside the other foot.
    """
    n = _count(n_steps)
    side = _check_side(first_side)
    L = float(step_length_m)
    if (radius_m is None) == (yaw_per_step_rad is None):
        raise UserError("curve needs exactly one of radius_m and yaw_per_step_rad")
    if radius_m is not None:
        if radius_m == 0 or not math.isfinite(radius_m):
            raise UserError(f"curve radius_m must be non-zero, got {radius_m}")
        dyaw = L / float(radius_m)
    else:
        dyaw = float(yaw_per_step_rad)
    if dyaw == 0 or not math.isfinite(dyaw):
        raise UserError(f"curve yaw per step must be non-zero, got {dyaw}")
    R = L / dyaw
    w = walk.foot_spacing_m if foot_spacing_m is None else float(foot_spacing_m)
    left, right = _stance(start, w)
    sides, poses = [], []
    for i in range(n):
        j = min(i + 1, n - 1)  # the last step closes at the same arc station as the one before
        th = dyaw * j
        centre = start.offset(R * math.sin(th), R * (1.0 - math.cos(th)), th)
        sides.append(side)
        poses.append(centre.offset(0.0, w / 2 if side == "left" else -w / 2))
        side = other_side(side)
    return _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s,
                      start_hold_s, end_double_support_s, end_hold_s)


def _count(n_steps) -> int:
    if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 1:
        raise UserError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    return int(n_steps)


GENERATORS = {"stand": stand, "straight": straight, "lateral": lateral, "turn": turn, "curve": curve}


# ---- validation -------------------------------------------------------------------------------


def _rect(pose: Pose2D, foot: FootGeometry) -> np.ndarray:
    cx, cy = pose.sole_centre(foot)
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    hx, hy = foot.length_m / 2, foot.width_m / 2
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return local @ np.array([[c, s], [-s, c]]) + (cx, cy)


def rectangles_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test of two convex quadrilaterals (4, 2); touching counts as apart."""
    for poly in (a, b):
        for i in range(4):
            e = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-e[1], e[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() + 1e-12 or pb.max() <= pa.min() + 1e-12:
                return False
    return True


def _check_pair(what: str, swing_side: str, swing: Pose2D, support: Pose2D, walk: WalkParams,
                foot: FootGeometry, check_length: bool = True) -> None:
    sx, sy = swing.sole_centre(foot)
    px, py = support.sole_centre(foot)
    c, s = math.cos(support.yaw_rad), math.sin(support.yaw_rad)
    dx, dy = c * (sx - px) + s * (sy - py), -s * (sx - px) + c * (sy - py)
    lat = dy if swing_side == "left" else -dy
    dyaw = wrap_angle(swing.yaw_rad - support.yaw_rad)
    tol = 1e-9
    if check_length and abs(dx) > walk.step_length_max_m + tol:
        raise UserError(f"{what}: step length {dx:.4g} m in the support foot's frame exceeds "
                        f"step_length_max_m {walk.step_length_max_m:g}")
    if lat <= 0:
        raise UserError(f"{what}: feet cross: the {swing_side} foot lands {abs(dy):.4g} m on the "
                        f"wrong side of the {other_side(swing_side)} foot")
    if lat < walk.step_width_min_m - tol:
        raise UserError(f"{what}: lateral distance {lat:.4g} m is under step_width_min_m "
                        f"{walk.step_width_min_m:g}")
    if lat > walk.step_width_max_m + tol:
        raise UserError(f"{what}: lateral distance {lat:.4g} m is over step_width_max_m "
                        f"{walk.step_width_max_m:g}")
    if abs(dyaw) > walk.step_yaw_max_rad + tol:
        raise UserError(f"{what}: yaw change {dyaw:.4g} rad between the feet exceeds "
                        f"step_yaw_max_rad {walk.step_yaw_max_rad:g}")
    if rectangles_overlap(_rect(swing, foot), _rect(support, foot)):
        raise UserError(f"{what}: the foot rectangles overlap (lateral distance {lat:.4g} m, "
                        f"yaw {dyaw:.4g} rad)")


def _duration(what: str, name: str, v: float, allow_zero: bool) -> None:
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        raise UserError(f"{what}: {name} must be {'>= 0' if allow_zero else '> 0'}, got {v}")


def check_plan(plan: FootstepPlan, walk: WalkParams, foot: FootGeometry) -> None:
    """Raise UserError naming the first step the robot cannot make (and the bad value).

    Checks, with the support foot's frame and sole centres: |step length| <= step_length_max_m,
    step_width_min_m <= lateral distance <= step_width_max_m, the swing foot on its own side (no
    crossing), |yaw between the feet| <= step_yaw_max_rad, no overlap of the foot rectangles;
    durations > 0 (holds >= 0) and finite; poses finite.
    """
    for name in ("left_start", "right_start"):
        if not getattr(plan, name).is_finite():
            raise UserError(f"plan {name} pose {getattr(plan, name)} is not finite")
    _duration("plan", "start_hold_s", plan.start_hold_s, True)
    _duration("plan", "end_double_support_s", plan.end_double_support_s, False)
    _duration("plan", "end_hold_s", plan.end_hold_s, True)
    _check_pair("start stance", "left", plan.left_start, plan.right_start, walk, foot,
                check_length=True)
    for i, st in enumerate(plan.steps):
        what = f"step {i} ({st.side} foot)"
        if not st.pose.is_finite():
            raise UserError(f"{what}: pose {st.pose.as_tuple()} is not finite")
        _duration(what, "single_support_s", st.single_support_s, False)
        _duration(what, "double_support_s", st.double_support_s, False)
        _check_pair(what, st.side, st.pose, plan.support_pose(i), walk, foot)


# ---- online replanning ------------------------------------------------------------------------


def replace_steps_after(plan: FootstepPlan, t_s: float, new_steps: Sequence[Footstep],
                        dt_s: float) -> FootstepPlan:
    """Replace the steps whose swing has not started by t with `new_steps`.

    On the tick grid (k = round(t / dt)): a step whose single support starts at or before tick k
    is kept; the later ones are replaced. If the first replaced step's double support is already
    under way at t, the ZMP is moving to its support foot: the first new step must swing the same
    foot, and keeps that double-support duration, so that the desired ZMP before t is unchanged.
    The holds and the final transfer keep their durations. Check the result with `check_plan`.
    """
    if not math.isfinite(t_s):
        raise UserError(f"replan time {t_s} is not finite")
    new_steps = list(new_steps)
    k_t = round(t_s / dt_s)
    edges = plan.segment_edges_s()
    k_edges = np.round(edges / dt_s)
    n = len(plan.steps)
    keep = 0
    while keep < n and k_edges[2 * keep + 2] <= k_t:  # single support of step `keep` started
        keep += 1
    transfer_start = k_edges[2 * keep + 1]  # double support of step `keep` (or final transfer)
    if transfer_start < k_t:
        if keep == n:
            if new_steps:
                raise UserError(f"replan at t={t_s:g} s: the plan's last step has ended "
                                f"(final transfer from {edges[2 * keep + 1]:g} s); too late to add steps")
            return plan
        old = plan.steps[keep]
        if not new_steps or new_steps[0].side != old.side:
            got = new_steps[0].side if new_steps else "no step"
            raise UserError(
                f"replan at t={t_s:g} s: step {keep} is in its double support "
                f"({edges[2 * keep + 1]:g}-{edges[2 * keep + 2]:g} s) shifting onto the "
                f"{other_side(old.side)} foot; the first new step must swing the {old.side} foot, "
                f"got {got}")
        first = new_steps[0]
        new_steps[0] = Footstep(first.side, first.pose, first.single_support_s, old.double_support_s)
    return FootstepPlan(plan.left_start, plan.right_start, list(plan.steps[:keep]) + new_steps,
                        plan.start_hold_s, plan.end_double_support_s, plan.end_hold_s)


# ---- TOML -------------------------------------------------------------------------------------

_STEP_KEYS = ("side", "x_m", "y_m", "yaw_rad", "single_support_s", "double_support_s")
_PLAN_KEYS = ("left_start", "right_start", "start_hold_s", "end_double_support_s", "end_hold_s",
              "single_support_s", "double_support_s", "steps", "generator")


def _number(v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise UserError(f"{where} must be a number, got {v!r}")
    if not math.isfinite(v):
        raise UserError(f"{where} must be finite, got {v!r}")
    return float(v)


def _positive(v: Any, where: str, allow_zero: bool = False) -> float:
    x = _number(v, where)
    if x < 0 or (x == 0 and not allow_zero):
        raise UserError(f"{where} must be {'>= 0' if allow_zero else '> 0'}, got {v!r}")
    return x


def _pose(table: Any, where: str) -> Pose2D:
    if not isinstance(table, dict):
        raise UserError(f"{where} must be a table with x_m, y_m, yaw_rad, got {table!r}")
    check_keys(table, ("x_m", "y_m", "yaw_rad"), where)
    for key in ("x_m", "y_m"):
        if key not in table:
            raise UserError(f"{where}: missing key {key!r}")
    return Pose2D(_number(table["x_m"], f"{where}.x_m"), _number(table["y_m"], f"{where}.y_m"),
                  _number(table.get("yaw_rad", 0.0), f"{where}.yaw_rad"))


def steps_from_toml(items: Any, where: str, single_support_s: float,
                    double_support_s: float) -> list[Footstep]:
    """Parse an array of step tables (side, x_m, y_m required; yaw_rad 0 and durations default)."""
    if not isinstance(items, list):
        raise UserError(f"{where} must be an array of tables ([[steps]]), got {items!r}")
    steps = []
    for i, item in enumerate(items):
        w = f"{where}[{i}] (step {i})"
        if not isinstance(item, dict):
            raise UserError(f"{w} must be a table, got {item!r}")
        check_keys(item, _STEP_KEYS, w)
        for key in ("side", "x_m", "y_m"):
            if key not in item:
                raise UserError(f"{w}: missing key {key!r}")
        if item["side"] not in SIDES:
            raise UserError(f"{w}.side must be 'left' or 'right', got {item['side']!r}")
        pose = Pose2D(_number(item["x_m"], f"{w}.x_m"), _number(item["y_m"], f"{w}.y_m"),
                      _number(item.get("yaw_rad", 0.0), f"{w}.yaw_rad"))
        ss = _positive(item.get("single_support_s", single_support_s), f"{w}.single_support_s")
        ds = _positive(item.get("double_support_s", double_support_s), f"{w}.double_support_s")
        steps.append(Footstep(item["side"], pose, ss, ds))
    return steps


def _generator_from_toml(table: Any, walk: WalkParams, where: str) -> FootstepPlan:
    if not isinstance(table, dict):
        raise UserError(f"{where} must be a table, got {table!r}")
    table = dict(table)
    kind = table.pop("kind", None)
    if kind not in GENERATORS:
        raise UserError(f"{where}.kind must be one of {', '.join(GENERATORS)}, got {kind!r}")
    fn = GENERATORS[kind]
    params = inspect.signature(fn).parameters
    known = [p for p in params if p not in ("walk", "start")]
    known += ["start_x_m", "start_y_m", "start_yaw_rad"]
    if "total_yaw_rad" in params:
        known.append("total_yaw_deg")
    if "total_yaw_deg" in table:
        if "total_yaw_rad" in table:
            raise UserError(f"{where}: give total_yaw_rad or total_yaw_deg, not both")
        table["total_yaw_rad"] = math.radians(_number(table.pop("total_yaw_deg"), f"{where}.total_yaw_deg"))
    check_keys(table, known, f"{where} (kind {kind!r})")
    kwargs: dict[str, Any] = {}
    start = [table.pop(k, 0.0) for k in ("start_x_m", "start_y_m", "start_yaw_rad")]
    kwargs["start"] = Pose2D(*(_number(v, f"{where}.start") for v in start))
    for key, value in table.items():
        w = f"{where}.{key}"
        if key in ("first_side",):
            if value not in SIDES:
                raise UserError(f"{w} must be 'left' or 'right', got {value!r}")
        elif key == "close":
            if not isinstance(value, bool):
                raise UserError(f"{w} must be true or false, got {value!r}")
        elif key == "n_steps":
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise UserError(f"{w} must be an integer >= 1, got {value!r}")
        elif isinstance(value, list):
            value = [_number(v, f"{w}[{j}]") for j, v in enumerate(value)]
            if key.endswith("_s"):
                for j, v in enumerate(value):
                    _positive(v, f"{w}[{j}] (step {j})")
        else:
            value = _number(value, w)
            if key.endswith("_s"):
                _positive(value, w, allow_zero=key in ("start_hold_s", "end_hold_s"))
        kwargs[key] = value
    required = [p.name for p in params.values()
                if p.default is inspect.Parameter.empty and p.name != "walk"]
    for name in required:
        if name not in kwargs:
            raise UserError(f"{where} (kind {kind!r}): missing key {name!r}")
    return fn(walk=walk, **kwargs)


def plan_from_dict(data: dict, walk: WalkParams, foot: FootGeometry, where: str = "plan",
                   check: bool = True) -> FootstepPlan:
    """A plan from a parsed TOML table: either a `[generator]` table or explicit `[[steps]]`.

    Explicit form: optional `left_start`/`right_start` tables (default: the nominal stance about
    the origin), `start_hold_s`, `end_double_support_s`, `end_hold_s`, default per-step
    `single_support_s`/`double_support_s` (default: the robot's), and `[[steps]]` with side, x_m,
    y_m (required), yaw_rad, single_support_s, double_support_s. Checked with `check_plan`.
    """
    check_keys(data, _PLAN_KEYS, where)
    if "generator" in data:
        extra = sorted(set(data) - {"generator"})
        if extra:
            raise UserError(f"{where}: {extra[0]!r} cannot be combined with [generator] "
                            "(put it inside the generator table)")
        plan = _generator_from_toml(data["generator"], walk, f"{where}: generator")
    else:
        if "steps" not in data:
            raise UserError(f"{where}: missing [[steps]] (or a [generator] table)")
        w = f"{where}:"
        ss = _positive(data.get("single_support_s", walk.single_support_s), f"{w} single_support_s")
        ds = _positive(data.get("double_support_s", walk.double_support_s), f"{w} double_support_s")
        left0, right0 = _stance(Pose2D(0.0, 0.0, 0.0), walk.foot_spacing_m)
        left = _pose(data["left_start"], f"{w} left_start") if "left_start" in data else left0
        right = _pose(data["right_start"], f"{w} right_start") if "right_start" in data else right0
        plan = FootstepPlan(
            left, right, steps_from_toml(data["steps"], f"{w} steps", ss, ds),
            _positive(data.get("start_hold_s", DEFAULT_START_HOLD_S), f"{w} start_hold_s", True),
            _positive(data.get("end_double_support_s", walk.double_support_s),
                      f"{w} end_double_support_s"),
            _positive(data.get("end_hold_s", DEFAULT_END_HOLD_S), f"{w} end_hold_s", True),
        )
    if check:
        try:
            check_plan(plan, walk, foot)
        except UserError as exc:
            raise UserError(f"{where}: {exc}") from None
    return plan


def load_plan_toml(path: Path | str, walk: WalkParams, foot: FootGeometry) -> FootstepPlan:
    """Load and check a plan file (see `plan_from_dict` for the format)."""
    return plan_from_dict(read_toml(path, "plan file"), walk, foot, where=str(path))


def _pose_dict(p: Pose2D) -> dict:
    return {"x_m": p.x_m, "y_m": p.y_m, "yaw_rad": p.yaw_rad}


def step_to_dict(st: Footstep) -> dict:
    return {"side": st.side, **_pose_dict(st.pose), "single_support_s": st.single_support_s,
            "double_support_s": st.double_support_s}


def plan_to_toml(plan: FootstepPlan) -> str:
    """The plan in the explicit TOML form (every value written; `load_plan_toml` reads it back)."""
    import tomli_w

    data = {"start_hold_s": plan.start_hold_s, "end_double_support_s": plan.end_double_support_s,
            "end_hold_s": plan.end_hold_s, "left_start": _pose_dict(plan.left_start),
            "right_start": _pose_dict(plan.right_start),
            "steps": [step_to_dict(st) for st in plan.steps]}
    return tomli_w.dumps(data)
