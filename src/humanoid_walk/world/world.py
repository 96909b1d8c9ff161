"""The world description: what the robot stands on, independent of any robot.

A floor, the plane z = `floor_height_m` (metres, world frame), with its MuJoCo contact parameters,
and on it the terrain (`terrain.Terrain`: stairs, slopes, boxes; none by default), whose solids
share the floor's contact parameters and whose surface is the ground height. The scene file
(`models/scene.xml`) adds what only the pictures see: the materials, the lights and the cameras.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from humanoid_walk.errors import UserError
from humanoid_walk.world.terrain import Terrain


@dataclass(frozen=True)
class FloorContact:
    """MuJoCo contact parameters of the floor (the foot boxes bring their own; MuJoCo combines
    the two geoms' values, the maximum friction of each kind)."""

    friction: tuple[float, float, float] = (1.0, 0.01, 0.0001)
    """Sliding, torsional and rolling friction coefficients."""
    condim: int = 3
    """Contact dimensionality: 3 = normal force and tangential friction."""


@dataclass(frozen=True)
class World:
    """A floor at `floor_height_m` with `contact`, the terrain on it, and the scene file of lights
    and cameras (a name in `models/`). A terrain stands on the floor z = 0 (its heights are world
    heights), so a world with terrain has its floor there."""

    floor_height_m: float = 0.0
    contact: FloorContact = FloorContact()
    scene_file: str = "scene.xml"
    terrain: Terrain = Terrain()

    def __post_init__(self) -> None:
        if not (abs(self.floor_height_m) < 1e3):
            raise UserError(f"floor height must be a finite number of metres, got {self.floor_height_m}")
        if self.contact.condim not in (1, 3, 4, 6):
            raise UserError(f"floor condim must be 1, 3, 4 or 6, got {self.contact.condim}")
        if not isinstance(self.terrain, Terrain):
            raise TypeError(f"World.terrain must be a Terrain, got {self.terrain!r}")
        if not self.terrain.is_flat and self.floor_height_m != 0.0:
            raise UserError(f"a world with terrain has its floor at z = 0, got floor height {self.floor_height_m}")

    def ground_height_m(self, x_m: float, y_m: float) -> float:
        """Height of the ground under the point (x, y), metres, world frame: the terrain's
        surface, or the floor where there is none."""
        if self.terrain.is_flat:
            return self.floor_height_m
        return self.terrain.height_m(x_m, y_m)

    def description(self) -> dict:
        """The description as plain data (a cache key part, a run's metadata); the terrain only
        when there is one, so a flat world's description is the one it had before terrain."""
        out = {"floor_height_m": self.floor_height_m, "contact": dataclasses.asdict(self.contact),
               "scene_file": self.scene_file}
        if not self.terrain.is_flat:
            out["terrain"] = self.terrain.description()
        return out


FLAT_FLOOR = World()
"""The world of every run today: the floor z = 0."""
