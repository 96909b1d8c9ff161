"""The world description: a floor and its terrain, the height under any point, its checks."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.world.terrain import Stairs, Terrain
from humanoid_walk.world.world import FLAT_FLOOR, FloorContact, World


def test_the_flat_floor_is_at_zero_everywhere():
    assert FLAT_FLOOR.floor_height_m == 0.0
    for x, y in ((0.0, 0.0), (12.5, -3.0), (-100.0, 40.0)):
        assert FLAT_FLOOR.ground_height_m(x, y) == 0.0
    assert World(floor_height_m=0.25).ground_height_m(3.0, -1.0) == 0.25


def test_the_description_is_plain_data():
    d = World(floor_height_m=-0.1, contact=FloorContact(friction=(0.8, 0.01, 0.0001))).description()
    assert d == {"floor_height_m": -0.1, "contact": {"friction": (0.8, 0.01, 0.0001), "condim": 3},
                 "scene_file": "scene.xml"}


def test_bad_values_name_themselves():
    with pytest.raises(UserError, match="floor height .* nan"):
        World(floor_height_m=float("nan"))
    with pytest.raises(UserError, match="condim must be 1, 3, 4 or 6, got 2"):
        World(contact=FloorContact(condim=2))


STEP = Terrain(stairs=(Stairs(start_x_m=0.5, rise_m=0.1, tread_m=0.3, count=2),))


def test_the_ground_is_the_terrain_surface():
    world = World(terrain=STEP)
    assert world.ground_height_m(0.4, 0.0) == 0.0
    assert world.ground_height_m(0.6, 0.0) == pytest.approx(0.1)
    assert world.ground_height_m(5.0, 0.0) == pytest.approx(0.2)
    assert world.ground_height_m(5.0, 3.0) == 0.0  # beside the stairs


def test_a_flat_world_describes_itself_as_before_terrain_and_a_terrain_adds_itself():
    assert FLAT_FLOOR.description() == World(terrain=Terrain()).description()
    assert "terrain" not in FLAT_FLOOR.description()
    d = World(terrain=STEP).description()
    assert d["terrain"] == {"stairs": [{"start_x_m": 0.5, "rise_m": 0.1, "tread_m": 0.3, "count": 2, "width_m": 2.0,
                                        "landing_m": 1.0}], "slopes": [], "boxes": []}
    assert {k: v for k, v in d.items() if k != "terrain"} == FLAT_FLOOR.description()


def test_a_world_with_terrain_has_its_floor_at_zero():
    with pytest.raises(UserError, match="a world with terrain has its floor at z = 0, got floor height 0.2"):
        World(floor_height_m=0.2, terrain=STEP)
