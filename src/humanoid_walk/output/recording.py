"""Rerun recording (.rrd) of a finished run, sent in columns (one `send_columns` call per entity).

The walking loop buffers a `RunLog`; `write_recording` writes it at the end, or a `RecordingProcess`
started with the run prepares the robot's geometry while the run goes on (`start_recording`) and
writes everything at the end (`finish_recording`). The file is ordered for its first frame: the
layout (blueprint), the body poses at the first tick, the meshes, ground and footsteps, then the
rest of the run, so that a viewer loading it never shows a mesh at the origin. Layout:

- `world/robot/<body>`: a Transform3D per tick (the world pose of the body); its visual geoms are
  static children `world/robot/<body>/<geom>` (named after the geom, its mesh or its shape) in the
  body frame (Mesh3D, Boxes3D, Ellipsoids3D, Capsules3D, Cylinders3D).
- `world/ground`, `world/footsteps/{left,right}` (static), `world/support_polygon` (outline) and
  `world/support_polygon/fill`, `world/zmp/{desired,reference,measured}/{point,trail}`,
  `world/com/{simulated,reference}/{point,ground}`, `world/com/simulated/plumb`,
  `world/forces/{left,right}`.
- Footstep adaptation: `world/footsteps/adapted` (the steps it moved, static) and
  `world/footsteps/original` (where the plan had them before); per tick of a capture-point check
  `world/capture/region` (the support sole checked against), `world/capture/checked` (the checked
  point) and `world/capture/dcm` (the measured DCM).
- `plots/<plot>/{plan,sim}/<line>`: Scalars on the `sim_time` timeline (a duration, seconds), styled
  once with SeriesLines (see `plot_series`); `plots/<plot>/axis/zero` zero lines; events as
  SeriesPoints in `plots/forces/events/<kind>` and a TextLog at `events`.
- Metadata as recording properties (`__properties/metadata`, `__properties/framing`) and a static
  TextDocument at `metadata`; the default blueprint (see `blueprint`) is stored in the file.
"""

from __future__ import annotations

import json
import os
import sys
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from humanoid_walk.geometry import placed_rectangle_xy, rectangle_corners
from humanoid_walk.output.blueprint import TIMELINE, Framing, RunViews, default_blueprint, framing_property
from humanoid_walk.output.lazy_modules import mujoco, rr
from humanoid_walk.output.plot_series import (
    BLACK,
    GREY,
    MAGENTA,
    PLANNED_WIDTH,
    PLOTS,
    SIDE_COLORS,
    TEAL,
    ZMP_COLORS,
    PlotLine,
    plot_lines,
    y_range,
)
from humanoid_walk.output.robot_scene import (
    RobotScene,
    _path_part,
    _quat_xyzw,
    _vertex_normals,
    log_body_poses,
    robot_scene,
)
from humanoid_walk.output.run_log import FootstepMark, RunLog

FORCE_SCALE_M_PER_N = 1e-3
"""Length of a contact-force arrow: 1 mm per newton (Talos standing: about 0.9 m in total)."""


SPAWN_PORT = 9876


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


_SIDE_COLOR_REPLANNED = {"left": (86, 180, 233), "right": (220, 150, 240)}


_FILL_COLOR = (120, 200, 160, 110)
"""The support polygon's fill: a light, translucent green."""


_EVENT_MARKERS = {"liftoff": "Up", "touchdown": "Down", "replan": "Diamond", "adapt": "Square", "fall": "Cross"}


_EVENT_LEVELS = {"liftoff": "INFO", "touchdown": "INFO", "replan": "WARN", "adapt": "WARN", "fall": "ERROR"}


_EVENT_COLORS = {"liftoff": (90, 90, 90), "touchdown": BLACK, "replan": (230, 120, 0), "adapt": MAGENTA,
                 "fall": (220, 0, 0)}
"""Greys for the step events (the force lines are blue and purple), colours for the rare ones (an
adaptation's, the adapted footsteps' colour)."""


# ----------------------------------------------------------------------------------------------
# helpers for columns


def _time(t_s: np.ndarray) -> rr.TimeColumn:
    return rr.TimeColumn(TIMELINE, duration=np.asarray(t_s, dtype=float))


def _finite_rows(a: np.ndarray) -> np.ndarray:
    return np.isfinite(a.reshape(len(a), -1)).all(axis=1)


def _xyz(series: Mapping[str, np.ndarray], prefix: str, z: float | str = 0.0) -> np.ndarray | None:
    """Stack `prefix_x`, `prefix_y` and a z (constant or the `prefix_z` column) into (T, 3)."""
    if f"{prefix}_x" not in series or f"{prefix}_y" not in series:
        return None
    x = np.asarray(series[f"{prefix}_x"], dtype=float)
    y = np.asarray(series[f"{prefix}_y"], dtype=float)
    if isinstance(z, str):
        if z not in series:
            return None
        zz = np.asarray(series[z], dtype=float)
    else:
        zz = np.full_like(x, z)
    return np.stack([x, y, zz], axis=1)


def _send_per_tick(rec: rr.RecordingStream, path: str, t_s: np.ndarray, data: np.ndarray, archetype,
                   field: str, color: Sequence[int], radius: float) -> None:
    """One `archetype` item per tick (Points3D positions (T, 3) or LineStrips3D strips (T, K, 3));
    ticks with a non-finite value show nothing."""
    ok = _finite_rows(data)
    columns = archetype.columns(**{field: data[ok].astype(np.float32)}).partition(ok.astype(np.int32))
    rec.send_columns(path, indexes=[_time(t_s)], columns=columns)
    rec.log(path, archetype.from_fields(colors=[color], radii=[radius]), static=True)


def _send_points(rec: rr.RecordingStream, path: str, t_s: np.ndarray, pos: np.ndarray,
                 color: Sequence[int], radius: float) -> None:
    _send_per_tick(rec, path, t_s, pos, rr.Points3D, "positions", color, radius)


def _trail_indices(t_s: np.ndarray) -> np.ndarray:
    """(T, K) tick indices of a trail of the last TRAIL_WINDOW_S seconds, newest first."""
    dt = float(np.median(np.diff(t_s))) if len(t_s) > 1 else 1.0
    stride = max(1, round(TRAIL_WINDOW_S / max(dt, 1e-9) / (TRAIL_POINTS - 1)))
    idx = np.arange(len(t_s))[:, None] - stride * np.arange(TRAIL_POINTS)[None, :]
    return np.clip(idx, 0, None)


def _send_strips(rec: rr.RecordingStream, path: str, t_s: np.ndarray, strips: np.ndarray,
                 color: Sequence[int], radius: float) -> None:
    _send_per_tick(rec, path, t_s, strips, rr.LineStrips3D, "strips", color, radius)


def _closed_strip(poly: np.ndarray, z: float) -> np.ndarray:
    poly = np.asarray(poly, dtype=float).reshape(-1, 2)
    closed = np.vstack([poly, poly[:1]])
    return np.column_stack([closed, np.full(len(closed), z)]).astype(np.float32)


def _rectangle(step: FootstepMark, z: float) -> np.ndarray:
    """The step's sole outline, closed, `z` above its sole plane."""
    p = step.pose
    if p.is_level:
        return _closed_strip(placed_rectangle_xy(p.x_m, p.y_m, p.yaw_rad, step.length_m, step.width_m), p.z_m + z)
    corners = rectangle_corners(step.length_m, step.width_m) @ p.rotation().T + (p.x_m, p.y_m, p.z_m)
    corners += z * p.rotation()[:, 2]
    return np.vstack([corners, corners[:1]]).astype(np.float32)


def _metadata_values(meta: Mapping[str, object], prefix: str = "") -> dict[str, object]:
    """Flatten nested metadata to `a.b` keys with str/int/float/bool values (others as JSON text)."""
    out: dict[str, object] = {}
    for key, value in meta.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(_metadata_values(value, prefix=f"{name}."))
            continue
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, (bool, int, float, str)):
            out[name] = value
        else:
            out[name] = json.dumps(value, default=_json_default)
    return out


def _json_default(value: object) -> object:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def has_display() -> bool:
    """Whether a native viewer window can open here (always true outside Linux)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or os.environ.get("WAYLAND_SOCKET"))


def viewer_url(address: str) -> str:
    """A gRPC URL for `--connect ADDR`: `host:port` becomes `rerun+http://host:port/proxy`;
    full `rerun://`, `rerun+http://` or `rerun+https://` URLs are kept; empty means the local default."""
    address = address.strip()
    if not address:
        return "rerun+http://127.0.0.1:9876/proxy"
    if address.startswith(("rerun://", "rerun+http://", "rerun+https://")):
        return address
    return f"rerun+http://{address}/proxy"


# ----------------------------------------------------------------------------------------------
# the recording


def _validate(model: mujoco.MjModel, log: RunLog) -> np.ndarray:
    t_s = np.asarray(log.t_s, dtype=float).reshape(-1)
    n = len(t_s)
    if np.asarray(log.qpos).shape != (n, model.nq):
        raise ValueError(f"RunLog.qpos has shape {np.asarray(log.qpos).shape}, expected ({n}, {model.nq})")
    for name, col in log.series.items():
        if len(col) != n:
            raise ValueError(f"RunLog.series[{name!r}] has {len(col)} rows, expected {n}")
    if log.support_polygons and len(log.support_polygons) != n:
        raise ValueError(f"RunLog.support_polygons has {len(log.support_polygons)} entries, expected {n}")
    regions = log.capture_regions_xy_m
    if regions is not None and np.shape(regions) != (n, 4, 2):
        raise ValueError(f"RunLog.capture_regions_xy_m has shape {np.shape(regions)}, expected ({n}, 4, 2)")
    if n and not np.all(np.diff(t_s) >= 0):
        raise ValueError("RunLog.t_s is not non-decreasing")
    return t_s


def _geom_archetypes(scene: RobotScene) -> list[tuple[str, object]]:
    """The robot's drawn geoms as Rerun archetypes (vertex normals computed), each in its body's
    frame: built while the run goes on, logged at its end."""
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


def _log_robot_transforms(rec: rr.RecordingStream, scene: RobotScene, t_s: np.ndarray, pos: np.ndarray,
                          quat: np.ndarray) -> None:
    """One Transform3D column per body (pos (T, B, 3) m, quat (T, B, 4) wxyz)."""
    if not len(t_s):
        return
    tcol = _time(t_s)
    for k, entity in enumerate(scene.body_entities):
        rec.send_columns(entity, indexes=[tcol],
                         columns=rr.Transform3D.columns(translation=pos[:, k].astype(np.float32),
                                                        quaternion=_quat_xyzw(quat[:, k]).astype(np.float32)))


def _log_ground(rec: rr.RecordingStream, log: RunLog, base_xy: np.ndarray) -> None:
    """A grey floor quad 1 m beyond the base track and the footsteps."""
    pts = np.vstack([np.asarray(base_xy, dtype=float).reshape(-1, 2), np.zeros((1, 2))]
                    + [[[f.pose.x_m, f.pose.y_m]] for f in [*log.footsteps, *log.original_footsteps]])
    pts = pts[np.isfinite(pts).all(axis=1)]
    (x0, y0), (x1, y1) = pts.min(axis=0) - 1.0, pts.max(axis=0) + 1.0
    quad = np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], dtype=np.float32)
    rec.log("world/ground", rr.Mesh3D(vertex_positions=quad, triangle_indices=[[0, 1, 2], [0, 2, 3]],
                                      vertex_normals=[[0, 0, 1]] * 4, albedo_factor=[200, 200, 195, 255]),
            static=True)


def _step_names(steps: Sequence[FootstepMark]) -> list[str]:
    """`L0`, `R0`, `L1`, ...: the side's initial and the step's rank among that side's steps."""
    names: list[str] = []
    seen: dict[str, int] = {}
    for s in steps:
        names.append(f"{s.side[0].upper()}{seen.get(s.side, 0)}")
        seen[s.side] = seen.get(s.side, 0) + 1
    return names


def _same_place(a: FootstepMark, b: FootstepMark) -> bool:
    return a.side == b.side and all(abs(u - v) < 1e-6 for u, v in zip(a.pose.as_tuple(), b.pose.as_tuple()))


def _adapted_indices(steps: Sequence[FootstepMark], original: Sequence[FootstepMark]) -> list[int]:
    """The final steps the footstep adaptation moved: those not where the plan had them before it
    (the later steps move with an adapted one); none when nothing was adapted (`original` empty)."""
    if not original:
        return []
    return [i for i, s in enumerate(steps) if i >= len(original) or not _same_place(s, original[i])]


def _log_footsteps(rec: rr.RecordingStream, steps: Sequence[FootstepMark],
                   original: Sequence[FootstepMark] = ()) -> None:
    """The final plan's footsteps by side (replanned ones lighter and thicker); after a footstep
    adaptation, the steps it moved apart (`adapted`, its colour) over where the plan had them
    before (`original`, grey): the 3D view's title says which is which, a step's label (shown on
    hover) names it."""
    moved = _adapted_indices(steps, original)
    names, original_names = _step_names(steps), _step_names(original)
    for side in ("left", "right"):
        mine = [(names[i], s) for i, s in enumerate(steps) if s.side == side and i not in moved]
        if not mine:
            continue
        rec.log(f"world/footsteps/{side}", rr.LineStrips3D(
            [_rectangle(s, Z_M["footsteps"]) for _, s in mine],
            colors=[_SIDE_COLOR_REPLANNED[side] if s.replanned else SIDE_COLORS[side] for _, s in mine],
            radii=[0.006 if s.replanned else 0.004 for _, s in mine],
            labels=[f"{name}{' replanned' if s.replanned else ''} t={s.t_land_s:.2f}s" for name, s in mine],
            show_labels=False), static=True)
    if moved:
        before = [i for i in moved if i < len(original)] + list(range(len(steps), len(original)))
        _log_step_set(rec, "world/footsteps/original", [original[i] for i in before],
                      [f"{original_names[i]} before adaptation" for i in before], GREY, 0.003,
                      Z_M["original"])
        _log_step_set(rec, "world/footsteps/adapted", [steps[i] for i in moved],
                      [f"{names[i]} adapted t={steps[i].t_land_s:.2f}s" for i in moved], MAGENTA, 0.006,
                      Z_M["footsteps"])


def _log_step_set(rec: rr.RecordingStream, path: str, steps: Sequence[FootstepMark], labels: Sequence[str],
                  color: Sequence[int], radius: float, z: float) -> None:
    if steps:
        rec.log(path, rr.LineStrips3D([_rectangle(s, z) for s in steps], colors=[color], radii=[radius],
                                      labels=list(labels), show_labels=False), static=True)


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


def _log_support_polygons(rec: rr.RecordingStream, t_s: np.ndarray, polys: Sequence[np.ndarray]) -> None:
    """The polygon's outline and its fill (a triangle fan; the polygon is convex), logged only on
    the ticks where it changes (latest-at shows it in between)."""
    closed, counts = _padded_polygons([np.asarray(p, dtype=float).reshape(-1, 2) for p in polys])
    changed = np.ones(len(closed), dtype=bool)
    changed[1:] = (counts[1:] != counts[:-1]) | np.any(closed[1:] != closed[:-1], axis=(1, 2))
    rows = np.flatnonzero(changed)
    shown = (counts[rows] > 0) & np.isfinite(closed[rows]).all(axis=(1, 2))
    ring = closed[rows[shown]]
    strips = np.concatenate([ring, np.full((*ring.shape[:2], 1), Z_M["outline"])], axis=2)
    columns = rr.LineStrips3D.columns(strips=strips.astype(np.float32)).partition(shown.astype(np.int32))
    rec.send_columns("world/support_polygon", indexes=[_time(t_s[rows])], columns=columns)
    rec.log("world/support_polygon", rr.LineStrips3D.from_fields(colors=[BLACK], radii=[0.003]), static=True)
    k = ring.shape[1] - 1  # the padded vertices, without the closing one
    if k < 3:
        return
    fan = np.stack([np.zeros(k - 2, dtype=int), np.arange(1, k - 1), np.arange(2, k)], axis=1).ravel()
    tris = np.concatenate([ring[:, fan], np.full((len(ring), len(fan), 1), Z_M["fill"])], axis=2)
    per_row = np.where(shown, len(fan), 0).astype(np.int32)
    columns = rr.Mesh3D.columns(vertex_positions=tris.reshape(-1, 3).astype(np.float32)).partition(per_row)
    rec.send_columns("world/support_polygon/fill", indexes=[_time(t_s[rows])], columns=columns)
    rec.log("world/support_polygon/fill", rr.Mesh3D.from_fields(albedo_factor=[_FILL_COLOR]), static=True)


def _log_scene_series(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray]) -> None:
    for name, prefix in (("desired", "zmp_desired"), ("reference", "zmp_ref"), ("measured", "zmp_measured")):
        pos = _xyz(series, prefix, z=Z_M["point"][name])
        if pos is None:
            continue
        color = ZMP_COLORS[name]
        _send_points(rec, f"world/zmp/{name}/point", t_s, pos, color, ZMP_RADIUS_M[name])
        trail = pos[_trail_indices(t_s)]
        trail[..., 2] = Z_M["trail"][name]
        _send_strips(rec, f"world/zmp/{name}/trail", t_s, trail, color, ZMP_TRAIL_RADIUS_M[name])
    for name, prefix, color in (("simulated", "com", SIDE_COLORS["left"]),
                                ("reference", "com_ref", ZMP_COLORS["reference"])):
        com = _xyz(series, prefix, z=f"{prefix}_z")
        if com is None:
            continue
        ground = com.copy()
        ground[:, 2] = Z_M["com"]
        _send_points(rec, f"world/com/{name}/point", t_s, com, color, 0.02)
        if name == "simulated":
            _send_strips(rec, f"world/com/{name}/plumb", t_s, np.stack([com, ground], axis=1), color, 0.002)
            # a point carried by a moving transform: the top view's camera can follow it (the viewer
            # follows an entity's transform, not the positions of its points)
            ok = _finite_rows(ground)
            rec.send_columns(f"world/com/{name}/ground", indexes=[_time(t_s[ok])],
                             columns=rr.Transform3D.columns(translation=ground[ok].astype(np.float32)))
            rec.log(f"world/com/{name}/ground", rr.Points3D([[0.0, 0.0, 0.0]], colors=[color], radii=[0.012]),
                    static=True)
        else:
            _send_points(rec, f"world/com/{name}/ground", t_s, ground, color, 0.008)
    for side in ("left", "right"):
        cop = _xyz(series, f"cop_{side}", z=0.0)
        fz = series.get(f"fz_{side}", series.get(f"f_{side}_z"))
        if cop is None or fz is None:
            continue
        fz = np.asarray(fz, dtype=float)
        fx = np.asarray(series.get(f"f_{side}_x", np.zeros_like(fz)), dtype=float)
        fy = np.asarray(series.get(f"f_{side}_y", np.zeros_like(fz)), dtype=float)
        vec = np.stack([fx, fy, fz], axis=1) * FORCE_SCALE_M_PER_N
        ok = _finite_rows(cop) & _finite_rows(vec) & (fz > 1.0)  # no arrow for a foot in the air
        columns = rr.Arrows3D.columns(origins=cop[ok].astype(np.float32), vectors=vec[ok].astype(np.float32))
        rec.send_columns(f"world/forces/{side}", indexes=[_time(t_s)], columns=columns.partition(ok.astype(np.int32)))
        rec.log(f"world/forces/{side}", rr.Arrows3D.from_fields(colors=[SIDE_COLORS[side]], radii=[0.008]),
                static=True)


def stepping_marks(log: RunLog) -> frozenset[str]:
    """Which of the footstep adaptation's marks the recording of `log` has (see `RunViews.marks`)."""
    marks = set()
    regions = log.capture_regions_xy_m
    if regions is not None and len(regions) and _finite_rows(np.asarray(regions, dtype=float)).any():
        marks.add("capture")
    if _adapted_indices(log.footsteps, log.original_footsteps):
        marks.add("adapted")
    return frozenset(marks)


def _log_capture(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray],
                 regions: np.ndarray | None) -> None:
    """The footstep adaptation's check per tick, on the ground: the support sole checked against
    (a thin outline, over the support polygon's), the checked point (the DCM offset put on the
    sole's centre; a ring, which hides no ZMP disc where it sits at the sole's centre) and the
    measured DCM (a dot); nothing where no check ran, no entity when the run made no check."""
    if regions is None:
        return
    corners = np.asarray(regions, dtype=float).reshape(len(t_s), -1, 2)
    strips = np.concatenate([corners, corners[:, :1]], axis=1)
    strips = np.concatenate([strips, np.full((*strips.shape[:2], 1), Z_M["capture"]["region"])], axis=2)
    if _finite_rows(strips).any():
        _send_strips(rec, "world/capture/region", t_s, strips, TEAL, 0.0015)
    checked = _xyz(series, "cp_check", z=Z_M["capture"]["checked"])
    if checked is not None and _finite_rows(checked).any():
        _send_strips(rec, "world/capture/checked", t_s, checked[:, None, :] + _ring(0.025), TEAL, 0.002)
    dcm = _xyz(series, "dcm", z=Z_M["capture"]["dcm"])
    if dcm is not None and _finite_rows(dcm).any():
        _send_points(rec, "world/capture/dcm", t_s, dcm, TEAL, 0.008)


def _ring(radius_m: float, segments: int = 24) -> np.ndarray:
    """(segments + 1, 3) a closed circle of `radius_m` around the origin in the ground plane."""
    a = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    return np.stack([radius_m * np.cos(a), radius_m * np.sin(a), np.zeros_like(a)], axis=1)


def _event_kinds(events: Sequence[tuple[float, str, str]]) -> list[str]:
    return sorted({str(e[1]) for e in events})


def _legend_rows(lines: Sequence[PlotLine], events: Sequence[tuple[float, str, str]]) -> dict[str, int]:
    rows: dict[str, int] = {}
    for line in lines:
        rows[line.plot] = rows.get(line.plot, 0) + 1
    for key in rows:
        rows[key] += int(PLOTS[key].zero_line) + (len(_event_kinds(events)) if key == "forces" else 0)
    return rows


def plot_layout(lines: Sequence[PlotLine], events: Sequence[tuple[float, str, str]] = ()
                ) -> tuple[list[str], dict[str, tuple[float, float] | None]]:
    """The plots that have lines and their fixed y ranges (room for the legend above the data)."""
    rows = _legend_rows(lines, events)
    ranges = {key: y_range([ln for ln in lines if ln.plot == key], PLOTS[key], n) for key, n in rows.items()}
    return list(rows), ranges


def _log_plots(rec: rr.RecordingStream, t_s: np.ndarray, lines: Sequence[PlotLine],
               series: Mapping[str, np.ndarray]) -> None:
    tcol = _time(t_s)
    for line in lines:
        path = f"plots/{line.path}"
        rec.send_columns(path, indexes=[tcol], columns=rr.Scalars.columns(scalars=line.values))
        style = {"interpolation_mode": rr.components.InterpolationMode.StepAfter} if line.step else {}
        rec.log(path, rr.SeriesLines(colors=[line.color], names=[line.name], widths=[line.width], **style),
                static=True)
    if len(t_s):
        ends = _time(np.array([t_s[0], t_s[-1]]))
        for key in sorted({line.plot for line in lines if PLOTS[line.plot].zero_line}):
            rec.send_columns(f"plots/{key}/axis/zero", indexes=[ends], columns=rr.Scalars.columns(scalars=[0.0, 0.0]))
            rec.log(f"plots/{key}/axis/zero", rr.SeriesLines(colors=[GREY], names=[PLOTS[key].zero_name],
                                                             widths=[PLANNED_WIDTH]), static=True)
    for column, values in series.items():
        arr = np.asarray(values)
        if arr.dtype.kind in "fiub" or column in ("support", "support_planned"):
            continue
        text = [str(v) for v in arr]  # a text column: log its changes
        rows = [i for i in range(len(text)) if i == 0 or text[i] != text[i - 1]]
        rec.send_columns(f"events/{_path_part(column)}", indexes=[_time(t_s[rows])],
                         columns=rr.TextLog.columns(text=[f"{column}: {text[i]}" for i in rows],
                                                    level=["DEBUG"] * len(rows)))


def _log_events(rec: rr.RecordingStream, events: Sequence[tuple[float, str, str]]) -> None:
    if not events:
        return
    ev = sorted(events, key=lambda e: float(e[0]))
    times = np.array([float(e[0]) for e in ev])
    rec.send_columns("events", indexes=[_time(times)],
                     columns=rr.TextLog.columns(text=[f"{kind}: {text}" if text else kind for _, kind, text in ev],
                                                level=[_EVENT_LEVELS.get(kind, "INFO") for _, kind, _ in ev]))
    for kind in _event_kinds(ev):
        sel = np.array([e[1] == kind for e in ev])
        path = f"plots/forces/events/{_path_part(kind)}"
        rec.send_columns(path, indexes=[_time(times[sel])], columns=rr.Scalars.columns(scalars=np.zeros(sel.sum())))
        rec.log(path, rr.SeriesPoints(names=[kind], markers=[_EVENT_MARKERS.get(kind, "Circle")],
                                      colors=[_EVENT_COLORS.get(kind, GREY)], marker_sizes=[5.0]), static=True)


def _log_metadata(rec: rr.RecordingStream, meta: Mapping[str, object]) -> None:
    values = _metadata_values(meta)
    if values:
        rec.send_property("metadata", rr.AnyValues(**values))
    text = "# Run metadata\n\n```json\n" + json.dumps(meta, indent=2, default=_json_default) + "\n```\n"
    rec.log("metadata", rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN), static=True)
    name = " / ".join(str(meta[k]) for k in ("robot", "scenario", "method", "stabilizer") if k in meta)
    if name:
        rec.send_recording_name(name)


class PendingRecording:
    """A recording between `start_recording` and `finish_recording`: the stream (no sink yet: the
    layout needs the run), the viewers to stream to and the robot's archetypes, ready to log."""

    def __init__(self, rec: rr.RecordingStream, path: Path | None, urls: list[str], scene: RobotScene,
                 geoms: list[tuple[str, object]]) -> None:
        self.rec, self.path, self.urls, self.scene, self.geoms = rec, path, urls, scene, geoms


def start_recording(path: Path | None, scene: RobotScene, *, spawn: bool, connect: str | None,
                    application_id: str, recording_id: str | None) -> PendingRecording:
    """What can be done before the run ends: a viewer spawned (it takes a while to start), the
    robot's geometry converted for Rerun."""
    rec = rr.RecordingStream(application_id, recording_id=recording_id)
    urls: list[str] = []
    if spawn:
        if not has_display():
            warnings.warn("no display (DISPLAY / WAYLAND_DISPLAY unset): not spawning a Rerun viewer; "
                          + (f"open the file later with `humanoid-walk view {path}`" if path else "nothing is written"),
                          RuntimeWarning, stacklevel=3)
        else:
            try:
                rec.spawn(port=SPAWN_PORT, connect=False)
                urls.append(viewer_url(f"127.0.0.1:{SPAWN_PORT}"))
            except Exception as exc:  # noqa: BLE001 (no viewer executable, ...: the file is still written)
                warnings.warn(f"could not spawn a Rerun viewer: {exc}", RuntimeWarning, stacklevel=3)
    if connect is not None and viewer_url(connect) not in urls:
        urls.append(viewer_url(connect))
    return PendingRecording(rec, path, urls, scene, _geom_archetypes(scene))


def run_framing(scene: RobotScene, pos: np.ndarray) -> Framing:
    """The cameras' framing from the body poses (T, B, 3): the pelvis at the first tick."""
    root = scene.root_index
    if root is None or not len(pos):
        return Framing(scene.tracked_entity)
    return Framing(scene.tracked_entity, tuple(float(v) for v in pos[0, root]))


def finish_recording(pending: PendingRecording, log: RunLog, pose_rows: np.ndarray, pos: np.ndarray,
                     quat: np.ndarray) -> None:
    """Everything of the run, in the order a loading viewer needs it (layout, first frame, static
    scene, then the run), then flush. pose_rows: ticks with a finite qpos; pos/quat their poses."""
    rec, scene, urls = pending.rec, pending.scene, pending.urls
    sinks = ([rr.FileSink(str(pending.path))] if pending.path is not None else []) + [rr.GrpcSink(u) for u in urls]
    if not sinks:
        rec.disconnect()
        return
    t_s = np.asarray(log.t_s, dtype=float).reshape(-1)
    lines = plot_lines(log.series, log.foot_offset_xy_m)
    plots, ranges = plot_layout(lines, log.events)
    views = RunViews("", "", run_framing(scene, pos), stepping_marks(log))
    try:
        rec.set_sinks(*sinks, default_blueprint=default_blueprint([views], plots=plots, y_ranges=ranges))
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        t_pose = t_s[pose_rows]
        _log_robot_transforms(rec, scene, t_pose[:1], pos[:1], quat[:1])  # the first frame before the meshes
        for entity, archetype in pending.geoms:
            rec.log(entity, archetype, static=True)
        if len(t_s):
            root = scene.root_index
            _log_ground(rec, log, pos[:, root, :2] if root is not None else np.zeros((0, 2)))
        _log_footsteps(rec, log.footsteps, log.original_footsteps)
        _log_metadata(rec, log.metadata)
        rec.send_property("framing", framing_property(views.framing))
        failed = _flush(rec, urls)  # keeps the first frame at the start of the file
        _log_robot_transforms(rec, scene, t_pose[1:], pos[1:], quat[1:])
        if len(t_s):
            if log.support_polygons:
                _log_support_polygons(rec, t_s, log.support_polygons)
            _log_scene_series(rec, t_s, log.series)
            _log_capture(rec, t_s, log.series, log.capture_regions_xy_m)
            _log_plots(rec, t_s, lines, log.series)
        _log_events(rec, log.events)
        failed = _flush(rec, urls) or failed
        if failed:
            warnings.warn(f"live Rerun stream failed ({', '.join(urls)}): {failed}; the file is complete",
                          RuntimeWarning, stacklevel=3)
    finally:
        rec.disconnect()


def _flush(rec: rr.RecordingStream, urls: list[str]) -> str | None:
    """Flush every sink; a live viewer that cannot be reached times out after 10 s (the file sink
    is written all the same). Returns why the flush failed, None when it did not."""
    try:
        rec.flush(timeout_sec=10.0 if urls else 1e38)
    except RuntimeError as exc:
        return str(exc)
    return None


def _prepare(model: mujoco.MjModel, log: RunLog) -> tuple[RobotScene, np.ndarray, np.ndarray, np.ndarray]:
    """The model-dependent part: scene, ticks with a finite qpos, body poses at those ticks."""
    _validate(model, log)
    qpos = np.asarray(log.qpos, dtype=float)
    scene = robot_scene(model)
    rows = np.flatnonzero(_finite_rows(qpos)) if len(qpos) else np.zeros(0, dtype=int)
    pos, quat = log_body_poses(model, log, rows, scene.bodies)
    return scene, rows, pos, quat


def write_recording(path: Path | None, model: mujoco.MjModel, log: RunLog, *, spawn: bool = False,
                    connect: str | None = None, application_id: str = "humanoid-walk",
                    recording_id: str | None = None) -> None:
    """Write `log` as a Rerun recording at `path` (default blueprint included).

    With `spawn` a local viewer is started and the same data streamed to it; with `connect` (an
    address, see `viewer_url`) the data is also streamed to a running viewer; `path` None streams
    only. The file is always complete; a viewer that cannot be reached gives a RuntimeWarning,
    not an error.
    `recording_id` None gives a fresh random id (two runs never merge in a viewer).
    See `RecordingProcess` for the same work in a child process.
    """
    scene, rows, pos, quat = _prepare(model, log)
    pending = start_recording(None if path is None else Path(path), scene, spawn=spawn, connect=connect,
                              application_id=application_id, recording_id=recording_id)
    finish_recording(pending, log, rows, pos, quat)
