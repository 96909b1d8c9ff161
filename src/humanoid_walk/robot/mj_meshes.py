"""The robot's meshes in its MuJoCo spec: only the visual ones stay (the URDF's collision geoms go:
Talos' interpenetrate at half-sitting; the foot boxes collide instead), each readable by MuJoCo
(Collada converted to STL once by `mesh_conversion`, unreadable ones dropped with a warning).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import mujoco

from humanoid_walk.errors import LoadWarning
from humanoid_walk.robot import mesh_conversion
from humanoid_walk.robot.description import RobotDescription

SHOWN_MAX = 3
"""Meshes named in the skipped-mesh warning; the rest are counted."""


def keep_visual_meshes(spec: mujoco.MjSpec, desc: RobotDescription) -> None:
    """Delete every colliding geom of the URDF and the meshes left unused, then make the rest
    readable (`readable_meshes`)."""
    for g in list(spec.geoms):
        if g.contype or g.conaffinity:
            spec.delete(g)
    used = {g.meshname for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)
    readable_meshes(spec, desc)


def readable_meshes(spec: mujoco.MjSpec, desc: RobotDescription) -> None:
    """Point every mesh MuJoCo cannot decode at its STL conversion; drop the meshes (and their
    visual geoms) that cannot be read, with one warning line naming them."""
    dropped = []
    for mesh in list(spec.meshes):
        path = Path(mesh.file)
        why = "" if path.is_file() else "file not found"
        if not why and mesh_conversion.needs_conversion(path):
            converted, why = mesh_conversion.convert_mesh(path)
            if converted is not None:
                mesh.file = str(converted)
        if why:
            dropped.append(f"{path.name} ({why})")
            for g in [g for g in spec.geoms if g.meshname == mesh.name]:
                spec.delete(g)
            spec.delete(mesh)
    if dropped:
        warnings.warn(f"{desc.name}: {len(dropped)} visual mesh(es) skipped: {shown_list(dropped)}", LoadWarning,
                      stacklevel=2)


def shown_list(items: list[str], shown: int = SHOWN_MAX) -> str:
    """The first `shown` items joined, then how many more (one readable warning line)."""
    more = f"; and {len(items) - shown} more" if len(items) > shown else ""
    return "; ".join(items[:shown]) + more
