"""The world description: what the robot stands on, independent of any robot.

Today one element, a flat floor: the plane z = `floor_height_m` (metres, world frame) with its
MuJoCo contact parameters. The scene file (`models/scene.xml`) adds what only the pictures see:
the floor's material, the lights and the cameras. A terrain element would add its geometry here
and its height to `ground_height_m`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from humanoid_walk.errors import UserError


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
    """A flat floor at `floor_height_m` with `contact`, and the scene file of lights and cameras
    (a name in `models/`)."""

    floor_height_m: float = 0.0
    contact: FloorContact = FloorContact()
    scene_file: str = "scene.xml"

    def __post_init__(self) -> None:
        if not (abs(self.floor_height_m) < 1e3):
            raise UserError(f"floor height must be a finite number of metres, got {self.floor_height_m}")
        if self.contact.condim not in (1, 3, 4, 6):
            raise UserError(f"floor condim must be 1, 3, 4 or 6, got {self.contact.condim}")

    def ground_height_m(self, x_m: float, y_m: float) -> float:
        """Height of the ground under the point (x, y), metres, world frame."""
        return self.floor_height_m

    def description(self) -> dict:
        """The description as plain data (a cache key part, a run's metadata)."""
        return dataclasses.asdict(self)


FLAT_FLOOR = World()
"""The world of every run today: the floor z = 0."""
