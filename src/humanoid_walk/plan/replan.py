"""A sudden change of the footsteps (the paper's Fig. 10): the steps after a time replaced, the
steps already walked or in progress kept.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan, other_side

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
                f"replan at t={t_s:g} s: step {keep + 1} is in its double support "
                f"({edges[2 * keep + 1]:g}-{edges[2 * keep + 2]:g} s) shifting onto the "
                f"{other_side(old.side)} foot; the first new step must swing the {old.side} foot, "
                f"got {got}")
        first = new_steps[0]
        new_steps[0] = Footstep(first.side, first.pose, first.single_support_s, old.double_support_s)
    return FootstepPlan(plan.left_start, plan.right_start, list(plan.steps[:keep]) + new_steps,
                        plan.start_hold_s, plan.end_double_support_s, plan.end_hold_s)


def replace_steps_from(plan: FootstepPlan, i: int, new_steps: Sequence[Footstep]) -> FootstepPlan:
    """Replace steps i, i + 1, ... with `new_steps`, step i possibly in flight (footstep
    adaptation). The first new step swings the same foot after step i's double support, so the
    desired ZMP up to step i's touch-down is unchanged; its single support may end at another
    time (the caller keeps it after the present)."""
    if not 0 <= i < len(plan.steps):
        raise UserError(f"step {i + 1} out of range (plan has {len(plan.steps)} steps)")
    new_steps = list(new_steps)
    old = plan.steps[i]
    if not new_steps or new_steps[0].side != old.side:
        raise UserError(f"step {i + 1} swings the {old.side} foot: the first new step must swing it too")
    first = new_steps[0]
    new_steps[0] = Footstep(first.side, first.pose, first.single_support_s, old.double_support_s)
    return FootstepPlan(plan.left_start, plan.right_start, list(plan.steps[:i]) + new_steps,
                        plan.start_hold_s, plan.end_double_support_s, plan.end_hold_s)
