"""JUnit XML of a stability suite, for CI systems that show test reports: one testsuite, a
testcase per case of each check (classname the check, name the case), a failure per case that
violates a threshold and an error per case whose run raised.

Only the attributes of the common JUnit schema are written; what else a case says goes into its
`<properties>` (the case id, the run's status, each metric measured and its threshold) and its
`<system-out>` (one line per threshold: measured, expected, held or not), so that a passing case
shows how close it came. A suite that cannot run (a bad file) is one testcase with an error
naming the problem (`bad_suite_xml`), so that a CI report step still finds a report.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

from humanoid_walk.experiments.check_suite import Verdict


def violation_text(v: Verdict) -> str:
    """"metric = measured (expected OP VALUE)" per violated threshold, `; `-separated."""
    parts = [f"{e.metric} = {_value(m)} (expected {e})" for e, m in v.violations]
    if v.status == "error":
        parts.insert(0, f"error: {v.error}")
    return "; ".join(parts)


def measured_text(v: Verdict) -> str:
    """One line per threshold: "metric = measured (expected OP VALUE): pass|FAIL"."""
    return "\n".join(f"{e.metric} = {_value(m)} (expected {e}): {'pass' if e.holds(m) else 'FAIL'}"
                     for e, m in v.measured)


def junit_xml(suite: str, verdicts: list[Verdict], times: dict[str, float]) -> bytes:
    """The XML document; `times` are the runs' wall seconds by case id."""
    failures = sum(1 for v in verdicts if v.violations and v.status != "error")
    errors = sum(1 for v in verdicts if v.status == "error")
    root, ts = _suites(suite, len(verdicts), failures, errors, sum(times.values()))
    for v in verdicts:
        tc = ET.SubElement(ts, "testcase", classname=v.check, name=v.case.label or v.case.case_id,
                           time=f"{times.get(v.case.case_id, 0.0):.3f}")
        props = ET.SubElement(tc, "properties")
        for name, value in (("case_id", v.case.case_id), ("status", v.status),
                            *((e.metric, m if isinstance(m, str) else _value(m)) for e, m in v.measured),
                            *((f"{e.metric}.expected", str(e)) for e, _ in v.measured)):
            ET.SubElement(props, "property", name=name, value=value)
        if v.status == "error":
            ET.SubElement(tc, "error", message=violation_text(v)).text = v.error or ""
        elif v.violations:
            ET.SubElement(tc, "failure", message=violation_text(v)).text = violation_text(v)
        if v.measured:
            ET.SubElement(tc, "system-out").text = measured_text(v)
    return _document(root)


def bad_suite_xml(suite: str, problem: str) -> bytes:
    """The report of a suite that could not run: one testcase with an error naming `problem`."""
    root, ts = _suites(suite, 1, 0, 1, 0.0)
    tc = ET.SubElement(ts, "testcase", classname=suite, name="suite and options", time="0.000")
    ET.SubElement(tc, "error", message=problem, type="bad input").text = problem
    return _document(root)


def _suites(suite: str, tests: int, failures: int, errors: int, time_s: float) -> tuple[ET.Element, ET.Element]:
    counts = {"tests": str(tests), "failures": str(failures), "errors": str(errors)}
    root = ET.Element("testsuites", name=suite, **counts)
    return root, ET.SubElement(root, "testsuite", name=suite, **counts, time=f"{time_s:.3f}")


def _document(root: ET.Element) -> bytes:
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def _value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return "none" if value is None else repr(value)
