"""The walking loop's one reference: the pattern generator's CoM and reference ZMP per tick, with
the dynamics filter's CoM correction when the stabilizer's feedforward is on.

The paper's Fig. 2 gives, per tick, the reference ZMP p_ref(k) and the CoM c(k) of the closed
loop LIPM (eq. 4-5, 13); Kajita et al. 2003's two-stage dynamics filter adds a second
generator's CoM to it (`dynamics_filter`). `ReferenceStream` hides which one a run has: without
the filter the generator is ticked here as the plan feed fills ticks; with it the filter computed
the samples ahead (and recomputes them at a replan). Either way `sample(k)` is the reference of
tick k, and the arrays keep every tick's samples for the run's columns.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk.control.dynamics_filter import DynamicsFilter
from humanoid_walk.pattern.protocol import PatternGenerator
from humanoid_walk.plan.plan_state import PlanState


@dataclass(frozen=True)
class ReferenceSample:
    """The reference of one tick, world frame."""

    zmp_xy_m: np.ndarray
    """(2,) reference ZMP, metres."""
    com_m: np.ndarray
    """(3,) reference CoM: x, y (with the dynamics filter's correction) and the LIPM's height z_c."""
    com_vel_mps: np.ndarray
    """(3,) its velocity (backward difference; zero at tick 0 and along z), m/s."""


class ReferenceStream:
    """The pattern (and optional dynamics filter) of one walk, sampled per control tick."""

    def __init__(self, pattern: PatternGenerator, dyn: DynamicsFilter | None, n_ticks: int, dt_s: float,
                 com_height_m: float) -> None:
        self.pattern = pattern
        self.dyn = dyn
        self.dt_s = float(dt_s)
        self.com_height_m = float(com_height_m)
        n = int(n_ticks)
        self._com_xy = np.full((n, 2), np.nan)  # the generator's samples without a filter
        self._zmp_xy = np.full((n, 2), np.nan)
        self._unadapted_com_xy: np.ndarray | None = None

    @property
    def com_ref_xy_m(self) -> np.ndarray:
        """(n, 2) the pattern's CoM per tick (without the correction), metres."""
        return self._com_xy if self.dyn is None else self.dyn.com_ref

    @property
    def zmp_ref_xy_m(self) -> np.ndarray:
        """(n, 2) the pattern's reference ZMP per tick, metres."""
        return self._zmp_xy if self.dyn is None else self.dyn.zmp_ref

    @property
    def correction_xy_m(self) -> np.ndarray:
        """(n, 2) the dynamics filter's CoM correction per tick (zeros without it), metres."""
        return self.dyn.correction if self.dyn is not None else np.zeros_like(self._com_xy)

    def com_xy(self, k: int) -> np.ndarray:
        """(2,) the reference CoM of tick k, the correction included, metres (a new array)."""
        if self.dyn is not None:
            return self.dyn.com_ref[k] + self.dyn.correction[k]
        return self._com_xy[k].copy()

    def sample(self, k: int) -> ReferenceSample:
        """The reference of tick k (filled: `fill` or the dynamics filter has reached it)."""
        xy = self.com_xy(k)
        vel = np.zeros(3)
        if k >= 1:
            vel[:2] = (xy - self.com_xy(k - 1)) / self.dt_s
        return ReferenceSample(zmp_xy_m=self.zmp_ref_xy_m[k].copy(), com_m=np.array([xy[0], xy[1], self.com_height_m]),
                               com_vel_mps=vel)

    def fill(self, cur: PlanState, k0: int, k1: int) -> None:
        """Samples of ticks k0 .. k1 - 1 on the plan `cur` (the filter has them already)."""
        if self.dyn is not None:
            return
        L = self.pattern.window_length
        zmp = cur.zmp.zmp_xy_m
        for k in range(k0, k1):
            kk = min(k, cur.n - 1)
            s = self.pattern.step(zmp[kk:kk + L])
            self._com_xy[k] = s.com_m
            self._zmp_xy[k] = s.zmp_ref_m

    def replan(self, cur: PlanState, t_s: float) -> None:
        """The generator continues on the new plan from t_s (may refuse: UserError, nothing changed)."""
        self.pattern.replan(cur.plan, cur.timeline, t_s)

    def recompute(self, cur: PlanState, k: int) -> None:
        """After `replan`: the dynamics filter's samples from tick k on for the new plan."""
        if self.dyn is not None:
            self.dyn.compute(cur, k)

    def keep_unadapted(self) -> None:
        """Keep the CoM reference as it is now (before the first footstep adaptation), when the
        dynamics filter has it for every tick ahead."""
        if self._unadapted_com_xy is None and self.dyn is not None:
            self._unadapted_com_xy = self.dyn.com_ref + self.dyn.correction

    def com_state(self, k: int, unadapted: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """The reference CoM (x, y) at tick k and its velocity (backward difference), metres and
        m/s; `unadapted`: those of the plan before the first footstep adaptation, when kept."""
        if unadapted and self._unadapted_com_xy is not None:
            now, before = self._unadapted_com_xy[k].copy(), self._unadapted_com_xy[max(k - 1, 0)]
        else:
            now, before = self.com_xy(k), self.com_xy(max(k - 1, 0))
        return now, (now - before) / self.dt_s if k >= 1 else np.zeros(2)
