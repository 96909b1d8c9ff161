"""The paper's three desired-ZMP profiles: the phase times of Fig. 8, the positions of Fig. 9 and
the change of plan of Fig. 10."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.paper_cases import CASES, DT_S, paper_case


@pytest.fixture(scope="module")
def cases():
    return {name: paper_case(name) for name in CASES}


def _phase_starts(plan, single: bool):
    flag = plan.single_support if single else ~plan.single_support
    edges = np.flatnonzero(np.diff(flag.astype(int)) == 1) + 1
    return np.round(plan.t_s[edges], 3)


def test_fig8_phase_times(cases):
    plan = cases["paper-fig8"].followed()
    ss_starts = _phase_starts(plan, True)
    assert list(ss_starts[:3]) == [1.7, 3.1, 5.0]
    ds_starts = _phase_starts(plan, False)
    assert list(ds_starts[:3]) == [2.6, 4.9, 5.2]
    assert plan.t_s[np.flatnonzero(np.diff(plan.zmp_xy_m[:, 1]))[0]] == pytest.approx(1.6)
    # single-support lengths 0.9, 1.8, then 0.2 s (sample counts)
    k = np.flatnonzero(np.diff(np.concatenate([[0], plan.single_support.astype(int), [0]])))
    lengths = (k[1::2] - k[0::2]) * DT_S
    assert np.allclose(lengths[:4], [0.9, 1.8, 0.2, 0.2])


def test_fig9_positions(cases):
    plan = cases["paper-fig9"].followed()
    held = np.unique(np.round(plan.zmp_xy_m[plan.single_support, 1], 6))
    assert list(held) == [-0.5, 0.1, 0.3]


def test_fig10_follows_the_new_plan_from_3_4_s(cases):
    case = cases["paper-fig10"]
    (_, old), (t_change, new) = case.plans
    assert t_change == case.change_time_s == 3.4
    k0 = int(round(t_change / DT_S))
    followed = case.followed()
    assert np.array_equal(followed.zmp_xy_m[:k0], old.zmp_xy_m[:k0])
    assert np.array_equal(followed.zmp_xy_m[k0:], new.zmp_xy_m[k0:])
    assert np.array_equal(old.zmp_xy_m[:k0 + 200], new.zmp_xy_m[:k0 + 200])  # change lies ahead


def test_unknown_case():
    with pytest.raises(UserError, match="paper-fig7"):
        paper_case("paper-fig7")
