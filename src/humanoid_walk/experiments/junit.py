"""JUnit XML of a stability suite, for CI systems that show test reports: one testsuite, a
testcase per case of each check (classname the check, name the case), a failure per case that
violates a threshold and an error per case whose run raised."""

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


def junit_xml(suite: str, verdicts: list[Verdict], times: dict[str, float]) -> bytes:
    """The XML document; `times` are the runs' wall seconds by case id."""
    failures = sum(1 for v in verdicts if v.violations and v.status != "error")
    errors = sum(1 for v in verdicts if v.status == "error")
    root = ET.Element("testsuites", name=suite, tests=str(len(verdicts)), failures=str(failures),
                      errors=str(errors))
    ts = ET.SubElement(root, "testsuite", name=suite, tests=str(len(verdicts)), failures=str(failures),
                       errors=str(errors), time=f"{sum(times.values()):.3f}")
    for v in verdicts:
        tc = ET.SubElement(ts, "testcase", classname=v.check, name=v.case.label or v.case.case_id,
                           time=f"{times.get(v.case.case_id, 0.0):.3f}")
        tc.set("case_id", v.case.case_id)
        if v.status == "error":
            ET.SubElement(tc, "error", message=violation_text(v)).text = v.error or ""
        elif v.violations:
            ET.SubElement(tc, "failure", message=violation_text(v)).text = violation_text(v)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def _value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return "none" if value is None else repr(value)
