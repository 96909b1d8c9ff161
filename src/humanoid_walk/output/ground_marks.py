"""What the recording draws on the ground, seen in the top view and the 3D view: the floor, the
support polygon (outline and fill), the ZMP points (desired, reference, measured) with a trail of
the last half second, the CoM and its ground projection, the contact forces at the feet' centres
of pressure. Each is a column per entity on the `sim_time` timeline. On terrain each marking sits
its height (Z_M) above the ground under it (`terrain_scene.on_surface`), not buried in a step.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.plot_series import BLACK, SIDE_COLORS, ZMP_COLORS
from humanoid_walk.output.rerun_columns import finite_rows, send_points, send_strips, time_column, with_z, xyz
from humanoid_walk.output.run_log import FootstepMark
from humanoid_walk.output.terrain_scene import TerrainBox, on_surface

FORCE_SCALE_M_PER_N = 1e-3
"""Length of a contact-force arrow: 1 mm per newton."""


TRAIL_WINDOW_S = 0.5


TRAIL_POINTS = 16


Z_M = {"fill": 0.001, "original": 0.0015, "footsteps": 0.002, "outline": 0.003, "com": 0.0035,
       "trail": {"desired": 0.004, "reference": 0.005, "measured": 0.006},
       "point": {"desired": 0.007, "reference": 0.008, "measured": 0.009},
       "capture": {"region": 0.0045, "checked": 0.0095, "dcm": 0.0105}}
"""Heights of the ground markings, m: above the floor, and the measured ZMP above the reference
above the desired one, so that what is measured is drawn on top in every view; the footsteps
before an adaptation under the ones walked; the capture-point check's marks on top."""


ZMP_RADIUS_M = {"desired": 0.016, "reference": 0.011, "measured": 0.007}
"""Point radii: decreasing, so that coinciding points show as rings around the measured one."""


ZMP_TRAIL_RADIUS_M = {"desired": 0.002, "reference": 0.0025, "measured": 0.003}


_FILL_COLOR = (120, 200, 160, 110)
"""The support polygon's fill: a light, translucent green."""


def log_ground(rec: rr.RecordingStream, base_xy: np.ndarray, steps: Sequence[FootstepMark]) -> None:
    """A grey floor quad 1 m beyond the base track `base_xy` (T, 2), m, and the footsteps."""
    pts = np.vstack([np.asarray(base_xy, dtype=float).reshape(-1, 2), np.zeros((1, 2))]
                    + [[[f.pose.x_m, f.pose.y_m]] for f in steps])
    pts = pts[np.isfinite(pts).all(axis=1)]
    (x0, y0), (x1, y1) = pts.min(axis=0) - 1.0, pts.max(axis=0) + 1.0
    quad = np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], dtype=np.float32)
    rec.log("world/ground", rr.Mesh3D(vertex_positions=quad, triangle_indices=[[0, 1, 2], [0, 2, 3]],
                                      vertex_normals=[[0, 0, 1]] * 4, albedo_factor=[200, 200, 195, 255]),
            static=True)


def _padded_polygons(polys: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Closed polygons as one (T, K, 2) array, each padded by repeating its first vertex (which
    draws the same strip), and the vertex counts (T,)."""
    counts = np.array([len(p) for p in polys], dtype=int)
    k = int(counts.max()) + 1 if len(counts) else 1
    out = np.zeros((len(polys), k, 2))
    for i, p in enumerate(polys):
        if len(p):
            out[i, :len(p)] = p
            out[i, len(p):] = p[0]
    return out, counts


def log_support_polygons(rec: rr.RecordingStream, t_s: np.ndarray, polys: Sequence[np.ndarray],
                         terrain: Sequence[TerrainBox] = ()) -> None:
    """The polygon's outline and its fill, logged only on the ticks where it changes (latest-at
    shows it in between); `polys` (M_i, 2) per tick, m; each vertex on the ground under it."""
    closed, counts = _padded_polygons([np.asarray(p, dtype=float).reshape(-1, 2) for p in polys])
    changed = np.ones(len(closed), dtype=bool)
    changed[1:] = (counts[1:] != counts[:-1]) | np.any(closed[1:] != closed[:-1], axis=(1, 2))
    rows = np.flatnonzero(changed)
    shown = (counts[rows] > 0) & np.isfinite(closed[rows]).all(axis=(1, 2))
    ring = closed[rows[shown]]
    strips = on_surface(with_z(ring, Z_M["outline"]), terrain)
    columns = rr.LineStrips3D.columns(strips=strips.astype(np.float32)).partition(shown.astype(np.int32))
    rec.send_columns("world/support_polygon", indexes=[time_column(t_s[rows])], columns=columns)
    rec.log("world/support_polygon", rr.LineStrips3D.from_fields(colors=[BLACK], radii=[0.003]), static=True)
    _log_support_fill(rec, t_s[rows], ring, shown, terrain)


def _log_support_fill(rec: rr.RecordingStream, t_s: np.ndarray, ring: np.ndarray, shown: np.ndarray,
                      terrain: Sequence[TerrainBox]) -> None:
    """The fill of the closed, padded polygons `ring` (N, K, 2) shown at the times `t_s`[`shown`]:
    a triangle fan (the polygon is convex); none below three vertices."""
    k = ring.shape[1] - 1  # the padded vertices, without the closing one
    if k < 3:
        return
    fan = np.stack([np.zeros(k - 2, dtype=int), np.arange(1, k - 1), np.arange(2, k)], axis=1).ravel()
    tris = on_surface(with_z(ring[:, fan], Z_M["fill"]), terrain)
    per_row = np.where(shown, len(fan), 0).astype(np.int32)
    columns = rr.Mesh3D.columns(vertex_positions=tris.reshape(-1, 3).astype(np.float32)).partition(per_row)
    rec.send_columns("world/support_polygon/fill", indexes=[time_column(t_s)], columns=columns)
    rec.log("world/support_polygon/fill", rr.Mesh3D.from_fields(albedo_factor=[_FILL_COLOR]), static=True)


def _trail_indices(t_s: np.ndarray) -> np.ndarray:
    """(T, K) tick indices of a trail of the last TRAIL_WINDOW_S seconds, newest first."""
    dt = float(np.median(np.diff(t_s))) if len(t_s) > 1 else 1.0
    stride = max(1, round(TRAIL_WINDOW_S / max(dt, 1e-9) / (TRAIL_POINTS - 1)))
    idx = np.arange(len(t_s))[:, None] - stride * np.arange(TRAIL_POINTS)[None, :]
    return np.clip(idx, 0, None)


def log_zmp(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray],
            terrain: Sequence[TerrainBox] = ()) -> None:
    """Per ZMP kind that the series have, a point per tick and the trail behind it."""
    for name, prefix in (("desired", "zmp_desired"), ("reference", "zmp_ref"), ("measured", "zmp_measured")):
        pos = xyz(series, prefix, z=Z_M["point"][name])
        if pos is None:
            continue
        color = ZMP_COLORS[name]
        send_points(rec, f"world/zmp/{name}/point", t_s, on_surface(pos, terrain), color, ZMP_RADIUS_M[name])
        trail = pos[_trail_indices(t_s)]
        trail[..., 2] = Z_M["trail"][name]
        send_strips(rec, f"world/zmp/{name}/trail", t_s, on_surface(trail, terrain), color, ZMP_TRAIL_RADIUS_M[name])


def log_com(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray],
            terrain: Sequence[TerrainBox] = ()) -> None:
    """The simulated and the reference CoM (a point per tick) and their projections on the ground
    under them; the simulated one with a plumb line down to its projection (the top view's camera
    follows it, up the steps too)."""
    for name, prefix, color in (("simulated", "com", SIDE_COLORS["left"]),
                                ("reference", "com_ref", ZMP_COLORS["reference"])):
        com = xyz(series, prefix, z=f"{prefix}_z")
        if com is None:
            continue
        ground = com.copy()
        ground[:, 2] = Z_M["com"]
        ground = on_surface(ground, terrain)
        send_points(rec, f"world/com/{name}/point", t_s, com, color, 0.02)
        if name == "simulated":
            send_strips(rec, f"world/com/{name}/plumb", t_s, np.stack([com, ground], axis=1), color, 0.002)
            _log_tracked_point(rec, f"world/com/{name}/ground", t_s, ground, color)
        else:
            send_points(rec, f"world/com/{name}/ground", t_s, ground, color, 0.008)


def _log_tracked_point(rec: rr.RecordingStream, path: str, t_s: np.ndarray, pos: np.ndarray,
                       color: Sequence[int]) -> None:
    """A point carried by a moving transform (T, 3), m: the top view's camera can follow it (the
    viewer follows an entity's transform, not the positions of its points)."""
    ok = finite_rows(pos)
    rec.send_columns(path, indexes=[time_column(t_s[ok])],
                     columns=rr.Transform3D.columns(translation=pos[ok].astype(np.float32)))
    rec.log(path, rr.Points3D([[0.0, 0.0, 0.0]], colors=[color], radii=[0.012]), static=True)


def log_forces(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray],
               terrain: Sequence[TerrainBox] = ()) -> None:
    """Each foot's contact force as an arrow from its centre of pressure (FORCE_SCALE_M_PER_N) on
    the ground under it; no arrow for a foot in the air."""
    for side in ("left", "right"):
        cop = xyz(series, f"cop_{side}", z=0.0)
        cop = None if cop is None else on_surface(cop, terrain)
        fz = series.get(f"fz_{side}", series.get(f"f_{side}_z"))
        if cop is None or fz is None:
            continue
        fz = np.asarray(fz, dtype=float)
        fx = np.asarray(series.get(f"f_{side}_x", np.zeros_like(fz)), dtype=float)
        fy = np.asarray(series.get(f"f_{side}_y", np.zeros_like(fz)), dtype=float)
        vec = np.stack([fx, fy, fz], axis=1) * FORCE_SCALE_M_PER_N
        ok = finite_rows(cop) & finite_rows(vec) & (fz > 1.0)
        columns = rr.Arrows3D.columns(origins=cop[ok].astype(np.float32), vectors=vec[ok].astype(np.float32))
        rec.send_columns(f"world/forces/{side}", indexes=[time_column(t_s)],
                         columns=columns.partition(ok.astype(np.int32)))
        rec.log(f"world/forces/{side}", rr.Arrows3D.from_fields(colors=[SIDE_COLORS[side]], radii=[0.008]),
                static=True)
