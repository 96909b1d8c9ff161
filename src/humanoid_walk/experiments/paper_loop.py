"""One pattern generator on one of the paper's cases: the LIPM closed loop with the method's
feedforward, driven by the case's desired ZMP, offline on a fixed plan and streaming, one sample
at a time, when the plan changes.

The fixed-plan path is the library's offline generator (`pattern.offline.generate`). A plan that
changes at a tick has no library counterpart: `pattern.streaming.run_streaming` ticks through
one fixed plan, and a walking run's replans go through footstep plans and the whole walking
loop; so the switch of windows from one plan to the next is here.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk.config import PatternConfig
from humanoid_walk.errors import UserError
from humanoid_walk.experiments.paper_cases import N_ORDER, PaperCase
from humanoid_walk.pattern.design import DEFAULT_POLES
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import PatternResult, generate
from humanoid_walk.pattern.streaming import StreamingPattern, make_streaming


def _stream_through_plans(case: PaperCase, stream: StreamingPattern, n: int) -> np.ndarray:
    """(4, n, 2) CoM, velocity, acceleration and reference ZMP of `stream` ticked `n` times through
    the case: at tick k the window comes from the plan in force at k (cut at that plan's end, its
    last sample once past it)."""
    L = stream.window_length
    starts = [int(round(t / case.dt_s)) for t, _ in case.plans]
    out = np.empty((4, n, 2))
    active = 0
    for k in range(n):
        while active + 1 < len(starts) and k >= starts[active + 1]:
            active += 1
        z = case.plans[active][1].zmp_xy_m
        window = z[k : k + L] if k < len(z) else z[-1:]
        s = stream.step(window)
        out[0, k], out[1, k], out[2, k], out[3, k] = s.com_m, s.com_vel_mps, s.com_acc_mps2, s.zmp_ref_m
    return out


def simulate_case(case: PaperCase, method: str, params: LipmParams, n_order: int = N_ORDER,
                  poles: Sequence[float] = DEFAULT_POLES, preview_qe: float = PatternConfig.preview_qe,
                  preview_r: float = PatternConfig.preview_r) -> PatternResult:
    """Run one method on a case: offline for a fixed plan, streaming when the plan changes."""
    if abs(params.dt_s - case.dt_s) > 1e-12:
        raise UserError(f"scenario {case.name} is sampled at {case.dt_s} s, not {params.dt_s} s")
    followed = case.followed()
    if len(case.plans) == 1:
        return generate(method, followed.zmp_xy_m, params, n_order, poles, preview_qe, preview_r)
    stream = make_streaming(method, params, n_order, poles, preview_qe, preview_r)
    out = _stream_through_plans(case, stream, len(followed.t_s))
    return PatternResult(com_m=out[0], com_vel_mps=out[1], com_acc_mps2=out[2], zmp_ref_m=out[3],
                         zmp_desired_m=followed.zmp_xy_m.copy(), method=method, dt_s=params.dt_s)
