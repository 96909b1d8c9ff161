"""The push map's phases, directions and impulse search (no simulation)."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments.push_map import (
    ImpulseSearch,
    PushPhase,
    cycle_phases,
    headings,
    lateral_kind,
    push_spec,
    relative_heading_deg,
    survived,
)
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.timeline import PlanTimeline
from tests.plan.talos_like import WALK

PHASE = PushPhase(0, 6.6, "double", "left", "double support")


def test_ten_phases_spread_over_the_gait_cycle_in_the_middle_of_the_walk():
    tl = PlanTimeline(straight(16, 0.2, WALK), 0.005)
    phases = cycle_phases(tl, 10)
    d = phases[1].time_s - phases[0].time_s
    cycle = 2 * (WALK.single_support_s + WALK.double_support_s)
    assert len(phases) == 10 and d == pytest.approx(cycle / 10)
    assert phases[0].time_s == pytest.approx(tl.step_phase(7)[0].start_s)  # double support before step 7
    assert [p.support for p in phases].count("double") >= 2
    assert {p.support for p in phases} == {"double", "left", "right"}
    for p in phases:  # the label is the plan's support at the push time
        assert tl.at(p.time_s).support_label == p.support
        assert p.group == "double support" if p.support == "double" else p.group.endswith("single support")
    with pytest.raises(ValueError):
        cycle_phases(PlanTimeline(straight(3, 0.2, WALK), 0.005))


def test_lateral_pushes_are_outward_or_inward_by_the_support_foot():
    assert lateral_kind(90.0, "left") == "outward" and lateral_kind(270.0, "left") == "inward"
    assert lateral_kind(270.0, "right") == "outward" and lateral_kind(90.0, "right") == "inward"
    assert lateral_kind(0.0, "left") is None and lateral_kind(45.0, "right") is None
    assert relative_heading_deg(45.0, "right") == 315.0 and relative_heading_deg(-90.0, "left") == 270.0
    assert headings(8) == [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]


def _search(truth: float, j0: float = 10.0) -> ImpulseSearch:
    s = ImpulseSearch("talos", True, 0.0, PHASE, j0=j0, j_max=200.0, tol=0.05)
    while (j := s.next_impulse()) is not None:
        s.update(j, j <= truth)
    return s


def test_the_search_brackets_the_largest_impulse_survived_to_five_percent():
    s = _search(37.3)
    assert s.lo <= 37.3 < s.hi and (s.hi - s.lo) <= 0.05 * s.lo
    assert s.history[:3] == [(10.0, True), (20.0, True), (40.0, False)]  # doubling, then bisection
    low = _search(3.0)  # falls at the first impulse: halves down
    assert low.lo <= 3.0 < low.hi and low.history[0] == (10.0, False)
    capped = _search(1000.0)
    assert capped.capped and capped.lo == 160.0 and capped.hi is None


def test_a_run_survives_when_it_neither_falls_nor_fails():
    assert survived({"fell": False, "failed": False})
    assert not survived({"fell": True}) and not survived({"failed": True}) and not survived({"error": "x"})


def test_the_spec_is_the_impulse_over_a_tenth_of_a_second():
    spec = push_spec("g1", False, 225.0, 6.6, 12.0, 9.6)
    assert spec["push"] == {"force_n": pytest.approx(120.0), "duration_s": 0.1, "time_s": 6.6, "direction_deg": 225.0}
    assert spec["overrides"] == {"stepping": {"enabled": False}, "sim": {"duration_s": 9.6}}
    assert "sim" not in push_spec("g1", True, 0.0, 6.6, 12.0, None)["overrides"]
