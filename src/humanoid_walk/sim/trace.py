"""Raw per-tick copies of the simulation's data, kept by a run's loop (walking or standing) so that
the measurement and the time-series columns are computed once, vectorised, after the loop.
"""

from __future__ import annotations

import math

import numpy as np

from humanoid_walk.sim.simulation import Simulation


class Trace:
    """Raw per-tick copies of the simulation's data, preallocated for `capacity` ticks: what a
    run's loop keeps (plain array copies) so that the measurement and the columns are computed
    once, vectorised, after the loop. Index 0 = left sole, 1 = right sole.

    Call `add()` after `Simulation.reset` or `advance`: a row holds the kinematics at t_s and the
    contact wrenches of the last physics step (see `sim.simulation`).

    Rows 0..n-1 of: t_s (T,); qpos (T, nq); com_m (T, 3) whole-robot CoM; sensordata (T, ns);
    site_xpos (T, nsite, 3), site_xmat (T, nsite, 9); body_pos_m (T, nbody, 3), body_quat_wxyz
    (T, nbody, 4) (for the recording). Derived: `wrench`, `com_vel_m_s`, `sole_pos_m`,
    `sole_rot`, `trunk_z_axis_z`.
    """

    def __init__(self, sim: Simulation, capacity: int):
        m, mj = sim.model, sim.mj
        n = int(capacity)
        self.n = 0
        self.t_s = np.zeros(n)
        self.qpos = np.zeros((n, m.nq))
        self.com_m = np.zeros((n, 3))
        self.sensordata = np.zeros((n, m.nsensordata))
        self.site_xpos = np.zeros((n, m.nsite, 3))
        self.site_xmat = np.zeros((n, m.nsite, 9))
        self.body_pos_m = np.zeros((n, m.nbody, 3))
        self.body_quat_wxyz = np.zeros((n, m.nbody, 4))
        self.actuator_force = np.zeros((n, m.nu))
        """(n, nu) servo torques, N m (clamped at the joints' effort limits)."""
        self._sim = sim
        self._wrench_idx = sim._wrench_idx
        self._comvel = sim._comvel
        self._sole = sim._sole
        self._trunk = mj.trunk_site
        d = sim.data
        # views into MjData (valid for its lifetime): the copies below are plain slice assignments
        self._src = (d.qpos, d.subtree_com[mj.root_body], d.sensordata, d.site_xpos, d.site_xmat, d.xpos, d.xquat,
                     d.actuator_force)

    def add(self) -> int:
        """Copy the simulation's current data into row n; returns that row."""
        k = self.n
        qpos, com, sens, sxp, sxm, xp, xq, force = self._src
        self.t_s[k] = self._sim.data.time
        self.qpos[k] = qpos
        self.com_m[k] = com
        self.sensordata[k] = sens
        self.site_xpos[k] = sxp
        self.site_xmat[k] = sxm
        self.body_pos_m[k] = xp
        self.body_quat_wxyz[k] = xq
        self.actuator_force[k] = force
        self.n = k + 1
        return k

    @property
    def wrench(self) -> np.ndarray:
        """(T, 2, 10) per-foot contact sensors: found, force (3) N, torque about the contact
        centroid (3) N m, centroid (3) m, world frame."""
        return self.sensordata[: self.n][:, self._wrench_idx]

    @property
    def com_vel_m_s(self) -> np.ndarray:
        return self.sensordata[: self.n, self._comvel]

    @property
    def sole_pos_m(self) -> np.ndarray:
        """(T, 2, 3) sole frame origins, world."""
        return self.site_xpos[: self.n][:, self._sole]

    @property
    def sole_rot(self) -> np.ndarray:
        """(T, 2, 3, 3) sole frame orientations (columns = sole axes in world)."""
        return self.site_xmat[: self.n][:, self._sole].reshape(-1, 2, 3, 3)

    @property
    def trunk_z_axis_z(self) -> np.ndarray:
        return self.site_xmat[: self.n, self._trunk, 8]

    def sole_pose(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Row k's sole positions (2, 3), m, and yaws (2,), rad."""
        rot = self.site_xmat[k, self._sole]
        return self.site_xpos[k, self._sole], np.arctan2(rot[:, 3], rot[:, 0])

    def sole_tilt(self, k: int) -> np.ndarray:
        """Row k's sole (roll, pitch) (2, 2), rad, URDF convention (R = Rz Ry Rx)."""
        out = np.empty((2, 2))
        for j, r in enumerate(self.site_xmat[k, self._sole].tolist()):  # (2, 9), row-major
            out[j] = math.atan2(r[7], r[8]), math.asin(max(-1.0, min(1.0, -r[6])))
        return out

    def foot_force_N(self) -> np.ndarray:
        """(T, 2, 3) net ground force on each foot, world frame."""
        return self.wrench[:, :, 1:4]

    def contact_row(self, k: int) -> np.ndarray:
        """Row k's per-foot contact sensors (2, 10), as `wrench` (`measure.contact` turns them
        into wrenches about the origin, CoPs and the ZMP)."""
        return self.sensordata[k, self._wrench_idx]
