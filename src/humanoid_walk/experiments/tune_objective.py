"""`humanoid-walk tune`'s objective: one number per trial from its suite's case results, lower
better, and whether the trial passed the suite.

The number is in millimetres: the mean measured ZMP error (rms) over the walking cases, plus
`MARGIN_WEIGHT` times the mean shortfall of their single-support ZMP margin below `margin_min_m`,
plus `FAILURE_PENALTY_MM`
per failing case: one whose status is a failure (`FAILING_STATUSES`: its measured ZMP left the
sole, it fell, failed or raised) or that broke one of its suite expectations. `incomplete` is not
a failure: the suite's own duration ended the run, not the robot. A walking case is one whose
metrics have a ZMP error; standing cases only pass or fail. A trial passes when no case fails.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from humanoid_walk.experiments.case_run import CaseOutcome
from humanoid_walk.experiments.check_suite import Check, judge

FAILURE_PENALTY_MM = 100.0
"""Added per failing case: more than any ZMP error a walk that passes has."""
MARGIN_WEIGHT = 10.0
"""Objective millimetres per millimetre of margin shortfall: the margin is a target the tuned robot
must meet, not a figure to trade for a little less ZMP error (at weight 1, a study settled on a
walk 0.1 mm short of a 10 mm margin, which cost it 0.025 mm)."""
FAILING_STATUSES = frozenset(("zmp_outside", "fell", "failed", "error"))
"""The run statuses (`runner.status`) that fail a case whatever its suite expects."""


@dataclass(frozen=True)
class CaseScore:
    """One case of a trial, as the objective and the summary read it."""

    scenario: str
    status: str
    rms_m: float | None
    """The measured ZMP error, rms (None for a standing case)."""
    margin_m: float | None
    """The smallest single-support ZMP margin (None when the case has none)."""
    failures: tuple[str, ...]
    """Why the case fails (its status, or the expectations it breaks); empty when it passes."""


@dataclass(frozen=True)
class TrialScore:
    value_mm: float
    passed: bool
    cases: tuple[CaseScore, ...]

    def worst(self) -> tuple[float | None, float | None]:
        """(the largest rms error, the smallest margin) over the walking cases, m."""
        rms = [c.rms_m for c in self.cases if c.rms_m is not None]
        margin = [c.margin_m for c in self.cases if c.margin_m is not None]
        return (max(rms) if rms else None, min(margin) if margin else None)


def rows_of(outcomes: Sequence[CaseOutcome]) -> dict[str, dict[str, Any]]:
    """Results rows by case id (the metrics with the status and the error), as `check` judges them."""
    return {o.case_id: {**o.metrics, "status": o.status, "error": o.error} for o in outcomes}


def case_scores(checks: Sequence[Check], rows: Mapping[str, Mapping[str, Any]]) -> list[CaseScore]:
    """Each case once (in suite order) with what fails it."""
    failures: dict[str, list[str]] = {}
    scenario: dict[str, str] = {}
    for v in judge(list(checks), rows):
        scenario[v.case.case_id] = v.case.config.scenario
        found = failures.setdefault(v.case.case_id, [])
        if v.status in FAILING_STATUSES and v.status not in found:
            found.append(v.status if v.error is None else f"{v.status}: {v.error}")
        if v.status != "error":  # an error has no metrics to break expectations with
            found += [f"{e.metric} {measured!r} not {e}" for e, measured in v.violations if e.metric != "status"]
    out = []
    for cid, why in failures.items():
        row = rows.get(cid, {})
        out.append(CaseScore(scenario[cid], str(row.get("status", "error")), _number(row.get("zmp_error_rms_m")),
                             _number(row.get("zmp_margin_min_single_support_m")), tuple(dict.fromkeys(why))))
    return out


def score(cases: Sequence[CaseScore], margin_min_m: float) -> TrialScore:
    """The objective of the module docstring."""
    walking = [c for c in cases if c.rms_m is not None]
    value = 0.0
    if walking:
        value += 1000.0 * sum(c.rms_m for c in walking) / len(walking)
        value += MARGIN_WEIGHT * 1000.0 * sum(max(0.0, margin_min_m - (c.margin_m if c.margin_m is not None else 0.0))
                                              for c in walking) / len(walking)
    failing = sum(1 for c in cases if c.failures)
    value += FAILURE_PENALTY_MM * failing
    return TrialScore(round(value, 4), failing == 0, tuple(cases))


def score_to_dict(s: TrialScore) -> dict[str, Any]:
    """The score as plain JSON data (what an Optuna storage keeps with its trial)."""
    return dataclasses.asdict(s)


def score_from_dict(d: Mapping[str, Any]) -> TrialScore:
    cases = tuple(CaseScore(**{**c, "failures": tuple(c["failures"])}) for c in d["cases"])
    return TrialScore(float(d["value_mm"]), bool(d["passed"]), cases)


def _number(value: Any) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None
