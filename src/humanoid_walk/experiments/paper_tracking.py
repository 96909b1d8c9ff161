"""How well a pattern tracks one of the paper's cases: the largest frontal error of the reference
ZMP against the desired ZMP in single support (the paper's measure, against its bound), and what
eq. (14) predicts for the advanced PZCSA on a fixed plan.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk.experiments.paper_cases import N_ORDER, PaperCase
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import PatternResult


@dataclass(frozen=True)
class Tracking:
    """One method's errors on one case, metres."""

    scenario: str
    method: str
    max_ss_error_m: float
    """Largest |y - y_d| (frontal, y axis) over single-support samples."""
    max_ss_error_interior_m: float
    """The same without the first and last sample of each single-support phase."""
    t_max_s: float
    max_error_m: float
    """Largest |y - y_d| over all samples (frontal)."""
    bound_m: float
    max_ss_error_x_m: float = float("nan")
    """Largest single-support |x - x_d| (sagittal, where the desired ZMP grows with the walk)."""

    @property
    def within(self) -> bool:
        return self.max_ss_error_m < self.bound_m


def tracking(case: PaperCase, result: PatternResult) -> Tracking:
    """The errors of `result` against the desired ZMP in force at each sample of `case`."""
    followed = case.followed()
    err = np.abs(result.zmp_ref_m[:, 1] - followed.zmp_xy_m[:, 1])
    ss = followed.single_support
    interior = ss & np.roll(ss, 1) & np.roll(ss, -1)
    interior[0] = interior[-1] = False
    k = int(np.argmax(np.where(ss, err, -1.0)))
    err_x = np.abs(result.zmp_ref_m[:, 0] - followed.zmp_xy_m[:, 0])
    return Tracking(case.name, result.method, float(err[ss].max()),
                    float(err[interior].max()) if interior.any() else float("nan"),
                    k * case.dt_s, float(err.max()), case.bound_m, float(err_x[ss].max()))


def eq14_prediction(case: PaperCase, params: LipmParams, n_order: int = N_ORDER) -> float:
    """Largest single-support error eq. (14) predicts for a fixed plan (frontal axis)."""
    yd = case.followed()
    y = yd.zmp_xy_m[:, 1]
    ahead = np.concatenate([y, np.full(n_order, y[-1])])[n_order : n_order + len(y)]
    err = np.abs(ahead - y) / (params.z_u ** n_order - 1.0)
    return float(err[yd.single_support].max())
