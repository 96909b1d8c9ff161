"""Step events of a walk from the planned phases of the simulated ticks: lift-off, touch-down,
completed steps, and each landed foot's placement error."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.control.reference_stream import ReferenceStream
from humanoid_walk.events import EventLog
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.runner.plan_feed import PlanFeed
from humanoid_walk.runner.step_events import StepEvents
from tests.plan.talos_like import DT, FOOT, WALK

PLAN = straight(4, 0.2, WALK)  # left 0.2, right 0.4, left 0.6, right closes at 0.6
LIFT_OFF = [1.1, 1.9, 2.7, 3.5]  # start hold 1 s, then per step 0.1 s double + 0.7 s single support
TOUCH_DOWN = [1.8, 2.6, 3.4, 4.2]
SIDES = ["left", "right", "left", "right"]


def _feed(n_ticks=None) -> PlanFeed:
    cur = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    pattern = make_streaming("zpetc", LipmParams(WALK.com_height_m, DT))  # any generator: not looked at here
    n = n_ticks or cur.n + 20
    feed = PlanFeed(cur, [], ReferenceStream(pattern, None, n, DT, WALK.com_height_m), n, FOOT, WALK.step_height_m,
                    DT, EventLog())
    feed.feed(feed.n_ticks - 1)
    return feed


def _book(feed: PlanFeed, every: int, k_end: int | None = None) -> StepEvents:
    """Book the ticks period by period, as the walking loop does (up to k_end, the last simulated tick)."""
    steps = StepEvents(EventLog(), DT)
    k_end = feed.n_ticks - 1 if k_end is None else k_end
    for k in range(0, k_end + 1, every):
        steps.book(k, min(k + every - 1, k_end), feed)
    return steps


def test_lift_offs_and_touch_downs_at_the_planned_times():
    steps = _book(_feed(), every=4)
    want = []
    for i in range(4):
        want.append((pytest.approx(LIFT_OFF[i]), "liftoff", f"step {i + 1}: {SIDES[i]} foot lifts off"))
        want.append((pytest.approx(TOUCH_DOWN[i]), "touchdown", f"step {i + 1}: {SIDES[i]} foot touches down"))
    assert steps.events.as_list() == want
    assert steps.steps_completed == 4


@pytest.mark.parametrize("every", [1, 3, 7, 160])
def test_the_events_do_not_depend_on_the_booking_period(every):
    assert _book(_feed(), every).events.as_list() == _book(_feed(), 4).events.as_list()


def test_a_run_that_stops_mid_swing_has_not_completed_that_step():
    feed = _feed()
    steps = _book(feed, every=4, k_end=round(3.0 / DT))  # step 2 lifted off at 2.7 s, lands at 3.4 s
    assert steps.steps_completed == 2
    assert [kind for _, kind, _ in steps.events] == ["liftoff", "touchdown"] * 2 + ["liftoff"]


def _soles(feed: PlanFeed, offset_left, offset_right) -> np.ndarray:
    """(n, 2, 2) sole positions: each foot where the plan has it at the start of every phase (its
    landed pose once it has landed), shifted by a constant offset per side."""
    tl = feed.timelines[0]
    out = np.empty((feed.n_ticks, 2, 2))
    for k in range(feed.n_ticks):
        ph = tl.phases[feed.segment[k]]
        out[k, 0] = (ph.left_start.x_m, ph.left_start.y_m)
        out[k, 1] = (ph.right_start.x_m, ph.right_start.y_m)
    return out + np.array([offset_left, offset_right])


def test_each_landing_is_measured_when_its_foot_supports_again_or_at_the_end():
    feed = _feed()
    steps = _book(feed, every=4)
    # steps 0-2 are measured at the next single support on that foot (steps 1-3 lift off the other one)
    assert [(k, j) for k, j, _ in steps.placements] == [(round(t / DT), 1 - j) for t, j in
                                                        zip(LIFT_OFF[1:], [1, 0, 1])]
    np.testing.assert_allclose([p for _, _, p in steps.placements],
                               [[0.2, 0.085, 0.0], [0.4, -0.085, 0.0], [0.6, 0.085, 0.0]])
    assert list(steps.landed) == [3]  # the closing step: no later single support
    soles = _soles(feed, (0.003, 0.004), (0.0, -0.002))  # 5 mm off on the left, 2 mm on the right
    assert steps.placement_errors(soles, fell=False) == pytest.approx([0.005, 0.002, 0.005, 0.002], abs=1e-12)
    assert steps.placement_errors(soles, fell=True) == pytest.approx([0.005, 0.002, 0.005], abs=1e-12)
    # a trace shorter than a placement's tick: that placement is not measured
    short = soles[:round(LIFT_OFF[3] / DT)]
    assert steps.placement_errors(short, fell=True) == pytest.approx([0.005, 0.002], abs=1e-12)
