"""The robot in a recording: meshes with normals, primitives, body transforms per tick."""

from __future__ import annotations

from collections import defaultdict

import mujoco
import numpy as np

from humanoid_walk.output.robot_entities import _vertex_normals, run_framing
from humanoid_walk.output.robot_scene import mesh_in_body_frame, robot_scene
from tests.output.small_scene import TORSO_FACES, TORSO_VERTS, small_model


def test_meshes_and_primitives_are_there(recorded):
    model, _, _, ents = recorded
    meshes = {e: c for e, c in ents.items() if "Mesh3D:vertex_positions" in c and e.startswith("/world/robot/")}
    assert len(meshes) == 1
    (path, cols), = meshes.items()
    assert path.startswith("/world/robot/base/")
    verts = np.array(cols["Mesh3D:vertex_positions"][0])
    faces = np.array(cols["Mesh3D:triangle_indices"][0])
    assert verts.shape == (int(model.mesh_vertnum[0]), 3) and faces.shape == (int(model.mesh_facenum[0]), 3)
    # the body-frame vertices are the ones given to MjSpec, shifted by the geom position
    np.testing.assert_allclose(verts, TORSO_VERTS + [0, 0, 0.02], atol=1e-6)
    np.testing.assert_array_equal(faces, TORSO_FACES)
    normals = np.array(cols["Mesh3D:vertex_normals"][0])
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
    prim = defaultdict(list)  # body -> archetype of each drawn geom
    for e, c in ents.items():
        if e.startswith("/world/robot/") and e.count("/") == 4:
            prim[e.split("/")[3]].append(next(iter(c)).split(":")[0])
    assert {k: sorted(v) for k, v in prim.items()} == {"base": ["Mesh3D"], "leg": ["Capsules3D"],
                                                      "foot": ["Boxes3D", "Ellipsoids3D"]}


def test_body_transforms_equal_mj_kinematics(recorded):
    model, log, _, ents = recorded
    data = mujoco.MjData(model)
    foot = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "foot")
    col = ents["/world/robot/foot"]
    assert len(col["Transform3D:translation"]) == len(log.t_s)
    for tick in (0, 77, 199):
        data.qpos[:] = log.qpos[tick]
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(col["Transform3D:translation"][tick][0], data.xpos[foot], atol=1e-6)
        xyzw = np.array(col["Transform3D:quaternion"][tick][0])
        np.testing.assert_allclose(xyzw[[3, 0, 1, 2]], data.xquat[foot], atol=1e-6)
    # the world pose of a mesh vertex: body transform applied to the body-frame vertex equals MuJoCo's geom pose
    data.qpos[:] = log.qpos[120]
    mujoco.mj_kinematics(model, data)
    verts, _ = mesh_in_body_frame(model, 1)
    base = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "base")
    world = verts @ data.xmat[base].reshape(3, 3).T + data.xpos[base]
    mid = model.geom_dataid[1]
    mj_world = model.mesh_vert[model.mesh_vertadr[mid]:][:8] @ data.geom_xmat[1].reshape(3, 3).T + data.geom_xpos[1]
    np.testing.assert_allclose(world, mj_world, atol=1e-6)


def test_vertex_normals_are_unit_and_zero_for_a_vertex_without_face():
    verts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [5.0, 5.0, 5.0]])
    normals = _vertex_normals(verts, np.array([[0, 1, 2]], dtype=np.uint32))
    np.testing.assert_allclose(normals, [[0, 0, 1], [0, 0, 1], [0, 0, 1], [0, 0, 0]])


def test_the_cameras_frame_the_pelvis_at_the_first_tick():
    scene = robot_scene(small_model())
    pos = np.zeros((3, len(scene.bodies), 3))
    pos[0, scene.root_index] = [0.1, -0.2, 0.6]
    framing = run_framing(scene, pos)
    assert framing.tracked_entity == scene.tracked_entity and framing.pelvis_xyz_m == (0.1, -0.2, 0.6)
    assert run_framing(scene, pos[:0]).pelvis_xyz_m == (0.0, 0.0, 1.0)  # no tick: the default
