"""Closing the loop on the measured ZMP of a stiff position-controlled humanoid.

The pattern generator plans the CoM of a LIPM; the multibody robot under position servos follows
that CoM closely, but its measured ZMP departs from the planned one (the swing leg's angular
momentum, servo tracking, feet creeping). Three parts, all on only with the stabilizer:

1. Feedforward (`dynamics_filter`): the predictable multibody part of the ZMP error, computed by
   a kinematic pre-pass, is removed through a second copy of the pattern generator (Kajita et al.
   2003's two-stage dynamics filter). `multibody_zmp_excess` is its formula.
2. `FootAnchor`: the IK's feet follow the simulated soles, so a creeping support foot does not
   accumulate into the placement error.
3. `Stabilizer`: the residual measured-ZMP error fed back through a CoM offset that is itself a
   LIPM (moving the ZMP of a stiff robot means accelerating its CoM the other way).
"""

from __future__ import annotations

import math

import numpy as np

from humanoid_walk.config import StabilizerConfig


class Stabilizer:
    """CoM-reference offset delta (2,) from the measured ZMP (both horizontal axes, metres).

    d_hat: first-order low-pass (filter_s) of p_meas - (p_ref + p_off), with p_off the ZMP offset
    commanded last tick (a disturbance observer). The offset is a LIPM,
    delta'' = omega^2 (delta - p_off), driven by p_off = -k_z d_hat + k_xi xi_off, where
    xi_off = delta + delta' / omega is the offset's own DCM, so it stays bounded
    (xi_off' = omega ((1 - k_xi) xi_off + k_z d_hat)). From -k_z d_hat to p_off the transfer is
    (s - omega) / (s + omega (k_xi - 1)): unit gain above omega, -1 / (k_xi - 1) at DC, the LIPM's
    non-minimum-phase zero: slow ZMP errors cannot be cancelled causally, which is why the
    predictable part goes through the feedforward. The measured DCM is not fed back: the servoed
    robot does not diverge like a LIPM, and doing so made G1 fall for every gain tried.
    """

    def __init__(self, cfg: StabilizerConfig, omega_rad_s: float, dt_s: float):
        self.cfg = cfg
        self.omega = float(omega_rad_s)
        self.dt = float(dt_s)
        self.reset()

    def reset(self) -> None:
        self.delta_m = np.zeros(2)
        self.delta_vel = np.zeros(2)
        self.d_hat = np.zeros(2)
        self.p_off = np.zeros(2)

    def update(self, zmp_ref_m, zmp_meas_m) -> np.ndarray:
        """Advance one tick; returns delta (2,) to add to the reference CoM.

        zmp_meas_m NaN (no ground contact) holds d_hat.
        """
        if not self.cfg.enabled:
            return self.delta_m
        c, w, dt = self.cfg, self.omega, self.dt
        # plain floats per axis: the same arithmetic as on 2-vectors, without numpy's per-call cost
        mx, my = float(zmp_meas_m[0]), float(zmp_meas_m[1])
        rx, ry = float(zmp_ref_m[0]), float(zmp_ref_m[1])
        (dhx, dhy), (px, py) = self.d_hat, self.p_off
        if math.isfinite(mx) and math.isfinite(my):
            k = dt / c.filter_s
            dhx += k * ((mx - (rx + px)) - dhx)
            dhy += k * ((my - (ry + py)) - dhy)
        (ex, ey), (vx, vy) = self.delta_m, self.delta_vel
        ox = -c.zmp_gain * dhx + c.dcm_gain * (ex + vx / w)
        oy = -c.zmp_gain * dhy + c.dcm_gain * (ey + vy / w)
        w2 = w * w
        ax, ay = w2 * (ex - ox), w2 * (ey - oy)
        vx, vy = vx + ax * dt, vy + ay * dt
        ex, ey = ex + vx * dt, ey + vy * dt
        n = float(np.hypot(ex, ey))
        if n > c.max_offset_m:
            ex, ey = ex * (c.max_offset_m / n), ey * (c.max_offset_m / n)
        self.d_hat = np.array([dhx, dhy])
        self.delta_vel = np.array([vx, vy])
        self.delta_m = np.array([ex, ey])
        self.p_off = np.array([ex - ax / w2, ey - ay / w2])
        return self.delta_m


def multibody_zmp_excess(com_m: np.ndarray, ang_mom: np.ndarray, zmp_lipm_m: np.ndarray,
                         mass_kg: float, dt_s: float, g: float = 9.81,
                         ang_mom_half_step_late: bool = False) -> np.ndarray:
    """(n, 2) multibody ZMP minus the LIPM ZMP, from sampled CoM (n, 3, metres) and centroidal
    angular momentum (n, 3, kg m^2/s), by central differences (end samples copy their neighbours):

        p_x = c_x - (c_z m c''_x + L'_y) / (m (g + c''_z)),
        p_y = c_y - (c_z m c''_y - L'_x) / (m (g + c''_z)).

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
    px = com_m[:, 0] - (com_m[:, 2] * mass_kg * acc[:, 0] + dL[:, 1]) / fz
    py = com_m[:, 1] - (com_m[:, 2] * mass_kg * acc[:, 1] - dL[:, 0]) / fz
    e = np.c_[px, py] - zmp_lipm_m
    if len(e) > 2:
        e[0] = e[1]
        e[-1] = e[-2]
    return e


class FootAnchor:
    """IK foot targets anchored at the simulated soles.

    The support foot's target is the planned pose plus the measured-minus-planned (x, y, yaw),
    low-passed with time constant `tau_s`; the swing foot goes from where it really lifted off to
    the planned landing (the lift-off error fades with the minimum-jerk scaling s(u)), so it lands
    exactly on the plan. tau_s <= 0 disables the anchor (targets as planned).
    """

    def __init__(self, tau_s: float, dt_s: float):
        self.tau = float(tau_s)
        self.dt = float(dt_s)
        self.err = [np.zeros(3), np.zeros(3)]    # (x, y, yaw) measured - planned, per side
        self.lift = [np.zeros(3), np.zeros(3)]   # err at lift-off
        self.swinging = [False, False]

    def apply(self, j: int, planned_pose, swing_u: float | None, sole_xy_m, sole_yaw_rad: float):
        """Corrected (x, y, z, yaw) target of foot j (0 left, 1 right). swing_u: the swing's
        normalised time in [0, 1], None when the foot is on the ground."""
        if self.tau <= 0:
            return tuple(planned_pose)
        px, py, pz, pyaw = (float(v) for v in planned_pose)
        if swing_u is not None:
            if not self.swinging[j]:
                self.swinging[j] = True
                self.lift[j] = self.err[j].copy()
            u = min(1.0, max(0.0, swing_u))
            fade = 1.0 - u ** 3 * (10 + u * (-15 + 6 * u))
            cx, cy, cyaw = (float(v) * fade for v in self.lift[j])
        else:
            if self.swinging[j]:
                self.swinging[j] = False
                self.err[j][:] = 0.0   # the swing ended on the planned pose
            a = self.dt / self.tau
            ex, ey, eyaw = self.err[j].tolist()
            ex += a * ((float(sole_xy_m[0]) - px) - ex)
            ey += a * ((float(sole_xy_m[1]) - py) - ey)
            eyaw += a * (((float(sole_yaw_rad) - pyaw + math.pi) % (2 * math.pi) - math.pi) - eyaw)
            self.err[j][:] = (ex, ey, eyaw)
            cx, cy, cyaw = ex, ey, eyaw
        return (px + cx, py + cy, pz, pyaw + cyaw)
