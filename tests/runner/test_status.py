"""A run's status from its metrics: ok only for a whole plan walked with the measured ZMP inside
the polygon in single support; otherwise the first thing that went wrong, said in words."""

from __future__ import annotations

import pytest

from humanoid_walk.runner.status import STATUSES, run_status, status_line

WALKED = {"fell": False, "failed": False, "failure": None, "steps_planned": 16, "steps_completed": 16,
          "zmp_margin_min_single_support_m": 0.0378, "zmp_inside_fraction_single_support": 1.0,
          "sim_time_s": 12.8}


@pytest.mark.parametrize("change, status", [
    ({}, "ok"),
    ({"zmp_margin_min_single_support_m": -0.0008, "zmp_inside_fraction_single_support": 0.997}, "zmp_outside"),
    ({"zmp_margin_min_single_support_m": 0.0}, "zmp_outside"),  # on the edge is not inside
    ({"steps_completed": 1, "sim_time_s": 2.0}, "incomplete"),
    ({"steps_completed": 1, "zmp_margin_min_single_support_m": -0.01}, "incomplete"),  # the cut comes first
    ({"fell": True, "fall_time_s": 3.2, "fall_reason": "base height 0.41 m", "steps_completed": 5}, "fell"),
    ({"failed": True, "failure": "whole-body IK infeasible", "fell": True}, "failed"),
    ({"steps_planned": None, "steps_completed": None, "zmp_margin_min_single_support_m": None}, "ok"),  # stand
])
def test_the_status_names_what_went_wrong_first(change, status):
    assert run_status({**WALKED, **change}) == status
    assert status in STATUSES


def test_the_status_line_says_it_in_words():
    assert status_line(WALKED) == ("status ok: all 16 planned steps, no fall, the measured ZMP inside the "
                                   "support polygon in single support")
    cut = {**WALKED, "steps_completed": 1, "sim_time_s": 2.0}
    assert status_line(cut) == ("status incomplete: the duration (2.00 s simulated) ended the run before the "
                                "plan: steps 1/16 completed")
    outside = {**WALKED, "zmp_margin_min_single_support_m": -0.0008, "zmp_inside_fraction_single_support": 0.997}
    assert status_line(outside) == ("status zmp_outside: the measured ZMP left the support polygon in single "
                                    "support by 0.8 mm (inside at 99.7 % of single-support ticks)")
    stop = {**outside, "joint_stop_worst_joint": "right_ankle_roll_joint", "joint_stop_worst_fraction": 0.022}
    assert status_line(stop).endswith("(inside at 99.7 % of single-support ticks); right_ankle_roll_joint at its "
                                      "position limit at 2.2 % of ticks")
    fell = {**WALKED, "fell": True, "fall_time_s": 3.2, "fall_reason": "base height 0.41 m"}
    assert status_line(fell) == "status fell: the robot fell at 3.20 s (base height 0.41 m)"
    assert status_line({"fell": False, "failure": None}) == "status ok: no fall"  # standing
