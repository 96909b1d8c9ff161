"""The terrain in the recording, static: its solids in stone grey with darker edges
(`world/terrain/solids`, `world/terrain/edges`, for the 3D view) and its top faces shaded by height
(`world/terrain/map`, outlined in `world/terrain/map/outlines`, for the top view: darker is
higher). Nothing at all on a flat floor.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.robot_scene import quat_xyzw
from humanoid_walk.output.terrain_scene import TerrainBox

STONE = (186, 182, 172)
"""The solids' fill: a light stone grey, darker than the floor's quad."""

STONE_EDGE = (92, 88, 80)

LOW, HIGH = (238, 222, 180), (164, 116, 72)
"""The top faces' colours at the floor's height and at the highest top: light sand to brown (no
colour of the ZMP, CoM, footstep or support marks, which stay readable on the darkest)."""

MAP_LIFT_M = 0.0005
"""The top faces are drawn this far above the solids' tops (no z-fighting with them)."""


def height_colors(z_m: np.ndarray, top_m: float) -> np.ndarray:
    """(N, 3) uint8 colours of heights `z_m` between LOW (at the floor, z = 0) and HIGH (at
    `top_m`, the highest top); LOW everywhere when `top_m` is not above the floor."""
    share = np.clip(np.asarray(z_m, dtype=float) / top_m, 0.0, 1.0) if top_m > 0 else np.zeros(np.shape(z_m))
    low, high = np.asarray(LOW, dtype=float), np.asarray(HIGH, dtype=float)
    return np.round(low + share[..., None] * (high - low)).astype(np.uint8)


def log_terrain(rec: rr.RecordingStream, boxes: Sequence[TerrainBox]) -> None:
    """The solids and their shaded top faces (see the module docstring); nothing without solids."""
    if not boxes:
        return
    centers = np.array([b.center_m for b in boxes], dtype=np.float32)
    halves = np.array([b.half_size_m for b in boxes], dtype=np.float32)
    quats = quat_xyzw(np.array([b.quat_wxyz for b in boxes], dtype=float)).astype(np.float32)
    names = [b.name for b in boxes]
    rec.log("world/terrain/solids", rr.Boxes3D(centers=centers, half_sizes=halves, quaternions=quats,
                                               colors=[STONE], fill_mode=rr.components.FillMode.Solid,
                                               labels=names, show_labels=False), static=True)
    rec.log("world/terrain/edges", rr.Boxes3D(centers=centers, half_sizes=halves, quaternions=quats,
                                              colors=[STONE_EDGE], radii=[0.002],
                                              fill_mode=rr.components.FillMode.MajorWireframe), static=True)
    _log_map(rec, boxes)


def _log_map(rec: rr.RecordingStream, boxes: Sequence[TerrainBox]) -> None:
    """The top faces: two triangles each, coloured by the height of each corner (a slope shades
    along its length), and their outlines."""
    tops = np.array([b.top_corners_m() for b in boxes])  # (N, 4, 3)
    tops[..., 2] += MAP_LIFT_M
    heights = tops[..., 2] - MAP_LIFT_M
    colors = height_colors(heights.reshape(-1), float(heights.max()))
    first = 4 * np.arange(len(boxes))[:, None]
    tris = np.concatenate([first + [0, 1, 2], first + [0, 2, 3]]).astype(np.uint32)
    up = np.tile(np.float32([0.0, 0.0, 1.0]), (tops.size // 3, 1))
    rec.log("world/terrain/map", rr.Mesh3D(vertex_positions=tops.reshape(-1, 3).astype(np.float32),
                                           triangle_indices=tris, vertex_normals=up, vertex_colors=colors),
            static=True)
    outlines = np.concatenate([tops, tops[:, :1]], axis=1).astype(np.float32)
    edge = np.round(0.6 * height_colors(heights.max(axis=1), float(heights.max()))).astype(np.uint8)
    rec.log("world/terrain/map/outlines", rr.LineStrips3D(outlines, colors=edge, radii=[0.002],
                                                          labels=[b.name for b in boxes], show_labels=False),
            static=True)
