"""Points of a URDF link's collision (or visual) geometry, for the extent of a foot: a box's eight corners, a
sphere's six extreme points, two rings of 16 points for a cylinder, a mesh's vertices.

A mesh file that cannot be read gives no points (it is then no foot geometry); Collada is read
as the MuJoCo loader reads it (`mesh_conversion`), other formats with trimesh.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from humanoid_walk.robot import mesh_conversion
from humanoid_walk.robot import robot_data_files as erd
from humanoid_walk.robot.urdf_model import Shape, UrdfModel, not_rotating


def rigid_collision_points(model: UrdfModel, link: str, folder: Path) -> list[np.ndarray]:
    """Points (one N x 3 array per shape, in `link`'s frame) of the collision shapes of `link` and
    of every link hanging from it through joints that do not rotate (at zero angles). `folder`:
    the URDF's folder, against which relative mesh file names and its own package are read."""
    return rigid_shape_points(model, link, folder, "collision")


def rigid_shape_points(model: UrdfModel, link: str, folder: Path, which: str) -> list[np.ndarray]:
    """`rigid_collision_points` for the shapes `which` names: "collision" or "visual"."""
    out = []
    for name, t in model.rigid_subtree(link, not_rotating):
        lk = model.links[name]
        for shape in lk.collisions if which == "collision" else lk.visuals:
            pts = shape_points(shape, folder)
            if pts is not None and len(pts):
                o = t @ shape.origin
                out.append(pts @ o[:3, :3].T + o[:3, 3])
    return out


def foot_points(model: UrdfModel, link: str, folder: Path) -> tuple[list[np.ndarray], str]:
    """The points of the foot rigid group under `link` and which geometry gave them: its
    collision geometry, else its visual geometry (a mesh's vertices), else none ("")."""
    for which in ("collision", "visual"):
        pts = rigid_shape_points(model, link, folder, which)
        if pts:
            return pts, which
    return [], ""


def shape_points(shape: Shape, folder: Path) -> np.ndarray | None:
    """The points of one shape in its own frame (None for no geometry or an unreadable mesh)."""
    if shape.kind == "box":
        s = np.array(shape.size_m) / 2
        return np.array([[sx, sy, sz] for sx in (-s[0], s[0]) for sy in (-s[1], s[1]) for sz in (-s[2], s[2])])
    if shape.kind == "sphere":
        r = shape.size_m[0]
        return np.array([[0, 0, -r], [r, 0, 0], [-r, 0, 0], [0, r, 0], [0, -r, 0], [0, 0, r]])
    if shape.kind == "cylinder":
        r, h = shape.size_m[0], shape.size_m[1] / 2
        ang = np.linspace(0, 2 * math.pi, 16, endpoint=False)
        ring = np.stack([r * np.cos(ang), r * np.sin(ang)], axis=1)
        return np.vstack([np.column_stack([ring, np.full(16, z)]) for z in (-h, h)])
    if shape.kind == "mesh":
        return mesh_vertices(shape, folder)
    return None


def mesh_vertices(shape: Shape, folder: Path) -> np.ndarray | None:
    """A mesh shape's vertices times its scale (None if the file cannot be read)."""
    name = shape.mesh_file
    path = erd.resolve_package_uri(name, folder) if name.startswith("package:") else Path(name)
    if not path.is_absolute():
        path = folder / path
    scale = np.array(shape.mesh_scale)
    try:
        if mesh_conversion.needs_conversion(path):
            v, _ = mesh_conversion.collada_vertices_faces(path)
        else:
            import trimesh

            v = np.asarray(trimesh.load(str(path), force="mesh", process=False).vertices, dtype=float)
    except Exception:  # an unreadable mesh is no foot geometry
        return None
    return v * scale
