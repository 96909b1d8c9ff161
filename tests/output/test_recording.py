"""The Rerun recording, read back with rerun.chunk.RrdReader."""

from __future__ import annotations

import warnings
from collections import defaultdict

import mujoco
import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from humanoid_walk.output.recording import viewer_url, write_recording
from humanoid_walk.output.robot_scene import mesh_in_body_frame, visual_geom_ids
from tests.output.small_scene import TORSO_FACES, TORSO_VERTS, fabricated_log, read_entities, small_model


def test_blueprint_is_stored(recorded):
    _, _, path, _ = recorded
    reader = RrdReader(path)
    assert [s.application_id for s in reader.recordings()] == ["humanoid-walk"]
    (bp,) = reader.blueprints()
    views = {}
    for chunk in reader.stream(store=bp):
        batch = chunk.to_record_batch()
        if "ViewBlueprint:display_name" in batch.schema.names:
            for name, origin, cls in zip(batch.column("ViewBlueprint:display_name").to_pylist(),
                                         batch.column("ViewBlueprint:space_origin").to_pylist(),
                                         batch.column("ViewBlueprint:class_identifier").to_pylist()):
                views[name[0]] = (origin[0], cls[0])
    assert views["3D"] == ("world", "3D")
    assert views["ZMP x (m)"] == ("plots/zmp_x", "TimeSeries")
    assert views["ZMP y (m)"] == ("plots/zmp_y", "TimeSeries")
    assert views["Vertical force (N)"] == ("plots/forces", "TimeSeries")
    assert views["ZMP margin (m)"] == ("plots/margin", "TimeSeries")


def test_entities_are_there(recorded):
    _, _, _, ents = recorded
    expected = {
        "/world/robot/base", "/world/robot/leg", "/world/robot/foot", "/world/ground",
        "/world/footsteps/left", "/world/footsteps/right", "/world/support_polygon",
        "/world/zmp/desired/point", "/world/zmp/reference/trail", "/world/zmp/measured/point",
        "/world/com/simulated/point", "/world/com/simulated/ground", "/world/forces/left", "/world/forces/right",
        "/plots/zmp_x/desired", "/plots/zmp_x/reference", "/plots/zmp_x/measured", "/plots/zmp_y/measured",
        "/plots/com_x/reference", "/plots/com_x/simulated", "/plots/forces/fz_left", "/plots/forces/fz_right",
        "/plots/margin/ZMP_margin", "/plots/error/ZMP_tracking_error", "/plots/support/measured",
        "/plots/other/lateral_gain", "/events", "/metadata", "/__properties/metadata",
        "/plots/forces/events/liftoff", "/plots/forces/events/replan",
    }
    assert expected <= set(ents)
    assert "/plots/support/planned" not in ents  # not in the log: not invented


def test_measured_zmp_series_and_time_match_input(recorded):
    _, log, _, ents = recorded
    for axis in "xy":
        col = ents[f"/plots/zmp_{axis}/measured"]
        got = np.array([row[0] for row in col["Scalars:scalars"]], dtype=float)
        want = log.series[f"zmp_measured_{axis}"]
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
        assert np.nanmax(np.abs(got - want)) < 1e-9
        t_ns = np.array(col["sim_time"], dtype=np.int64)
        np.testing.assert_array_equal(t_ns, np.round(log.t_s * 1e9).astype(np.int64))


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


def test_capsule_endpoints_match_mujoco(recorded):
    model, _, _, ents = recorded
    (cols,) = [c for e, c in ents.items() if e.startswith("/world/robot/leg/") and "Capsules3D:lengths" in c]
    start = np.array(cols["Capsules3D:translations"][0][0])
    xyzw = np.array(cols["Capsules3D:quaternions"][0][0])
    length = cols["Capsules3D:lengths"][0][0]
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, xyzw[[3, 0, 1, 2]])
    end = start + rot.reshape(3, 3) @ [0, 0, length]
    ends = sorted([tuple(np.round(start, 6)), tuple(np.round(end, 6))])
    np.testing.assert_allclose(ends, [(0, 0, -0.3), (0, 0, 0)], atol=1e-6)  # the MJCF fromto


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


def test_points_vanish_where_undefined(recorded):
    _, _, _, ents = recorded
    pts = ents["/world/zmp/measured/point"]["Points3D:positions"]
    assert [len(p) for p in pts[48:57]] == [1, 1, 0, 0, 0, 0, 0, 1, 1]
    trail = ents["/world/zmp/measured/trail"]["LineStrips3D:strips"]
    assert len(trail[10]) == 1 and len(trail[10][0]) == 16 and len(trail[52]) == 0
    polys = ents["/world/support_polygon"]
    assert [len(p) for p in polys["LineStrips3D:strips"]] == [1, 1, 0]  # logged on change only
    assert len(polys["LineStrips3D:strips"][0][0]) == 5  # closed square
    forces = ents["/world/forces/left"]
    np.testing.assert_allclose(forces["Arrows3D:vectors"][0][0], [0, 0, 0.040], atol=1e-6)


def test_footsteps_events_metadata(recorded):
    _, log, _, ents = recorded
    left = ents["/world/footsteps/left"]
    assert len(left["LineStrips3D:strips"][0]) == 2
    assert sum("replanned" in s for s in left["LineStrips3D:labels"][0]) == 1
    right_rect = np.array(ents["/world/footsteps/right"]["LineStrips3D:strips"][0][0])
    np.testing.assert_allclose(right_rect[:4, :2].mean(axis=0), [0.15, -0.1], atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(right_rect[0, :2] - right_rect[1, :2]), 0.2, atol=1e-6)
    texts = [t[0] for t in ents["/events"]["TextLog:text"]]
    assert texts == ["liftoff: right", "touchdown: right", "replan: push at 0.9 s"]
    props = ents["/__properties/metadata"]
    assert props["robot"] == [["tiny"]] and props["parameters.kp"] == [[3000.0]]
    assert "advanced" in ents["/metadata"]["TextDocument:text"][0][0]


def test_stand_without_desired_zmp_and_two_runs_do_not_mix(tmp_path):
    model = small_model()
    a, b = tmp_path / "a.rrd", tmp_path / "b.rrd"
    write_recording(a, model, fabricated_log(model, n=60, with_desired=False))
    write_recording(b, model, fabricated_log(model, n=90))
    ea, eb = read_entities(a), read_entities(b)
    assert "/plots/zmp_x/desired" not in ea and "/world/zmp/desired/point" not in ea
    assert len(ea["/plots/zmp_x/measured"]["Scalars:scalars"]) == 60
    assert len(eb["/plots/zmp_x/measured"]["Scalars:scalars"]) == 90
    ids = {RrdReader(p).recordings()[0].recording_id for p in (a, b)}
    assert len(ids) == 2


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


def test_bad_log_shape_is_refused(tmp_path):
    model = small_model()
    log = fabricated_log(model, n=20)
    log.qpos = log.qpos[:, :-1]
    with pytest.raises(ValueError, match="qpos"):
        write_recording(tmp_path / "x.rrd", model, log)


def test_live_stream_to_a_listening_server(tmp_path):
    """--connect: the data goes to a gRPC server as well as to the (complete) file."""
    model = small_model()
    server = rr.RecordingStream("viewer-stand-in")
    url = server.serve_grpc(grpc_port=_free_port())
    path = tmp_path / "live.rrd"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            address = url.split("//")[1].split("/")[0]  # host:port
            write_recording(path, model, fabricated_log(model, n=30), connect=address)
            write_recording(None, model, fabricated_log(model, n=30), connect=address)  # live only
    finally:
        server.disconnect()
    assert len(read_entities(path)["/plots/zmp_x/measured"]["Scalars:scalars"]) == 30


def test_spawn_without_display_warns_and_writes_the_file(tmp_path, monkeypatch):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)
    model = small_model()
    path = tmp_path / "spawn.rrd"
    with pytest.warns(RuntimeWarning, match="no display"):
        write_recording(path, model, fabricated_log(model, n=30), spawn=True)
    assert len(read_entities(path)["/plots/zmp_x/measured"]["Scalars:scalars"]) == 30


@pytest.mark.slow
def test_unreachable_viewer_warns_but_writes_the_file(tmp_path):
    model = small_model()
    path = tmp_path / "nolive.rrd"
    with pytest.warns(RuntimeWarning, match="live Rerun stream failed"):
        write_recording(path, model, fabricated_log(model, n=30), connect=f"127.0.0.1:{_free_port()}")
    assert len(read_entities(path)["/plots/zmp_x/measured"]["Scalars:scalars"]) == 30


def test_viewer_url():
    assert viewer_url("") == "rerun+http://127.0.0.1:9876/proxy"
    assert viewer_url("10.0.0.2:9000") == "rerun+http://10.0.0.2:9000/proxy"
    assert viewer_url("rerun+https://host/proxy") == "rerun+https://host/proxy"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
