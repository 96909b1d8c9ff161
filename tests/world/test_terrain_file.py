"""The scenario file's `[terrain]` table: the elements it reads, and one line naming each mistake."""

from __future__ import annotations

import tomllib

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.world.terrain import Box, Slope, Stairs, Terrain
from humanoid_walk.world.terrain_file import terrain_from_dict

WHERE = "scenario 'x'"

ISSUE_EXAMPLE = """
[[terrain.stairs]]
start_x_m = 0.45
rise_m = 0.15
tread_m = 0.30
count = 6
width_m = 2.0
landing_m = 1.0
[[terrain.slope]]
start_x_m = 3.0
length_m = 2.0
angle_deg = 10.0
landing_m = 1.0
[[terrain.box]]
center_xy_m = [1.2, 1.5]
size_xy_m = [0.26, 0.18]
top_z_m = 0.05
yaw_deg = 0.0
"""


def _read(text: str) -> Terrain:
    return terrain_from_dict(tomllib.loads(text)["terrain"], WHERE)


def test_the_issue_example_reads_with_defaults():
    t = _read(ISSUE_EXAMPLE)
    assert t == Terrain(stairs=(Stairs(0.45, 0.15, 0.3, 6),), slopes=(Slope(3.0, 2.0, 10.0),),
                        boxes=(Box((1.2, 1.5), (0.26, 0.18), 0.05),))
    assert isinstance(t.stairs[0].rise_m, float) and t.stairs[0].count == 6
    assert t.surface_at(3.5, 0.0).patch == "slope[0]" and t.surface_at(3.0 - 1e-3, 0.0).z_m == pytest.approx(0.9)


def test_no_terrain_and_an_empty_table_are_the_floor():
    assert terrain_from_dict(None, WHERE).is_flat
    assert terrain_from_dict({}, WHERE) == Terrain()
    assert terrain_from_dict({"stairs": []}, WHERE) == Terrain()


def test_integers_are_read_as_numbers():
    t = terrain_from_dict({"box": [{"center_xy_m": [1, 0], "size_xy_m": [1, 1], "top_z_m": 1}]}, WHERE)
    assert t.boxes[0] == Box((1.0, 0.0), (1.0, 1.0), 1.0) and isinstance(t.boxes[0].top_z_m, float)


STAIRS = {"start_x_m": 0.5, "rise_m": 0.15, "tread_m": 0.3, "count": 3}
SLOPE = {"start_x_m": 0.5, "length_m": 2.0, "angle_deg": 10.0}
BOX = {"center_xy_m": [1.0, 0.0], "size_xy_m": [0.3, 0.2], "top_z_m": 0.05}


def _with(base: dict, **changes) -> dict:
    out = dict(base)
    for key, value in changes.items():
        if value is None:
            del out[key]
        else:
            out[key] = value
    return out


@pytest.mark.parametrize("data, message", [
    (3, r"scenario 'x': terrain must be a table .*got 3"),
    ({"stair": [STAIRS]}, r"scenario 'x': terrain: unknown key 'stair' \(did you mean 'stairs'\?\) "
                          r"\(known: stairs, slope, box\)"),
    ({"slopes": [SLOPE]}, r"unknown key 'slopes' \(did you mean 'slope'\?\)"),
    ({"stairs": STAIRS}, r"scenario 'x': terrain.stairs must be an array of tables \(\[\[terrain.stairs\]\]\)"),
    ({"stairs": [_with(STAIRS, tread_m=-0.3)]}, r"^scenario 'x': terrain.stairs\[0\].tread_m must be > 0, got -0.3$"),
    ({"stairs": [STAIRS, _with(STAIRS, start_x_m=3.0, tread=0.3)]},
     r"scenario 'x': terrain.stairs\[1\]: unknown key 'tread' \(did you mean 'tread_m'\?\)"),
    ({"stairs": [_with(STAIRS, count=None)]}, r"scenario 'x': terrain.stairs\[0\]: missing key 'count'"),
    ({"stairs": [_with(STAIRS, count=2.5)]}, r"terrain.stairs\[0\].count must be an integer >= 1, got 2.5"),
    ({"stairs": [_with(STAIRS, count=0)]}, r"terrain.stairs\[0\].count must be an integer >= 1, got 0"),
    ({"stairs": [_with(STAIRS, rise_m=0)]}, r"terrain.stairs\[0\].rise_m must not be 0, got 0"),
    ({"stairs": [_with(STAIRS, rise_m=float("nan"))]}, r"terrain.stairs\[0\].rise_m must be finite, got nan"),
    ({"stairs": [_with(STAIRS, width_m=0.0)]}, r"terrain.stairs\[0\].width_m must be > 0, got 0.0"),
    ({"stairs": [_with(STAIRS, landing_m=-1)]}, r"terrain.stairs\[0\].landing_m must be >= 0, got -1"),
    ({"stairs": [_with(STAIRS, start_x_m="0.5")]}, r"terrain.stairs\[0\].start_x_m must be a number, got '0.5'"),
    ({"slope": [_with(SLOPE, length_m=0)]}, r"terrain.slope\[0\].length_m must be > 0, got 0"),
    ({"slope": [_with(SLOPE, angle_deg=-50.0)]}, r"terrain.slope\[0\].angle_deg must be > -45 and < 45, got -50.0"),
    ({"slope": [_with(SLOPE, angle_deg=float("inf"))]}, r"terrain.slope\[0\].angle_deg must be finite, got inf"),
    ({"box": [_with(BOX, size_xy_m=[0.3, -0.2])]}, r"terrain.box\[0\].size_xy_m\[1\] must be > 0, got -0.2"),
    ({"box": [_with(BOX, center_xy_m=[1.0])]},
     r"terrain.box\[0\].center_xy_m must be a list of 2 numbers, got \[1.0\]"),
    ({"box": [_with(BOX, yaw_deg=True)]}, r"terrain.box\[0\].yaw_deg must be a number, got True"),
    ({"stairs": [STAIRS, _with(STAIRS, start_x_m=1.5)]},
     r"^scenario 'x': terrain.stairs\[1\] starts at x = 1.5 m, before the end of terrain.stairs\[0\]'s landing at "
     r"x = 2.1 m: profile elements must not overlap$"),
    ({"stairs": [STAIRS], "slope": [_with(SLOPE, start_x_m=2.0)]},
     r"scenario 'x': terrain.slope\[0\] starts at x = 2 m, before the end of terrain.stairs\[0\]'s landing"),
    ({"box": [BOX, _with(BOX, center_xy_m=[1.2, 0.1])]}, r"^scenario 'x': terrain.box\[1\] overlaps terrain.box\[0\]$"),
    ({"stairs": [STAIRS], "box": [_with(BOX, top_z_m=0.3)]},
     r"^scenario 'x': terrain.box\[0\].top_z_m = 0.3 is buried: not above stairs\[0\].tread\[1\] at z = 0.3 m "
     r"under its centre$"),
    ({"stairs": [_with(STAIRS, rise_m=-0.15)]},
     r"^scenario 'x': terrain.stairs\[0\] goes below the floor: stairs\[0\].tread\[0\] reaches z = -0.15 m$"),
])
def test_each_mistake_is_one_line_naming_it(data, message):
    with pytest.raises(UserError, match=message) as info:
        terrain_from_dict(data, WHERE)
    assert "\n" not in str(info.value)
