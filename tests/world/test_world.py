"""The world description: a flat floor, its height under any point, its checks."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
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
