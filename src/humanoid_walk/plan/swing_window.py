"""Swings that clear the terrain between their two footholds with as little waiting as it allows.

`swing.SwingTrajectory` between two heights moves horizontally only inside a window of its
normalised time. The safe window (the foot `clearance_m` above the higher end before it moves)
needs no knowledge of the ground, but lifting a trailing foot straight up behind the body bends
its knee and extends its hip towards their limits (Talos's trailing ankle reaches its limit on a
0.15 m step-over). With the terrain known, `clear_swing` widens the window step by step towards
(0, 1), the plain swing, and keeps the widest whose sampled sole path keeps `clearance_m` above
every surface it passes over (`worst_gap`): the swing of a riser just ahead of the toe waits, the
swing of a tread far ahead does not. A step-over climb passes two edges, the riser ahead of its
start and the one behind its landing: its window's start and end are widened apart, so that a
landing just past an edge delays only the end (G1 fell onto its landing with the two moved
together).

A step-over (from one side of the support foot's tread height to the other, up or down) also
lifts the heel, turning the sole about its toe (`swing.heel_lift_profile`) by the largest of
`HEEL_LIFTS_RAD` that still clears: a trailing foot held high behind the body with its sole level
(lifted over two risers, or kept above its tread while the body goes down) drives the ankle pitch
to its limit (Talos and G1 on their stair scenarios), and with it the dynamics filter's
kinematic pre-pass, whose multibody ZMP then spikes and, through the preview, drags the CoM
command back seconds ahead. The toe keeps the path of the swing without the lift, so the lift
cannot bring the sole nearer an edge ahead.

The path is looked at on the grid of `surface.sole_grid` at `SWING_SAMPLES` poses: while the
whole sole is over the surface it leaves or the one it lands on, it must only not dip in (1 mm);
partly over anything else (an edge, a tread between, an obstacle) it must keep the clearance.
"""

from __future__ import annotations

import math

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.surface import Surface, is_flat, sole_grid
from humanoid_walk.plan.swing import SwingTrajectory, safe_window
from humanoid_walk.robot.description import FootGeometry

SWING_SAMPLES = 20
"""Swing poses checked per step, evenly spaced in time, the lift-off and touch-down excluded."""

SUPPORT_TOLERANCE_M = 1e-3
"""How far a sole point may lie from the surface under it and still count as resting on it."""

HEEL_LIFTS_RAD = (0.5, 0.4, 0.3, 0.2, 0.1)
"""Heel lifts a climbing swing tries, largest first (`swing.heel_lift_profile`)."""

WIDENINGS = 10
"""Steps from the safe window to the plain swing that `clear_swing` tries."""


def plane_height(pose: ContactPose, x_m: float, y_m: float) -> float:
    """Height at (x, y) of the plane of the sole frame `pose` (its x-y plane)."""
    n = pose.rotation()[:, 2]
    return pose.z_m - (n[0] * (x_m - pose.x_m) + n[1] * (y_m - pose.y_m)) / n[2]


def swing_gaps(pose: ContactPose, start: ContactPose, end: ContactPose, foot: FootGeometry,
               terrain: Surface) -> tuple[list[tuple[float, str]], float]:
    """(height of the swing sole above the surface, the patch) at each point of the sole grid, and
    the least height the sole must keep: while the whole sole is over the surface it leaves or
    the one it lands on (their planes there), only not to dip in (-1 mm); else, partly over an
    edge, a tread between or an obstacle, the clearance (NaN: the caller's)."""
    gaps, on_start, on_end = [], True, True
    for x, y in sole_grid(pose, foot):
        sp = terrain.surface_at(x, y)
        on_start = on_start and abs(sp.z_m - plane_height(start, x, y)) <= SUPPORT_TOLERANCE_M
        on_end = on_end and abs(sp.z_m - plane_height(end, x, y)) <= SUPPORT_TOLERANCE_M
        gaps.append((plane_height(pose, x, y) - sp.z_m, sp.patch))
    return gaps, (-SUPPORT_TOLERANCE_M if on_start or on_end else math.nan)


def worst_gap(swing: SwingTrajectory, foot: FootGeometry, terrain: Surface,
              clearance_m: float) -> tuple[float, float, str] | None:
    """The first sampled point of `swing` (times normalised to [0, 1]) that keeps less than it must
    above the terrain, as (its height above the surface, the swing's normalised time, the patch);
    None when the whole sampled path clears."""
    t0, span = swing.t_start_s, swing.t_end_s - swing.t_start_s
    for k in range(1, SWING_SAMPLES + 1):
        u = k / (SWING_SAMPLES + 1)
        gaps, need = swing_gaps(swing.pose(t0 + u * span), swing.start, swing.end, foot, terrain)
        gap, patch = min(gaps)
        if gap < (clearance_m - 1e-9 if math.isnan(need) else need):
            return gap, u, patch
    return None


def clear_swing(start: ContactPose, end: ContactPose, t_start_s: float, t_end_s: float, height_m: float,
                clearance_m: float, foot: FootGeometry, terrain: Surface | None,
                support_z_m: float | None = None) -> SwingTrajectory:
    """The swing from `start` to `end` with the widest horizontal window (`_windows`, from the
    plain swing's (0, 1) down to the safe one) that clears `terrain` (`worst_gap`); the safe swing
    when none does or when there is no terrain (a plan check then reports it), the plain swing of
    a level step whose path clears, so a flat plan's swings are today's bit for bit. A step-over
    (`_steps_over`: the support foot, at `support_z_m`, stands between the start's and the end's
    heights, more than `height_m` from each) lifts the heel (`_heel_lifted`); a step-over climb
    also tries the window's start and end apart."""
    safe = SwingTrajectory(start, end, t_start_s, t_end_s, height_m, clearance_m)
    if is_flat(terrain):
        return safe
    if start.z_m == end.z_m:
        plain = SwingTrajectory(start, end, t_start_s, t_end_s, height_m, clearance_m)
        if worst_gap(plain, foot, terrain, clearance_m) is None:
            return plain
        if height_m <= clearance_m:
            return plain
        # a level swing over something higher between (a stone, a box): it waits for the clearance too
        safe = SwingTrajectory(start, end, t_start_s, t_end_s, height_m, clearance_m,
                               safe_window(start.z_m, end.z_m, height_m, clearance_m))
    over = _steps_over(start.z_m, end.z_m, support_z_m, height_m)
    for window in _windows(safe.horizontal_window, over and end.z_m > start.z_m):
        swing = SwingTrajectory(start, end, t_start_s, t_end_s, height_m, clearance_m, window)
        if worst_gap(swing, foot, terrain, clearance_m) is None:
            return _heel_lifted(swing, foot, terrain) if over else swing
    return safe


def _steps_over(start_z_m: float, end_z_m: float, support_z_m: float | None, height_m: float) -> bool:
    """The swing passes the support foot's tread height (a step-over on stairs, up or down): the
    support stands more than the swing's `height_m` above one end and below the other. A walk
    on a slope, whose footholds differ by a few centimetres, does not."""
    if support_z_m is None:
        return False
    lo, hi = sorted((start_z_m, end_z_m))
    return support_z_m - lo > height_m and hi - support_z_m > height_m


def _windows(safe: tuple[float, float], pairs: bool) -> list[tuple[float, float]]:
    """The windows to try, widest first, from the plain swing's (0, 1) to `safe`: with `pairs`,
    every pair of a start and an end each in WIDENINGS steps (the earlier start first between
    equally wide ones); else the two ends moved together."""
    ua, ub = safe
    fs = [k / WIDENINGS for k in range(WIDENINGS + 1)]
    if not pairs:
        return [(f * ua, 1.0 - f * (1.0 - ub)) for f in fs]
    return sorted(((fa * ua, 1.0 - fb * (1.0 - ub)) for fa in fs for fb in fs), key=lambda w: (w[0] - w[1], w[0]))


def _heel_lifted(swing: SwingTrajectory, foot: FootGeometry, terrain: Surface) -> SwingTrajectory:
    """`swing` with the largest of `HEEL_LIFTS_RAD` (about the toe) whose path still clears
    `terrain`; `swing` itself when none does."""
    toe = foot.offset_x_m + foot.length_m / 2
    for lift in HEEL_LIFTS_RAD:
        lifted = SwingTrajectory(swing.start, swing.end, swing.t_start_s, swing.t_end_s, swing.height_m,
                                 swing.clearance_m, swing.horizontal_window, lift, toe)
        if worst_gap(lifted, foot, terrain, swing.clearance_m) is None:
            return lifted
    return swing
