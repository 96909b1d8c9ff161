"""The desired ZMP of a footstep plan (the paper's p_d, Fig. 2's input): held on the support foot in
single support, a linear transfer between the feet in double support, sampled every dt.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import FootstepPlan, other_side
from humanoid_walk.robot.description import FootGeometry

if TYPE_CHECKING:
    import numpy.typing as npt

# ---- desired ZMP and timeline -----------------------------------------------------------------


def _mid(left: ContactPose, right: ContactPose, foot: FootGeometry) -> tuple[float, float]:
    (ax, ay), (bx, by) = left.sole_centre(foot.on("left")), right.sole_centre(foot.on("right"))
    return (ax + bx) / 2.0, (ay + by) / 2.0


def zmp_support_points(plan: FootstepPlan, foot: FootGeometry) -> np.ndarray:
    """(n+2, 2) ZMP hold points: start middle, each step's support sole centre, final middle."""
    pts = [_mid(*plan.feet_before(0), foot)]
    pts += [plan.support_pose(i).sole_centre(foot.on(other_side(st.side))) for i, st in enumerate(plan.steps)]
    pts.append(_mid(*plan.final_feet, foot))
    return np.asarray(pts, dtype=float)


def plan_to_zmp(plan: FootstepPlan, foot: FootGeometry, dt_s: float) -> DesiredZmp:
    """Desired ZMP of a plan, sampled every dt_s (world frame), via `zmp_plan.desired_zmp`."""
    d = plan.segment_durations_s()
    return desired_zmp(zmp_support_points(plan, foot), hold_s=d[0::2], transfer_s=d[1::2], dt_s=dt_s)


@dataclass(frozen=True)
class DesiredZmp:
    t_s: np.ndarray
    """(N,) sample times k * dt, seconds."""
    zmp_xy_m: np.ndarray
    """(N, 2) desired ZMP, metres."""
    single_support: np.ndarray
    """(N,) bool: sample lies in a hold flagged as single support."""
    dt_s: float


def desired_zmp(points_xy_m: npt.ArrayLike, hold_s: npt.ArrayLike, transfer_s: npt.ArrayLike, dt_s: float,
                single_support: npt.ArrayLike | None = None) -> DesiredZmp:
    """Sample the desired ZMP: hold point 0, transfer to point 1, hold point 1, ..., hold point n-1.

    points_xy_m: (n, 2) support points, metres; hold_s: (n,) hold durations, seconds;
    transfer_s: (n-1,) linear transfer durations, seconds; single_support: (n,) bool flag per hold
    (default: every hold but the first and the last). Samples t = k dt for k = 0 .. round(total/dt);
    a hold of zero length is allowed, a transfer of zero length is a step in the ZMP.
    """
    pts = np.asarray(points_xy_m, dtype=float)
    hold = np.asarray(hold_s, dtype=float).ravel()
    transfer = np.asarray(transfer_s, dtype=float).ravel()
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 1:
        raise UserError(f"support points must be an (n, 2) array, got shape {pts.shape}")
    n = len(pts)
    if len(hold) != n or len(transfer) != n - 1:
        raise UserError(f"{n} support points need {n} holds and {n - 1} transfers, "
                        f"got {len(hold)} and {len(transfer)}")
    for name, arr in (("support point", pts.ravel()), ("hold", hold), ("transfer", transfer)):
        bad = ~np.isfinite(arr)
        if bad.any():
            raise UserError(f"{name} value {arr[bad][0]} is not finite")
    if (hold < 0).any() or (transfer < 0).any():
        raise UserError("hold and transfer durations must be >= 0")
    if not (dt_s > 0 and np.isfinite(dt_s)):
        raise UserError(f"dt must be > 0, got {dt_s}")
    if single_support is None:
        single = np.ones(n, bool)
        single[0] = single[-1] = False
    else:
        single = np.asarray(single_support, dtype=bool).ravel()
        if len(single) != n:
            raise UserError(f"single_support needs {n} flags, got {len(single)}")

    # Knots of the piecewise-linear profile: (start of hold i, end of hold i) at point i.
    durations = np.empty(2 * n - 1)
    durations[0::2] = hold
    durations[1::2] = transfer
    edges = np.concatenate([[0.0], np.cumsum(durations)])
    hold_start, hold_end = edges[0:-1:2], edges[1::2]
    total = edges[-1]
    count = int(round(total / dt_s)) + 1
    t = np.arange(count) * dt_s
    knots_t = np.empty(2 * n)
    knots_t[0::2], knots_t[1::2] = hold_start, hold_end
    knots_p = np.repeat(pts, 2, axis=0)
    # Interpolate on the integer sample grid, with knots that lie on a sample (to rounding of the
    # durations) snapped onto it: a sample at a zero-length transfer (repeated knots, where np.interp
    # takes the right-hand value) then always gets the new point, as its segment index below says,
    # instead of depending on whether k * dt rounds below or above the cumulative sum.
    knots_k = knots_t / dt_s
    snapped = np.round(knots_k)
    knots_k = np.where(np.abs(knots_k - snapped) < 1e-6, snapped, knots_k)
    samples = np.arange(count, dtype=float)
    zmp = np.column_stack([np.interp(samples, knots_k, knots_p[:, j]) for j in range(2)])
    # Segment of each sample, decided on the integer sample grid (robust to rounding of k * dt).
    k_edges = np.round(edges / dt_s)
    idx = np.searchsorted(k_edges, np.arange(count), side="right") - 1
    idx = np.clip(idx, 0, 2 * n - 2)
    in_hold = idx % 2 == 0
    flag = np.zeros(count, bool)
    flag[in_hold] = single[idx[in_hold] // 2]
    return DesiredZmp(t_s=t, zmp_xy_m=zmp, single_support=flag, dt_s=float(dt_s))
