"""Swing-foot compensation: the swing foot's target raised and tilted by how far the simulated
foot runs from its plan, so that it leaves and meets the ground when and as planned.

Under position servos the swing foot runs a millimetre or two below its planned height and a few
milliradians off its planned roll and pitch (the legs' compliance). The height profile's last
millimetres take a large share of the swing, so uncompensated the foot loads the ground tens of
milliseconds before the planned touch-down (and unloads after the planned lift-off) while the
reference ZMP still expects one foot, and the tilt puts the first contact on a heel or an edge:
either way the measured ZMP jumps away from the reference at every step. Each foot's
compensation c of (height, roll, pitch) integrates the error while the foot swings and fades out
once it is down:

    swinging:  c' = (planned - measured) / tau          on the ground:  c' = -c / tau_fade

(tau per component: `height_tau_s`, `tilt_tau_s`), and the foot's target is the plan plus c
(bounded). At touch-down the foot meets the ground where its compensated target does; the fade
then presses it to its planned pose over tau_fade, about a double support, as it takes its share
of the weight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SwingCompensationGains:
    """The compensation's time constants and bounds."""

    height_tau_s: float
    """Integral time constant on the height error while swinging, seconds (0: height off)."""
    tilt_tau_s: float
    """The same on the roll and pitch errors, seconds (0: tilt off)."""
    fade_s: float
    """Time constant of the fade once the foot is down, seconds."""
    height_max_m: float
    """Bound of the height compensation, metres."""
    tilt_max_rad: float
    """Bound of each tilt compensation, radians."""


class SwingFootCompensation:
    """Per-foot (height m, roll rad, pitch rad) compensation of the feet targets (see the module
    docstring)."""

    def __init__(self, gains: SwingCompensationGains, dt_s: float) -> None:
        self.gains = gains
        self.dt = float(dt_s)
        self.c = np.zeros((2, 3))
        """[[left dz, droll, dpitch], [right ...]]."""
        self._planned: list[tuple[float, float, float] | None] = [None, None]  # each foot's plan at the previous solve
        g = gains
        h = 0.0 if g.height_tau_s <= 0 else 1.0 / g.height_tau_s
        t = 0.0 if g.tilt_tau_s <= 0 else 1.0 / g.tilt_tau_s
        self._rate = (h, t, t)
        self._bound = (g.height_max_m, g.tilt_max_rad, g.tilt_max_rad)
        self._fade = math.exp(-self.dt / g.fade_s)

    @property
    def active(self) -> bool:
        return any(self._rate)

    def update(self, j: int, swinging: bool, planned: tuple[float, float, float],
               measured: tuple[float, float, float]) -> tuple[float, float, float]:
        """Advance foot j (0 left, 1 right) one period; returns what to add to its target's
        (z, roll, pitch). `measured` is the foot's simulated (z, roll, pitch) at the tick the
        previous solve targeted, compared with that solve's plan; `planned` is this solve's."""
        c = self.c[j].tolist()
        before = self._planned[j]
        if swinging and before is not None:  # a previous plan to compare with
            c = [ci + self.dt * r * (p - m) for ci, r, p, m in zip(c, self._rate, before, measured)]
        elif not swinging:
            c = [ci * self._fade for ci in c]
        c = [min(b, max(-b, ci)) for ci, b in zip(c, self._bound)]
        self.c[j] = c
        self._planned[j] = (float(planned[0]), float(planned[1]), float(planned[2]))
        return c[0], c[1], c[2]
