"""The terrain's solids as the compiled MuJoCo model has them, for the recording: every box geom of
the world body named `scene/terrain/<name>` (what `world.mujoco_world` builds from the terrain),
with its pose and the corners of its top face, and the height of the surface they make (where
the ground markings go). Read from the model, not from the terrain description, so that the
recording shows what the simulation collided with. No rerun here (the recording child gets these
pickled).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_walk.output.lazy_modules import mujoco

TERRAIN_GEOM_PREFIX = "scene/terrain/"
"""Name prefix of the terrain's geoms in a compiled scene (the world's `scene/` prefix, then
`terrain/`)."""


@dataclass(frozen=True)
class TerrainBox:
    """One terrain solid in the world frame: `name` (its geom's name without the prefix, e.g.
    `stairs[0].tread[2]`), centre, m, half sizes along its own axes, m, orientation (w, x, y, z)."""

    name: str
    center_m: tuple[float, float, float]
    half_size_m: tuple[float, float, float]
    quat_wxyz: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def rotation(self) -> np.ndarray:
        """(3, 3) rotation from the box's axes to the world's."""
        w, x, y, z = self.quat_wxyz
        return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])

    def top_face(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The face that looks most upward (its outward normal has the largest z): its centre,
        m, and its two half edges (3,) each, m; their cross product points up."""
        rot, half = self.rotation(), np.asarray(self.half_size_m, dtype=float)
        up = int(np.argmax(np.abs(rot[2])))
        a, b = (k for k in range(3) if k != up)
        centre = np.asarray(self.center_m, dtype=float) + np.sign(rot[2, up] or 1.0) * half[up] * rot[:, up]
        u, v = half[a] * rot[:, a], half[b] * rot[:, b]
        return centre, u, (v if np.cross(u, v)[2] > 0 else -v)

    def top_corners_m(self) -> np.ndarray:
        """(4, 3) world corners of the top face (`top_face`), in order around it: the tread of a
        step, the surface of a slope."""
        centre, u, v = self.top_face()
        return np.array([centre + u + v, centre - u + v, centre - u - v, centre + u - v])


def terrain_boxes(model: mujoco.MjModel) -> tuple[TerrainBox, ...]:
    """The box geoms of the world body whose names start with TERRAIN_GEOM_PREFIX, in model
    order; none on a flat floor. Other shapes (meshes, planes) are not read yet."""
    out = []
    for g in np.flatnonzero((model.geom_bodyid == 0) & (model.geom_type == mujoco.mjtGeom.mjGEOM_BOX)):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(g)) or ""
        if not name.startswith(TERRAIN_GEOM_PREFIX):
            continue
        out.append(TerrainBox(name.removeprefix(TERRAIN_GEOM_PREFIX), _floats(model.geom_pos[g]),
                              _floats(model.geom_size[g]), _floats(model.geom_quat[g])))
    return tuple(out)


def _floats(values: np.ndarray) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


def surface_height_m(boxes: Sequence[TerrainBox], xy_m: np.ndarray) -> np.ndarray:
    """(...,) height of the ground under the points `xy_m` (..., 2), m: the highest top face of
    `boxes` above each point (its plane's height there), else the floor (z = 0); NaN where a
    point is not finite."""
    xy = np.asarray(xy_m, dtype=float)
    height = np.where(np.isfinite(xy).all(axis=-1), 0.0, np.nan)
    for box in boxes:
        centre, u, v = box.top_face()
        normal = np.cross(u, v)
        d_xy = xy - centre[:2]
        dz = -(d_xy @ normal[:2]) / normal[2]
        along_u = (d_xy @ u[:2] + dz * u[2]) / (u @ u)
        along_v = (d_xy @ v[:2] + dz * v[2]) / (v @ v)
        inside = (np.abs(along_u) <= 1.0 + 1e-9) & (np.abs(along_v) <= 1.0 + 1e-9)
        height = np.where(inside, np.fmax(height, centre[2] + dz), height)
    return height


def on_surface(points_m: np.ndarray, boxes: Sequence[TerrainBox]) -> np.ndarray:
    """Points (..., 3), m, whose z is a height above the ground, raised by the height of the
    ground under them (`surface_height_m`); the same array when there are no boxes (a flat floor
    records exactly as before)."""
    if not boxes:
        return points_m
    out = np.array(points_m, dtype=float)
    out[..., 2] += surface_height_m(boxes, out[..., :2])
    return out
