"""The push map: the largest 0.1 s trunk push a walk survives, per push direction and per phase
of the gait cycle, found by bisection on the impulse through the grid runner.

Phases: `n_phases` push times spread evenly over one gait cycle (two steps: a double support and
a single support on each foot) in the middle of the walk. Directions: world headings every
360 / n_directions degrees (0 = +x, the walking direction; 90 = +y, left). Relative to the
support foot at the push time (the foot the weight is on or moving onto in a double support) a
lateral push is *outward* (away from the other foot: over the support foot's outer edge) or
*inward* (towards the swing foot).

The search per (robot, stepping, direction, phase): the impulse doubles from `j0` until the
robot falls (or its IK fails), then bisects until the gap is at most `tol` (relative) of the
largest impulse survived; all searches run in lock step, one grid of runs per round.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from humanoid_walk.plan.timeline import PlanTimeline

PUSH_DURATION_S = 0.1


@dataclass(frozen=True)
class PushPhase:
    """One push time of the cycle and what supports the robot then."""

    index: int
    time_s: float
    support: str
    """'double', 'left' or 'right': the planned support at the push's start."""
    support_foot: str
    """The foot the weight is on (single support) or moving onto (double support)."""
    group: str
    """'double support', 'early single support' or 'late single support'."""


def cycle_phases(timeline: PlanTimeline, n_phases: int = 10) -> list[PushPhase]:
    """`n_phases` push times evenly over the gait cycle of the two steps in the middle of the plan
    (from the double support before step n // 2 - 1 to the one before step n // 2 + 1)."""
    n = len(timeline.plan.steps)
    if n < 4:
        raise ValueError(f"a push map needs a plan of at least 4 steps, got {n}")
    i0 = n // 2 - 1
    t0 = timeline.step_phase(i0)[0].start_s
    t1 = timeline.step_phase(i0 + 2)[0].start_s
    out = []
    for j in range(n_phases):
        t = round(t0 + j * (t1 - t0) / n_phases, 6)
        ph = timeline.at(t)
        if ph.kind == "double":
            group = "double support"
        else:
            u = (t - ph.start_s) / (ph.end_s - ph.start_s)
            group = "early single support" if u < 0.5 else "late single support"
        out.append(PushPhase(j, t, ph.support_label, ph.support_side or "left", group))
    return out


def relative_heading_deg(heading_deg: float, support_foot: str) -> float:
    """A world heading in the support foot's terms (the robot walking along +x): 0 forward,
    90 outward, 270 inward (mirrored for the right foot), in [0, 360)."""
    h = heading_deg if support_foot == "left" else -heading_deg
    return h % 360.0


def lateral_kind(heading_deg: float, support_foot: str) -> str | None:
    """'outward' or 'inward' for a sideways heading (90 or 270), None otherwise."""
    rel = relative_heading_deg(heading_deg, support_foot)
    return {90.0: "outward", 270.0: "inward"}.get(round(rel, 6))


@dataclass
class ImpulseSearch:
    """Bisection on one push's impulse (N s); a run's outcome is survived or not."""

    robot: str
    stepping: bool
    heading_deg: float
    phase: PushPhase
    j0: float
    """First impulse tried, N s."""
    j_max: float
    tol: float = 0.05
    lo: float = 0.0
    """Largest impulse survived so far."""
    hi: float | None = None
    """Smallest impulse that made the robot fall (or its IK fail)."""
    capped: bool = False
    error: str | None = None
    done: bool = False
    history: list[tuple[float, bool]] = field(default_factory=list)

    def next_impulse(self) -> float | None:
        """The next impulse to try, None when the search is over."""
        if self.done:
            return None
        if self.hi is None:  # growing: every impulse so far survived
            j = self.j0 if self.lo == 0 else 2 * self.lo
            if j > self.j_max:
                self.capped = self.done = True
                return None
            return j
        if self.lo == 0:  # shrinking: every impulse so far felled it
            j = self.hi / 2
            if j < self.j0 / 16:
                self.done = True
                return None
            return j
        if self.hi - self.lo <= self.tol * self.lo:
            self.done = True
            return None
        return (self.lo + self.hi) / 2

    def update(self, impulse: float, survived: bool, error: str | None = None) -> None:
        if error:
            self.error, self.done = error, True
            return
        self.history.append((impulse, survived))
        if survived:
            self.lo = max(self.lo, impulse)
        else:
            self.hi = impulse if self.hi is None else min(self.hi, impulse)


def survived(row: dict) -> bool:
    """A run that neither fell nor failed (an infeasible IK is a fall of the controller)."""
    return not row.get("fell") and not row.get("failed") and not row.get("error")


def push_spec(robot: str, stepping: bool, heading_deg: float, time_s: float, impulse_n_s: float,
              duration_s: float | None, scenario: str = "forward") -> dict:
    """A grid spec: the walk with one push of `impulse_n_s` over PUSH_DURATION_S at `time_s`."""
    overrides: dict = {"stepping": {"enabled": stepping}}
    if duration_s is not None:
        overrides["sim"] = {"duration_s": duration_s}
    return dict(robot=robot, scenario=scenario, method="pzcsa", stabilizer=True,
                push=dict(force_n=impulse_n_s / PUSH_DURATION_S, duration_s=PUSH_DURATION_S, time_s=time_s,
                          direction_deg=float(heading_deg)),
                overrides=overrides)


def headings(n_directions: int) -> list[float]:
    return [i * 360.0 / n_directions for i in range(n_directions)]


def mass_scaled(impulse_talos_n_s: float, mass_kg: float, talos_mass_kg: float) -> float:
    """The same velocity change for another robot: impulse scaled by mass."""
    return impulse_talos_n_s * mass_kg / talos_mass_kg if math.isfinite(mass_kg) else math.nan
