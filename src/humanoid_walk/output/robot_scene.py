"""The robot's visual geometry from the MuJoCo model (meshes, primitives, colours, entity names from
body names) and the world poses of its bodies, for the recording.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_walk.output.entity_paths import numbered, path_part
from humanoid_walk.output.lazy_modules import mujoco
from humanoid_walk.output.run_log import RunLog
from humanoid_walk.output.terrain_scene import TerrainBox, terrain_boxes

# ----------------------------------------------------------------------------------------------
# model geometry


def visual_geom_ids(model: mujoco.MjModel) -> list[int]:
    """Geoms to draw: the robot's visual-only geoms (contype = conaffinity = 0) when it has any,
    otherwise every geom of a non-world body; fully transparent geoms are left out."""
    robot = np.flatnonzero(model.geom_bodyid > 0)
    visual_only = robot[(model.geom_contype[robot] == 0) & (model.geom_conaffinity[robot] == 0)]
    ids = visual_only if len(visual_only) else robot
    return [int(g) for g in ids if _geom_rgba(model, int(g))[3] > 0]


def root_body_id(model: mujoco.MjModel) -> int:
    """The body carrying the free joint (the floating base), else body 1."""
    free = np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
    if len(free):
        return int(model.jnt_bodyid[free[0]])
    return 1 if model.nbody > 1 else 0


def body_entity_names(model: mujoco.MjModel) -> list[str]:
    """One entity path part per body (its name, or `body_<i>` when unnamed or duplicated)."""
    names: list[str] = []
    seen: set[str] = set()
    for b in range(model.nbody):
        name = path_part(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or f"body_{b}")
        if name in seen:
            name = f"{name}_{b}"
        seen.add(name)
        names.append(name)
    return names


def _geom_rgba(model: mujoco.MjModel, g: int) -> np.ndarray:
    rgba = np.array(model.geom_rgba[g], dtype=float)
    mat = int(model.geom_matid[g])
    if mat >= 0 and np.allclose(rgba, [0.5, 0.5, 0.5, 1.0]):
        rgba = np.array(model.mat_rgba[mat], dtype=float)
    return rgba


def _rgba8(rgba: np.ndarray) -> list[int]:
    return [round(255 * min(max(c, 0.0), 1.0)) for c in rgba]


def quat_xyzw(wxyz: np.ndarray) -> np.ndarray:
    """MuJoCo quaternions are w, x, y, z; Rerun wants x, y, z, w."""
    return np.asarray(wxyz)[..., [1, 2, 3, 0]]


def _rotation(quat_wxyz: np.ndarray) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat_wxyz, dtype=float))
    return mat.reshape(3, 3)


def mesh_in_body_frame(model: mujoco.MjModel, g: int) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) of mesh geom `g` expressed in its body's frame, m, and triangles (F, 3)."""
    mid = int(model.geom_dataid[g])
    v0, nv = int(model.mesh_vertadr[mid]), int(model.mesh_vertnum[mid])
    f0, nf = int(model.mesh_faceadr[mid]), int(model.mesh_facenum[mid])
    verts = np.asarray(model.mesh_vert[v0:v0 + nv], dtype=float)
    faces = np.asarray(model.mesh_face[f0:f0 + nf], dtype=np.uint32)
    verts = verts @ _rotation(model.geom_quat[g]).T + model.geom_pos[g]
    return verts, faces


@dataclass
class GeomShape:
    """One drawn geom in its body's frame: a Rerun archetype name and its arguments (numpy only)."""

    entity: str
    archetype: str  # Mesh3D | Boxes3D | Ellipsoids3D | Capsules3D | Cylinders3D
    fields: dict[str, object]


@dataclass
class RobotScene:
    """What the recording needs from the model, without rerun and cheap to pickle: the drawn
    geoms, the bodies that carry them (plus the floating base) and their entity paths, and the
    terrain's solids."""

    bodies: list[int]
    body_entities: list[str]
    root_entity: str | None
    geoms: list[GeomShape]
    tracked_entity: str | None = None
    """A drawn geom of the floating base (or of the body with geometry nearest to it): what a 3D
    view's camera follows (the viewer cannot follow an entity that has only a transform)."""
    terrain: tuple[TerrainBox, ...] = ()
    """The world's terrain solids (`terrain_scene`); none on a flat floor."""

    @property
    def root_index(self) -> int | None:
        """Index of the floating base in `bodies`."""
        if self.root_entity is None:
            return None
        return self.body_entities.index(self.root_entity)


def _geom_shape(model: mujoco.MjModel, g: int, entity: str) -> GeomShape | None:
    """Geom `g` in its body's frame; None for types not drawn (planes, height fields, ...)."""
    kind = int(model.geom_type[g])
    size = np.asarray(model.geom_size[g], dtype=float)
    pos = np.asarray(model.geom_pos[g], dtype=float)
    quat = quat_xyzw(model.geom_quat[g])
    color = _rgba8(_geom_rgba(model, g))
    T = mujoco.mjtGeom
    if kind == T.mjGEOM_MESH:
        verts, faces = mesh_in_body_frame(model, g)
        return GeomShape(entity, "Mesh3D", {"vertex_positions": verts.astype(np.float32), "triangle_indices": faces,
                                            "albedo_factor": color})
    if kind == T.mjGEOM_BOX:
        fields = {"half_sizes": [size], "centers": [pos], "quaternions": [quat]}
        archetype = "Boxes3D"
    elif kind in (T.mjGEOM_SPHERE, T.mjGEOM_ELLIPSOID):
        half = np.full(3, size[0]) if kind == T.mjGEOM_SPHERE else size
        fields = {"half_sizes": [half], "centers": [pos], "quaternions": [quat]}
        archetype = "Ellipsoids3D"
    elif kind == T.mjGEOM_CAPSULE:
        # Rerun's capsule runs from its translation along +z; MuJoCo's is centred on the geom.
        start = pos - _rotation(model.geom_quat[g])[:, 2] * size[1]
        fields = {"lengths": [2 * size[1]], "radii": [size[0]], "translations": [start], "quaternions": [quat]}
        archetype = "Capsules3D"
    elif kind == T.mjGEOM_CYLINDER:
        fields = {"lengths": [2 * size[1]], "radii": [size[0]], "centers": [pos], "quaternions": [quat]}
        archetype = "Cylinders3D"
    else:
        return None
    fields["colors"] = [color]
    return GeomShape(entity, archetype, fields)


_GEOM_KIND = {"Mesh3D": "mesh", "Boxes3D": "box", "Ellipsoids3D": "ellipsoid", "Capsules3D": "capsule",
              "Cylinders3D": "cylinder"}


def geom_entity_part(model: mujoco.MjModel, g: int, archetype: str) -> str:
    """A readable entity name for geom `g`: its own name, else its mesh's name (from the mesh file
    of the URDF link), else its shape (`box`, `cylinder`, ...)."""
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
    if not name and int(model.geom_type[g]) == mujoco.mjtGeom.mjGEOM_MESH:
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_MESH, int(model.geom_dataid[g]))
    return path_part(name) if name else _GEOM_KIND.get(archetype, "geom")


def _body_depth(model: mujoco.MjModel, b: int) -> int:
    depth = 0
    while b > 0:
        b, depth = int(model.body_parentid[b]), depth + 1
    return depth


def robot_scene(model: mujoco.MjModel) -> RobotScene:
    """The drawn geoms of `model` (see `visual_geom_ids`), the bodies to pose each tick and the
    terrain's solids."""
    names = body_entity_names(model)
    geoms = visual_geom_ids(model)
    root = root_body_id(model)
    bodies = sorted(b for b in {int(model.geom_bodyid[g]) for g in geoms} | {root} if b > 0)
    shapes, taken, owner = [], set(), []
    for g in geoms:
        body = int(model.geom_bodyid[g])
        shape = _geom_shape(model, g, "")
        if shape is None:
            continue
        base = f"world/robot/{names[body]}/{geom_entity_part(model, g, shape.archetype)}"
        entity = numbered(base, taken)
        taken.add(entity)
        shape.entity = entity
        shapes.append(shape)
        owner.append(body)
    tracked = None
    if shapes:  # the root's own geometry, else the shallowest body's (ties: lowest body id)
        near = min(range(len(shapes)), key=lambda i: (owner[i] != root, _body_depth(model, owner[i]), owner[i]))
        tracked = shapes[near].entity
    return RobotScene(bodies=bodies, body_entities=[f"world/robot/{names[b]}" for b in bodies],
                      root_entity=f"world/robot/{names[root]}" if root > 0 else None, geoms=shapes,
                      tracked_entity=tracked, terrain=terrain_boxes(model))


def log_body_poses(model: mujoco.MjModel, log: RunLog, rows: np.ndarray,
                   bodies: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """Body poses of `log` at `rows`: its own `body_pos_m` / `body_quat_wxyz` when it has them
    (taken from the simulation), else recomputed from qpos."""
    ids = np.asarray(bodies, dtype=int)
    if log.body_pos_m is not None and log.body_quat_wxyz is not None:
        bp, bq = np.asarray(log.body_pos_m), np.asarray(log.body_quat_wxyz)
        if bp.shape == (len(log.qpos), model.nbody, 3) and bq.shape == (len(log.qpos), model.nbody, 4):
            return bp[rows][:, ids], bq[rows][:, ids]
    return body_poses(model, np.asarray(log.qpos, dtype=float)[rows], bodies)


def body_poses(model: mujoco.MjModel, qpos: np.ndarray, bodies: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, B, 3), m, and quaternions (T, B, 4) wxyz of `bodies` for each qpos row."""
    data = mujoco.MjData(model)
    ids = np.asarray(bodies, dtype=int)
    pos = np.empty((len(qpos), len(ids), 3))
    quat = np.empty((len(qpos), len(ids), 4))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        pos[i] = data.xpos[ids]
        quat[i] = data.xquat[ids]
    return pos, quat
