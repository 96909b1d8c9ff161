"""A small MuJoCo scene and a fabricated run log for the output tests, and a reader of .rrd files."""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from pathlib import Path

import mujoco
import numpy as np
import pyarrow as pa
from rerun.chunk import RrdReader

from humanoid_walk.frames import ContactPose
from humanoid_walk.geometry import placed_rectangle_xy
from humanoid_walk.output.run_log import FootstepMark, RunLog

TORSO_VERTS = np.array([[0.1, 0.08, -0.05], [-0.1, 0.08, -0.05], [-0.1, -0.08, -0.05], [0.1, -0.08, -0.05],
                        [0.07, 0.05, 0.12], [-0.07, 0.05, 0.12], [-0.07, -0.05, 0.12], [0.07, -0.05, 0.12]])


TORSO_FACES = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5],
                        [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])


TERRAIN_GEOMS = {  # name: (half sizes, centre, quaternion wxyz), m
    "scene/terrain/stairs[0].tread[0]": ([0.15, 0.5, 0.075], [0.6, 0.0, 0.075], [1.0, 0.0, 0.0, 0.0]),
    "scene/terrain/stairs[0].tread[1]": ([0.15, 0.5, 0.15], [0.9, 0.0, 0.15], [1.0, 0.0, 0.0, 0.0]),
    "scene/terrain/slope[0]": ([0.4, 0.3, 0.02], [1.6, 0.4, 0.1], [0.9945, -0.0075, -0.0998, 0.0299]),
}
"""Terrain solids as the world builder names them: two steps (tops at 0.15 and 0.30 m) and a
yawed and pitched slab (a slope rising along its length)."""


def small_model(visual_feet: bool = False, terrain: bool = False) -> mujoco.MjModel:
    """Floating mesh torso, a capsule leg on a hinge, a foot (box + sphere) on a second hinge.

    With `visual_feet`, the foot also gets a visual-only cylinder (contype = conaffinity = 0).
    With `terrain`, the world body also has the boxes of TERRAIN_GEOMS and a box that is not
    terrain (`scene/crate`).
    """
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1])
    if terrain:
        for name, (half, pos, quat) in TERRAIN_GEOMS.items():
            spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=half, pos=pos, quat=quat)
        spec.worldbody.add_geom(name="scene/crate", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1] * 3, pos=[3, 3, 0.1])
    spec.add_mesh(name="torso_mesh", uservert=TORSO_VERTS.ravel().tolist(), userface=TORSO_FACES.ravel().tolist())
    base = spec.worldbody.add_body(name="base", pos=[0, 0, 0.6])
    base.add_freejoint()
    base.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="torso_mesh", pos=[0, 0, 0.02], rgba=[0.2, 0.4, 0.8, 1])
    leg = base.add_body(name="leg", pos=[0, 0.05, -0.05])
    leg.add_joint(name="hip", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    leg.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, -0.3], size=[0.03, 0, 0])
    foot = leg.add_body(name="foot", pos=[0, 0, -0.33])
    foot.add_joint(name="ankle", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    foot.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.08, 0.04, 0.01], pos=[0.03, 0, 0])
    foot.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.02, 0, 0], pos=[-0.04, 0, 0.02])
    if visual_feet:
        foot.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.03, 0.02, 0], contype=0, conaffinity=0)
    return spec.compile()


def fabricated_log(model: mujoco.MjModel, n: int = 200, dt: float = 0.005, with_desired: bool = True) -> RunLog:
    t = np.arange(n) * dt
    qpos = np.tile(model.qpos0, (n, 1))
    qpos[:, 0] = 0.1 * t
    qpos[:, 1] = 0.02 * np.sin(3 * t)
    yaw = 0.3 * t
    qpos[:, 3], qpos[:, 6] = np.cos(yaw / 2), np.sin(yaw / 2)
    qpos[:, 7] = 0.4 * np.sin(4 * t)
    qpos[:, 8] = -0.2 * np.sin(4 * t)
    zmp_x = 0.1 * t + 0.01 * np.sin(20 * t)
    zmp_y = 0.05 * np.sin(2 * np.pi * t)
    series = {
        "zmp_ref_x": 0.1 * t, "zmp_ref_y": 0.05 * np.sin(2 * np.pi * t + 0.1),
        "zmp_measured_x": zmp_x, "zmp_measured_y": zmp_y,
        "com_x": 0.1 * t, "com_y": 0.02 * np.sin(3 * t), "com_z": np.full(n, 0.55),
        "com_ref_x": 0.1 * t, "com_ref_y": 0.02 * np.sin(3 * t), "com_ref_z": np.full(n, 0.55),
        "fz_left": 40 + 10 * np.sin(t), "fz_right": 40 - 10 * np.sin(t),
        "cop_left_x": zmp_x, "cop_left_y": zmp_y + 0.1, "cop_right_x": zmp_x, "cop_right_y": zmp_y - 0.1,
        "f_left_x": np.zeros(n), "f_left_y": np.zeros(n), "f_left_z": 40 + 10 * np.sin(t),
        "zmp_margin_m": 0.04 + 0.01 * np.cos(t), "zmp_error_m": np.abs(0.01 * np.sin(20 * t)),
        "support": np.where(t < 0.5, "double", "left"),
        "support_planned": np.where(t < 0.45, "double", np.where(t < 0.8, "left", "right")),
        "left_sole_x": 0.05 * t, "left_sole_y": np.full(n, 0.1), "left_sole_yaw": np.full(n, 0.2),
        "right_sole_x": 0.05 * t + 0.1, "right_sole_y": np.full(n, -0.1), "right_sole_yaw": np.zeros(n),
        "left_sole_z": np.zeros(n), "right_sole_z": np.maximum(0.0, 0.05 * np.sin(4 * t)),
        "trunk_tilt_rad": np.full(n, 0.01),
        "base_z": np.full(n, 0.6),
        "lateral_gain": np.linspace(0, 1, n),
    }
    if with_desired:
        series["zmp_desired_x"] = 0.1 * np.round(t)
        series["zmp_desired_y"] = np.zeros(n)
    series["zmp_measured_x"][50:55] = np.nan  # no contact: no measured ZMP
    square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    polys = [square if i < 100 else (square[:3] if i < 150 else np.zeros((0, 2))) for i in range(n)]
    steps = [FootstepMark("left", ContactPose(0.0, 0.1, 0.0), 0.2, 0.1, 0.0),
             FootstepMark("right", ContactPose(0.15, -0.1, 0.1), 0.2, 0.1, 0.6),
             FootstepMark("left", ContactPose(0.30, 0.1, 0.0), 0.2, 0.1, 1.2, replanned=True)]
    events = [(0.5, "liftoff", "right"), (0.8, "touchdown", "right"), (0.9, "replan", "push at 0.9 s")]
    meta = {"robot": "tiny", "scenario": "forward", "method": "advanced", "parameters": {"kp": 3000.0, "dt": dt},
            "version": "0.1.0"}
    return RunLog(t, qpos, series, steps, polys, events, meta, foot_offset_xy_m=(0.02, 0.0))


CHECKED_TICKS = slice(100, 180)
"""The ticks of `with_stepping`'s capture-point checks."""


def with_stepping(log: RunLog) -> RunLog:
    """`log` after a footstep adaptation: its last step (L1) moved 0.1 m left and 0.02 m on from
    where the plan had it, capture-point checks against the left sole at (0, 0.1) on the ticks
    CHECKED_TICKS (the checked point walking out of the sole), the adapt event."""
    n = len(log.t_s)
    log.original_footsteps = [dataclasses.replace(f, replanned=False) for f in log.footsteps]
    last = log.footsteps[-1]
    moved = last.pose.offset(0.02, 0.1)  # the step's yaw is 0: 0.02 m on, 0.1 m left
    log.footsteps = [*log.footsteps[:-1], dataclasses.replace(last, pose=moved)]
    log.capture_regions_xy_m = np.full((n, 4, 2), np.nan)
    log.capture_regions_xy_m[CHECKED_TICKS] = placed_rectangle_xy(0.0, 0.1, 0.0, 0.2, 0.1)
    k = np.arange(n)[CHECKED_TICKS]
    x = 0.002 * (k - k[0])  # leaves the sole (x within +-0.1) at the 51st check
    columns = {"dcm_x": 0.05 + x, "dcm_y": np.full(len(k), 0.12), "cp_check_x": x, "cp_check_y": np.full(len(k), 0.1),
               "cp_margin_m": np.minimum(0.1 - x, 0.05)}
    for name, values in columns.items():
        log.series[name] = np.full(n, np.nan)
        log.series[name][CHECKED_TICKS] = values
    log.events = [*log.events, (0.95, "adapt", "step 2 moved (20, 100) mm: capture point 4 mm outside the left sole")]
    return log


def read_entities(path: Path) -> dict[str, dict[str, list]]:
    """entity path -> component column name -> values (python lists, rows in file order)."""
    out: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name == "rerun.controls.RowId":
                continue
            col = batch.column(name)
            if pa.types.is_duration(col.type):  # to_pylist would round to microseconds
                col = col.cast(pa.int64())
            out[chunk.entity_path][name].extend(col.to_pylist())
    return out


def read_blueprint(path: Path) -> dict[str, dict[str, list]]:
    """Blueprint entity (`/view/<id>`, `/view/<id>/EyeControls3D`, `/time_panel`, ...) -> component
    column name -> first row's value, over all its chunks."""
    reader = RrdReader(path)
    (bp,) = reader.blueprints()
    out: dict[str, dict[str, list]] = defaultdict(dict)
    for chunk in reader.stream(store=bp):
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if ":" in name:
                out[chunk.entity_path][name] = batch.column(name).to_pylist()[0]
    return out


def views(bp: dict[str, dict[str, list]]) -> dict[str, dict]:
    """Display name -> {id, class, origin, contents (query expressions), eye (EyeControls3D columns),
    y_range}."""
    out = {}
    for entity, cols in bp.items():
        if entity.count("/") != 2 or "ViewBlueprint:display_name" not in cols:
            continue
        queries = bp.get(f"{entity}/ViewContents", {}).get("ViewContents:query", ["$origin/**"])
        out[cols["ViewBlueprint:display_name"][0]] = {
            "id": entity, "class": cols["ViewBlueprint:class_identifier"][0],
            "origin": cols["ViewBlueprint:space_origin"][0], "contents": queries,
            "eye": bp.get(f"{entity}/EyeControls3D", {}),
            "y_range": (bp.get(f"{entity}/ScalarAxis", {}).get("ScalarAxis:range") or [None])[0]}
    return out


def in_view(entity: str, view: dict) -> bool:
    """Whether `entity` matches the view's contents (`+ path`, `+ path/**`, `$origin` expanded)."""
    origin = "/" + view["origin"].strip("/")
    included = False
    for q in view["contents"]:
        q = q.strip()
        sign, expr = (q[0], q[1:].strip()) if q[:1] in "+-" else ("+", q)
        expr = expr.replace("$origin", origin.rstrip("/") or "/")
        expr = "/" + expr.strip("/")
        hit = (entity == expr[:-3] or entity.startswith(expr[:-2])) if expr.endswith("/**") else entity == expr
        if expr == "/**":
            hit = True
        if hit:
            included = sign == "+"
    return included


def rgba_u32(rgb) -> int:
    """A colour as Rerun stores it (0xRRGGBBAA)."""
    r, g, b = rgb
    return (r << 24) | (g << 16) | (b << 8) | 0xFF


def strip_centres(strips: list) -> np.ndarray:
    """The centre of each closed strip (its vertices but the closing one)."""
    return np.array([np.mean(np.array(s)[:-1, :2], axis=0) for s in strips])
