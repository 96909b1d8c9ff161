"""The paper's measure on its three simulations: the advanced PZCSA within the paper's bounds,
eq. (14) exact on the fixed plans, preview control and ZPETC on the same inputs."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments.paper_cases import CASES, paper_case, paper_params
from humanoid_walk.experiments.paper_loop import simulate_case
from humanoid_walk.experiments.paper_tracking import eq14_prediction, tracking

pytestmark = pytest.mark.sim

P = paper_params()


@pytest.fixture(scope="module")
def cases():
    return {name: paper_case(name) for name in CASES}


@pytest.mark.parametrize("name", CASES)
def test_advanced_pzcsa_within_the_papers_bounds(cases, name):
    case = cases[name]
    t = tracking(case, simulate_case(case, "pzcsa", P))
    assert t.max_ss_error_m < case.bound_m
    assert t.max_ss_error_m > 0.1 * case.bound_m  # the bound is not trivially loose either


@pytest.mark.parametrize("name", ["paper-fig8", "paper-fig9"])
def test_eq14_predicts_the_fixed_plan_error(cases, name):
    case = cases[name]
    t = tracking(case, simulate_case(case, "pzcsa", P))
    assert t.max_ss_error_m == pytest.approx(eq14_prediction(case, P), abs=1e-9)


def test_fig9_error_is_the_papers_3_1_mm(cases):
    assert eq14_prediction(cases["paper-fig9"], P) == pytest.approx(0.8 / (P.z_u ** 320 - 1), rel=1e-6)
    assert 3.0e-3 < 0.8 / (P.z_u ** 320 - 1) < 3.2e-3


def test_preview_and_zpetc_are_run_on_the_same_inputs(cases):
    case = cases["paper-fig9"]
    prev = tracking(case, simulate_case(case, "preview", P))
    zpetc = tracking(case, simulate_case(case, "zpetc", P))
    assert 1e-3 < prev.max_ss_error_m < 0.05
    assert zpetc.max_ss_error_m > 1.0  # its corner spikes
    assert zpetc.max_ss_error_interior_m < 1e-9  # exact inside the holds
