"""Feedforward of the multibody ZMP error: the two-stage dynamics filter of Kajita et al. (2003).

A kinematic pre-pass runs pattern -> swing -> whole-body IK over the plan without the simulation
and computes the multibody ZMP of that motion from the IK model's centroidal momentum
(`stabilizer.multibody_zmp_excess`); its excess e(k) over the pattern's LIPM ZMP is mostly the
swing leg's angular momentum. The walking loop feeds -g e through a second copy of the pattern
generator (same design, same preview window) and adds its CoM to the reference CoM: the LIPM ZMP
of the sum is p_ref - g e, so the multibody ZMP of the commanded motion is p_ref (Talos forward:
the IK motion's own ZMP error drops from 30 / 6.6 mm to 5.8 / 1.9 mm rms in x / y).

The pre-pass solves the IK at the whole-body period (every `every` ticks, at the ticks whose
targets the loop solves for) and interpolates the excess linearly onto the ticks. Both
generators are ticked here, every tick, on windows known at set-up (the plan, and the excess):
`com_ref`, `zmp_ref` and `correction` hold their samples, and the loop reads them. A replan at
tick k0 restores both generators to their state before k0 (kept per tick) and recomputes from
there, so the samples are those a generator streaming in the loop would give.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.control.references import com_targets, feet_targets
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.frames import mean_angle
from humanoid_walk.geometry import GRAVITY_MPS2
from humanoid_walk.plan.plan_state import PlanState

if TYPE_CHECKING:
    from humanoid_walk.pattern.streaming import StreamingPattern


def multibody_zmp_excess(com_m: np.ndarray, ang_mom: np.ndarray, zmp_lipm_m: np.ndarray,
                         mass_kg: float, dt_s: float, g: float = GRAVITY_MPS2,
                         ang_mom_half_step_late: bool = False, plane_z_m: float | np.ndarray = 0.0) -> np.ndarray:
    """(n, 2) multibody ZMP minus the LIPM ZMP, from sampled CoM (n, 3, metres) and centroidal
    angular momentum (n, 3, kg m^2/s), by central differences (end samples copy their neighbours),
    on the ZMP plane z = h (`plane_z_m`, one height or one per sample; 0 on a flat floor):

        p_x = c_x - ((c_z - h) m c''_x + L'_y) / (m (g + c''_z)),
        p_y = c_y - ((c_z - h) m c''_y - L'_x) / (m (g + c''_z)).

    `ang_mom_half_step_late`: L[k] belongs to t_k - dt/2 (momentum of the backward-difference
    velocity of an IK step, as the pre-pass computes it), so L'(t_k) = (L[k+1] - L[k]) / dt.
    """
    acc = np.zeros_like(com_m)
    dL = np.zeros_like(ang_mom)
    acc[1:-1] = (com_m[2:] - 2 * com_m[1:-1] + com_m[:-2]) / dt_s ** 2
    if ang_mom_half_step_late:
        dL[1:-1] = (ang_mom[2:] - ang_mom[1:-1]) / dt_s
    else:
        dL[1:-1] = (ang_mom[2:] - ang_mom[:-2]) / (2 * dt_s)
    fz = mass_kg * (acc[:, 2] + g)
    height = com_m[:, 2] - plane_z_m
    px = com_m[:, 0] - (height * mass_kg * acc[:, 0] + dL[:, 1]) / fz
    py = com_m[:, 1] - (height * mass_kg * acc[:, 1] - dL[:, 0]) / fz
    e = np.c_[px, py] - zmp_lipm_m
    if len(e) > 2:
        e[0] = e[1]
        e[-1] = e[-2]
    return e


SETTLE_TICKS = 4
"""Ticks at the start of a pre-pass whose excess is replaced by the next one (IK start-up)."""


def solve_ticks(k0: int, n_ticks: int, every: int) -> np.ndarray:
    """Ticks >= k0 at which the whole-body stage solves: k = m * every + every - 1 (the last
    tick of each period), plus the run's last tick."""
    first = k0 + (-(k0 + 1)) % every
    ks = np.arange(first, n_ticks, every)
    if n_ticks - 1 >= k0 and (len(ks) == 0 or ks[-1] != n_ticks - 1):
        ks = np.append(ks, n_ticks - 1)
    return ks


class DynamicsFilter:
    """The pre-pass, the main pattern's samples and the second-stage generator of one run.

    `make_ik(dt_s)` builds a fresh `WholeBodyIK` for the pre-pass; `main_pattern` and
    `correction_pattern` are fresh streaming generators of the same design; `gain_xy` weighs the
    excess per axis; `every` is the whole-body period in ticks.
    """

    def __init__(self, make_ik: Callable[[float], WholeBodyIK], main_pattern: StreamingPattern,
                 correction_pattern: StreamingPattern, gain_xy: Sequence[float], n_ticks: int, com0_m: np.ndarray,
                 z_c_m: float, dt_s: float, every: int = 1) -> None:
        self.make_ik = make_ik
        self.main = main_pattern
        self.pattern = correction_pattern
        self.gain = np.asarray(gain_xy, dtype=float)
        self.n_ticks = int(n_ticks)
        self.com0 = np.asarray(com0_m, dtype=float)
        self.z_c = float(z_c_m)
        self.dt = float(dt_s)
        self.every = int(every)
        n = self.n_ticks
        self.com_ref = np.zeros((n, 2))
        """(n, 2) the main pattern's CoM per tick, metres."""
        self.zmp_ref = np.zeros((n, 2))
        """(n, 2) the main pattern's reference ZMP per tick, metres."""
        self.e_ff = np.zeros((n, 2))
        """(n, 2) gain-weighted multibody ZMP excess of the commanded motion, metres."""
        self.correction = np.zeros((n, 2))
        """(n, 2) the second stage's CoM, metres: add it to com_ref."""
        nz = main_pattern.design.phi.shape[0]
        self._z_main = np.full((n, nz, 2), np.nan)  # generator states before each tick (NaN: none yet)
        self._z_corr = np.full((n, nz, 2), np.nan)
        self._solves: dict[int, tuple[np.ndarray, ...]] = {}  # pre-pass IK (q, qd, CoM, angular momentum) by solve tick

    def compute(self, cur: PlanState, k0: int = 0) -> None:
        """(Re)compute everything from tick k0 on for the plan `cur`."""
        n = self.n_ticks
        if k0 >= n:
            return
        last = cur.n - 1
        plane, base = _heights(cur, n)
        self._restore(self.main, self._z_main, k0)
        self.com_ref[k0:], self.zmp_ref[k0:], self._z_main[k0:] = self.main.run_profile(cur.zmp.zmp_xy_m, k0, n, k0)

        # kinematic pre-pass at the whole-body period
        ks = solve_ticks(k0, n, self.every)
        ik: WholeBodyIK = self.make_ik(self.every * self.dt)
        r = ik.robot
        before = sorted(k for k in self._solves if k < k0)
        if before:
            ik.set_state(*self._solves[before[-1]][:2])
        prev = before[-2:]  # solves before k0 that the excess's differences reach over
        com = np.zeros((len(ks), 3))
        ang = np.zeros((len(ks), 3))
        for j, k in enumerate(ks.tolist()):
            t = k * self.dt
            ph = cur.timeline.sample(min(k, last))
            (lp, rp), support, _ = feet_targets(cur, ph, t)
            ik.solve(BodyTargets(com_m=com_targets(self.com_ref[k], t, self.com0, self.z_c, float(base[k])),
                                 left_foot=lp.transform(), right_foot=rp.transform(),
                                 trunk_yaw_rad=mean_angle(lp.yaw_rad, rp.yaw_rad), support=support, time_s=t),
                     predict=True)
            com[j] = r.com_world()
            ang[j] = (np.asarray(r.centroidal_map()) @ np.asarray(r.state.qd))[3:6]
            self._solves[k] = (np.array(r.state.q), np.array(r.state.qd), com[j].copy(), ang[j].copy())
        solved = set(ks.tolist())
        for k in [k for k in self._solves if k >= k0 and k not in solved]:
            del self._solves[k]
        if len(ks):
            # The excess at the solve ticks (spacing `every` ticks but perhaps the last). The
            # commanded CoM alone has a LIPM ZMP of zmp_ref by construction, but its sampled
            # acceleration is not that of every tick: take that part out at the solve ticks and
            # put it back per tick, so only the smooth rest (the IK CoM's deviation from the
            # command, the angular momentum) is interpolated.
            # A restart (replan) takes the two solves before k0 along, so that k0 is not an end
            # sample of the differences (which would copy its neighbour's), then drops them.
            mass = r.total_mass()
            ks_all = np.r_[np.array(prev, dtype=int), ks]
            com_all = np.vstack([np.array([self._solves[k][2] for k in prev]).reshape(-1, 3), com])
            ang_all = np.vstack([np.array([self._solves[k][3] for k in prev]).reshape(-1, 3), ang])
            e = _excess(com_all, ang_all, self.zmp_ref[ks_all], mass, ks_all * self.dt, plane[ks_all])
            if self.every > 1:
                cmd = com_targets(self.com_ref[ks_all], ks_all * self.dt, self.com0, self.z_c, base[ks_all])
                e -= _excess(cmd, np.zeros_like(cmd), self.zmp_ref[ks_all], mass, ks_all * self.dt, plane[ks_all])
            settle = math.ceil(SETTLE_TICKS / self.every)
            if not prev and len(e) > settle:
                e[:settle] = e[settle]  # a fresh IK's first solves carry its start-up transient
            use = slice(max(0, len(prev) - 1), None)  # the last solve before k0 bounds the interpolation
            t = np.arange(k0, n, dtype=float)
            e_all = np.c_[np.interp(t, ks_all[use], e[use, 0]), np.interp(t, ks_all[use], e[use, 1])]
            if self.every > 1:
                f0 = max(0, k0 - 2)
                cmd = com_targets(self.com_ref[f0:], np.arange(f0, n) * self.dt, self.com0, self.z_c, base[f0:])
                e_all += multibody_zmp_excess(cmd, np.zeros_like(cmd), self.zmp_ref[f0:], mass, self.dt,
                                              plane_z_m=plane[f0:])[k0 - f0:]
            self.e_ff[k0:] = self.gain * e_all

        # second stage on the excess
        self._restore(self.pattern, self._z_corr, k0)
        self.correction[k0:], _, self._z_corr[k0:] = self.pattern.run_profile(-self.e_ff, k0, n, k0)

    @staticmethod
    def _restore(pattern: StreamingPattern, states: np.ndarray, k0: int) -> None:
        z = states[k0]
        pattern.restore(None if np.isnan(z).any() else z, k0)


def _heights(cur: PlanState, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n,) the plan's ZMP plane and CoM base per tick, held at the plan's end."""
    idx = np.minimum(np.arange(n), cur.n - 1)
    return cur.heights.zmp_plane_z_m[idx], cur.heights.com_base_z_m[idx]


def _excess(com: np.ndarray, ang: np.ndarray, zmp_ref: np.ndarray, mass: float, t_s: np.ndarray,
            plane_z_m: np.ndarray) -> np.ndarray:
    """`multibody_zmp_excess` on samples at times t_s: uniform spacing but for a shorter last
    interval, which is handled by interpolating the last sample onto the uniform grid."""
    late = {"ang_mom_half_step_late": True}
    if len(t_s) < 3:
        return multibody_zmp_excess(com, ang, zmp_ref, mass, float(t_s[1] - t_s[0]) if len(t_s) > 1 else 1.0,
                                    plane_z_m=plane_z_m, **late)
    h = float(t_s[1] - t_s[0])
    if abs((t_s[-1] - t_s[-2]) - h) < 1e-9:
        return multibody_zmp_excess(com, ang, zmp_ref, mass, h, plane_z_m=plane_z_m, **late)
    e = multibody_zmp_excess(com[:-1], ang[:-1], zmp_ref[:-1], mass, h, plane_z_m=plane_z_m[:-1], **late)
    return np.vstack([e, e[-1:]])
