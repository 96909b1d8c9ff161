"""The tuning objective from case results (fake outcomes, no simulation): the mean ZMP error, the
margin shortfall and the failures, judged by the suite."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments.case_run import CaseOutcome
from humanoid_walk.experiments.check_suite import suite_sweep
from humanoid_walk.experiments.tune_objective import (
    FAILURE_PENALTY_MM,
    MARGIN_WEIGHT,
    case_scores,
    rows_of,
    score,
    score_from_dict,
    score_to_dict,
)
from humanoid_walk.experiments.tune_study import default_suite, tune_checks


@pytest.fixture(scope="module")
def checks():
    return tune_checks(default_suite("g1"), "g1", "the default suite")


def _outcomes(checks, by_scenario: dict[str, tuple]) -> list[CaseOutcome]:
    """(status, rms_m, margin_m, extra metrics) per scenario."""
    out = []
    for case in suite_sweep(checks).cases:
        status, rms, margin, extra = by_scenario[case.config.scenario]
        metrics = {"fell": status == "fell", "failed": status == "failed", **extra}
        if rms is not None:
            metrics |= {"zmp_error_rms_m": rms, "zmp_margin_min_single_support_m": margin}
        out.append(CaseOutcome(case.case_id, status, None if status == "ok" else "why", metrics))
    return out


def test_the_default_suite_stands_and_walks_four_scenarios_on_the_tuned_robot(checks):
    cases = suite_sweep(checks).cases
    assert [c.config.scenario for c in cases] == ["stand", "forward", "turn", "lateral", "backward"]
    assert {c.config.robot for c in cases} == {"g1"}


def test_all_passing_is_the_mean_error_plus_the_margin_shortfall_in_mm(checks):
    ok = _outcomes(checks, {"stand": ("ok", None, None, {}), "forward": ("ok", 0.012, 0.02, {}),
                            "turn": ("ok", 0.010, 0.004, {}), "lateral": ("ok", 0.014, 0.010, {}),
                            "backward": ("ok", 0.008, 0.0, {})})
    s = score(case_scores(checks, rows_of(ok)), margin_min_m=0.01)
    # mean rms 11 mm; shortfalls 0, 6, 0, 10 mm -> mean 4 mm, weighed MARGIN_WEIGHT
    assert s.passed and s.value_mm == pytest.approx(11.0 + MARGIN_WEIGHT * 4.0)
    assert s.worst() == pytest.approx((0.014, 0.0))
    assert [c.scenario for c in s.cases] == ["stand", "forward", "turn", "lateral", "backward"]


def test_each_failing_case_adds_the_penalty_and_says_why(checks):
    bad = _outcomes(checks, {"stand": ("fell", None, None, {}), "forward": ("ok", 0.012, 0.02, {}),
                             "turn": ("failed", 0.02, 0.02, {}), "lateral": ("ok", 0.012, 0.02, {}),
                             "backward": ("ok", 0.012, 0.02, {})})
    s = score(case_scores(checks, rows_of(bad)), margin_min_m=0.01)
    assert not s.passed and s.value_mm == pytest.approx(14.0 + 2 * FAILURE_PENALTY_MM)
    failures = {c.scenario: c.failures for c in s.cases}
    assert failures["stand"] == ("fell: why", "fell True not == False")
    assert failures["turn"][0] == "failed: why" and failures["forward"] == ()


def test_a_case_without_a_result_fails_and_the_score_survives_storage(checks):
    some = _outcomes(checks, {"stand": ("ok", None, None, {}), "forward": ("ok", 0.012, 0.02, {}),
                              "turn": ("ok", 0.012, 0.02, {}), "lateral": ("ok", 0.012, 0.02, {}),
                              "backward": ("ok", 0.012, 0.02, {})})[:-1]
    s = score(case_scores(checks, rows_of(some)), margin_min_m=0.01)
    assert not s.passed and s.cases[-1].failures == ("error: no result",)
    assert score_from_dict(score_to_dict(s)) == s


def test_a_zmp_outside_the_sole_fails_a_case_and_the_suite_s_own_duration_does_not(checks):
    mixed = _outcomes(checks, {"stand": ("ok", None, None, {}), "forward": ("zmp_outside", 0.012, -0.001, {}),
                               "turn": ("incomplete", 0.010, 0.02, {}), "lateral": ("ok", 0.012, 0.02, {}),
                               "backward": ("ok", 0.012, 0.02, {})})
    s = score(case_scores(checks, rows_of(mixed)), margin_min_m=0.01)
    failures = {c.scenario: c.failures for c in s.cases}
    assert failures["forward"] == ("zmp_outside: why",) and failures["turn"] == ()
    # mean rms 11.5 mm; shortfall 11 mm on forward alone -> 2.75 mm; one failing case
    assert not s.passed and s.value_mm == pytest.approx(11.5 + MARGIN_WEIGHT * 2.75 + FAILURE_PENALTY_MM)
