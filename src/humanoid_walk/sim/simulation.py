"""Headless MuJoCo simulation of a humanoid under joint position servos, stepped per control tick.

`build_robot(desc, cfg)` gives a `Robot`: the MuJoCo model, the PlaCo factory, the joint mapping
and the nominal configuration. `Simulation(robot.mj, control_dt_s)` owns MjModel/MjData and
advances one control tick (several physics steps) per `step(...)`, returning a `SimState`.

Timing inside a tick (mj_step1/mj_step2 split, the same cost as mj_step): the targets are set,
then `n_substeps` times [mj_step2 (forces at t, integrate to t + h); mj_step1 (positions,
velocities, contacts at t + h)]. So in the returned state the kinematic quantities (qpos, qvel,
base, CoM, soles, trunk) are at `t_s`, and the contact wrenches are the ground forces of the last
physics step, computed at `t_s - h` and acting over [t_s - h, t_s] (what integrated the
velocity to t_s). The plain `mj_step` would leave xpos/subtree_com one step behind qpos.
"""

from __future__ import annotations

import collections
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NoReturn

import mujoco
import numpy as np

from humanoid_walk.errors import RunFailed, UserError
from humanoid_walk.robot.mj_robot_model import MjRobotModel

LEFT, RIGHT = 0, 1


_BAD_TEXT = {
    mujoco.mjtWarning.mjWARN_BADCTRL: "bad ctrl (NaN or huge)",
    mujoco.mjtWarning.mjWARN_BADQPOS: "bad qpos (NaN or huge)",
    mujoco.mjtWarning.mjWARN_BADQVEL: "bad qvel (NaN or huge)",
    mujoco.mjtWarning.mjWARN_BADQACC: "bad qacc (NaN or huge)",
    mujoco.mjtWarning.mjWARN_CONTACTFULL: "contact buffer full",
    mujoco.mjtWarning.mjWARN_CNSTRFULL: "constraint buffer full",
    mujoco.mjtWarning.mjWARN_INERTIA: "mass matrix not positive definite",
}


_MJ_WARNINGS: collections.deque[str] = collections.deque(maxlen=8)
"""MuJoCo's last warning texts (its default handler prints them and writes MUJOCO_LOG.TXT)."""


def _install_warning_handler() -> None:
    """Route MuJoCo's C-level warnings into `_MJ_WARNINGS` (process-wide, once, unless someone
    else installed a handler): a failed run reports them in its message instead of printing."""
    if mujoco.get_mju_user_warning() is None:
        mujoco.set_mju_user_warning(lambda msg: _MJ_WARNINGS.append(str(msg).strip()))


@dataclass(slots=True)
class SimState:
    """The simulated robot at one control tick. Arrays are copies (treat them as read-only);
    index 0 = left, 1 = right.

    Kinematics at `t_s`; contact wrenches from the last physics step (see the module docstring).
    """

    t_s: float
    qpos: np.ndarray
    """(7 + n) MuJoCo order: root xyz (m), root quaternion wxyz, joints (rad, `joint_names` order)."""
    qvel: np.ndarray
    """(6 + n) root linear velocity (world, m/s), root angular velocity (base frame, rad/s), joints."""
    ctrl: np.ndarray
    """(n) servo position targets in force during the tick (rad), after velocity/torque feedforward."""
    base_pos_m: np.ndarray
    base_quat_wxyz: np.ndarray
    com_m: np.ndarray
    """(3) whole-robot centre of mass, world, metres."""
    com_vel_m_s: np.ndarray
    sole_pos_m: np.ndarray
    """(2, 3) sole frame origins, world."""
    sole_rot: np.ndarray
    """(2, 3, 3) sole frame orientations (columns = sole axes in world)."""
    sole_yaw_rad: np.ndarray
    """(2) yaw of each sole's x axis."""
    foot_force_N: np.ndarray
    """(2, 3) net ground force on each foot, world frame."""
    foot_moment_Nm: np.ndarray
    """(2, 3) net ground moment on each foot about the world origin, world frame."""
    foot_contacts: np.ndarray
    """(2) number of contact points of each foot box with the floor."""
    trunk_tilt_rad: float
    """Angle between the trunk link's z axis and the vertical."""
    fall: str | None = None
    """Why the robot counts as fallen at this tick (None while standing/walking)."""


class Simulation:
    """MuJoCo model + data, advanced one control tick at a time.

    Joint targets are arrays in `mj.joint_names` order (radians); `Robot.qmap` converts from
    PlaCo's order. The servo is MuJoCo's position actuator: torque = kp (ctrl - q) - kv qdot,
    clamped to the URDF effort; `step(q, qd, tau)` sets ctrl = q + kv/kp qd + tau/kp, which gives
    torque = kp (q - q_sim) + kv (qd - qd_sim) + tau (velocity and torque feedforward).
    """

    def __init__(self, mj: MjRobotModel, control_dt_s: float = 0.005) -> None:
        h = mj.model.opt.timestep
        ratio = control_dt_s / h
        if not (control_dt_s > 0) or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise UserError(f"control_dt_s {control_dt_s} must be a whole multiple of the timestep {h}")
        _install_warning_handler()
        self.mj = mj
        self.model = mj.model
        self.data = mujoco.MjData(mj.model)
        self.control_dt_s = float(control_dt_s)
        self.n_substeps = int(round(ratio))
        m = self.model
        self._kp = m.actuator_gainprm[:, 0].copy()
        self._kv = -m.actuator_biasprm[:, 2].copy()
        self._kv_over_kp = self._kv / self._kp
        self._h = float(m.opt.timestep)
        self._sole = np.array(mj.sole_sites)
        self._wrench_idx = np.array(mj.contact_sensor_adr)[:, None] + np.arange(10)
        self._comvel = slice(mj.com_vel_sensor_adr, mj.com_vel_sensor_adr + 3)
        self._fall = mj.desc.fall
        self._cos_tilt_max = math.cos(self._fall.trunk_tilt_max_rad)
        self._pushes: list[tuple[int, np.ndarray, float]] = []
        self.fall_time_s: float | None = None
        self.fall_reason: str | None = None
        self.reset()

    # ---- state ---------------------------------------------------------------------------------
    def reset(self, qpos: np.ndarray | None = None, ctrl: np.ndarray | None = None) -> SimState:
        """Back to t = 0 at the `stand` keyframe, or at `qpos` (MuJoCo order), at rest.
        Servo targets default to the joint angles of the configuration (hold still)."""
        m, d = self.model, self.data
        mujoco.mj_resetDataKeyframe(m, d, self.mj.key_stand)
        if qpos is not None:
            qpos = np.asarray(qpos, dtype=float)
            if qpos.shape != (m.nq,):
                raise UserError(f"qpos must have {m.nq} values, got {qpos.shape}")
            d.qpos[:] = qpos
        d.ctrl[:] = d.qpos[self.mj.qpos_adr] if ctrl is None else ctrl
        d.qvel[:] = 0.0
        d.time = 0.0
        self._pushes.clear()
        d.xfrc_applied[:] = 0.0
        self.fall_time_s = None
        self.fall_reason = None
        mujoco.mj_forward(m, d)
        self._warn = d.warning.number  # a live view of mjData's warning counters
        self._warnings = int(self._warn.sum())
        self._ticks = 0
        return self.state()

    def state(self) -> SimState:
        """The current state (kinematics at data.time, contact forces of the last step)."""
        d = self.data
        mj = self.mj
        sens = d.sensordata
        w = sens[self._wrench_idx]  # (2, 10): found, force(3), torque(3), pos(3) per foot
        (_, fx0, fy0, fz0, tx0, ty0, tz0, px0, py0, pz0), (_, fx1, fy1, fz1, tx1, ty1, tz1, px1, py1, pz1) = w.tolist()
        moment = np.array([  # torque about the centroid + pos x force: about the world origin
            [tx0 + py0 * fz0 - pz0 * fy0, ty0 + pz0 * fx0 - px0 * fz0, tz0 + px0 * fy0 - py0 * fx0],
            [tx1 + py1 * fz1 - pz1 * fy1, ty1 + pz1 * fx1 - px1 * fz1, tz1 + px1 * fy1 - py1 * fx1]])
        force = w[:, 1:4]
        rot = d.site_xmat[self._sole].reshape(2, 3, 3)
        tz = float(d.site_xmat[mj.trunk_site, 8])
        qpos = d.qpos.copy()
        return SimState(
            t_s=float(d.time), qpos=qpos, qvel=d.qvel.copy(), ctrl=d.ctrl.copy(),
            base_pos_m=qpos[0:3], base_quat_wxyz=qpos[3:7],
            com_m=d.subtree_com[mj.root_body].copy(), com_vel_m_s=sens[self._comvel].copy(),
            sole_pos_m=d.site_xpos[self._sole], sole_rot=rot,
            sole_yaw_rad=np.arctan2(rot[:, 1, 0], rot[:, 0, 0]),
            foot_force_N=force, foot_moment_Nm=moment, foot_contacts=w[:, 0].astype(int),
            trunk_tilt_rad=math.acos(min(1.0, max(-1.0, tz))),
            fall=self._check_fall(float(qpos[2]), tz),
        )

    def _check_fall(self, base_z: float, trunk_z_axis_z: float) -> str | None:
        if self.fall_reason is not None:
            return self.fall_reason
        reason = None
        if base_z < self._fall.base_height_min_m:
            reason = f"base height {base_z:.3f} m below {self._fall.base_height_min_m} m"
        elif trunk_z_axis_z < self._cos_tilt_max:
            tilt = math.acos(min(1.0, max(-1.0, float(trunk_z_axis_z))))
            reason = f"trunk tilt {tilt:.3f} rad above {self._fall.trunk_tilt_max_rad} rad"
        if reason is not None:
            self.fall_time_s = float(self.data.time)
            self.fall_reason = reason
        return reason

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    # ---- stepping ------------------------------------------------------------------------------
    def targets_from(self, joints: dict[str, float], base: np.ndarray | None = None) -> np.ndarray:
        """Joint targets array from a {name: rad} dict; joints not named keep `base` (default:
        the current targets)."""
        out = self.data.ctrl.copy() if base is None else np.array(base, dtype=float)
        out[self.mj.joint_index(list(joints))] = list(joints.values())
        return out

    def step(self, q_target: np.ndarray, qd_target: np.ndarray | None = None,
             tau_ff: np.ndarray | None = None) -> SimState:
        """Advance one control tick with joint targets (rad, `joint_names` order), optional target
        velocities (rad/s) and feedforward torques (N m). Raises RunFailed on numerical failure."""
        ctrl = np.asarray(q_target, dtype=float)
        if qd_target is not None:
            ctrl = ctrl + self._kv / self._kp * np.asarray(qd_target, dtype=float)
        if tau_ff is not None:
            ctrl = ctrl + np.asarray(tau_ff, dtype=float) / self._kp
        if ctrl.shape != (self.model.nu,):
            raise UserError(f"joint targets must have {self.model.nu} values (joint_names order), "
                            f"got shape {ctrl.shape}")
        self.advance(ctrl)
        return self.state()

    def servo_ctrl(self, q_target: np.ndarray, qd_target: np.ndarray, tau_ff: np.ndarray) -> np.ndarray:
        """The ctrl that `step(q, qd, tau)` sets: q + kv/kp qd + tau/kp (see the class docstring)."""
        return q_target + self._kv_over_kp * qd_target + tau_ff / self._kp

    def advance(self, ctrl: np.ndarray, check: bool = True) -> None:
        """One control tick with the final servo targets `ctrl` (from `servo_ctrl`), without the
        `SimState` readout: the fast path of the run loops (walking, standing), which read `data`
        into a `Trace`. Same physics as `step`; raises RunFailed on a non-finite target or a numerical
        failure (MuJoCo's warning counters are read only with `check`: a caller may check once
        every few ticks, and a failure is then reported up to that many ticks late, its rows
        already traced; a reset state is seen at once). Call `check_fall()` after it."""
        m, d = self.model, self.data
        if not math.isfinite(float(ctrl @ ctrl)):
            bad = self.mj.joint_names[int(np.flatnonzero(~np.isfinite(ctrl))[0])]
            raise RunFailed(f"non-finite joint target for {bad!r} at t = {d.time:.4f} s")
        d.ctrl[:] = ctrl
        h = self._h
        t_end = d.time + self.n_substeps * h
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        for _ in range(self.n_substeps):
            if self._pushes:
                self._update_pushes()
            step2(m, d)
            step1(m, d)
        self._ticks += 1
        if abs(d.time - t_end) > 0.5 * h or (check and self._warn.sum() != self._warnings):
            self._numerical_failure(t_end)

    def check_fall(self) -> str | None:
        """Why the robot counts as fallen now (sticky: the first reason), or None."""
        d = self.data
        return self._check_fall(float(d.qpos[2]), float(d.site_xmat[self.mj.trunk_site, 8]))

    def _numerical_failure(self, t_end: float) -> NoReturn:
        d = self.data
        what = [text for w, text in _BAD_TEXT.items() if d.warning[w].number > 0]
        t = t_end - self.n_substeps * self.model.opt.timestep
        detail = f" (MuJoCo: {_MJ_WARNINGS[-1]})" if _MJ_WARNINGS else ""
        raise RunFailed(f"numerical failure in the simulation near t = {t:.4f} s: "
                        f"{', '.join(what) or 'state reset by MuJoCo'}{detail}")

    # ---- disturbances --------------------------------------------------------------------------
    def apply_external_force(self, body: str, force_xyz_N: Sequence[float], until_time_s: float,
                             torque_xyz_Nm: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        """Apply a world-frame force (at the body's centre of mass) and torque to `body` from now
        until the simulation time reaches `until_time_s` (physics-step resolution)."""
        bid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0:
            raise UserError(f"unknown body {body!r} for an external force")
        w = np.concatenate([np.asarray(force_xyz_N, float), np.asarray(torque_xyz_Nm, float)])
        if w.shape != (6,) or not np.isfinite(w).all():
            raise UserError(f"external force/torque must be 3 finite numbers each, got {w}")
        self._pushes.append((bid, w, float(until_time_s)))
        self._update_pushes()

    def _update_pushes(self) -> None:
        d = self.data
        d.xfrc_applied[:] = 0.0
        self._pushes = [p for p in self._pushes if d.time < p[2] - 1e-12]
        for bid, w, _ in self._pushes:
            d.xfrc_applied[bid] += w
