"""The result builder's pieces that need no simulation: footstep adaptation's metrics and the
footstep marks of a plan."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.runner.footstep_adaptation import CaptureLog
from humanoid_walk.runner.walk_result import plan_marks, stepping_metrics
from tests.plan.talos_like import DT, FOOT, WALK


def test_stepping_metrics_count_steps_and_adaptations_and_the_largest_displacement():
    log = CaptureLog(10)
    log.adaptations = [SimpleNamespace(step_index=3), SimpleNamespace(step_index=3), SimpleNamespace(step_index=5)]
    margin = np.array([np.nan, 0.01, -0.004, np.nan])
    m = stepping_metrics(log, {3: np.array([0.03, 0.04]), 5: np.array([0.0, -0.01])}, margin)
    assert m == {"steps_adapted": 2, "adaptations": 3, "step_displacement_max_m": pytest.approx(0.05),
                 "cp_margin_min_m": -0.004}
    none = stepping_metrics(CaptureLog(4), {}, np.full(4, np.nan))
    assert none == {"steps_adapted": 0, "adaptations": 0, "step_displacement_max_m": 0.0, "cp_margin_min_m": None}


def test_plan_marks_are_the_sole_centres_with_their_landing_times():
    state = PlanState(straight(4, 0.2, WALK), FOOT, DT, WALK.step_height_m)
    marks = plan_marks(state, SimpleNamespace(desc=SimpleNamespace(foot=FOOT)), frozenset({2}))
    assert [m.side for m in marks] == [s.side for s in state.plan.steps]
    assert [m.replanned for m in marks] == [i == 2 for i in range(len(marks))]
    assert (marks[0].pose.x_m, marks[0].pose.y_m) == pytest.approx((0.2, WALK.foot_spacing_m / 2))
    assert [m.t_land_s for m in marks] == pytest.approx(list(state.timeline.single_end_s[:len(marks)]))
    assert all((m.length_m, m.width_m) == (FOOT.length_m, FOOT.width_m) for m in marks)
