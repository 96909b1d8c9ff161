"""Servo targets between two whole-body solves.

The whole-body stage solves every `whole_body_dt_s` for the targets of the period's last tick;
in between, the joint position and torque targets ramp linearly from the previous solution to
the new one, and the velocity feedforward ramps from the previous period's mean joint velocity
to this period's. A velocity held constant per period would step the servo torque by kv * dv at
every solve and put a ripple at the solve rate into the measured ZMP.
"""

from __future__ import annotations

import numpy as np


class ServoRamp:
    """Per-tick (position, velocity, torque) servo targets of one period, in MuJoCo's joint order."""

    def __init__(self, q_start: np.ndarray, velocity_scale: float, dt_s: float):
        self.q_prev = np.asarray(q_start, dtype=float)
        """Position targets (rad) of the previous period's last tick."""
        self.velocity_scale = float(velocity_scale)
        """Scale of the velocity feedforward (`stabilizer.velocity_ff_scale`, 1 without it)."""
        self.dt_s = float(dt_s)
        self.v_from: np.ndarray | None = None
        """Velocity target (rad/s) at the end of the previous period (None before the first)."""
        self.tau_prev: np.ndarray | None = None
        """Torque targets (N m) of the previous period's last tick (None before the first)."""

    def ramp(self, q_new: np.ndarray, tau_new: np.ndarray, ticks: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ticks, n) positions (rad), velocities (rad/s) and torques (N m) for the period's ticks,
        ending at q_new and tau_new."""
        if self.tau_prev is None:
            self.tau_prev = tau_new
        v_bar = (q_new - self.q_prev) / (ticks * self.dt_s)
        if self.v_from is None:
            self.v_from = v_bar
        sv = np.arange(1, ticks + 1)[:, None] / ticks
        q = self.q_prev + sv * (q_new - self.q_prev)
        qd = self.velocity_scale * (self.v_from + sv * (v_bar - self.v_from))
        tau = self.tau_prev + sv * (tau_new - self.tau_prev)
        self.v_from = v_bar
        self.q_prev, self.tau_prev = q_new, tau_new
        return q, qd, tau
