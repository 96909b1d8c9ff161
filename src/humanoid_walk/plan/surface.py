"""Footsteps on the terrain's surface: a pose given in x, y and yaw put on the surface under its
sole (z, roll and pitch from the surface), an explicit height checked against it, and the grid
of sole points the terrain checks look under.

The terrain is `world.terrain.Terrain`; this stage reads it through `Surface`, the few methods it
uses. No terrain, or a flat one, leaves every pose exactly as given (z 0, level): a flat plan is
the same plan bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Protocol

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.robot.description import FootGeometry

Z_TOLERANCE_M = 1e-3
"""How far an explicit `z_m` may lie from the surface under the step."""


class SurfacePointLike(Protocol):
    patch: str
    z_m: float
    normal: tuple[float, float, float]


class Surface(Protocol):
    """What the plan stage reads of a terrain (`world.terrain.Terrain` has these)."""

    stairs: tuple
    slopes: tuple

    @property
    def is_flat(self) -> bool: ...

    def surface_at(self, x_m: float, y_m: float) -> SurfacePointLike: ...

    def footstep_pose(self, x_m: float, y_m: float, yaw_rad: float, foot: FootGeometry) -> ContactPose: ...

    def sole_patches(self, pose: ContactPose, foot: FootGeometry) -> frozenset[str]: ...


def is_flat(terrain: Surface | None) -> bool:
    return terrain is None or terrain.is_flat


def on_surface(pose: ContactPose, foot: FootGeometry, terrain: Surface | None) -> ContactPose:
    """`pose`'s x, y and yaw put on the surface under the sole (`foot`: that side's rectangle,
    `FootGeometry.on`); the pose itself when the terrain is flat or None."""
    if is_flat(terrain):
        return pose
    return terrain.footstep_pose(pose.x_m, pose.y_m, pose.yaw_rad, foot)


def checked_height(pose: ContactPose, z_m: float | None, what: str) -> ContactPose:
    """`pose` (on its surface) when the explicit height `z_m` (None: not given) is within
    `Z_TOLERANCE_M` of it; a UserError naming `what` and both heights otherwise."""
    if z_m is not None and not abs(z_m - pose.z_m) <= Z_TOLERANCE_M:
        raise UserError(f"{what}: z_m {z_m:.4g} is not on the surface under it (its height there is "
                        f"{pose.z_m:.4g} m; tolerance {Z_TOLERANCE_M * 1000:g} mm)")
    return pose


def plan_on_surface(plan: FootstepPlan, foot: FootGeometry, terrain: Surface | None) -> FootstepPlan:
    """The plan with its start feet and every footstep on the surface (the plan itself when flat)."""
    if is_flat(terrain):
        return plan
    steps = [replace(st, pose=on_surface(st.pose, foot.on(st.side), terrain)) for st in plan.steps]
    return FootstepPlan(on_surface(plan.left_start, foot.on("left"), terrain),
                        on_surface(plan.right_start, foot.on("right"), terrain), steps, plan.start_hold_s,
                        plan.end_double_support_s, plan.end_hold_s)


def steps_on_surface(steps: Sequence[Footstep], foot: FootGeometry, terrain: Surface | None) -> list[Footstep]:
    """Footsteps put on the surface (replanned steps given in x, y, yaw)."""
    return [replace(st, pose=on_surface(st.pose, foot.on(st.side), terrain)) for st in steps]


def sole_grid(pose: ContactPose, foot: FootGeometry) -> list[tuple[float, float]]:
    """World (x, y) of the sole rectangle's corners, edge midpoints and centre (`foot` that
    side's): the points the terrain's `sole_patches` looks under."""
    hx, hy = foot.length_m / 2.0, foot.width_m / 2.0
    return [pose.point(foot.offset_x_m + i * hx, foot.offset_y_m + j * hy)
            for i in (-1, 0, 1) for j in (-1, 0, 1)]
