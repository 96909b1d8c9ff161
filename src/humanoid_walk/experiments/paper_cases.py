"""The paper's Sec. IV set-up: its parameters and the desired-ZMP profiles of its three
simulations (Fig. 8, 9, 10), each a `PaperCase`.

Parameters as in the paper: z_c = 0.814 m, T = 5 ms, N_order = 320, g = 9.81 m/s^2. The paper's
text leaves open the free poles, the step positions and part of the timing; the choices are in
the case descriptions below and in results/paper/tracking.md. All cases are frontal-plane (y)
experiments as in the paper; x advances 0.1 m per step so that the plans are walks.

A `PaperCase` is a desired-ZMP profile with the times from which the generator knows each plan,
not a footstep scenario of `plan.scenarios` (`Scenario`, which the walking runs load from files):
the name says which one is meant.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.plan.desired_zmp import DesiredZmp, desired_zmp
from humanoid_walk.validators import did_you_mean

if TYPE_CHECKING:
    import numpy.typing as npt

COM_HEIGHT_M = 0.814
"""The paper's CoM height z_c."""

DT_S = 0.005
"""The paper's sampling period T."""

N_ORDER = 320
"""The paper's N_order (its Fig. 6, 8-10; also the run configuration's default, PatternConfig.n_order)."""
"""The paper's N_order: forthcoming desired-ZMP samples the generators see."""

CASES = ("paper-fig8", "paper-fig9", "paper-fig10")
"""The three simulations, in the paper's order."""

METHOD_LABELS = {"pzcsa": "advanced PZCSA", "pzcsa-basic": "PZCSA", "preview": "preview control",
                 "zpetc": "ZPETC"}
"""The paper's names of the pattern generators (`pattern.design.METHODS`)."""

STEP_X_M = 0.1
"""Forward advance per footstep, so that the frontal-plane plans are walks."""

HALF_WIDTH_M = 0.1
"""Lateral offset of the alternating footsteps from the walking line."""

FIG10_CHANGE_S = 3.4
"""Fig. 10: when the path ahead changes."""

FIG10_SHIFT_M = -0.2
"""Fig. 10: lateral shift of the footsteps from FIG10_FIRST_MOVED on."""

FIG10_FIRST_MOVED = 3
"""Fig. 10: index (0-based) of the first footstep the change moves."""


def paper_params() -> LipmParams:
    """The paper's LIPM: z_c 0.814 m sampled at T = 5 ms."""
    return LipmParams(com_height_m=COM_HEIGHT_M, dt_s=DT_S)


@dataclass(frozen=True)
class PaperCase:
    """A desired-ZMP experiment; `plans[i] = (t_from_s, plan)`: what the generator knows from t_from."""

    name: str
    title: str
    bound_m: float
    """The paper's bound on the single-support tracking error."""
    plans: tuple[tuple[float, DesiredZmp], ...]
    description: str
    change_time_s: float | None = None

    @property
    def dt_s(self) -> float:
        return self.plans[0][1].dt_s

    def followed(self) -> DesiredZmp:
        """The desired ZMP actually in force at each sample (the active plan's value)."""
        n = max(len(p.t_s) for _, p in self.plans)
        zmp = np.empty((n, 2))
        single = np.zeros(n, bool)
        for t_from, p in self.plans:
            k0 = int(round(t_from / self.dt_s))
            idx = np.minimum(np.arange(k0, n), len(p.t_s) - 1)
            zmp[k0:] = p.zmp_xy_m[idx]
            single[k0:] = p.single_support[idx] & (np.arange(k0, n) < len(p.t_s))
        return DesiredZmp(t_s=np.arange(n) * self.dt_s, zmp_xy_m=zmp, single_support=single,
                          dt_s=self.dt_s)


def walking_plan(footsteps_y_m: npt.ArrayLike, transfer_s: npt.ArrayLike, single_s: npt.ArrayLike, dt_s: float,
                 start_hold_s: float = 1.6, end_transfer_s: float = 0.2, end_hold_s: float = 2.0,
                 end_y_m: float | None = None) -> DesiredZmp:
    """Stand at (0, 0), then one support point per footstep (x += 0.1 m, y given), then stop.

    Footstep i is reached by a linear transfer of transfer_s[i] (double support) and held for
    single_s[i] (single support); the stop is a transfer to y = end_y_m (default: the midpoint
    of the last two footsteps), held end_hold_s.
    """
    ys = np.asarray(footsteps_y_m, dtype=float)
    n = len(ys)
    pts = np.zeros((n + 2, 2))
    pts[1 : n + 1, 0] = STEP_X_M * np.arange(1, n + 1)
    pts[1 : n + 1, 1] = ys
    pts[-1] = [pts[n, 0], ys[-2:].mean() if end_y_m is None else end_y_m]
    hold = np.concatenate([[start_hold_s], single_s, [end_hold_s]])
    transfer = np.concatenate([transfer_s, [end_transfer_s]])
    return desired_zmp(pts, hold, transfer, dt_s)


def _alternate(n: int) -> np.ndarray:
    return HALF_WIDTH_M * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)


def case_fig8(dt_s: float = DT_S) -> PaperCase:
    """Fig. 8: the walking phase times change."""
    td = [0.1, 0.5] + [0.1] * 6
    ts = [0.9, 1.8] + [0.2] * 6
    plan = walking_plan(_alternate(len(td)), td, ts, dt_s, end_transfer_s=0.1)
    return PaperCase(
        "paper-fig8", "Fig. 8: walking phase times changing", 1e-3, ((0.0, plan),),
        "Stand at y = 0 until 1.6 s; 8 footsteps at y = +0.1, -0.1, ... m (x += 0.1 m each). "
        "Double support Td = 0.1 s from 1.6 s, 0.5 s from 2.6 s, 0.1 s from 4.9 s; single support "
        "Ts = 0.9 s from 1.7 s, 1.8 s from 3.1 s, 0.2 s from 5.0 s (the paper says 5.1 s, which "
        "cannot follow a 0.1 s double support starting at 4.9 s: the durations are kept, and Ts = "
        "0.2 s starts at 5.0 s). Stop: 0.1 s transfer to y = 0, held 2 s.")


def case_fig9(dt_s: float = DT_S) -> PaperCase:
    """Fig. 9: the desired ZMP positions change."""
    plan = walking_plan([0.1, -0.5, 0.3], [0.2] * 3, [0.8] * 3, dt_s, end_y_m=0.0)
    return PaperCase(
        "paper-fig9", "Fig. 9: desired ZMP positions changing", 3.2e-3, ((0.0, plan),),
        "Stand at y = 0 until 1.6 s; footsteps at y = 0.1, -0.5, 0.3 m (x += 0.1 m each), "
        "Td = 0.2 s, Ts = 0.8 s; stop: 0.2 s transfer to y = 0, held 2 s. The largest change of "
        "desired ZMP within N_order samples is 0.8 m (-0.5 to 0.3), so eq. (14) bounds the "
        "advanced-PZCSA error by 0.8 / (z_u^320 - 1) = 3.1 mm.")


def case_fig10(dt_s: float = DT_S, shift_m: float = FIG10_SHIFT_M,
               change_s: float = FIG10_CHANGE_S) -> PaperCase:
    """Fig. 10: the walking path changes suddenly (a second plan known from `change_s` on)."""
    n = 8
    td, ts = [0.2] * n, [0.8] * n
    ys_old = _alternate(n)
    ys_new = ys_old.copy()
    ys_new[FIG10_FIRST_MOVED:] += shift_m
    old = walking_plan(ys_old, td, ts, dt_s)
    new = walking_plan(ys_new, td, ts, dt_s)
    return PaperCase(
        "paper-fig10", "Fig. 10: sudden change of walking path", 1e-2,
        ((0.0, old), (change_s, new)),
        f"Stand at y = 0 until 1.6 s; 8 footsteps at y = +0.1, -0.1, ... m, Td = 0.2 s, Ts = 0.8 s. "
        f"At {change_s} s (single support on footstep 2, y = -0.1 m; footstep 3 lands at 3.6 s) the "
        f"path ahead moves sideways by {shift_m:+.1f} m from footstep 4 on (its transfer starts at "
        f"4.6 s): a side step around an obstacle. The streaming generator sees only the old plan "
        f"before {change_s} s and only the new one from then on.",
        change_time_s=change_s)


def paper_case(name: str, dt_s: float = DT_S) -> PaperCase:
    """The case called `name` (one of CASES), sampled at `dt_s`."""
    builders = {"paper-fig8": case_fig8, "paper-fig9": case_fig9, "paper-fig10": case_fig10}
    if name not in builders:
        raise UserError(f"unknown scenario {name!r}{did_you_mean(str(name), CASES)} (choose from {', '.join(CASES)})")
    return builders[name](dt_s)
