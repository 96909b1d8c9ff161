"""The robot's geometry and bodies for the recording: drawn geoms, entity names, world poses per tick."""

from __future__ import annotations

import mujoco
import numpy as np

from humanoid_walk.output.recording import write_recording
from humanoid_walk.output.robot_scene import body_poses, visual_geom_ids
from tests.output.small_scene import fabricated_log, read_entities, small_model


def test_body_poses_shape():
    model = small_model()
    log = fabricated_log(model, n=5)
    pos, quat = body_poses(model, log.qpos, [1, 3])
    assert pos.shape == (5, 2, 3) and quat.shape == (5, 2, 4)
    np.testing.assert_allclose(pos[:, 0, 0], log.qpos[:, 0])


def test_no_geom_numbers_in_entity_names(recorded):
    _, _, _, ents = recorded
    drawn = [e for e in ents if e.startswith("/world/robot/") and e.count("/") == 4]
    assert drawn and not [e for e in drawn if e.split("/")[-1].startswith("geom_")]
    assert {e.split("/")[-1] for e in drawn} >= {"torso_mesh", "capsule", "box", "ellipsoid"}


def test_capsule_endpoints_match_mujoco(recorded):
    _, _, _, ents = recorded
    (cols,) = [c for e, c in ents.items() if e.startswith("/world/robot/leg/") and "Capsules3D:lengths" in c]
    start = np.array(cols["Capsules3D:translations"][0][0])
    xyzw = np.array(cols["Capsules3D:quaternions"][0][0])
    length = cols["Capsules3D:lengths"][0][0]
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, xyzw[[3, 0, 1, 2]])
    end = start + rot.reshape(3, 3) @ [0, 0, length]
    ends = sorted([tuple(np.round(start, 6)), tuple(np.round(end, 6))])
    np.testing.assert_allclose(ends, [(0, 0, -0.3), (0, 0, 0)], atol=1e-6)  # the MJCF fromto


def test_visual_only_geoms_win(tmp_path):
    model = small_model(visual_feet=True)
    ids = visual_geom_ids(model)
    assert [model.geom_type[g] for g in ids] == [mujoco.mjtGeom.mjGEOM_CYLINDER]
    path = tmp_path / "v.rrd"
    write_recording(path, model, fabricated_log(model, n=20))
    ents = read_entities(path)
    drawn = [e for e, c in ents.items() if e.startswith("/world/robot/") and e.count("/") == 4]
    assert len(drawn) == 1 and "Cylinders3D:lengths" in ents[drawn[0]]
    # bodies without a drawn geom get no transform, except the floating base (camera tracking)
    assert "/world/robot/leg" not in ents and "/world/robot/base" in ents
