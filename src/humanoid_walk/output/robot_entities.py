"""The robot in the recording: its drawn geoms as Rerun archetypes (static, each in its body's
frame), one Transform3D column per body (the body's world pose per tick), and the cameras'
framing from those poses. The geometry comes from `robot_scene` (no rerun there)."""

from __future__ import annotations

import numpy as np

from humanoid_walk.output.blueprint import Framing
from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.rerun_columns import time_column
from humanoid_walk.output.robot_scene import RobotScene, quat_xyzw


def _vertex_normals(verts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (unit; zero where a vertex has no face)."""
    idx = faces.astype(np.int64)
    tri = verts[idx]
    fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # length = twice the area
    corners = idx.ravel()
    normals = np.stack([np.bincount(corners, weights=np.repeat(fn[:, c], 3), minlength=len(verts))
                        for c in range(3)], axis=1)
    norm = np.linalg.norm(normals, axis=1, keepdims=True)
    return np.divide(normals, norm, out=np.zeros_like(normals), where=norm > 0)


def geom_archetypes(scene: RobotScene) -> list[tuple[str, object]]:
    """The robot's drawn geoms as (entity, Rerun archetype) (vertex normals computed, primitives
    solid), each in its body's frame: built while the run goes on, logged at its end."""
    solid = rr.components.FillMode.Solid
    out = []
    for shape in scene.geoms:
        fields = dict(shape.fields)
        if shape.archetype == "Mesh3D":
            fields["vertex_normals"] = _vertex_normals(fields["vertex_positions"].astype(float),
                                                       fields["triangle_indices"]).astype(np.float32)
        else:
            fields["fill_mode"] = solid
        out.append((shape.entity, getattr(rr, shape.archetype)(**fields)))
    return out


def log_robot_transforms(rec: rr.RecordingStream, scene: RobotScene, t_s: np.ndarray, pos: np.ndarray,
                         quat: np.ndarray) -> None:
    """One Transform3D column per body of `scene` at the times `t_s` (T,), s: pos (T, B, 3) m,
    quat (T, B, 4) wxyz; nothing for no tick."""
    if not len(t_s):
        return
    tcol = time_column(t_s)
    for k, entity in enumerate(scene.body_entities):
        rec.send_columns(entity, indexes=[tcol],
                         columns=rr.Transform3D.columns(translation=pos[:, k].astype(np.float32),
                                                        quaternion=quat_xyzw(quat[:, k]).astype(np.float32)))


def run_framing(scene: RobotScene, pos: np.ndarray) -> Framing:
    """The cameras' framing from the body poses (T, B, 3): the pelvis at the first tick."""
    root = scene.root_index
    if root is None or not len(pos):
        return Framing(scene.tracked_entity)
    return Framing(scene.tracked_entity, tuple(float(v) for v in pos[0, root]))
