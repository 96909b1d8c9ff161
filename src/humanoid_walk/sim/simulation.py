"""Headless MuJoCo simulation of a humanoid under joint position servos, stepped per control tick.

`build_robot(desc, cfg)` gives a `Robot`: the MuJoCo model, the PlaCo factory, the joint mapping
and the nominal configuration. `Simulation(robot.mj, control_dt_s)` owns MjModel/MjData and
advances one control tick (several physics steps) per `advance(ctrl)`; a run's loop copies each
tick's data into a `sim.trace.Trace`, which the measurement reads after the loop.

Timing inside a tick (mj_step1/mj_step2 split, the same cost as mj_step): the targets are set,
then `n_substeps` times [mj_step2 (forces at t, integrate to t + h); mj_step1 (positions,
velocities, contacts at t + h)]. So after a tick the kinematic quantities (qpos, qvel, base,
CoM, soles, trunk) are at `data.time`, and the contact wrenches are the ground forces of the
last physics step, computed at `data.time - h` and acting over [t - h, t] (what integrated the
velocity to t). The plain `mj_step` would leave xpos/subtree_com one step behind qpos.

The fall check measures the base height above the world's ground under the base.
"""

from __future__ import annotations

import collections
import math
from collections.abc import Sequence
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


class Simulation:
    """MuJoCo model + data, advanced one control tick at a time.

    Joint targets are arrays in `mj.joint_names` order (radians); `Robot.qmap` converts from
    PlaCo's order. The servo is MuJoCo's position actuator: torque = kp (ctrl - q) - kv qdot,
    clamped to the URDF effort; `advance(servo_ctrl(q, qd, tau))` sets ctrl = q + kv/kp qd + tau/kp,
    which gives torque = kp (q - q_sim) + kv (qd - qd_sim) + tau (velocity and torque feedforward).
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
        self._world = mj.world
        self._cos_tilt_max = math.cos(self._fall.trunk_tilt_max_rad)
        self._pushes: list[tuple[int, np.ndarray, float]] = []
        self.fall_time_s: float | None = None
        self.fall_reason: str | None = None
        self.reset()

    # ---- state ---------------------------------------------------------------------------------
    def reset(self, qpos: np.ndarray | None = None, ctrl: np.ndarray | None = None) -> None:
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
        self.check_fall()

    def sole_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The soles' current positions (2, 3), m, world frame, and yaws (2,), rad."""
        rot = self.data.site_xmat[self._sole]
        return self.data.site_xpos[self._sole].copy(), np.arctan2(rot[:, 3], rot[:, 0])

    def _check_fall(self, base_xyz: np.ndarray, trunk_z_axis_z: float) -> str | None:
        if self.fall_reason is not None:
            return self.fall_reason
        reason = None
        x, y, z = base_xyz.tolist()
        height = z - self._world.ground_height_m(x, y)
        if height < self._fall.base_height_min_m:
            reason = f"base height {height:.3f} m below {self._fall.base_height_min_m} m"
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

    def servo_ctrl(self, q_target: np.ndarray, qd_target: np.ndarray, tau_ff: np.ndarray) -> np.ndarray:
        """The servo targets for joint targets q (rad), target velocities qd (rad/s) and feedforward
        torques tau (N m): q + kv/kp qd + tau/kp (see the class docstring)."""
        return q_target + self._kv_over_kp * qd_target + tau_ff / self._kp

    def advance(self, ctrl: np.ndarray, check: bool = True) -> None:
        """One control tick with the final servo targets `ctrl` (from `servo_ctrl`, radians,
        `joint_names` order); the run loops (walking, standing) copy `data` into a `Trace` after
        it. Raises RunFailed on a non-finite target or a numerical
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
        return self._check_fall(d.qpos[0:3], float(d.site_xmat[self.mj.trunk_site, 8]))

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
