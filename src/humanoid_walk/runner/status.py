"""A run's status: one word that says what happened, computed once from its metrics so that
metrics.json, the run's summary line, a sweep's results table and a suite's verdicts agree.

`ok` claims the most: every planned step completed, no fall, no failure, and the measured ZMP
inside the support polygon at every planned single-support tick (a positive margin). Anything
less is named by what went wrong first, in this order:

- `error`: the run raised (a sweep's or a suite's case; never in a metrics.json);
- `failed`: the run stopped without a fall (e.g. an infeasible whole-body IK);
- `fell`: the fall check stopped it;
- `incomplete`: no fall and no failure, but fewer steps completed than planned (the duration
  ended the run before the plan did);
- `zmp_outside`: every step walked, but the measured ZMP left the support polygon in single
  support (a margin <= 0 at some tick).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

STATUSES = ("ok", "zmp_outside", "incomplete", "fell", "failed", "error")
"""Every status, from the best to the worst."""

WALKED = frozenset(("ok", "zmp_outside"))
"""The statuses of a run that walked its whole plan."""


def run_status(metrics: Mapping[str, Any]) -> str:
    """The status of a finished run from its metrics.json fields (`failure`, `fell`,
    `steps_planned` / `steps_completed`, `zmp_margin_min_single_support_m`)."""
    if metrics.get("failed") or metrics.get("failure"):
        return "failed"
    if metrics.get("fell"):
        return "fell"
    planned, completed = metrics.get("steps_planned"), metrics.get("steps_completed")
    if planned is not None and (completed or 0) < planned:
        return "incomplete"
    margin = metrics.get("zmp_margin_min_single_support_m")
    if margin is not None and margin <= 0:
        return "zmp_outside"
    return "ok"


def status_reason(metrics: Mapping[str, Any]) -> str | None:
    """Why a run's status is not ok, in words (None when it is ok)."""
    status = metrics.get("status") or run_status(metrics)
    m = metrics
    if status == "failed":
        return f"the run failed: {m.get('failure')}"
    if status == "fell":
        t = m.get("fall_time_s")
        return f"the robot fell at {t:.2f} s ({m.get('fall_reason')})" if t is not None else "the robot fell"
    if status == "incomplete":
        sim = m.get("sim_time_s")
        ended = f"the duration ({sim:.2f} s simulated)" if sim is not None else "the duration"
        return (f"{ended} ended the run before the plan: steps {m.get('steps_completed')}/"
                f"{m.get('steps_planned')} completed")
    if status == "zmp_outside":
        margin = m["zmp_margin_min_single_support_m"]
        inside = m.get("zmp_inside_fraction_single_support")
        share = f" (inside at {100 * inside:.1f} % of single-support ticks)" if inside is not None else ""
        return f"the measured ZMP left the support polygon in single support by {_mm(-margin)}{share}{_stop(m)}"
    if status == "error":
        return f"the run raised: {m.get('error')}"
    return None


def _stop(m: Mapping[str, Any]) -> str:
    """"; JOINT at its position limit at N % of ticks" when a joint reached one (a foot on its edge
    may be why the ZMP left the sole), else nothing."""
    joint, share = m.get("joint_stop_worst_joint"), m.get("joint_stop_worst_fraction")
    return f"; {joint} at its position limit at {100 * share:.1f} % of ticks" if joint and share else ""


def _mm(metres: float) -> str:
    """Millimetres with one decimal, or three below 0.1 mm (an edge touched, not "0.0 mm")."""
    mm = 1000 * metres
    return f"{mm:.1f} mm" if mm >= 0.1 else f"{mm:.3f} mm"


def status_line(metrics: Mapping[str, Any]) -> str:
    """"status ok: ..." or "status incomplete: the duration ...", the summary's first word on it."""
    status = metrics.get("status") or run_status(metrics)
    reason = status_reason(metrics)
    if reason is not None:
        return f"status {status}: {reason}"
    planned = metrics.get("steps_planned")
    steps = f"all {planned} planned steps, " if planned else ""
    inside = ", the measured ZMP inside the support polygon in single support" if planned else ""
    return f"status ok: {steps}no fall{inside}"
