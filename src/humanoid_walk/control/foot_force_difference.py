"""Foot force difference control: in double support, the difference of the two feet's vertical
forces made to follow the commanded weight split, by moving the feet targets up and down.

Kajita et al. 2010 ("Biped walking stabilization based on linear inverted pendulum tracking",
eq. 22-23; lipm_walking_controller's `vdcHeight` / foot force difference): with
dz = z_left - z_right the height difference of the feet targets,

    dz' = k_f ((f_L - f_R)_measured - (f_L - f_R)_desired) - dz / T

a foot that carries more than its share is raised (its leg shortened against the ground, which
unloads it) and the other lowered; the leak 1 / T brings dz back to zero when the forces agree
and in single support, where the loop is open (the swing foot carries nothing by plan). A stiff
position-controlled leg turns a millimetre of dz into a large force change: k_f sets the loop's
bandwidth, about k_f times the legs' vertical stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ForceDifferenceGains:
    """The controller's gains and bound."""

    gain_m_per_Ns: float
    """k_f: rate of dz per newton of force-difference error, m / (N s); 0: off."""
    leak_s: float
    """T: time constant of dz's return to zero, seconds."""
    max_m: float
    """Bound of |dz|, metres."""


class FootForceDifference:
    """dz = z_left - z_right of the feet targets (see the module docstring)."""

    def __init__(self, gains: ForceDifferenceGains, dt_s: float) -> None:
        self.gains = gains
        self.dt = float(dt_s)
        self.dz_m = 0.0

    @property
    def active(self) -> bool:
        return self.gains.gain_m_per_Ns > 0

    def update(self, double_support: bool, left_share: float, force_z_N: np.ndarray) -> float:
        """Advance one period: `left_share` the commanded share of the vertical force on the left
        foot, `force_z_N` (2,) the measured vertical forces [left, right]. Returns dz, metres."""
        g = self.gains
        rate = -self.dz_m / g.leak_s
        total = float(force_z_N[0] + force_z_N[1])
        if double_support and total > 0:
            measured = float(force_z_N[0] - force_z_N[1])
            desired = (2.0 * left_share - 1.0) * total
            rate += g.gain_m_per_Ns * (measured - desired)
        self.dz_m = float(np.clip(self.dz_m + rate * self.dt, -g.max_m, g.max_m))
        return self.dz_m

    def offsets_m(self) -> tuple[float, float]:
        """Vertical offsets of the [left, right] feet targets: +dz / 2 and -dz / 2."""
        return 0.5 * self.dz_m, -0.5 * self.dz_m
