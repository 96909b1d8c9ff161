"""Feedforward of the multibody ZMP error: the two-stage dynamics filter of Kajita et al. (2003).

A kinematic pre-pass runs pattern -> swing -> whole-body IK over the plan without the simulation
and computes the multibody ZMP of that motion from the IK model's centroidal momentum
(`stabilizer.multibody_zmp_excess`); its excess e(k) over the pattern's LIPM ZMP is mostly the
swing leg's angular momentum. The walking loop feeds -g e through a second copy of the pattern
generator (same design, same preview window) and adds its CoM to the reference CoM: the LIPM ZMP
of the sum is p_ref - g e, so the multibody ZMP of the commanded motion is p_ref (Talos forward:
the IK motion's own ZMP error drops from 30 / 6.6 mm to 5.8 / 1.9 mm rms in x / y).
"""

from __future__ import annotations

import copy

import numpy as np

from .kinematics import BodyTargets, WholeBodyIK, pose_matrix
from .stabilizer import multibody_zmp_excess
from .targets import PlanState, com_target, feet_targets, mean_angle

SETTLE_TICKS = 4
"""Ticks at the start of a pre-pass whose excess is replaced by the next one (IK start-up)."""


class DynamicsFilter:
    """The pre-pass and the second-stage generator of one run.

    `make_ik()` builds a fresh `WholeBodyIK` for the pre-pass; `correction_pattern` is a streaming
    generator of the same design as the main one; `gain_xy` weighs the excess per axis.
    """

    def __init__(self, make_ik, correction_pattern, gain_xy, n_ticks: int, com0_m, z_c_m: float, dt_s: float):
        self.make_ik = make_ik
        self.pattern = correction_pattern
        self.gain = np.asarray(gain_xy, dtype=float)
        self.n_ticks = int(n_ticks)
        self.com0 = np.asarray(com0_m, dtype=float)
        self.z_c = float(z_c_m)
        self.dt = float(dt_s)
        self.e_ff = np.zeros((self.n_ticks, 2))
        self._q: np.ndarray | None = None
        self._qd: np.ndarray | None = None

    def compute(self, cur: PlanState, main_pattern, k0: int = 0) -> None:
        """(Re)compute the excess from tick k0 on with a copy of `main_pattern` in its state at k0
        (a replan restarts the pre-pass from its own stored IK state, not the loop's)."""
        ik: WholeBodyIK = self.make_ik()
        r = ik.robot
        if k0 > 0 and self._q is not None:
            r.state.q = self._q[k0 - 1].copy()
            r.state.qd = self._qd[k0 - 1].copy()
        pattern = copy.deepcopy(main_pattern)
        L = pattern.window_length
        n = self.n_ticks - k0
        com = np.zeros((n, 3))
        ang = np.zeros((n, 3))
        ref = np.zeros((n, 2))
        qs = np.zeros((n, len(r.state.q)))
        qds = np.zeros((n, len(r.state.qd)))
        for j in range(n):
            k = k0 + j
            t = k * self.dt
            kk = min(k, cur.n - 1)
            ph = cur.timeline.sample(kk)
            s = pattern.step(cur.zmp.zmp_xy_m[kk:kk + L])
            (lp, rp), support, _ = feet_targets(cur, ph, t)
            ik.solve(BodyTargets(com_m=com_target(s.com_m, t, self.com0, self.z_c), left_foot=pose_matrix(*lp),
                                 right_foot=pose_matrix(*rp), trunk_yaw_rad=mean_angle(lp[3], rp[3]),
                                 support=support))
            com[j] = r.com_world()
            ang[j] = (np.asarray(r.centroidal_map()) @ np.asarray(r.state.qd))[3:6]
            ref[j] = s.zmp_ref_m
            qs[j] = r.state.q
            qds[j] = r.state.qd
        e = multibody_zmp_excess(com, ang, ref, r.total_mass(), self.dt)
        if len(e) > SETTLE_TICKS:
            e[:SETTLE_TICKS] = e[SETTLE_TICKS]  # the IK's first solves carry its start-up transient
        self.e_ff[k0:] = e * self.gain
        if self._q is None:
            self._q = np.zeros((self.n_ticks, qs.shape[1]))
            self._qd = np.zeros((self.n_ticks, qds.shape[1]))
        self._q[k0:] = qs
        self._qd[k0:] = qds

    def com_correction(self, k: int) -> np.ndarray:
        """One tick of the second stage: the CoM (2,) whose LIPM ZMP is -e_ff from tick k on."""
        L = self.pattern.window_length
        return self.pattern.step(-self.e_ff[k:k + L]).com_m
