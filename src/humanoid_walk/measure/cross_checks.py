"""Two independent ways to the ground wrench, for tests: the contact loop (`mj_contactForce` over
`data.contact`) and Newton-Euler on the whole robot's momentum.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from humanoid_walk.geometry import GRAVITY_MPS2, cross3
from humanoid_walk.measure.contact import cop_from_wrench, moment_about_origin
from humanoid_walk.robot.mj_robot_model import MjRobotModel


def foot_wrenches_from_contacts(mj: MjRobotModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cross-check: per-foot ground wrenches from the contact loop.

    For each contact of a foot box with any world geom (the feet touch nothing else),
    `mj_contactForce` gives [f_normal, f_tangent1, f_tangent2, torque_normal, torque_t1,
    torque_t2] in the contact frame, whose axes are the rows of `contact.frame` (normal first,
    pointing from geom1 to geom2); it is the force geom1 exerts on geom2. World force on the
    foot: s * frame.T @ f[:3] with s = +1 when the foot is geom2, -1 when it is geom1; moment
    about the origin: pos x f_world + s * frame.T @ f[3:].

    Needs `data` after a full `mj_forward` (contacts and constraint forces of the same instant).
    Returns force (2, 3), moment about the world origin (2, 3), contact count (2,).
    """
    m = mj.model
    force = np.zeros((2, 3))
    moment = np.zeros((2, 3))
    count = np.zeros(2, dtype=int)
    n = data.ncon
    if n == 0:
        return force, moment, count
    con = data.contact  # struct-of-arrays views over the n active contacts
    geom = con.geom[:n]
    feet = np.array(mj.foot_geoms)
    side = np.full(n, -1)
    sign = np.zeros(n)
    for k, g in enumerate(mj.foot_geoms):
        as2 = (geom[:, 1] == g) & ~np.isin(geom[:, 0], feet)  # the world geom is geom1: force on the foot
        as1 = (geom[:, 0] == g) & ~np.isin(geom[:, 1], feet)  # the foot is geom1: reverse it
        side[as2 | as1] = k
        sign[as2], sign[as1] = 1.0, -1.0
    use = np.flatnonzero((side >= 0) & (con.efc_address[:n] >= 0))  # efc < 0: no force (gap zone)
    f6 = np.zeros((len(use), 6))
    for row, i in enumerate(use.tolist()):
        mujoco.mj_contactForce(m, data, i, f6[row])
    frames = con.frame[:n][use].reshape(-1, 3, 3)  # rows: normal, tangent 1, tangent 2
    s = sign[use][:, None]
    fw = s * np.einsum("kji,kj->ki", frames, f6[:, :3])  # frame.T @ f
    tw = s * np.einsum("kji,kj->ki", frames, f6[:, 3:])
    mw = moment_about_origin(tw, con.pos[:n][use], fw)
    for k in (0, 1):
        sel = side[use] == k
        force[k] = fw[sel].sum(axis=0)
        moment[k] = mw[sel].sum(axis=0)
        count[k] = int(sel.sum())
    return force, moment, count


@dataclass(frozen=True)
class Momentum:
    """The robot's centroidal quantities at one instant (world frame)."""

    mass_kg: float
    com_m: np.ndarray
    linear_kg_m_s: np.ndarray
    """P = m c_dot."""
    angular_origin_kg_m2_s: np.ndarray
    """L about the world origin = L about the CoM + c x P."""


def momentum(mj: MjRobotModel, data: mujoco.MjData) -> Momentum:
    """Momentum of the robot from `data` after mj_forward (or mj_step1); calls mj_subtreeVel."""
    mujoco.mj_subtreeVel(mj.model, data)
    b = mj.root_body
    mass = float(mj.model.body_subtreemass[b])
    c = data.subtree_com[b].copy()
    p = mass * data.subtree_linvel[b]
    return Momentum(mass, c, p, data.subtree_angmom[b] + cross3(c, p))


def zmp_from_momentum(before: Momentum, after: Momentum, dt_s: float,
                      gravity: Sequence[float] = (0.0, 0.0, -GRAVITY_MPS2),
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The second, independent ZMP: the ground wrench from Newton-Euler on the whole robot,
    F = dP/dt - m g and M_O = dL_O/dt - c x m g (finite difference over one physics step
    `before` -> `after`, gravity moment at `before`), then p = (-M_y / F_z, M_x / F_z).

    Returns (zmp (2,), force (3,), moment about the origin (3,)).
    """
    g = np.asarray(gravity, dtype=float)
    weight = before.mass_kg * g
    force = (after.linear_kg_m_s - before.linear_kg_m_s) / dt_s - weight
    moment = (after.angular_origin_kg_m2_s - before.angular_origin_kg_m2_s) / dt_s - cross3(before.com_m, weight)
    return cop_from_wrench(force, moment), force, moment
