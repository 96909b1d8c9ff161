"""Stability suites: thresholds parsed ("OP NUMBER" or a literal), bad suites named, cases judged
on rows, and the metric names that `expect` knows are those that runs write."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.check_suite import KNOWN, judge, parse_expectation, read_suite, suite_sweep


@pytest.mark.parametrize("value, measured, holds", [
    (">= 0.01", 0.01, True), (">= 0.01", 0.0099, False), ("<= 0.02", 0.021, False), ("< 1e-3", 0.0009, True),
    ("> -0.001", -0.0002, True), ("== 16", 16, True), (16, 16, True), (16, 15, False), ("<= 0.02", None, False),
    (">= 0", True, False),
])
def test_thresholds(value, measured, holds):
    assert parse_expectation("zmp_error_rms_m", value, "s").holds(measured) is holds


@pytest.mark.parametrize("metric, value, measured, holds", [
    ("fell", False, False, True), ("fell", False, 0, False), ("status", "ok", "ok", True),
    ("status", "ok", "zmp_outside", False), ("robot", "g1", "g1", True),
])
def test_literals_of_flags_and_texts(metric, value, measured, holds):
    assert parse_expectation(metric, value, "s").holds(measured) is holds


@pytest.mark.parametrize("metric, value, message", [
    ("zmp_rms", "<= 0.02", r"s: expect: unknown metric 'zmp_rms'"),
    ("zmp_error_rms_m", "=< 0.02", r"s: expect: zmp_error_rms_m = '=< 0.02' is not \"OP NUMBER\""),
    ("zmp_error_rms_m", ">= small", r"'>= small' is not \"OP NUMBER\" with OP one of >=, <=, >, <, =="),
    ("fell", [False], r"fell must be true or false, got \[False\]"),
    ("zmp_error_rms_m", "~ 0.01", r"s: expect: zmp_error_rms_m = '~ 0.01' is not \"OP NUMBER\""),
    ("zmp_error_rms_m", "0.01", r"zmp_error_rms_m = '0.01' is not \"OP NUMBER\""),  # a number as text
    ("zmp_error_rms_m", True, r"zmp_error_rms_m must be a number or \"OP NUMBER\", got True"),
    ("fell", "false", r"fell must be true or false, got 'false'"),
    ("status", "okay", r"status must be one of ok, zmp_outside, .*, got 'okay' \(did you mean 'ok'\?\)"),
    ("robot", 1, r"robot must be a string, got 1"),
    ("zmp_eror_rms_m", "<= 0.02", r"unknown metric 'zmp_eror_rms_m' \(did you mean 'zmp_error_rms_m'\?\)"),
])
def test_bad_thresholds(metric, value, message):
    with pytest.raises(UserError, match=message):
        parse_expectation(metric, value, "s")


SUITE = """
[base]
"sim.duration_s" = 1.0
[[check]]
name = "flat"
robot = ["talos", "g1"]
expect = { fell = false, zmp_error_rms_m = "<= 0.02" }
[[check]]
name = "g1 only"
robot = "g1"
expect = { ticks = 200 }
"""


def test_suite_cases_and_verdicts(tmp_path):
    path = tmp_path / "suite.toml"
    path.write_text(SUITE)
    checks = read_suite(path)
    assert [(c.name, len(c.cases)) for c in checks] == [("flat", 2), ("g1 only", 1)]
    sweep = suite_sweep(checks)
    assert [c.config.robot for c in sweep.cases] == ["talos", "g1"]  # G1 of both checks runs once
    talos, g1 = (c.case_id for c in sweep.cases)
    rows = {talos: {"status": "ok", "fell": False, "zmp_error_rms_m": 0.025, "ticks": 200},
            g1: {"status": "error", "error": "the worker process died"}}
    verdicts = judge(checks, rows)
    assert [(v.check, v.case.config.robot, v.passed) for v in verdicts] == [
        ("flat", "talos", False), ("flat", "g1", False), ("g1 only", "g1", False)]
    (bad, measured), = verdicts[0].violations
    assert (bad.metric, str(bad), measured) == ("zmp_error_rms_m", "<= 0.02", 0.025)


@pytest.mark.parametrize("text, message", [
    ('[[check]]\nname = "a"\nrobot = ["talos"]\n', r"check 'a': no expect table"),
    ('[[check]]\nname = "a"\nrobot = ["t2"]\nexpect = { fell = false }',
     r"check 'a': case 1 \(robot=t2\): unknown robot"),
    ('[[check]]\nname = "a"\nexpect = { fel = false }', r"check 'a': expect: unknown metric 'fel'"),
    ('[[checks]]\nname = "a"', r"unknown key 'checks'"),
])
def test_bad_suites(tmp_path, text, message):
    path = tmp_path / "suite.toml"
    path.write_text(text)
    with pytest.raises(UserError, match=message):
        read_suite(path)


@pytest.mark.sim
def test_expect_knows_every_metric_a_walk_writes(local_rows):
    columns = set(local_rows[0]) - {"case_id", "pattern.method"}
    assert columns <= KNOWN, sorted(columns - KNOWN)
