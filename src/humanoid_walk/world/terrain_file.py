"""The `[terrain]` table of a scenario file, read into a `Terrain`.

    [[terrain.stairs]]   start_x_m, rise_m, tread_m, count; width_m = 2.0, landing_m = 1.0
    [[terrain.slope]]    start_x_m, length_m, angle_deg; width_m = 2.0, landing_m = 1.0
    [[terrain.box]]      center_xy_m, size_xy_m, top_z_m; yaw_deg = 0.0

Each value is checked by its rule (`terrain_rules`) and the whole by `Terrain` (overlaps, buried
boxes, heights below the floor); every mistake is one UserError line naming the file, the element
and the key: "scenario 'x': terrain.stairs[0].tread_m must be > 0, got -0.3".
"""

from __future__ import annotations

import dataclasses
from typing import Any

from humanoid_walk.errors import UserError
from humanoid_walk.validators import check_keys, require
from humanoid_walk.world.terrain import Box, Slope, Stairs, Terrain
from humanoid_walk.world.terrain_rules import RULES

KINDS: dict[str, type] = {"stairs": Stairs, "slope": Slope, "box": Box}
"""The arrays of tables of `[terrain]` and the element each one holds."""


def terrain_from_dict(data: Any, where: str) -> Terrain:
    """The terrain of a scenario file's `terrain` value (None: no terrain, the flat floor);
    `where` names the file ("scenario 'stairs-up'")."""
    if data is None:
        return Terrain()
    if not isinstance(data, dict):
        raise UserError(f"{where}: terrain must be a table ([[terrain.stairs]], [[terrain.slope]], "
                        f"[[terrain.box]]), got {data!r}")
    check_keys(data, KINDS, f"{where}: terrain")
    elements = {kind: _elements(data.get(kind, []), kind, where) for kind in KINDS}
    try:
        return Terrain(stairs=elements["stairs"], slopes=elements["slope"], boxes=elements["box"])
    except UserError as exc:
        raise UserError(f"{where}: {exc}") from None


def _elements(items: Any, kind: str, where: str) -> tuple[Any, ...]:
    """The elements of one array of tables (`[[terrain.KIND]]`)."""
    if not isinstance(items, list) or not all(isinstance(item, dict) for item in items):
        raise UserError(f"{where}: terrain.{kind} must be an array of tables ([[terrain.{kind}]]), got {items!r}")
    return tuple(_element(item, KINDS[kind], f"{where}: terrain.{kind}[{i}]") for i, item in enumerate(items))


def _element(item: dict, cls: type, where: str) -> Any:
    """One element from its table: known keys, the required ones present, each value by its rule."""
    fields = dataclasses.fields(cls)
    check_keys(item, [f.name for f in fields], where)
    require(item, [f.name for f in fields if f.default is dataclasses.MISSING], where)
    rules = RULES[cls.__name__]
    return cls(**{key: rules[key](value, f"{where}.{key}") for key, value in item.items()})
