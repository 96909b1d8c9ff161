"""The whole-body stage of the walking loop, once per whole-body period: stabilizer, feet targets
(anchored at the simulated soles), whole-body IK and torque feedforward, giving the servo
targets of the period's last tick.

In lipm_walking_controller's terms this is the stabilizer run plus the task update: the
measured ZMP moves the CoM reference (`Stabilizer`), the feet follow the plan from where the
soles really are (`FootAnchor`), the IK turns CoM, feet and trunk targets into joint angles,
and inverse dynamics gives the torques of that motion with the ground wrench split between the
soles by the reference ZMP.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.control.foot_anchor import FootAnchor
from humanoid_walk.control.references import com_target, feet_targets
from humanoid_walk.control.stabilizer import Stabilizer
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.frames import ContactPose, mean_angle
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.robot.joint_map import QMap

if TYPE_CHECKING:
    from humanoid_walk.plan.timeline import Phase
    from humanoid_walk.stage_clock import Clock


@dataclass
class Feedback:
    """What the whole-body stage reads from the simulation: the latest measured ZMP (NaN without
    contact) and sole poses."""

    zmp_xy_m: np.ndarray
    """(2,) measured ZMP, world frame."""
    sole_pos_m: np.ndarray
    """(2, 3) sole positions [left, right], world frame."""
    sole_yaw_rad: np.ndarray
    """(2,) sole yaws."""


@dataclass
class WholeBodyCommand:
    """One solve's result: servo targets of the period's last tick and what the outputs keep."""

    q_ctrl: np.ndarray
    """Joint position targets, rad, MuJoCo's joint order."""
    tau_ctrl: np.ndarray
    """Joint torque feedforward, N m, MuJoCo's joint order."""
    planned_poses: list[ContactPose]
    """Planned poses of [left, right] at the solve's tick (before the anchor)."""
    offset_xy_m: np.ndarray
    """(2,) the stabilizer's CoM offset."""


def left_share(support: str, left_pose: ContactPose, right_pose: ContactPose, zmp_ref_xy: np.ndarray) -> float:
    """Share of the weight on the left foot: 1 or 0 in single support; in double support, from
    where the reference ZMP projects onto the segment between the two sole centres."""
    if support != "double":
        return 1.0 if support == "left" else 0.0
    ax, ay = left_pose.x_m, left_pose.y_m
    abx, aby = right_pose.x_m - ax, right_pose.y_m - ay
    u = ((zmp_ref_xy[0] - ax) * abx + (zmp_ref_xy[1] - ay) * aby) / max(abx * abx + aby * aby, 1e-9)
    return 1.0 - min(1.0, max(0.0, u))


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

    def solve(self, cur: PlanState, phase: Phase, t_s: float, reference: tuple[np.ndarray, np.ndarray, np.ndarray],
              feedback: Feedback, clock: Clock) -> WholeBodyCommand:
        """Targets for time t_s (the period's last tick) in `phase` of the plan `cur`; `reference`
        is `PlanFeed.reference`'s (ZMP at t_s, CoM at t_s, ZMP of the latest simulated tick)."""
        zmp_ref, com_ref, zmp_ref_measured = reference
        poses, support, swing_u = feet_targets(cur, phase, t_s)
        left, right = (self.anchor.apply(j, poses[j], swing_u[j], feedback.sole_pos_m[j], feedback.sole_yaw_rad[j])
                       for j in (0, 1))
        clock.lap("feet")
        offset = self.stabilizer.update(zmp_ref_measured, feedback.zmp_xy_m)
        clock.lap("stabilizer")
        com_cmd = com_target(com_ref + offset, t_s, self.com0_m, self.com_height_m)
        q = self.ik.solve(BodyTargets(com_m=com_cmd, left_foot=left.transform(), right_foot=right.transform(),
                                      trunk_yaw_rad=mean_angle(left.yaw_rad, right.yaw_rad), support=support,
                                      time_s=t_s),
                          predict=True)
        q_ctrl = self.qmap.placo_to_ctrl(q)
        clock.lap("ik")
        qd = np.array(self.ik.robot.state.qd)
        qdd = None if self._qd_prev is None else (qd - self._qd_prev) / self.period_s
        self._qd_prev = qd
        share = left_share(support, left, right, zmp_ref)
        tau = self.qmap.placo_to_ctrl(np.concatenate([np.zeros(7), self.ik.feedforward_torques(qdd, share)]))
        clock.lap("feedforward")
        return WholeBodyCommand(q_ctrl=q_ctrl, tau_ctrl=tau, planned_poses=poses, offset_xy_m=offset)
