"""Configuration mapping between PlaCo/pinocchio and MuJoCo, by joint name.

PlaCo/pinocchio q: [x, y, z, qx, qy, qz, qw, joints in pinocchio order] (pinocchio's depth-first
order of the URDF tree, children visited by name; not the file order).
MuJoCo qpos: [x, y, z, qw, qx, qy, qz, joints in the URDF file order]; ctrl: one position target
per joint, in `MjRobotModel.joint_names` order.
Velocities: pinocchio's free-flyer v is [linear, angular] both in the *base* frame; MuJoCo's free
joint qvel is [linear in the *world* frame, angular in the base frame].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_walk.errors import UserError


def _quat_wxyz_to_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


@dataclass(frozen=True)
class QMap:
    """Index maps between the two joint orders (both lists hold the same actuated joints)."""

    placo_joint_names: tuple[str, ...]
    mj_joint_names: tuple[str, ...]
    mj_from_placo: np.ndarray
    """mj_joints = placo_joints[mj_from_placo]"""
    placo_from_mj: np.ndarray
    """placo_joints = mj_joints[placo_from_mj]"""

    @classmethod
    def from_names(cls, placo_joint_names: Sequence[str], mj_joint_names: Sequence[str]) -> QMap:
        p, m = tuple(placo_joint_names), tuple(mj_joint_names)
        if sorted(p) != sorted(m) or len(set(p)) != len(p):
            only = sorted(set(p) ^ set(m))
            raise UserError(f"PlaCo and MuJoCo joints differ (e.g. {only[0] if only else 'duplicates'!r})")
        ip = {n: i for i, n in enumerate(p)}
        im = {n: i for i, n in enumerate(m)}
        return cls(p, m, np.array([ip[n] for n in m], dtype=int), np.array([im[n] for n in p], dtype=int))

    @property
    def n_joints(self) -> int:
        return len(self.mj_joint_names)

    # ---- positions -----------------------------------------------------------------------------
    def placo_to_qpos(self, q: np.ndarray) -> np.ndarray:
        """PlaCo q (7 + n) -> MuJoCo qpos (7 + n)."""
        q = np.asarray(q, dtype=float)
        out = np.empty_like(q)
        out[0:3] = q[0:3]
        out[3] = q[6]
        out[4:7] = q[3:6]
        out[7:] = q[7:][self.mj_from_placo]
        return out

    def qpos_to_placo(self, qpos: np.ndarray) -> np.ndarray:
        """MuJoCo qpos (7 + n) -> PlaCo q (7 + n)."""
        qpos = np.asarray(qpos, dtype=float)
        out = np.empty_like(qpos)
        out[0:3] = qpos[0:3]
        out[3:6] = qpos[4:7]
        out[6] = qpos[3]
        out[7:] = qpos[7:][self.placo_from_mj]
        return out

    def placo_to_ctrl(self, q: np.ndarray) -> np.ndarray:
        """Joint part of a PlaCo q (7 + n, or the n joints alone) -> MuJoCo joint order (n)."""
        q = np.asarray(q, dtype=float)
        joints = q[7:] if len(q) == self.n_joints + 7 else q
        return joints[self.mj_from_placo]

    def ctrl_to_placo(self, joints_mj: np.ndarray) -> np.ndarray:
        """n joint values in MuJoCo order -> PlaCo joint order."""
        return np.asarray(joints_mj, dtype=float)[self.placo_from_mj]

    # ---- velocities ----------------------------------------------------------------------------
    def qvel_to_placo(self, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """MuJoCo qvel (6 + n) at `qpos` -> pinocchio v (6 + n): base linear velocity to the base frame."""
        R = _quat_wxyz_to_matrix(np.asarray(qpos[3:7], dtype=float))
        qvel = np.asarray(qvel, dtype=float)
        out = np.empty_like(qvel)
        out[0:3] = R.T @ qvel[0:3]
        out[3:6] = qvel[3:6]
        out[6:] = qvel[6:][self.placo_from_mj]
        return out

    def placo_to_qvel(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """pinocchio v (6 + n) at PlaCo `q` -> MuJoCo qvel (6 + n)."""
        q = np.asarray(q, dtype=float)
        R = _quat_wxyz_to_matrix(np.array([q[6], q[3], q[4], q[5]]))
        v = np.asarray(v, dtype=float)
        out = np.empty_like(v)
        out[0:3] = R @ v[0:3]
        out[3:6] = v[3:6]
        out[6:] = v[6:][self.mj_from_placo]
        return out
