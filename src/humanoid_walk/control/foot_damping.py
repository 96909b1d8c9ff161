"""Foot damping: each loaded foot's measured CoP made to track its desired CoP by tilting the
foot's target, an admittance on the ankle (Kajita et al. 2010, eq. 20-21; Caron et al. 2019's
foot damping in lipm_walking_controller).

A position-controlled ankle whose foot lies flat on the ground turns a tilt theta of the foot's
target into an ankle torque of about k_a theta (k_a the ankle servo's stiffness, N m / rad), and
the foot's CoP moves by that torque over its normal force f_z. So the tilt rate

    theta_pitch' = -r e_x f_z / k_a - theta_pitch / T,    theta_roll' = r e_y f_z / k_a - theta_roll / T

(e the CoP error, measured minus desired, in the sole frame; pitch about the sole's y axis, toe
down positive; roll about its x axis, the +y edge up positive) closes the CoP loop at about the
rate r (1/s) whatever the robot's size, and the leak 1 / T returns the target to the plan's
orientation (faster once the foot is unloaded, in swing). Each tilt is bounded by `max_rad`; the tilts
are added to the target's roll and pitch (small angles).

Desired CoPs: one loaded foot takes the commanded ZMP; two loaded feet take their sole centres,
shifted by how far the commanded ZMP lies off the segment between them (on the segment, the force
split puts the ZMP where it is commanded).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FootDampingGains:
    """The admittance's rate, leak and bound."""

    rate_per_s: float
    """r: the CoP loop's rate, 1/s (0: off)."""
    leak_s: float
    """T: time constant of a loaded foot's tilts' return to zero, seconds."""
    unloaded_leak_s: float
    """The same for an unloaded foot (in swing), seconds: level again well before it lands."""
    max_rad: float
    """Bound of each tilt, radians."""
    ankle_stiffness_Nm_per_rad: float
    """k_a: the ankle servo's stiffness, N m / rad."""
    filter_s: float = 0.0
    """Time constant of the low-pass on the CoP error, seconds (0: none)."""
    loaded_share: float = 0.1
    """A foot is loaded when it carries at least this share of the total normal force."""


def desired_cops(zmp_cmd_xy: np.ndarray, centres_xy: np.ndarray, loaded: np.ndarray) -> np.ndarray:
    """(2, 2) desired CoP of [left, right] (NaN for an unloaded foot), world frame: see the module
    docstring. `centres_xy` (2, 2) are the sole centres, `loaded` (2,) bool."""
    out = np.full((2, 2), np.nan)
    p = np.asarray(zmp_cmd_xy, dtype=float)
    if loaded.all():
        a, b = centres_xy[0], centres_xy[1]
        ab = b - a
        u = float(np.clip((p - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0))
        off = p - (a + u * ab)
        out[:] = centres_xy + off
    else:
        out[loaded] = p
    return out


class FootDamping:
    """Per-foot (roll, pitch) tilts of the feet targets (see the module docstring)."""

    def __init__(self, gains: FootDampingGains, dt_s: float) -> None:
        self.gains = gains
        self.dt = float(dt_s)
        self.tilt_rad = np.zeros((2, 2))
        self.error_m = np.zeros((2, 2))
        """The low-passed CoP errors in the sole frames, metres."""
        """[[left roll, left pitch], [right roll, right pitch]], radians."""

    @property
    def active(self) -> bool:
        return self.gains.rate_per_s > 0

    def loaded(self, force_z_N: np.ndarray) -> np.ndarray:
        """(2,) bool: which feet carry at least `loaded_share` of the total normal force."""
        total = float(force_z_N[0] + force_z_N[1])
        return (force_z_N >= self.gains.loaded_share * total) & (total > 0)

    def update(self, cop_xy_m: np.ndarray, cop_desired_xy_m: np.ndarray, force_z_N: np.ndarray,
               sole_yaw_rad: np.ndarray) -> np.ndarray:
        """Advance one period on the measured CoPs `cop_xy_m` (2, 2) against `cop_desired_xy_m`
        (2, 2; NaN: unloaded), world frame; returns the tilts (2, 2)."""
        g = self.gains
        for j in (0, 1):
            e = cop_xy_m[j] - cop_desired_xy_m[j]
            loaded = bool(np.all(np.isfinite(e)))
            rate = -self.tilt_rad[j] / (g.leak_s if loaded else g.unloaded_leak_s)
            if loaded:
                c, s = np.cos(sole_yaw_rad[j]), np.sin(sole_yaw_rad[j])
                local = np.array([c * e[0] + s * e[1], -s * e[0] + c * e[1]])  # in the sole frame
                a = 1.0 if g.filter_s <= 0 else min(1.0, self.dt / g.filter_s)
                self.error_m[j] += a * (local - self.error_m[j])
                ex, ey = self.error_m[j]
                k = g.rate_per_s * float(force_z_N[j]) / g.ankle_stiffness_Nm_per_rad
                rate = rate + np.array([k * ey, -k * ex])
            self.tilt_rad[j] = np.clip(self.tilt_rad[j] + rate * self.dt, -g.max_rad, g.max_rad)
        return self.tilt_rad
