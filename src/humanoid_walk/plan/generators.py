"""Footstep plans from a few parameters: stand, straight (forward or backward), lateral, turn and
curve, each alternating feet from a double-support stance at the robot's foot spacing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import (
    DEFAULT_END_HOLD_S,
    DEFAULT_START_HOLD_S,
    SIDES,
    Footstep,
    FootstepPlan,
    other_side,
)
from humanoid_walk.robot.description import WalkParams
from humanoid_walk.validators import one_of

GAITS = ("step-over", "step-to")
"""Stair gaits: one footstep per tread (the feet passing each other), or both feet on each tread."""

# ---- generators -------------------------------------------------------------------------------


def _per_step(value: float | Sequence[float], n: int, name: str) -> list[float]:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)] * n
    vals = [float(v) for v in value]
    if len(vals) != n:
        raise UserError(f"{name} lists {len(vals)} values for {n} steps")
    return vals


def _stance(start: ContactPose, spacing_m: float) -> tuple[ContactPose, ContactPose]:
    return start.offset(0.0, spacing_m / 2.0), start.offset(0.0, -spacing_m / 2.0)


def _check_side(side: str) -> str:
    return one_of(side, "first_side", SIDES)


def _make_plan(left: ContactPose, right: ContactPose, sides: Sequence[str], poses: Sequence[ContactPose],
               walk: WalkParams,
               single_support_s: float | Sequence[float] | None, double_support_s: float | Sequence[float] | None,
               start_hold_s: float, end_double_support_s: float | None, end_hold_s: float) -> FootstepPlan:
    n = len(sides)
    ss = _per_step(walk.single_support_s if single_support_s is None else single_support_s, n,
                   "single_support_s")
    ds = _per_step(walk.double_support_s if double_support_s is None else double_support_s, n,
                   "double_support_s")
    steps = [Footstep(s, p, a, b) for s, p, a, b in zip(sides, poses, ss, ds)]
    end_ds = walk.double_support_s if end_double_support_s is None else float(end_double_support_s)
    return FootstepPlan(left, right, steps, float(start_hold_s), end_ds, float(end_hold_s))


def stand(duration_s: float, walk: WalkParams, *, start: ContactPose = ContactPose(0.0, 0.0, 0.0),
          foot_spacing_m: float | None = None) -> FootstepPlan:
    """No step: double support with the ZMP between the feet for `duration_s`."""
    td = walk.double_support_s
    if not (duration_s > td and math.isfinite(duration_s)):
        raise UserError(f"stand duration_s must be > {td} s (the final transfer), got {duration_s}")
    left, right = _stance(start, walk.foot_spacing_m if foot_spacing_m is None else foot_spacing_m)
    return FootstepPlan(left, right, [], duration_s - td, td, 0.0)


def straight(n_steps: int, step_length_m: float | Sequence[float], walk: WalkParams, *,
             foot_spacing_m: float | Sequence[float] | None = None, first_side: str = "left", close: bool = True,
             start: ContactPose = ContactPose(0.0, 0.0, 0.0), single_support_s: float | Sequence[float] | None = None,
             double_support_s: float | Sequence[float] | None = None, start_hold_s: float = DEFAULT_START_HOLD_S,
             end_double_support_s: float | None = None,
             end_hold_s: float = DEFAULT_END_HOLD_S, gait: str = "step-over") -> FootstepPlan:
    """Walk along the start heading (negative step_length_m: backward).

    `gait` ("step-over" or "step-to", `GAITS`) says how stairs are climbed (`stair_steps.straight_on`,
    the generator on a terrain); without stairs both give these footsteps.

    Each footstep lands `step_length_m` ahead of the support foot and `foot_spacing_m` beside it
    (both in the support foot's frame, scalars or one value per step). With a scalar length and
    `close`, the last step lands beside the support foot: the body moves (n_steps - 1) * length.
    The start stance has the robot's nominal foot spacing around `start`.
    """
    n = _count(n_steps)
    side = _check_side(first_side)
    one_of(gait, "gait", GAITS)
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


def lateral(n_steps: int, step_width_m: float, walk: WalkParams, *, foot_spacing_m: float | None = None,
            start: ContactPose = ContactPose(0.0, 0.0, 0.0), single_support_s: float | Sequence[float] | None = None,
            double_support_s: float | Sequence[float] | None = None,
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
         foot_spacing_m: float | None = None, start: ContactPose = ContactPose(0.0, 0.0, 0.0),
         single_support_s: float | Sequence[float] | None = None,
         double_support_s: float | Sequence[float] | None = None, start_hold_s: float = DEFAULT_START_HOLD_S,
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
        centre = replace(start, yaw_rad=start.yaw_rad + dyaw * p)
        sides += [lead, other_side(lead)]
        poses += [centre.offset(0.0, sgn * w / 2), centre.offset(0.0, -sgn * w / 2)]
    return _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s,
                      start_hold_s, end_double_support_s, end_hold_s)


def curve(n_steps: int, step_length_m: float, walk: WalkParams, *, radius_m: float | None = None,
          yaw_per_step_rad: float | None = None, foot_spacing_m: float | None = None, first_side: str = "left",
          start: ContactPose = ContactPose(0.0, 0.0, 0.0), single_support_s: float | Sequence[float] | None = None,
          double_support_s: float | Sequence[float] | None = None,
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


def _count(n_steps: int) -> int:
    if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 1:
        raise UserError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    return int(n_steps)


GENERATORS = {"stand": stand, "straight": straight, "lateral": lateral, "turn": turn, "curve": curve}
