"""The rule of every value of a terrain element, written once: the scenario file's parser checks
the values it reads with them (naming the file), and `Terrain` checks the elements it is built
from with them (naming the element), so a terrain made in code is held to the file's rules.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from humanoid_walk import validators as v
from humanoid_walk.errors import UserError

MAX_SLOPE_DEG = 45.0
"""A slope's angle is below this in magnitude (steeper is a wall, not a walking surface)."""


def nonzero(value: Any, where: str) -> float:
    """A finite number other than 0."""
    x = v.number(value, where)
    if x == 0.0:
        raise UserError(f"{where} must not be 0, got {value!r}")
    return x


def count(value: Any, where: str) -> int:
    """An integer >= 1."""
    return v.integer(value, where, minimum=1)


def angle(value: Any, where: str) -> float:
    """A slope angle in degrees, |angle| < `MAX_SLOPE_DEG`."""
    return v.in_range(value, where, -MAX_SLOPE_DEG, MAX_SLOPE_DEG)


def point_xy(value: Any, where: str) -> tuple[float, float]:
    """A list of two finite numbers."""
    x, y = v.numbers(value, where, 2)
    return x, y


def size_xy(value: Any, where: str) -> tuple[float, float]:
    """A list of two numbers > 0."""
    x, y = v.numbers(value, where, 2)
    return v.positive(x, f"{where}[0]"), v.positive(y, f"{where}[1]")


RULES: dict[str, dict[str, v.Rule]] = {
    "Stairs": {"start_x_m": v.number, "rise_m": nonzero, "tread_m": v.positive, "count": count,
               "width_m": v.positive, "landing_m": v.non_negative},
    "Slope": {"start_x_m": v.number, "length_m": v.positive, "angle_deg": angle, "width_m": v.positive,
              "landing_m": v.non_negative},
    "Box": {"center_xy_m": point_xy, "size_xy_m": size_xy, "top_z_m": v.number, "yaw_deg": v.number},
}
"""Per element class name, the rule of each field (every field has one)."""


def check_element(element: Any, where: str) -> None:
    """Every field of a terrain element against its rule ("WHERE.key must be ..., got ...")."""
    rules = RULES[type(element).__name__]
    for f in dataclasses.fields(element):
        rules[f.name](getattr(element, f.name), f"{where}.{f.name}")
