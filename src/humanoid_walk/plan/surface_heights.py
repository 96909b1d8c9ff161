"""The heights a plan's footholds give the rest of the pipeline, per sample of its timeline.

The paper's generator is the x/y LIPM: the CoM at a constant height z_c above the plane of the
ZMP. Off a flat floor two heights say where that plane and the CoM are:

- **The ZMP plane** `zmp_plane_z_m`: the horizontal plane on which the reference ZMP is planned
  and the ZMP is measured (`measure.contact`: the point of that plane about which the total
  contact wrench has no horizontal moment). In single support it is the support sole's height,
  so the measured ZMP is that sole's CoP (on a level sole); in the start hold and the end hold
  the mean height of the two feet; in a double support it moves linearly from the previous
  phase's height to the next one's, as the desired ZMP moves from foot to foot. It is continuous,
  and on a flat floor it is 0 everywhere. On a static stance the ZMP on any horizontal plane is
  the CoM's projection, whatever the plane's height.
- **The CoM base** `com_base_z_m`: the CoM target is z_c above it. It is the height of the lower
  foot, blended over each step's double and single support by the minimum-jerk scaling from the
  lower foot before the step to the lower foot after it: a constant height above a reference
  surface interpolated between the support footholds (as BaselineWalkingController does), with
  zero vertical velocity and acceleration at each step's ends. The lower foot rather than the
  feet's mean keeps the lower leg at its nominal bend when the feet stand on two treads, so on a
  stair climb the leg on the upper tread lifts the body in its single support instead of the
  trailing leg being stretched towards its reach.

A flat plan's heights are exact zeros, so the CoM target and the measured ZMP of a flat walk
are those of the planar formulas bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk.plan.timeline import PlanTimeline


@dataclass(frozen=True)
class SurfaceHeights:
    """The plan's ZMP plane and CoM base per timeline sample, metres, world frame."""

    zmp_plane_z_m: np.ndarray
    """(N,) height of the ZMP plane."""
    com_base_z_m: np.ndarray
    """(N,) height the CoM target stands z_c above."""

    @property
    def flat(self) -> bool:
        """Every height is zero (a plan on the floor z = 0)."""
        return not (self.zmp_plane_z_m.any() or self.com_base_z_m.any())


def surface_heights(timeline: PlanTimeline) -> SurfaceHeights:
    """The heights of `timeline`'s plan on its sample grid (see the module docstring)."""
    plan = timeline.plan
    n_steps = len(plan.steps)
    heights = [(left.z_m, right.z_m) for left, right in (plan.feet_before(i) for i in range(n_steps + 1))]
    if not any(z for pair in heights for z in pair):
        zeros = np.zeros(timeline.n_samples)
        return SurfaceHeights(zmp_plane_z_m=zeros, com_base_z_m=zeros.copy())
    return SurfaceHeights(zmp_plane_z_m=_zmp_plane(timeline, heights), com_base_z_m=_com_base(timeline, heights))


def _zmp_plane(timeline: PlanTimeline, heights: list[tuple[float, float]]) -> np.ndarray:
    """Per segment: the holds at the feet's mean height, a single support at the support sole's,
    a double support linear from the previous segment's height to the next one's."""
    plan = timeline.plan
    n = len(plan.steps)
    level = np.empty(2 * n + 3)  # the height each segment holds (a double support: the one it ends at)
    level[0] = 0.5 * (heights[0][0] + heights[0][1])
    for i, step in enumerate(plan.steps):
        support = heights[i][1] if step.side == "left" else heights[i][0]
        level[2 * i + 1] = level[2 * i + 2] = support
    level[2 * n + 1] = level[2 * n + 2] = 0.5 * (heights[n][0] + heights[n][1])
    start = np.concatenate([[level[0]], level[:-1]])  # where each segment starts
    return _linear(timeline, start, level)


def _com_base(timeline: PlanTimeline, heights: list[tuple[float, float]]) -> np.ndarray:
    """The lower foot's height, each step's change blended over its double and single support."""
    lower = np.array([min(left, right) for left, right in heights])
    n = len(timeline.plan.steps)
    before = np.concatenate([[lower[0]], np.repeat(lower[:n], 2), [lower[n], lower[n]]])  # per segment
    after = np.concatenate([[lower[0]], np.repeat(lower[1:], 2), [lower[n], lower[n]]])
    edges = timeline.plan.segment_edges_s()
    t = timeline.t_s
    seg = timeline.segment
    step_start = np.array([edges[s - 1] if s % 2 == 0 and 0 < s <= 2 * n else edges[s] for s in range(2 * n + 3)])
    step_end = np.array([edges[s + 2] if s % 2 == 1 and s <= 2 * n else edges[s + 1] for s in range(2 * n + 3)])
    u = np.clip((t - step_start[seg]) / np.maximum(step_end[seg] - step_start[seg], 1e-12), 0.0, 1.0)
    s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
    return before[seg] * (1.0 - s) + after[seg] * s


def _linear(timeline: PlanTimeline, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Per sample: linear from its segment's start height to its end height over the segment
    (constant where they agree)."""
    edges = timeline.plan.segment_edges_s()
    seg = timeline.segment
    span = np.maximum(edges[1:] - edges[:-1], 1e-12)
    u = np.clip((timeline.t_s - edges[seg]) / span[seg], 0.0, 1.0)
    return start[seg] + (end[seg] - start[seg]) * u
