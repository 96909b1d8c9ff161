"""Checks of a plan against the robot's step limits (length, width, yaw, no crossing, no foot
overlap) and its durations, before anything runs.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.geometry import placed_rectangle_xy
from humanoid_walk.plan.footsteps import FootstepPlan, other_side
from humanoid_walk.plan.surface import Surface, is_flat
from humanoid_walk.plan.terrain_checks import check_on_terrain
from humanoid_walk.robot.description import FootGeometry, WalkParams

# ---- validation -------------------------------------------------------------------------------


def _rect(pose: ContactPose, foot: FootGeometry) -> np.ndarray:
    """(4, 2) world corners of the sole rectangle at `pose` (`foot` that side's: `FootGeometry.on`)."""
    cx, cy = pose.sole_centre(foot)
    return placed_rectangle_xy(cx, cy, pose.yaw_rad, foot.length_m, foot.width_m)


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


def _centre(pose: ContactPose, foot: FootGeometry) -> ContactPose:
    """The pose of the sole rectangle's centre (`foot` that side's: `FootGeometry.on`)."""
    return pose.offset(foot.offset_x_m, foot.offset_y_m)


def _check_pair(what: str, swing_side: str, swing: ContactPose, support: ContactPose, walk: WalkParams,
                foot: FootGeometry, check_length: bool = True) -> None:
    swing_foot, support_foot = foot.on(swing_side), foot.on(other_side(swing_side))
    rel = _centre(swing, swing_foot).relative_to(_centre(support, support_foot))
    dx, dy, dyaw = rel.x_m, rel.y_m, rel.yaw_rad
    lat = dy if swing_side == "left" else -dy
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
    if rectangles_overlap(_rect(swing, swing_foot), _rect(support, support_foot)):
        raise UserError(f"{what}: the foot rectangles overlap (lateral distance {lat:.4g} m, "
                        f"yaw {dyaw:.4g} rad)")


def _duration(what: str, name: str, v: float, allow_zero: bool) -> None:
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        raise UserError(f"{what}: {name} must be {'>= 0' if allow_zero else '> 0'}, got {v}")


def check_plan(plan: FootstepPlan, walk: WalkParams, foot: FootGeometry, terrain: Surface | None = None) -> None:
    """Raise UserError naming the first step the robot cannot make (and the bad value).

    Checks, with the support foot's frame and sole centres: |step length| <= step_length_max_m,
    step_width_min_m <= lateral distance <= step_width_max_m, the swing foot on its own side (no
    crossing), |yaw between the feet| <= step_yaw_max_rad, no overlap of the foot rectangles;
    durations > 0 (holds >= 0) and finite; poses finite. On a terrain (not flat), also
    `terrain_checks.check_on_terrain`: each sole supported, the rise within step_height_max_m,
    the swings clear of every edge.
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
        what = f"step {i + 1} ({st.side} foot)"  # counted from 1
        if not st.pose.is_finite():
            raise UserError(f"{what}: pose {st.pose.as_tuple()} is not finite")
        _duration(what, "single_support_s", st.single_support_s, False)
        _duration(what, "double_support_s", st.double_support_s, False)
        _check_pair(what, st.side, st.pose, plan.support_pose(i), walk, foot)
    if not is_flat(terrain):
        check_on_terrain(plan, walk, foot, terrain)


def nearest_feasible_pose(target: ContactPose, side: str, support: ContactPose, walk: WalkParams,
                          foot: FootGeometry) -> ContactPose | None:
    """The pose nearest `target` (per coordinate of the support foot's frame, sole centres) that
    `check_plan` accepts for a `side` foot stepping beside `support`: length clipped to
    +-step_length_max_m, lateral distance to [step_width_min_m, step_width_max_m] on the foot's
    own side, yaw to +-step_yaw_max_rad. None when the clipped pose still overlaps the support
    foot (a turn at the width limit). The clipping moves the step in the support's sole plane;
    the pose keeps the target's height and tilt."""
    swing_foot, support_foot = foot.on(side), foot.on(other_side(side))
    support_centre = _centre(support, support_foot)
    rel = _centre(target, swing_foot).relative_to(support_centre)
    sign = 1.0 if side == "left" else -1.0
    dx = min(max(rel.x_m, -walk.step_length_max_m), walk.step_length_max_m)
    lat = min(max(sign * rel.y_m, walk.step_width_min_m), walk.step_width_max_m)
    dyaw = min(max(rel.yaw_rad, -walk.step_yaw_max_rad), walk.step_yaw_max_rad)
    centre = support_centre.offset(dx, sign * lat, dyaw)
    pose = replace(centre.with_point_at_origin(swing_foot.offset_x_m, swing_foot.offset_y_m), z_m=target.z_m,
                   roll_rad=target.roll_rad, pitch_rad=target.pitch_rad)
    if rectangles_overlap(_rect(pose, swing_foot), _rect(support, support_foot)):
        return None
    return pose
