"""The walking loop's side of footstep adaptation: once per whole-body period, the capture-point
check on the latest simulated tick and, when it fails, the new footsteps into the plan feed.

`CaptureLog` keeps, per checked tick, what the recording and the metrics show: the measured
DCM, the checked point, the support sole it was checked against and the margin; and every
adaptation made.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from humanoid_walk.control.stabilizer import StabilizerOutput
from humanoid_walk.control.step_adaptation import Adaptation, StepAdapter, dcm
from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.replan import replace_steps_from
from humanoid_walk.plan.timeline import Phase
from humanoid_walk.runner.plan_feed import PlanFeed
from humanoid_walk.sim.trace import Trace


@dataclass
class CaptureLog:
    """Per tick (NaN where no check ran) the check's values; the adaptations in order."""

    n_ticks: int
    dcm_xy_m: np.ndarray = field(init=False)
    """(n, 2) measured DCM."""
    point_xy_m: np.ndarray = field(init=False)
    """(n, 2) checked point: support sole centre + (measured - commanded DCM)."""
    centre_xy_m: np.ndarray = field(init=False)
    """(n, 2) centre of the support sole checked against."""
    yaw_rad: np.ndarray = field(init=False)
    margin_m: np.ndarray = field(init=False)
    """(n,) capture-point margin, > 0 inside the support sole."""
    adaptations: list[Adaptation] = field(default_factory=list)

    def __post_init__(self) -> None:
        n = self.n_ticks
        self.dcm_xy_m = np.full((n, 2), np.nan)
        self.point_xy_m = np.full((n, 2), np.nan)
        self.centre_xy_m = np.full((n, 2), np.nan)
        self.yaw_rad = np.full(n, np.nan)
        self.margin_m = np.full(n, np.nan)


def support_poses(feed: PlanFeed, trace: Trace, phase: Phase,
                  row: int) -> tuple[ContactPose | None, ContactPose | None]:
    """The phase's support sole as simulated at `row` and as the plan before any adaptation put
    it (None outside the steps)."""
    if phase.support_side is None or not 0 <= phase.step_index < len(feed.cur.plan.steps):
        return None, None
    j = 0 if phase.support_side == "left" else 1
    pos, yaw = trace.sole_pose(row)
    real = ContactPose(float(pos[j, 0]), float(pos[j, 1]), float(yaw[j]), z_m=float(pos[j, 2]))
    before = (feed.unadapted or feed.cur).plan.feet_before(phase.step_index)
    return real, before[j]


def check_and_adapt(adapter: StepAdapter, feed: PlanFeed, trace: Trace, stabilizer: StabilizerOutput,
                    log: CaptureLog) -> None:
    """The check on the trace's last row against the plan of the next tick to feed, with the
    commanded CoM moved by the stabilizer's latest output; an adaptation it calls for goes into
    `feed` (in force from that tick)."""
    row = trace.n - 1
    k_next = feed.k_fed
    if row < 1 or k_next >= feed.n_ticks:
        return
    com_cmd, vel_cmd = feed.reference.com_state(row, unadapted=True)
    com_cmd, vel_cmd = com_cmd + stabilizer.com_offset_m, vel_cmd + stabilizer.com_offset_vel_mps
    com, vel = trace.com_m[row, :2], trace.com_vel_m_s[row, :2]
    xi_cmd = dcm(com_cmd, vel_cmd, adapter.omega)
    xi = dcm(com, vel, adapter.omega)
    cur = feed.cur
    phase = feed.phase_at(k_next)
    check = adapter.check(cur, phase, xi, xi_cmd, *support_poses(feed, trace, phase, row))
    if check is None:
        return
    log.dcm_xy_m[row], log.point_xy_m[row], log.centre_xy_m[row] = xi, check.point_m, check.support_centre_m
    log.yaw_rad[row], log.margin_m[row] = check.support_yaw_rad, check.margin_m
    moved = dict(adapter.moved)
    a = adapter.adapt(cur, phase, k_next * feed.dt_s, check)
    if a is None:
        return
    plan = replace_steps_from(cur.plan, a.step_index, a.steps)
    swings = {a.step_index: a.swing}
    d = a.displacement_m
    try:
        feed.adapt(plan, swings, a.step_index,
                   f"step {a.step_index + 1} moved ({d[0] * 1e3:.0f}, {d[1] * 1e3:.0f}) mm: {a.reason}")
    except UserError as exc:  # the generator cannot replan here (PlaCo in a double support)
        adapter.moved = moved
        feed.events.add(k_next * feed.dt_s, "adapt", f"step {a.step_index + 1} not moved: {exc}")
        return
    log.adaptations.append(a)
