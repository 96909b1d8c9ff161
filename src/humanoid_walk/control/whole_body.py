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

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.control.feedback import Feedback
from humanoid_walk.control.foot_anchor import FootAnchor
from humanoid_walk.control.foot_damping import FootDamping, desired_cops
from humanoid_walk.control.foot_force_difference import FootForceDifference
from humanoid_walk.control.force_distribution import left_share
from humanoid_walk.control.reference_stream import ReferenceSample
from humanoid_walk.control.references import com_targets, feet_targets
from humanoid_walk.control.stabilizer import Stabilizer, StabilizerOutput
from humanoid_walk.control.swing_compensation import SwingFootCompensation
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.frames import ContactPose, mean_angle
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.robot.description import FootGeometry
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
                 com0_m: np.ndarray, com_height_m: float, period_s: float, foot: FootGeometry,
                 force_difference: FootForceDifference, swing_compensation: SwingFootCompensation,
                 foot_damping: FootDamping) -> None:
        self.ik = ik
        self.foot_damping = foot_damping
        self.force_difference = force_difference
        self.swing_compensation = swing_compensation
        self.stabilizer = stabilizer
        self.anchor = anchor
        self.qmap = qmap
        self.com0_m = com0_m
        self.com_height_m = float(com_height_m)
        self.period_s = float(period_s)
        self.feet = (foot.on("left"), foot.on("right"))
        """Each foot's rectangle in its sole frame [left, right] (its centre: the weight split's end points)."""
        self._qd_prev: np.ndarray | None = None  # the IK's joint velocity at the previous solve

    def solve(self, cur: PlanState, phase: Phase, t_s: float, target: ReferenceSample, measured: ReferenceSample,
              feedback: Feedback, clock: Clock) -> WholeBodyCommand:
        """Targets for time t_s (the period's last tick) in `phase` of the plan `cur`: `target` is
        the reference at t_s, `measured` the reference of the tick `feedback` measured."""
        out = self.stabilizer.update(measured, feedback)
        clock.lap("stabilizer")
        poses, support, swing_u = feet_targets(cur, phase, t_s)
        left, right = (self.anchor.apply(j, poses[j], swing_u[j], feedback.sole_pos_m[j], feedback.sole_yaw_rad[j])
                       for j in (0, 1))
        if self.swing_compensation.active:
            left, right = self._compensated_swings(left, right, poses, swing_u, feedback)
        if self.foot_damping.active:
            left, right = self._foot_tilts(left, right, measured.zmp_xy_m + out.zmp_offset_m, feedback)
        clock.lap("feet")
        share = out.left_share
        if share is None:
            share = left_share(support, left, right, target.zmp_xy_m, self.feet)
        if self.force_difference.active:
            left, right = self._height_difference(left, right, support, measured, feedback)
        base = float(cur.heights.com_base_z_m[cur.timeline.index(t_s)])
        com_cmd = com_targets(target.com_m[:2] + out.com_offset_m, t_s, self.com0_m, self.com_height_m, base)
        q = self.ik.solve(BodyTargets(com_m=com_cmd, left_foot=left.transform(), right_foot=right.transform(),
                                      trunk_yaw_rad=mean_angle(left.yaw_rad, right.yaw_rad), support=support,
                                      time_s=t_s),
                          predict=True)
        q_ctrl = self.qmap.placo_to_ctrl(q)
        clock.lap("ik")
        qd = np.array(self.ik.robot.state.qd)
        qdd = None if self._qd_prev is None else (qd - self._qd_prev) / self.period_s
        self._qd_prev = qd
        tau = self.qmap.placo_to_ctrl(np.concatenate([np.zeros(7), self.ik.feedforward_torques(qdd, share)]))
        clock.lap("feedforward")
        return WholeBodyCommand(q_ctrl=q_ctrl, tau_ctrl=tau, planned_poses=poses, stabilizer=out)

    def _compensated_swings(self, left: ContactPose, right: ContactPose, planned: list[ContactPose],
                            swing_u: list[float | None], feedback: Feedback) -> tuple[ContactPose, ContactPose]:
        """The feet targets raised and tilted by the swing-foot compensation."""
        out = []
        tilt = feedback.sole_tilt_rad.tolist()
        for j, pose in enumerate((left, right)):
            p, u = planned[j], swing_u[j]
            dz, droll, dpitch = self.swing_compensation.update(
                j, u is not None and u < 1.0, (p.z_m, p.roll_rad, p.pitch_rad),
                (float(feedback.sole_pos_m[j][2]), tilt[j][0], tilt[j][1]))
            out.append(ContactPose(pose.x_m, pose.y_m, pose.yaw_rad, z_m=pose.z_m + dz, roll_rad=pose.roll_rad + droll,
                                   pitch_rad=pose.pitch_rad + dpitch))
        return out[0], out[1]

    def _foot_tilts(self, left: ContactPose, right: ContactPose, zmp_cmd_xy: np.ndarray,
                    feedback: Feedback) -> tuple[ContactPose, ContactPose]:
        """The feet targets tilted by foot damping, on the CoPs the commanded ZMP of the measured
        tick gives the loaded feet."""
        fz = feedback.foot_force_N[:, 2]
        yaw = feedback.sole_yaw_rad
        centres = np.array([ContactPose(float(feedback.sole_pos_m[j][0]), float(feedback.sole_pos_m[j][1]),
                                        float(yaw[j])).sole_centre(self.feet[j]) for j in (0, 1)])
        desired = desired_cops(zmp_cmd_xy, centres, self.foot_damping.loaded(fz))
        tilt = self.foot_damping.update(feedback.cop_xy_m, desired, fz, yaw)
        return (replace(left, roll_rad=left.roll_rad + tilt[0, 0], pitch_rad=left.pitch_rad + tilt[0, 1]),
                replace(right, roll_rad=right.roll_rad + tilt[1, 0], pitch_rad=right.pitch_rad + tilt[1, 1]))

    def _height_difference(self, left: ContactPose, right: ContactPose, support: str, measured: ReferenceSample,
                           feedback: Feedback) -> tuple[ContactPose, ContactPose]:
        """The feet targets moved up and down by foot force difference control, on the split the
        reference ZMP of the measured tick asks for."""
        share = left_share(support, left, right, measured.zmp_xy_m, self.feet)
        self.force_difference.update(support == "double", share, feedback.foot_force_N[:, 2])
        dl, dr = self.force_difference.offsets_m()
        return replace(left, z_m=left.z_m + dl), replace(right, z_m=right.z_m + dr)
