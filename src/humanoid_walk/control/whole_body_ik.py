"""Whole-body inverse kinematics with PlaCo's `KinematicsSolver`, once per whole-body period.

Tasks (highest first): the support foot (or both feet in double support) fixed as a hard 6D
frame task; the swing foot on its trajectory (soft, heavy); the CoM on the pattern generator's
reference; the trunk upright with its yaw between the feet; every joint regularised towards the
nominal posture (arms and head held there). Joint and velocity limits are on.

The solver integrates its own kinematic model: its output configuration is the commanded one,
sent to the simulation's joint servos together with its velocity and the inverse-dynamics torques
of the motion (`WholeBodyIK.feedforward_torques`). Stabilisation acts on the CoM and feet targets
(`stabilizer`, `dynamics_filter`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.errors import RunFailed
from humanoid_walk.frames import ContactPose, mean_angle, yaw_rotation
from humanoid_walk.robot.robot import Robot

if TYPE_CHECKING:
    import pinocchio
    import placo


@dataclass(frozen=True)
class IKWeights:
    """Weights of the soft tasks (the support feet are hard constraints)."""

    swing_foot: float = 100.0
    com: float = 10.0
    trunk: float = 1.0
    posture: float = 1e-2
    regularization: float = 1e-5


@dataclass
class BodyTargets:
    """Targets of one tick, world frame, metres and radians."""

    com_m: np.ndarray
    """(3,) CoM position."""
    left_foot: np.ndarray
    """(4, 4) left sole frame pose."""
    right_foot: np.ndarray
    """(4, 4) right sole frame pose."""
    trunk_yaw_rad: float
    support: str
    """'double', 'left' or 'right': which feet are fixed (hard) this tick."""
    time_s: float = math.nan
    """The plan time of these targets (only to say when, should the IK fail)."""


LIMIT_MARGIN_RAD = 1e-3
"""A joint this close to a position limit counts as at the limit in a failure message."""


def joints_at_limits(robot: placo.RobotWrapper, rest: dict[str, float] | None = None,
                     margin: float = LIMIT_MARGIN_RAD) -> list[str]:
    """'name (angle at lower|upper limit)' of every joint of `robot` within `margin` of a limit,
    but those whose `rest` angle (the nominal posture) is at that limit too: they stay there by
    design (Talos' grippers, closed at their upper stop) and explain nothing."""
    rest = rest or {}
    out = []
    for name in robot.joint_names():
        lower, upper = (float(x) for x in robot.get_joint_limits(name))
        q, q_rest = float(robot.get_joint(name)), rest.get(name, 0.0)
        if q <= lower + margin and q_rest > lower + margin:
            out.append(f"{name} ({q:.3f} at lower {lower:.3f})")
        elif q >= upper - margin and q_rest < upper - margin:
            out.append(f"{name} ({q:.3f} at upper {upper:.3f})")
    return out


def infeasible_message(robot: placo.RobotWrapper, targets: BodyTargets, error: str,
                       rest: dict[str, float] | None = None) -> str:
    """What a failed solve was asked and where the joints were: the time, the support phase,
    the joints at their limits in the last solved configuration (`rest`: the nominal posture)."""
    when = "" if math.isnan(targets.time_s) else f" at t = {targets.time_s:.3f} s"
    limits = joints_at_limits(robot, rest)
    where = f"joints at their limits: {', '.join(limits)}" if limits else "no joint at its limit"
    return f"whole-body IK infeasible{when} ({targets.support} support; {where}): {error}"


def _solve_base_transpose(J_base: np.ndarray, b: np.ndarray) -> np.ndarray:
    """w with J_base^T w = b, for the free-flyer block of a frame Jacobian in world-aligned axes
    at the frame: J_base = [[R, -[d]x R], [0, R]] (R the base orientation, d the frame's offset
    from the base origin), so f = R b_lin and m = R b_ang - d x f: no linear solve."""
    R = J_base[3:, 3:]
    f = R @ b[:3]
    D = -J_base[:3, 3:] @ R.T  # [d]x
    (fx, fy, fz), (dx, dy, dz) = f.tolist(), (D[2, 1], D[0, 2], D[1, 0])
    out = np.empty(6)
    out[:3] = f
    # d x f written out (np.cross costs several times more per call)
    out[3:] = R @ b[3:] - np.array([dy * fz - dz * fy, dz * fx - dx * fz, dx * fy - dy * fx])
    return out


class WholeBodyIK:
    """PlaCo kinematics solver set up for walking on a humanoid `placo.RobotWrapper`.

    `left_sole` / `right_sole` / `trunk` are frame names of the robot; `posture` the nominal
    joint angles (radians) every joint is regularised towards.
    """

    def __init__(self, robot: placo.RobotWrapper, left_sole: str, right_sole: str, trunk: str,
                 posture: dict[str, float], dt_s: float, weights: IKWeights | None = None) -> None:
        import placo

        self.robot = robot
        self.weights = weights or IKWeights()
        w = self.weights
        self.joint_names: list[str] = list(robot.joint_names())
        self.solver = placo.KinematicsSolver(robot)
        self.solver.mask_fbase(False)
        self.solver.enable_joint_limits(True)
        self.solver.enable_velocity_limits(True)
        self.solver.dt = dt_s
        robot.update_kinematics()
        self._feet = {
            "left": self.solver.add_frame_task(left_sole, robot.get_T_world_frame(left_sole)),
            "right": self.solver.add_frame_task(right_sole, robot.get_T_world_frame(right_sole)),
        }
        self._feet_names = {"left": left_sole, "right": right_sole}
        self.com_task = self.solver.add_com_task(robot.com_world())
        self.com_task.configure("com", "soft", w.com)
        self.trunk_task = self.solver.add_orientation_task(trunk, np.eye(3))
        self.trunk_task.configure("trunk", "soft", w.trunk)
        self._rest = dict(posture)
        self.posture_task = self.solver.add_joints_task()
        self.posture_task.set_joints({n: float(posture.get(n, 0.0)) for n in self.joint_names})
        self.posture_task.configure("posture", "soft", w.posture)
        self.solver.add_regularization_task(w.regularization)
        self._support: str | None = None
        self._configure_support("double")
        # (pinocchio model, data) for the inverse dynamics, made on first use
        self._pin: tuple[pinocchio.Model, pinocchio.Data] | None = None
        self._stepped = False  # a velocity to predict with (after the first solve)

    def _configure_support(self, support: str) -> None:
        if support == self._support:
            return
        w = self.weights
        for side, task in self._feet.items():
            if support in ("double", side):
                task.configure(f"{side}_foot", "hard", 1.0, 1.0)
            else:
                task.configure(f"{side}_foot", "soft", w.swing_foot, w.swing_foot)
        self._support = support

    def solve(self, targets: BodyTargets, predict: bool = False) -> np.ndarray:
        """One IK step towards `targets`; returns the solver's configuration q (pinocchio order, xyzw).

        predict: linearise the QP about q + qd dt (the last step repeated) instead of q, so that
        one step has only the change of velocity left to solve (at a long period, one QP step
        from q leaves the motion's curvature unsolved); qd is then the whole step's velocity.
        """
        q_start = None
        if predict and self._stepped:
            import pinocchio as pin

            r = self.robot
            q_start = np.array(r.state.q)
            r.state.q = pin.integrate(r.model, q_start, np.asarray(r.state.qd) * self.solver.dt)
        self._configure_support(targets.support)
        self._feet["left"].T_world_frame = targets.left_foot
        self._feet["right"].T_world_frame = targets.right_foot
        self.com_task.target_world = np.asarray(targets.com_m, dtype=float)
        self.trunk_task.R_world_frame = yaw_rotation(targets.trunk_yaw_rad)
        self.robot.update_kinematics()
        try:
            self.solver.solve(True)
        except RuntimeError as exc:  # placo raises QPError (a RuntimeError) when infeasible
            if q_start is not None:
                self.robot.state.q = q_start  # the last solved configuration
                self.robot.update_kinematics()
            raise RunFailed(infeasible_message(self.robot, targets, str(exc), self._rest)) from None
        q = self.robot.state.q
        if not np.all(np.isfinite(q)):
            raise RunFailed("whole-body IK returned a non-finite configuration")
        if q_start is not None:
            import pinocchio as pin

            self.robot.state.qd = pin.difference(self.robot.model, q_start, q) / self.solver.dt
        self._stepped = True
        return q.copy()

    def settle_on(self, left: ContactPose, right: ContactPose, solves: int = 40) -> None:
        """Move the model's feet onto the stance `left`, `right` (a stance off the floor: a foot on a
        step), at rest: the lower foot held, the other brought onto its pose as a soft task, then
        both held; joint velocity limits off meanwhile (the feet may start far from the stance,
        which no bounded step reaches at once). The CoM target is the model's CoM, raised with
        the lower foot."""
        lower = "left" if left.z_m <= right.z_m else "right"
        com = np.asarray(self.robot.com_world(), dtype=float)
        self.solver.enable_velocity_limits(False)
        try:
            for k in range(solves):
                self.solve(BodyTargets(com_m=com, left_foot=left.transform(), right_foot=right.transform(),
                                       trunk_yaw_rad=mean_angle(left.yaw_rad, right.yaw_rad),
                                       support=lower if k < solves // 2 else "double", time_s=0.0))
        finally:
            self.solver.enable_velocity_limits(True)
        self.robot.state.qd[:] = 0.0
        self._stepped = False

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Continue from configuration q moving at qd (pinocchio order): the next predicted solve
        extrapolates from them, as if this solver had made that step."""
        self.robot.state.q = np.array(q, dtype=float)
        self.robot.state.qd = np.array(qd, dtype=float)
        self._stepped = True

    def feedforward_torques(self, qdd: np.ndarray | None, left_share: float) -> np.ndarray:
        """Inverse-dynamics joint torques (N m, pinocchio joint order) of the IK motion with the
        ground wrenches split between the soles: left carries `left_share` in [0, 1].

        tau = RNEA(q, v, qdd)_joints - J_L^T w_L - J_R^T w_R, where the sole wrenches w (force and
        moment at each sole origin, world axes) balance the floating-base rows, RNEA_base = J^T w,
        with the least weighted norm sum |w_i|^2 / share_i (a side with no share carries nothing;
        one side alone is the unique fixed-foot solution). qdd None: static (gravity only).
        """
        import pinocchio as pin

        r = self.robot
        if self._pin is None:
            self._pin = (r.model, r.model.createData())
        model, data = self._pin
        q = r.state.q
        if qdd is None:
            rhs = pin.computeGeneralizedGravity(model, data, q)
        else:
            rhs = pin.rnea(model, data, q, r.state.qd, qdd)
        share = min(1.0, max(0.0, float(left_share)))
        if share >= 1.0 - 1e-6 or share <= 1e-6:
            J = r.frame_jacobian(self._feet_names["left" if share > 0.5 else "right"], "local_world_aligned")
            w = _solve_base_transpose(J[:, :6], rhs[:6])
            return rhs[6:] - J[:, 6:].T @ w
        JL = r.frame_jacobian(self._feet_names["left"], "local_world_aligned")
        JR = r.frame_jacobian(self._feet_names["right"], "local_world_aligned")
        # A w = rhs_base with A = [J_L,base^T  J_R,base^T]; weighted least norm w = S A^T (A S A^T)^-1 b
        A = np.hstack([JL[:, :6].T, JR[:, :6].T])
        S = np.repeat([share, 1.0 - share], 6)
        w = S * (A.T @ np.linalg.solve((A * S) @ A.T, rhs[:6]))
        return rhs[6:] - JL[:, 6:].T @ w[:6] - JR[:, 6:].T @ w[6:]

    def sole_pose(self, side: str) -> np.ndarray:
        """Current (4, 4) pose of a sole frame in the IK model."""
        return self.robot.get_T_world_frame(self._feet_names[side])


def make_whole_body_ik(robot: Robot, dt_s: float,
                       stance: tuple[ContactPose, ContactPose] | None = None) -> WholeBodyIK:
    """A fresh `WholeBodyIK` on a fresh PlaCo model of `robot`, solving steps of dt_s seconds. With
    a `stance` (left, right) off the floor (a platform, a foot on a step), its nominal posture is
    raised by the lower foot's height and its feet settled onto the stance (`settle_on`); on the
    floor, or with none, the nominal posture as it is."""
    d = robot.desc
    placo_robot = robot.make_placo()
    off_floor = stance is not None and any(p.z_m != 0.0 or not p.is_level for p in stance)
    if off_floor:
        placo_robot.state.q[2] += min(stance[0].z_m, stance[1].z_m)
        placo_robot.update_kinematics()
    ik = WholeBodyIK(placo_robot, d.left_sole, d.right_sole, d.trunk_link, d.posture, dt_s)
    if off_floor and (stance[0].z_m != stance[1].z_m or not (stance[0].is_level and stance[1].is_level)):
        ik.settle_on(*stance)
    return ik
