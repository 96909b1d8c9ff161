"""The MuJoCo model of a robot description in its world: the robot's spec (`robot_spec`) with the
world attached beside it (`world.mujoco_world`) and a `stand` keyframe (the nominal posture,
soles on the ground, sole midpoint at the origin), compiled.

The physics options (`MjOptions`) and the mass scaling are applied to the compiled model
(`mj_options`); the compiled model before them is cached on disk (`model_cache`), since the
compile (the visual meshes) costs several times a cached load (results/bench.md). Its key has
two parts, each from its own concept: the robot's (`cache_key`: the description, the URDF text
and meshes, the robot builder's sources) and the world's (`mujoco_world.world_cache_key_parts`);
a new world recompiles the robot once and shares nothing of the robot's key.
"""

from __future__ import annotations

import dataclasses
import hashlib
import platform
import re

import mujoco
import numpy as np

from humanoid_walk import __version__
from humanoid_walk.errors import UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot import (
    inertia_fixes,
    mesh_conversion,
    mj_meshes,
    mj_robot_model,
    mj_sensors,
    model_cache,
    robot_spec,
    servos,
    urdf_inertia,
    urdf_model,
)
from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.robot.mj_options import MjOptions, apply_options, check_options
from humanoid_walk.robot.mj_robot_model import KEY_STAND, MjRobotModel, robot_model, set_stand_key
from humanoid_walk.robot.model_cache import source_digest
from humanoid_walk.world.mujoco_world import add_world, world_cache_key_parts
from humanoid_walk.world.world import FLAT_FLOOR, World


def build_mj_model(desc: RobotDescription, options: MjOptions | None = None,
                   mass_scale: float = 1.0, *, world: World = FLAT_FLOOR, cache: bool = True) -> MjRobotModel:
    """Build and compile the simulation model of `desc` in `world` (see the module docstring).

    mass_scale multiplies every body's mass and inertia of the compiled model (model-error
    studies: the simulated robot is heavier or lighter than the one the controller knows).

    The compiled model before the options and the mass scaling (which do not change what the
    compiler produces) is kept in `model_cache` under a digest of its inputs (`scene_cache_key`);
    a hit costs a file load instead of the compile. Both ways end in the same `apply_options` +
    `robot_model`, and the cached file is the freshly compiled model itself, so a hit gives the
    identical model. `cache=False` neither reads nor writes the cache.
    """
    options = options or MjOptions()
    check_options(options, mass_scale)
    text = _mujoco_urdf_text(desc)
    path = (model_cache.entry_path(f"{desc.name}-mujoco", scene_cache_key(cache_key(desc, text), world), ".mjb")
            if cache else None)
    m = model_cache.load_model(path)
    if m is not None:
        try:
            robot_model(m, desc, options, 1.0, world)  # the file is what it claims to be
        except Exception:  # a foreign or damaged file that MuJoCo still loaded: rebuild it
            m = None
    if m is None:
        m = _compile(desc, text, world)
        set_stand_key(robot_model(m, desc, options, 1.0, world))
        if path is not None:
            model_cache.save_model(m, path)
    apply_options(m, options, mass_scale)
    return robot_model(m, desc, options, mass_scale, world)


CACHE_SCHEMA = 3
"""Bump when `_compile` / `set_stand_key` change what they produce (the builder modules' text is
part of the key as well, so an edit there without a bump still misses)."""


_BUILDER_MODULES = (inertia_fixes, mj_meshes, mj_robot_model, mj_sensors, robot_spec, servos, urdf_inertia,
                    urdf_model)
"""The modules whose code the compiled model depends on (urdf_model: the URDF reader the inertia
checks parse with)."""


def cache_key(desc: RobotDescription, urdf_text: str) -> str:
    """The robot's part of the key: a digest of everything the robot's spec is made of, the
    description (not its file path), the URDF text MuJoCo parses, the meshes it names (path,
    size, mtime), the builder's sources, the MuJoCo and package versions, the machine type."""
    content = dataclasses.asdict(desc)
    content.pop("source", None)
    meshes = sorted(set(_MESH_FILE.findall(urdf_text)))
    return model_cache.digest({
        "schema": CACHE_SCHEMA,
        "builder": [source_digest(mod.__file__) for mod in _BUILDER_MODULES] + [source_digest(__file__)],
        "mujoco": mujoco.__version__,
        "humanoid_walk": __version__,
        "machine": platform.machine(),
        "desc": content,
        "urdf": hashlib.blake2b(urdf_text.encode(), digest_size=20).hexdigest(),
        "meshes": [model_cache.file_stamp(p) for p in meshes],
        "mesh_conversion": [mesh_conversion.RULES_VERSION, source_digest(mesh_conversion.__file__)],
    })


def scene_cache_key(robot_key: str, world: World) -> str:
    """The compiled scene's key: the robot's key and the world's parts."""
    return model_cache.digest({"robot": robot_key, "world": world_cache_key_parts(world)})




_MESH_FILE = re.compile(r"""<mesh\b[^>]*?\bfilename\s*=\s*["']([^"']+)["']""")


def _mujoco_urdf_text(desc: RobotDescription) -> str:
    """`robots.urdf_text` with the compiler element that keeps the visual meshes."""
    text, n = re.subn(r"(<robot\b[^>]*>)",
                      r'\1<mujoco><compiler discardvisual="false" strippath="false"/></mujoco>',
                      robots.urdf_text(desc), count=1)
    if n != 1:
        raise UserError(f"{desc.urdf!r}: no <robot> element")
    return text


def _compile(desc: RobotDescription, text: str, world: World) -> mujoco.MjModel:
    """The robot's spec with the world attached and a zero `stand` keyframe (`set_stand_key`
    fills it in), compiled with MuJoCo's default options."""
    spec, n_servos = robot_spec.robot_spec(desc, text)
    add_world(spec, world)
    spec.add_key(name=KEY_STAND, qpos=np.zeros(7 + n_servos), ctrl=np.zeros(n_servos))
    try:
        return spec.compile()
    except ValueError as exc:
        raise UserError(f"{desc.name}: the MuJoCo model does not compile: {exc}") from None
