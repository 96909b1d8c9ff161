"""The JUnit XML of a suite, parsed back: a testcase per case and check, failures naming the
threshold and the measured value, errors with the reason."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from humanoid_walk.experiments.check_suite import Verdict, parse_expectation
from humanoid_walk.experiments.junit import junit_xml
from humanoid_walk.experiments.sweep_file import expand


def test_junit_parsed_back():
    a, b = expand({}, {"robot": ["talos", "g1"]}, [], "s").cases
    rms = parse_expectation("zmp_error_rms_m", "<= 0.02", "s")
    verdicts = [Verdict("flat", a, [], "ok", None), Verdict("flat", b, [(rms, 0.0251)], "ok", None),
                Verdict("push", b, [(rms, None)], "error", "the worker process died")]
    root = ET.fromstring(junit_xml("default", verdicts, {a.case_id: 1.5, b.case_id: 2.0}))
    (suite,) = root.findall("testsuite")
    counts = (suite.get("tests"), suite.get("failures"), suite.get("errors"), suite.get("time"))
    assert counts == ("3", "1", "1", "3.500")
    cases = suite.findall("testcase")
    assert [(c.get("classname"), c.get("name"), c.get("time")) for c in cases] == [
        ("flat", "robot=talos", "1.500"), ("flat", "robot=g1", "2.000"), ("push", "robot=g1", "2.000")]
    assert cases[0].find("failure") is None and cases[0].find("error") is None
    assert cases[1].find("failure").get("message") == "zmp_error_rms_m = 0.0251 (expected <= 0.02)"
    error = cases[2].find("error")
    assert error.get("message") == "error: the worker process died; zmp_error_rms_m = none (expected <= 0.02)"
    assert error.text == "the worker process died"
