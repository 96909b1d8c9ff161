"""Checks of a plan against the terrain, before anything runs: every sole supported by one
plane, every footstep's rise or drop within the robot's limit, every swing clear of the edges it
passes over (called by `limits.check_plan` when a terrain is given).

The sole is looked at on the grid of `surface.sole_grid` (corners, edge midpoints, centre), the
points the terrain's `sole_patches` samples. Adjacent patches in one plane (a landing and the
ground beyond it) support a sole together.
"""

from __future__ import annotations

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import FootstepPlan
from humanoid_walk.plan.surface import Surface, sole_grid
from humanoid_walk.plan.swing_window import SUPPORT_TOLERANCE_M, clear_swing, plane_height, worst_gap
from humanoid_walk.robot.description import FootGeometry, WalkParams


def gaps_m(pose: ContactPose, foot: FootGeometry, terrain: Surface) -> list[tuple[float, str]]:
    """(height of the sole plane above the surface, the patch) at each point of the sole grid."""
    out = []
    for x, y in sole_grid(pose, foot):
        sp = terrain.surface_at(x, y)
        out.append((plane_height(pose, x, y) - sp.z_m, sp.patch))
    return out


def check_support(what: str, side: str, pose: ContactPose, foot: FootGeometry, terrain: Surface) -> None:
    """UserError unless every point of the sole lies on the surface (within 1 mm): the message
    names the patches the sole spans."""
    gaps = gaps_m(pose, foot, terrain)
    worst = max(gaps, key=lambda g: abs(g[0]))
    if abs(worst[0]) <= SUPPORT_TOLERANCE_M:
        return
    patches = sorted(terrain.sole_patches(pose, foot) | {p for _, p in gaps})
    if len(patches) > 1:
        raise UserError(f"{what}: the {side} sole spans {' and '.join(patches)} (a point of it "
                        f"{abs(worst[0]):.3g} m {'above' if worst[0] > 0 else 'below'} {worst[1]})")
    raise UserError(f"{what}: the {side} sole is {abs(worst[0]):.3g} m {'above' if worst[0] > 0 else 'below'} "
                    f"the surface of {patches[0]}")


def sole_centre_z(pose: ContactPose, foot: FootGeometry) -> float:
    return pose.point_3d(foot.offset_x_m, foot.offset_y_m)[2]


def check_rise(what: str, side: str, pose: ContactPose, support: ContactPose, walk: WalkParams,
               foot: FootGeometry, support_foot: FootGeometry) -> None:
    """UserError when the sole centre lands more than step_height_max_m above or below the
    support sole's centre (the leg's reach, like step_length_max_m in the support's frame)."""
    rise = sole_centre_z(pose, foot) - sole_centre_z(support, support_foot)
    if abs(rise) > walk.step_height_max_m + 1e-9:
        raise UserError(f"{what}: the {side} sole lands {abs(rise):.4g} m {'above' if rise > 0 else 'below'} "
                        f"the support sole, beyond step_height_max_m {walk.step_height_max_m:g}")


def check_swing(what: str, side: str, start: ContactPose, end: ContactPose, walk: WalkParams, foot: FootGeometry,
                terrain: Surface, support_z_m: float | None = None) -> None:
    """UserError when the swing from `start` to `end` (the one the walk will take:
    `swing_window.clear_swing` with the walk's step height and clearance and the support foot's
    height `support_z_m`) passes less than swing_clearance_m above a surface other than the two it
    leaves and lands on (an edge, a tread between, an obstacle), or dips into any surface
    (`swing_window.worst_gap`)."""
    tr = clear_swing(start, end, 0.0, 1.0, walk.step_height_m, walk.swing_clearance_m, foot, terrain, support_z_m)
    worst = worst_gap(tr, foot, terrain, walk.swing_clearance_m)
    if worst is not None:
        gap, u, patch = worst
        where = "below" if gap < 0 else "above"
        raise UserError(f"{what}: the {side} swing passes {abs(gap) * 100:.3g} cm {where} {patch} at "
                        f"{u:.0%} of the swing, under swing_clearance_m {walk.swing_clearance_m:g}")


def check_on_terrain(plan: FootstepPlan, walk: WalkParams, foot: FootGeometry, terrain: Surface) -> None:
    """The start feet and every footstep supported (`check_support`), each footstep's rise
    (`check_rise`) and swing (`check_swing`) within the robot's limits; steps counted from 1."""
    for side, pose in (("left", plan.left_start), ("right", plan.right_start)):
        check_support(f"{side}_start", side, pose, foot.on(side), terrain)
    for i, st in enumerate(plan.steps):
        what, own = f"step {i + 1}", foot.on(st.side)
        left, right = plan.feet_before(i)
        support_side = "right" if st.side == "left" else "left"
        check_support(what, st.side, st.pose, own, terrain)
        check_rise(what, st.side, st.pose, plan.support_pose(i), walk, own, foot.on(support_side))
        check_swing(what, st.side, left if st.side == "left" else right, st.pose, walk, own, terrain,
                    plan.support_pose(i).z_m)

