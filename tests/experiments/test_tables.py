"""The report helpers on sweep rows: outcomes and reasons by status, millimetres and percentages."""

from __future__ import annotations

from humanoid_walk.experiments.tables import fmt_mm, fmt_pct, markdown_table, outcome, reason, stopped


def test_outcome_and_reason_by_status():
    ok = {"status": "ok", "fell": False, "failed": False, "failure": None}
    fell = {"status": "fell", "fell": True, "failed": False, "failure": None, "error": "base low"}
    failed = {"status": "failed", "fell": False, "failed": True, "failure": "whole-body IK failed"}
    error = {"status": "error", "error": "the worker process died", "fell": None}
    assert [outcome(r) for r in (ok, fell, failed, error)] == ["no", "**fell**", "**failed**", "-"]
    assert [reason(r) for r in (ok, fell, failed, error)] == ["", "", "whole-body IK failed",
                                                               "the worker process died"]
    assert [stopped(r) for r in (ok, fell, failed, error)] == [False, True, True, True]
    outside = {**ok, "status": "zmp_outside"}  # walked the whole plan, the ZMP left the foot
    cut = {**ok, "status": "incomplete"}  # the duration cut the plan
    assert [stopped(outside), stopped(cut)] == [False, True]


def test_markdown_table():
    rows = [{"robot": "g1", "zmp_error_rms_m": 0.01234, "zmp_inside_fraction": 0.9972},
            {"robot": "talos", "zmp_error_rms_m": None, "zmp_inside_fraction": None}]
    cols = [("robot", "robot", str), ("rms mm", "zmp_error_rms_m", fmt_mm), ("in %", "zmp_inside_fraction", fmt_pct)]
    assert markdown_table(rows, cols).splitlines() == [
        "| robot | rms mm | in % |", "|---|---|---|", "| g1 | 12.3 | 99.7 |", "| talos | - | - |"]
