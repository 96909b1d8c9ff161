"""The world built into a MuJoCo scene with `MjSpec`, beside the robot.

`add_world(spec, world)` attaches, under the name prefix `scene/`, the scene file (materials,
lights, cameras, the `<visual>` settings) and the world's geoms: the floor plane and one box per
terrain solid (`Terrain.solids`, named `scene/terrain/<solid name>`, with the floor's contact
parameters and the scene file's `terrain` materials, alternating so that treads read apart). Every
world geom collides with the robot's foot boxes and with nothing else (contype 0 /
conaffinity 1 against the feet's 1 / 0), so a contact of a foot is always a foot against the
world, whatever world geom it touches.

The compiled order is the one a robot model had when the floor was part of its scene file: the
world's geoms belong to MuJoCo's world body, which comes first.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import mujoco
import numpy as np

from humanoid_walk.paths import models_dir
from humanoid_walk.world import terrain as terrain_module
from humanoid_walk.world.terrain import Solid
from humanoid_walk.world.world import World

PREFIX = "scene/"


_SOURCE = Path(__file__).read_bytes()
"""This builder's source (a part of the key of the scenes it builds), read at import."""


_TERRAIN_SOURCE = Path(terrain_module.__file__).read_bytes()
"""The source of the terrain's solids (a part of the key of a scene with terrain)."""


FLOOR_GEOM = PREFIX + "floor"


TERRAIN_PREFIX = "terrain/"
"""Terrain geoms are named `scene/terrain/<solid name>`."""


TERRAIN_MATERIALS = ("terrain", "terrain_alt")
"""The scene file's materials of the terrain solids, alternating from one solid to the next."""


WORLD_CONTYPE, WORLD_CONAFFINITY = 0, 1
"""Collision bits of every world geom (the foot boxes have 1 / 0)."""


def scene_path(world: World) -> Path:
    return models_dir() / world.scene_file


def add_world(spec: mujoco.MjSpec, world: World) -> None:
    """Attach the world's scene and geoms to `spec`'s world body (see the module docstring)."""
    scene = mujoco.MjSpec.from_file(str(scene_path(world)))
    _add_floor(scene, world)
    _add_terrain(scene, world)
    _copy_visual(spec, scene)
    spec.attach(scene, frame=spec.worldbody.add_frame(), prefix=PREFIX)


def _add_floor(scene: mujoco.MjSpec, world: World) -> None:
    """The floor: an infinite plane at the world's floor height (size 0 0: infinite; 0.05 is the
    grid spacing of its rendering), textured by the scene file's `floor` material."""
    c = world.contact
    scene.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05],
        pos=[0.0, 0.0, world.floor_height_m], material="floor",
        contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY, condim=c.condim, friction=list(c.friction), group=0,
    )


def _add_terrain(scene: mujoco.MjSpec, world: World) -> None:
    """Every terrain solid as a box geom with the floor's contact parameters (a slope's column
    takes its slab's material)."""
    c = world.contact
    k = -1
    for solid in world.terrain.solids():
        k += not solid.name.endswith(".base")
        scene.worldbody.add_geom(
            name=TERRAIN_PREFIX + solid.name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(solid.half_size_m),
            pos=list(solid.center_m), quat=solid_quat(solid), material=TERRAIN_MATERIALS[k % 2],
            contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY, condim=c.condim, friction=list(c.friction), group=0,
        )


def solid_quat(solid: Solid) -> list[float]:
    """MuJoCo's (w, x, y, z) quaternion of a solid's rotation Rz(yaw) Ry(pitch)."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, solid.rotation().ravel())
    return q.tolist()


def _copy_visual(dst: mujoco.MjSpec, src: mujoco.MjSpec) -> None:
    """The scene file's `<visual>` settings (headlight, offscreen size, shadows) into `dst`."""
    for part in ("global_", "headlight", "map", "quality", "rgba", "scale"):
        a, b = getattr(dst.visual, part), getattr(src.visual, part)
        for attr in dir(b):
            if not attr.startswith("_"):
                try:
                    setattr(a, attr, getattr(b, attr))
                except (AttributeError, TypeError):
                    pass


def world_cache_key_parts(world: World) -> dict:
    """Everything `add_world` reads: the description, the scene file's text, this builder's
    source and, with terrain, the source of its solids (a part of a compiled scene's cache key)."""
    parts = {
        "world": world.description(),
        "scene": scene_path(world).read_text(),
        "builder": hashlib.blake2b(_SOURCE, digest_size=16).hexdigest(),
    }
    if not world.terrain.is_flat:
        parts["terrain"] = hashlib.blake2b(_TERRAIN_SOURCE, digest_size=16).hexdigest()
    return parts
