"""What `humanoid-walk tune` searches: each parameter's range, derived from the robot file's own
values, and how a set of values becomes a robot table and a run's stabilizer gains.

The parameters: the walking timing (`walk.single_support_s`, `walk.double_support_s`), the LIPM's
CoM height (`walk.com_height_m`), the leg servos' stiffness and damping (`servo.kp_scale`,
`servo.kv_scale`: factors on every servo group that drives a leg joint, so the ratios between
groups stay as written) and the stabilizer's gains (`stabilizer.zmp_gain`, `stabilizer.dcm_gain`,
written into the robot file's own `[stabilizer]` table, which a run that leaves them unset uses).
Each range spans the robot's value (its `[stabilizer]` gain, else the built-in one), so the robot
as written is one point of the space. The robot file's `[tune]` table overrides a range
(`"walk.single_support_s" = [0.7, 1.1]`), fixes a value (`= 0.9`: set, not searched) or leaves a
parameter out (`= false`: kept as written).
"""

from __future__ import annotations

import copy
import fnmatch
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from humanoid_walk.config import ROBOT_STABILIZER_GAINS
from humanoid_walk.errors import UserError

COM_HEIGHT_HIGH = 1.06
"""Top of the CoM height's range, as a factor on the robot's `walk.com_height_m`. A draft sets that
3 % below its nominal posture's CoM, so a range ending at +3 % never lets the search straighten
the legs beyond the posture (Romeo's draft walked with its ankle pitch at its stop); a height the
legs cannot reach fails its trial (the IK or a fall), which the objective penalises."""


@dataclass(frozen=True)
class Param:
    """One searched parameter: its range, whether it is searched on a log scale, and the value the
    robot (or the run default) has."""

    name: str
    low: float
    high: float
    nominal: float
    log: bool = False


@dataclass(frozen=True)
class Space:
    """The searched parameters and the fixed ones (`[tune]` values set, not searched)."""

    params: tuple[Param, ...]
    fixed: dict[str, float]

    def nominal(self) -> dict[str, float]:
        """The robot as written, as values of the searched parameters."""
        return {p.name: p.nominal for p in self.params}


def derived_ranges(robot: Mapping[str, Any]) -> list[Param]:
    """Each parameter's range from the robot table's values (a parsed robot TOML)."""
    walk = robot["walk"]
    ss, ds, h = float(walk["single_support_s"]), float(walk["double_support_s"]), float(walk["com_height_m"])
    gains = {**ROBOT_STABILIZER_GAINS, **dict(robot.get("stabilizer", {}))}
    zmp, dcm = float(gains["zmp_gain"]), float(gains["dcm_gain"])
    return [
        Param("walk.single_support_s", round(0.75 * ss, 3), round(1.5 * ss, 3), ss),
        Param("walk.double_support_s", round(min(0.05, ds), 3), round(max(0.3, 2.0 * ds), 3), ds),
        Param("walk.com_height_m", round(0.95 * h, 4), round(COM_HEIGHT_HIGH * h, 4), h),
        Param("servo.kp_scale", 0.4, 2.5, 1.0, log=True),
        Param("servo.kv_scale", 0.4, 2.5, 1.0, log=True),
        Param("stabilizer.zmp_gain", 0.0, 1.2, zmp),
        Param("stabilizer.dcm_gain", 1.0, 3.0, dcm),
    ]


def search_space(robot: Mapping[str, Any], where: str = "robot file") -> Space:
    """The derived ranges with the robot table's `[tune]` overrides applied (UserError naming a
    bad key or value)."""
    params = {p.name: p for p in derived_ranges(robot)}
    fixed: dict[str, float] = {}
    for key, value in dict(robot.get("tune", {})).items():
        w = f"{where}: tune.{key}"
        if key not in params:
            raise UserError(f"{w}: unknown parameter (known: {', '.join(params)})")
        p = params[key]
        if value is False:
            del params[key]
        elif _is_number(value):
            fixed[key] = float(value)
            del params[key]
        elif isinstance(value, list) and len(value) == 2 and all(_is_number(v) for v in value) \
                and 0 <= value[0] < value[1]:
            params[key] = Param(key, float(value[0]), float(value[1]), min(max(p.nominal, value[0]), value[1]),
                                p.log and value[0] > 0)
        else:
            raise UserError(f"{w} = {value!r}: give [low, high] (0 <= low < high), a number (fixed) or false")
    return Space(tuple(params.values()), fixed)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def robot_with(robot: Mapping[str, Any], values: Mapping[str, float]) -> dict[str, Any]:
    """A copy of the robot table with the `walk.*`, `servo.*` and `stabilizer.*` values of
    `values` applied (the gains into its `[stabilizer]` table)."""
    out = copy.deepcopy(dict(robot))
    for key, v in values.items():
        table, _, name = key.partition(".")
        if table in ("walk", "stabilizer"):
            out.setdefault(table, {})[name] = round(float(v), 4)
    kp, kv = values.get("servo.kp_scale", 1.0), values.get("servo.kv_scale", 1.0)
    for group in leg_servo_groups(out):
        g = out["servo"][group]
        g["kp"], g["kv"] = round(float(g["kp"]) * kp, 1), round(float(g["kv"]) * kv, 2)
    return out


def stabilizer_values(values: Mapping[str, float]) -> dict[str, float]:
    """The stabilizer gains among `values` (dotted keys without the table): a trial's cases set
    them, so that they win over whatever the suite's cases took from the robot as written."""
    return {k.partition(".")[2]: round(float(v), 4) for k, v in values.items() if k.startswith("stabilizer.")}


def leg_servo_groups(robot: Mapping[str, Any]) -> list[str]:
    """The servo groups that drive a leg joint: for each leg joint the first group whose patterns
    match it (the description's rule)."""
    groups: list[str] = []
    for joint in robot["leg_joints"]:
        for name, g in robot["servo"].items():
            if any(fnmatch.fnmatchcase(joint, pat) for pat in g["joints"]):
                if name not in groups:
                    groups.append(name)
                break
    return groups
