"""Stability suites for CI: `[[check]]` tables, each a grid of cases (the keys of a sweep; lists
expand) and an `expect` table of thresholds on the metrics, judged on a sweep's rows.

An `expect` value is a literal (equality: `fell = false`, `status = "ok"`) or "OP NUMBER" with OP
one of >=, <=, >, <, == (`zmp_error_rms_m = "<= 0.02"`), of the metric's kind: a string for the
text metrics, true or false for the flags, a number or "OP NUMBER" for the rest. The whole suite
(keys, robots, scenarios, plans, metrics, operators and numbers) is checked before any case runs.
A case whose run raised (status `error`) fails every check it belongs to, with the reason.
"""

from __future__ import annotations

import math
import operator
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.sweep_file import Case, Sweep, expand
from humanoid_walk.runner.status import STATUSES
from humanoid_walk.toml_tables import read_toml
from humanoid_walk.validators import check_keys, did_you_mean, one_of, table

WALKING_METRICS = (
    "robot", "scenario", "method", "stabilizer", "fell", "fall_time_s", "fall_reason", "failed", "failure",
    "sim_time_s", "wall_time_s", "real_time_factor", "steps_planned", "steps_completed", "distance_m",
    "foot_placement_error_max_m", "foot_height_error_max_m", "zmp_error_rms_m", "zmp_error_max_m",
    "zmp_error_cmd_rms_m",
    "zmp_error_cmd_max_m", "dcm_error_rms_m", "dcm_error_max_m", "zmp_inside_fraction",
    "zmp_inside_fraction_single_support", "zmp_margin_min_single_support_m", "zmp_margin_min_m",
    "com_error_rms_m", "com_jerk_rms_mps3", "ticks", "wall_per_tick_us", "loop_wall_time_s",
    "torque_saturation_worst_joint", "torque_saturation_worst_fraction", "joint_stop_worst_joint",
    "joint_stop_worst_fraction", "steps_adapted", "adaptations", "step_displacement_max_m", "cp_margin_min_m")
STANDING_METRICS = (
    "control_dt_s", "timestep_s", "mass_kg", "mass_scale", "settle_s", "com_drift_after_settle_m",
    "zmp_com_offset_max_m", "fz_total_error_max_rel", "double_support_fraction", "version")
OUTPUT_METRICS = ("execute_wall_time_s", "record_wall_time_s", "record_overhead_fraction", "video_wall_time_s")
KNOWN = frozenset((*WALKING_METRICS, *STANDING_METRICS, *OUTPUT_METRICS, "status", "error"))
"""What `expect` may name: the scalar fields of metrics.json (walking and standing) and a row's status."""
TEXT_METRICS = frozenset(("robot", "scenario", "method", "stabilizer", "fall_reason", "failure",
                          "torque_saturation_worst_joint", "joint_stop_worst_joint", "version", "status", "error"))
"""The metrics whose values are text (an `expect` literal of them is a string)."""
FLAG_METRICS = frozenset(("fell", "failed"))
"""The metrics whose values are true or false."""

OPERATORS: dict[str, Callable[[Any, Any], bool]] = {
    ">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt, "==": operator.eq}
_THRESHOLD = re.compile(r"^\s*(>=|<=|==|>|<)\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$")


@dataclass(frozen=True)
class Expectation:
    metric: str
    op: str
    """One of OPERATORS; literals are "==" """
    value: Any

    def holds(self, measured: Any) -> bool:
        if self.op == "==" and not isinstance(self.value, float):
            return measured == self.value and type(measured) is type(self.value)
        if isinstance(measured, bool) or not isinstance(measured, (int, float)) or math.isnan(measured):
            return False
        return OPERATORS[self.op](measured, self.value)

    def __str__(self) -> str:
        return f"{self.op} {self.value}" if self.op != "==" or isinstance(self.value, float) else f"== {self.value!r}"


@dataclass(frozen=True)
class Check:
    name: str
    cases: list[Case]
    expect: list[Expectation]


@dataclass(frozen=True)
class Verdict:
    """One case of one check: the expectations it violates and the values measured."""

    check: str
    case: Case
    violations: list[tuple[Expectation, Any]]
    status: str
    error: str | None
    measured: tuple[tuple[Expectation, Any], ...] = ()
    """Every expectation of the check with the value measured (those held too)."""

    @property
    def passed(self) -> bool:
        return not self.violations and self.status != "error"


def parse_expectation(metric: str, value: Any, where: str) -> Expectation:
    """One threshold, checked whole: a known metric, and a value of its kind (text metrics a
    string, `status` one of STATUSES; flags true or false; numbers a number or "OP NUMBER")."""
    if metric not in KNOWN:
        raise UserError(f"{where}: expect: unknown metric {metric!r}{did_you_mean(metric, sorted(KNOWN))} "
                        "(the metrics.json fields, e.g. fell, zmp_error_rms_m, zmp_margin_min_single_support_m)")
    w = f"{where}: expect: {metric}"
    if metric in TEXT_METRICS:
        if not isinstance(value, str):
            raise UserError(f"{w} must be a string, got {value!r}")
        return Expectation(metric, "==", one_of(value, w, STATUSES) if metric == "status" else value)
    if metric in FLAG_METRICS:
        if not isinstance(value, bool):
            raise UserError(f"{w} must be true or false, got {value!r}")
        return Expectation(metric, "==", value)
    if isinstance(value, str):
        m = _THRESHOLD.match(value)
        if m is None:
            raise UserError(f"{w} = {value!r} is not \"OP NUMBER\" with OP one of {', '.join(OPERATORS)}"
                            f"{_closest_threshold(value)}")
        return Expectation(metric, m.group(1), float(m.group(2)))
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UserError(f"{w} must be a number or \"OP NUMBER\", got {value!r}")
    return Expectation(metric, "==", float(value))


_REVERSED = {"=>": ">=", "=<": "<=", "=": "==", "!=": "==", "≤": "<=", "≥": ">="}
"""Operators as people mistype them, and the one they mean; anything else: an upper bound."""


def _closest_threshold(value: str) -> str:
    """' (did you mean "<= 0.01"?)' for a threshold with a number in it, else an example."""
    m = re.match(r"^\s*([^\d\s.+-]*)\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$", value)
    if m is None:
        return ' (e.g. "<= 0.02")'
    op = _REVERSED.get(m.group(1), "<=")
    return f' (did you mean "{op} {m.group(2)}"?)'


def read_suite(path: Path | str) -> list[Check]:
    """The checks of a suite file, every case validated (UserError naming the check and the key)."""
    return suite_checks(read_toml(path, "suite file"), str(path))


def suite_checks(data: Mapping[str, Any], path: str) -> list[Check]:
    """The checks of a parsed suite table (`path`: where it comes from, for errors)."""
    check_keys(data, ("base", "check"), str(path))
    if not isinstance(data.get("base", {}), dict):
        raise UserError(f"{path}: base must be a table ([base]), got {data['base']!r}")
    base = table(data.get("base", {}), f"{path}: base")
    checks = data.get("check")
    if not isinstance(checks, list) or not checks or not all(isinstance(c, dict) for c in checks):
        raise UserError(f"{path}: no checks (give one or more [[check]] tables)")
    out = []
    for i, check_table in enumerate(checks, 1):
        name = check_table.get("name", f"check {i}")
        where = f"{path}: check {name!r}"
        expect = check_table.get("expect")
        if not isinstance(expect, dict) or not expect:
            raise UserError(f"{where}: no expect table")
        grid = {k: v for k, v in check_table.items() if k not in ("name", "expect")}
        cases = expand(base, grid, [], where).cases if grid else expand(base, {}, [{}], where).cases
        out.append(Check(str(name), cases, [parse_expectation(k, v, where) for k, v in expect.items()]))
    return out


def suite_sweep(checks: list[Check]) -> Sweep:
    """Every case of the suite once (a case in two checks runs once)."""
    cases = list({c.case_id: c for check in checks for c in check.cases}.values())
    keys = list(dict.fromkeys(k for c in cases for k in c.swept))
    return Sweep(cases=cases, swept_keys=keys)


def judge(checks: list[Check], rows: Mapping[str, Mapping[str, Any]]) -> list[Verdict]:
    """Each case of each check against its expectations, from the rows by case id."""
    verdicts = []
    for check in checks:
        for case in check.cases:
            row = rows.get(case.case_id, {"status": "error", "error": "no result"})
            measured = tuple((e, row.get(e.metric)) for e in check.expect)
            bad = [(e, m) for e, m in measured if not e.holds(m)]
            verdicts.append(Verdict(check.name, case, bad, row["status"], row.get("error"), measured))
    return verdicts
