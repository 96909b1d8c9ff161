"""The plan's side of the walking loop: planned values and pattern samples per tick, replans."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.control.reference_stream import ReferenceStream
from humanoid_walk.events import EventLog
from humanoid_walk.frames import ContactPose
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.footsteps import Footstep
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.timeline import SINGLE
from humanoid_walk.runner.plan_feed import PlanFeed, kept_steps
from tests.plan.talos_like import DT, FOOT, WALK

LIPM = LipmParams(com_height_m=WALK.com_height_m, dt_s=DT)
N_ORDER = 120  # a shorter window than the default 320: the same code, a faster test
PLAN = straight(4, 0.2, WALK)  # left 0.2, right 0.4, left 0.6, right closes at 0.6; 5.3 s
T_REPLAN = 3.4  # step 2 lands: steps 0-2 are kept, step 3 on is replaced
NEW_STEPS = [Footstep("right", ContactPose(0.8, -0.085), 0.7, 0.1), Footstep("left", ContactPose(0.8, 0.085), 0.7, 0.1)]


class RecordingPattern:
    """A streaming generator that records the replans it is told of."""

    def __init__(self):
        self.inner = make_streaming("pzcsa", LIPM, n_order=N_ORDER)
        self.window_length = self.inner.window_length
        self.replans = []

    def step(self, window):
        return self.inner.step(window)

    def replan(self, plan, timeline, t_s):
        self.replans.append((plan, timeline, t_s))
        self.inner.replan(plan, timeline, t_s)


def _feed(replans=(), extra_ticks=100):
    cur = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    events = EventLog()
    n = cur.n + extra_ticks
    feed = PlanFeed(cur, replans, ReferenceStream(RecordingPattern(), None, n, DT, WALK.com_height_m), n, FOOT,
                    WALK.step_height_m, DT, events)
    return feed, events


def _streamed(plans_from_tick):
    """A fresh generator stepped on windows of the plan in force at each tick (plans_from_tick:
    [(first tick, PlanState), ...]), held at each plan's end, for `n` ticks."""
    stream = make_streaming("pzcsa", LIPM, n_order=N_ORDER)
    L = stream.window_length

    def run(n):
        out = np.empty((n, 2, 2))
        for k in range(n):
            cur = [p for k0, p in plans_from_tick if k >= k0][-1]
            kk = min(k, cur.n - 1)
            s = stream.step(cur.zmp.zmp_xy_m[kk:kk + L])
            out[k] = s.com_m, s.zmp_ref_m
        return out

    return run


def test_without_a_replan_the_feed_fills_up_to_the_tick_asked_for_with_the_plans_values():
    feed, events = _feed()
    cur, n = feed.cur, feed.n_ticks
    assert np.isnan(feed.zmp_desired_xy).all() and feed.k_fed == 0
    feed.feed(10)
    assert feed.k_fed == 11  # up to the tick asked for: an adaptation may change the plan after it
    assert np.isfinite(feed.zmp_desired_xy[:11]).all() and np.isnan(feed.zmp_desired_xy[11:]).all()
    for k_end in (11, 500, n - 1):  # period by period, as the loop asks
        feed.feed(k_end)
    assert feed.k_fed == n
    held = np.minimum(np.arange(n), cur.n - 1)  # past the plan's end its last sample is held
    np.testing.assert_array_equal(feed.zmp_desired_xy, cur.zmp.zmp_xy_m[held])
    np.testing.assert_array_equal(feed.support_planned, cur.timeline.support_planned[held])
    np.testing.assert_array_equal(feed.segment, cur.timeline.segment[held])
    np.testing.assert_array_equal(feed.single_planned, cur.timeline.phase_code[held] == SINGLE)
    assert feed.single_planned.sum() == round(4 * 0.7 / DT)
    assert feed.timelines == [cur.timeline] and not feed.timeline_of.any()
    got = _streamed([(0, cur)])(n)
    np.testing.assert_array_equal(feed.reference.com_ref_xy_m, got[:, 0])
    np.testing.assert_array_equal(feed.reference.zmp_ref_xy_m, got[:, 1])
    assert np.abs(feed.reference.com_ref_xy_m[-1] - [0.6, 0.0]).max() < 1e-3  # the CoM ends between the final feet
    assert list(events) == [] and feed.reference.pattern.replans == [] and feed.replanned_steps == set()
    assert feed.phase_at(n - 1) is cur.timeline.phases[-1]


def test_a_replan_waits_for_its_tick():
    feed, events = _feed([(T_REPLAN, NEW_STEPS)])
    k_re = round(T_REPLAN / DT)
    feed.feed(k_re - 1)
    assert feed.k_fed == k_re  # filled up to the replan, not beyond
    assert np.isfinite(feed.zmp_desired_xy[:k_re]).all() and np.isnan(feed.zmp_desired_xy[k_re:]).all()
    assert list(events) == [] and feed.reference.pattern.replans == [] and feed.cur.plan is PLAN


def test_a_replan_replaces_the_later_steps_and_is_recorded():
    old = PlanState(PLAN, FOOT, DT, WALK.step_height_m)
    feed, events = _feed([(T_REPLAN, NEW_STEPS)])
    feed.feed(feed.n_ticks - 1)
    k_re = round(T_REPLAN / DT)
    new = feed.cur
    assert new.plan.steps[:3] == PLAN.steps[:3] and list(new.plan.steps[3:]) == NEW_STEPS
    assert feed.replanned_steps == {3, 4}
    assert list(events) == [(pytest.approx(T_REPLAN), "replan", "steps 3.. replaced (2 new)")]
    (plan, timeline, t), = feed.reference.pattern.replans
    assert plan is new.plan and timeline is new.timeline and t == pytest.approx(T_REPLAN)
    # the planned values: the old plan's before the replan's tick, the new plan's from it on
    np.testing.assert_array_equal(feed.zmp_desired_xy[:k_re], old.zmp.zmp_xy_m[:k_re])
    held = np.minimum(np.arange(k_re, feed.n_ticks), new.n - 1)
    np.testing.assert_array_equal(feed.zmp_desired_xy[k_re:], new.zmp.zmp_xy_m[held])
    np.testing.assert_allclose(feed.zmp_desired_xy[-1], [0.8, 0.0], atol=1e-12)  # it walks on to 0.8 m
    assert len(feed.timelines) == 2 and feed.timelines[0].plan is PLAN and feed.timelines[1] is new.timeline
    assert (feed.timeline_of[:k_re] == 0).all() and (feed.timeline_of[k_re:] == 1).all()
    # the pattern learns of the new steps only through its windows from the replan's tick on
    got = _streamed([(0, old), (k_re, new)])(feed.n_ticks)
    np.testing.assert_array_equal(feed.reference.com_ref_xy_m, got[:, 0])
    assert feed.phase_at(feed.n_ticks - 1) is new.timeline.phases[-1]


def test_replanned_steps_are_all_those_after_the_first_change():
    """Replace step 3 only (the steps after it equal the old ones): steps 3, 4, 5 are replanned."""
    plan = straight(6, 0.2, WALK)  # ... right 0.8 (step 3), left 1.0, right closes at 1.0
    cur = PlanState(plan, FOOT, DT, WALK.step_height_m)
    new_steps = [Footstep("right", ContactPose(0.75, -0.085), 0.7, 0.1), *plan.steps[4:]]
    events = EventLog()
    stream = ReferenceStream(RecordingPattern(), None, cur.n, DT, WALK.com_height_m)
    feed = PlanFeed(cur, [(T_REPLAN, new_steps)], stream, cur.n, FOOT, WALK.step_height_m, DT, events)
    feed.feed(cur.n - 1)
    assert feed.cur.plan.steps[3] != plan.steps[3]
    assert events.as_list()[0].text == "steps 3.. replaced (3 new)"
    assert feed.replanned_steps == {3, 4, 5}


def test_kept_steps_is_the_common_prefix():
    plan = straight(6, 0.2, WALK)
    steps = list(plan.steps)
    assert kept_steps(steps, steps) == len(steps)
    assert kept_steps(steps, [*steps[:2], steps[3], *steps[3:]]) == 2
    assert kept_steps(steps, []) == 0
