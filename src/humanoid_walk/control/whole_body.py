"""The whole-body stage of the walking loop, once per whole-body period: stabilizer, feet targets
(anchored at the simulated soles), whole-body IK and torque feedforward, giving the servo
targets of the period's last tick.

In lipm_walking_controller's terms this is the stabilizer run plus the task update: the
stabilizer (any `control.stabilizer.Stabilizer`) moves the CoM reference from the measured
state, the feet follow the plan from where the soles really are (`FootAnchor`), the IK turns
CoM, feet and trunk targets into joint angles, and inverse dynamics gives the torques of that
motion with the ground wrench split between the soles (the stabilizer's split, or
`force_distribution`'s from the reference ZMP).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.control.feedback import Feedback
from humanoid_walk.control.foot_anchor import FootAnchor
from humanoid_walk.control.force_distribution import left_share
from humanoid_walk.control.reference_stream import ReferenceSample
from humanoid_walk.control.references import com_targets, feet_targets
from humanoid_walk.control.stabilizer import Stabilizer, StabilizerOutput
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.frames import ContactPose, mean_angle
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.robot.joint_map import QMap

if TYPE_CHECKING:
    from humanoid_walk.plan.timeline import Phase
    from humanoid_walk.stage_clock import Clock


@dataclass
class WholeBodyCommand:
    """One solve's result: servo targets of the period's last tick and what the outputs keep."""

    q_ctrl: np.ndarray
    """Joint position targets, rad, MuJoCo's joint order."""
    tau_ctrl: np.ndarray
    """Joint torque feedforward, N m, MuJoCo's joint order."""
    planned_poses: list[ContactPose]
    """Planned poses of [left, right] at the solve's tick (before the anchor)."""
    stabilizer: StabilizerOutput
    """What the stabilizer commanded for this solve."""


class WholeBodyStage:
    """Stabilizer + feet targets + IK + torque feedforward for one robot and one run."""

    def __init__(self, ik: WholeBodyIK, stabilizer: Stabilizer, anchor: FootAnchor, qmap: QMap,
                 com0_m: np.ndarray, com_height_m: float, period_s: float) -> None:
        self.ik = ik
        self.stabilizer = stabilizer
        self.anchor = anchor
        self.qmap = qmap
        self.com0_m = com0_m
        self.com_height_m = float(com_height_m)
        self.period_s = float(period_s)
        self._qd_prev: np.ndarray | None = None  # the IK's joint velocity at the previous solve

    def solve(self, cur: PlanState, phase: Phase, t_s: float, target: ReferenceSample, measured: ReferenceSample,
              feedback: Feedback, clock: Clock) -> WholeBodyCommand:
        """Targets for time t_s (the period's last tick) in `phase` of the plan `cur`: `target` is
        the reference at t_s, `measured` the reference of the tick `feedback` measured."""
        poses, support, swing_u = feet_targets(cur, phase, t_s)
        left, right = (self.anchor.apply(j, poses[j], swing_u[j], feedback.sole_pos_m[j], feedback.sole_yaw_rad[j])
                       for j in (0, 1))
        clock.lap("feet")
        out = self.stabilizer.update(measured, feedback)
        clock.lap("stabilizer")
        com_cmd = com_targets(target.com_m[:2] + out.com_offset_m, t_s, self.com0_m, self.com_height_m)
        q = self.ik.solve(BodyTargets(com_m=com_cmd, left_foot=left.transform(), right_foot=right.transform(),
                                      trunk_yaw_rad=mean_angle(left.yaw_rad, right.yaw_rad), support=support,
                                      time_s=t_s),
                          predict=True)
        q_ctrl = self.qmap.placo_to_ctrl(q)
        clock.lap("ik")
        qd = np.array(self.ik.robot.state.qd)
        qdd = None if self._qd_prev is None else (qd - self._qd_prev) / self.period_s
        self._qd_prev = qd
        share = out.left_share if out.left_share is not None else left_share(support, left, right, target.zmp_xy_m)
        tau = self.qmap.placo_to_ctrl(np.concatenate([np.zeros(7), self.ik.feedforward_torques(qdd, share)]))
        clock.lap("feedforward")
        return WholeBodyCommand(q_ctrl=q_ctrl, tau_ctrl=tau, planned_poses=poses, stabilizer=out)
