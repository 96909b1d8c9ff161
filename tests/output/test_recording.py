"""The Rerun recording, read back with rerun.chunk.RrdReader."""

from __future__ import annotations

import warnings
from collections import defaultdict

import mujoco
import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from humanoid_walk.geometry import placed_rectangle_xy
from humanoid_walk.output.plot_series import GREY, MAGENTA, TEAL
from humanoid_walk.output.recording import write_recording
from humanoid_walk.output.recording_stream import viewer_url
from humanoid_walk.output.robot_scene import mesh_in_body_frame, visual_geom_ids
from tests.output.small_scene import (
    CHECKED_TICKS,
    TORSO_FACES,
    TORSO_VERTS,
    fabricated_log,
    in_view,
    read_blueprint,
    read_entities,
    small_model,
    views,
    with_stepping,
)


def test_blueprint_is_stored(recorded):
    _, _, path, _ = recorded
    reader = RrdReader(path)
    assert [s.application_id for s in reader.recordings()] == ["humanoid-walk"]
    v = views(read_blueprint(path))
    assert (v["3D"]["origin"], v["3D"]["class"]) == ("world", "3D")
    for key in ("zmp_error", "zmp_x_foot", "zmp_y", "margin", "forces", "com_error", "zmp_x", "support", "other"):
        (view,) = [x for x in v.values() if x["origin"] == f"plots/{key}"]
        assert view["class"] == "TimeSeries"
    assert v["Events"]["class"] == "TextLog" and v["Metadata"]["class"] == "TextDocument"


def test_the_first_plots_are_the_zmp_error_and_the_zmp_from_the_foot(recorded):
    _, _, path, _ = recorded
    bp = read_blueprint(path)
    v = views(bp)
    by_id = {x["id"].removeprefix("/"): name for name, x in v.items()}
    containers = {e.removeprefix("/"): c for e, c in bp.items() if "ContainerBlueprint:contents" in c}
    stacks = [c["ContainerBlueprint:contents"] for c in containers.values()
              if any(by_id.get(item, "").startswith("ZMP tracking error") for item in c["ContainerBlueprint:contents"])]
    (stack,) = stacks
    assert [v[by_id[item]]["origin"] for item in stack[:4]] == ["plots/zmp_error", "plots/zmp_x_foot", "plots/zmp_y",
                                                                "plots/margin"]


def test_the_3d_camera_follows_an_entity_with_geometry(recorded):
    _, log, path, ents = recorded
    v = views(read_blueprint(path))
    tracked = "/" + v["3D"]["eye"]["EyeControls3D:tracking_entity"][0]
    assert tracked.startswith("/world/robot/base/")
    assert any(c.startswith(("Mesh3D:", "Boxes3D:", "Capsules3D:", "Ellipsoids3D:", "Cylinders3D:"))
               for c in ents[tracked])
    parent = tracked.rsplit("/", 1)[0]
    assert len(ents[parent]["Transform3D:translation"]) == len(log.t_s)  # it moves with the pelvis
    # the camera starts beside and ahead of the pelvis, at about its height
    eye = np.array(v["3D"]["eye"]["EyeControls3D:position"][0])
    target = np.array(v["3D"]["eye"]["EyeControls3D:look_target"][0])
    np.testing.assert_allclose(target, ents[parent]["Transform3D:translation"][0][0], atol=1e-6)
    assert eye[0] > target[0] and eye[1] < target[1] and abs(eye[2] - target[2]) < 0.5 * target[2]


def test_the_top_view_follows_the_com_projection_and_shows_the_ground_markings(recorded):
    _, log, path, ents = recorded
    (top,) = [x for name, x in views(read_blueprint(path)).items() if name.startswith("Feet from above")]
    tracked = "/" + top["eye"]["EyeControls3D:tracking_entity"][0]
    assert tracked == "/world/com/simulated/ground" and in_view(tracked, top)
    assert "Points3D:positions" in ents[tracked]
    xy = np.array([row[0] for row in ents[tracked]["Transform3D:translation"]])[:, :2]
    np.testing.assert_allclose(xy, np.c_[log.series["com_x"], log.series["com_y"]], atol=1e-6)
    eye = np.array(top["eye"]["EyeControls3D:position"][0])
    assert eye[2] > 0.2 and top["eye"]["EyeControls3D:eye_up"][0] == [0.0, 1.0, 0.0]  # from above, +y up
    for entity in ("/world/zmp/measured/point", "/world/zmp/desired/trail", "/world/support_polygon",
                   "/world/support_polygon/fill", "/world/footsteps/left", "/world/ground"):
        assert in_view(entity, top), entity
    assert not in_view("/world/robot/foot/box", top)  # the feet would hide the ZMP


def test_time_starts_paused_with_the_time_panel_on_sim_time(recorded):
    _, _, path, _ = recorded
    panel = read_blueprint(path)["/time_panel"]
    assert panel["TimePanelBlueprint:timeline"] == ["sim_time"]
    assert panel["TimePanelBlueprint:play_state"] == [rr.blueprint.components.PlayState.Paused.value]


def test_every_plotted_entity_is_in_a_view(recorded):
    _, _, path, ents = recorded
    v = views(read_blueprint(path))
    plotted = [e for e in ents if e.startswith("/plots/")]
    assert len(plotted) > 20
    for entity in plotted + ["/events", "/metadata"]:
        assert any(in_view(entity, view) for view in v.values()), entity


def test_zmp_error_is_measured_minus_reference_in_mm(recorded):
    _, log, _, ents = recorded
    for axis in "xy":
        got = np.array([row[0] for row in ents[f"/plots/zmp_error/sim/{axis}"]["Scalars:scalars"]], dtype=float)
        want = 1e3 * (log.series[f"zmp_measured_{axis}"] - log.series[f"zmp_ref_{axis}"])
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
        assert np.nanmax(np.abs(got - want)) < 1e-9


def test_zmp_x_in_the_stance_foot_in_single_support(recorded):
    _, log, _, ents = recorded
    s = log.series
    got = np.array([row[0] for row in ents["/plots/zmp_x_foot/plan/reference"]["Scalars:scalars"]], dtype=float)
    for i in (120, 180):  # planned left, right support
        left = np.array([s["left_sole_x"][i] + 0.02 * np.cos(0.2), s["left_sole_y"][i] + 0.02 * np.sin(0.2)])
        right = np.array([s["right_sole_x"][i] + 0.02, s["right_sole_y"][i]])
        phase = s["support_planned"][i]
        centre, yaw = {"left": (left, 0.2), "right": (right, 0.0)}[phase]
        rel = np.array([s["zmp_ref_x"][i], s["zmp_ref_y"][i]]) - centre
        assert got[i] == pytest.approx(1e3 * (np.cos(yaw) * rel[0] + np.sin(yaw) * rel[1]), abs=1e-9), phase
    double = np.array(s["support_planned"]) == "double"
    assert np.isnan(got[double]).all() and np.isfinite(got[~double]).all()


def test_measured_lines_are_drawn_last_and_planned_ones_thinner(recorded):
    _, _, _, ents = recorded
    for plot in ("zmp_y", "zmp_x", "zmp_x_foot"):
        lines = sorted(e for e in ents if e.startswith(f"/plots/{plot}/"))  # the viewer's draw order
        kinds = ["plan/reference", "sim/measured"] if plot == "zmp_x_foot" else ["plan/desired", "plan/reference",
                                                                               "sim/measured"]
        assert lines == [f"/plots/{plot}/{k}" for k in kinds]
        widths = [ents[e]["SeriesLines:widths"][0][0] for e in lines]
        assert widths == sorted(widths) and widths[0] < widths[-1]
    kinds = ("plan/desired", "plan/reference", "sim/measured")
    colors = {ents[f"/plots/zmp_y/{k}"]["SeriesLines:colors"][0][0] for k in kinds}
    assert len(colors) == 3


def test_margin_plot_has_zero_in_range_and_a_zero_line(recorded):
    _, log, path, ents = recorded
    (margin,) = [x for x in views(read_blueprint(path)).values() if x["origin"] == "plots/margin"]
    lo, hi = margin["y_range"]
    values = 1e3 * log.series["zmp_margin_m"]
    assert lo < 0 < hi and lo <= values.min() and hi > values.max()
    assert ents["/plots/margin/axis/zero"]["Scalars:scalars"] == [[0.0], [0.0]]
    assert min(e for e in ents if e.startswith("/plots/margin/")) == "/plots/margin/axis/zero"  # drawn first


def test_legends_sit_above_the_data(recorded):
    """Each main plot's fixed y range leaves room above its data, where its legend (top corner) goes."""
    _, _, path, ents = recorded
    for view in views(read_blueprint(path)).values():
        if view["class"] != "TimeSeries" or view["y_range"] is None:
            continue
        values = [v[0] for e, c in ents.items() if in_view(e, view) for v in c.get("Scalars:scalars", []) if v]
        values = np.array(values, dtype=float)
        lo, hi = view["y_range"]
        top = np.nanmax(values)
        assert lo <= np.nanmin(values) and (hi - top) > 0.2 * (hi - lo), view["origin"]


def test_no_geom_numbers_in_entity_names(recorded):
    _, _, _, ents = recorded
    drawn = [e for e in ents if e.startswith("/world/robot/") and e.count("/") == 4]
    assert drawn and not [e for e in drawn if e.split("/")[-1].startswith("geom_")]
    assert {e.split("/")[-1] for e in drawn} >= {"torso_mesh", "capsule", "box", "ellipsoid"}


def test_the_first_frame_comes_before_the_meshes_in_the_file(recorded):
    """A viewer loading the file shows the first tick with every mesh where it belongs: each body's
    pose at the first tick is written before any mesh, and the static scene before the run."""
    _, log, path, _ = recorded
    order = [(c.entity_path, c.is_static, c.num_rows) for c in RrdReader(path).stream()]
    first_mesh = min(i for i, (e, static, _) in enumerate(order) if static and e.count("/") == 4
                     and e.startswith("/world/robot/"))
    bodies = {"/world/robot/base", "/world/robot/leg", "/world/robot/foot"}
    first_pose = {e: i for i, (e, static, _) in reversed(list(enumerate(order))) if e in bodies and not static}
    assert set(first_pose) == bodies and max(first_pose.values()) < first_mesh
    ground = next(i for i, (e, *_) in enumerate(order) if e == "/world/ground")
    plots = min(i for i, (e, *_) in enumerate(order) if e.startswith("/plots/"))
    assert ground < plots
    ents = read_entities(path)
    t0_ns = round(log.t_s[0] * 1e9)
    for body in bodies:
        assert ents[body]["sim_time"][0] == t0_ns


def test_entities_are_there(recorded):
    _, _, _, ents = recorded
    expected = {
        "/world/robot/base", "/world/robot/leg", "/world/robot/foot", "/world/ground",
        "/world/footsteps/left", "/world/footsteps/right", "/world/support_polygon",
        "/world/support_polygon/fill",
        "/world/zmp/desired/point", "/world/zmp/reference/trail", "/world/zmp/measured/point",
        "/world/com/simulated/point", "/world/com/simulated/ground", "/world/forces/left", "/world/forces/right",
        "/plots/zmp_x/plan/desired", "/plots/zmp_x/plan/reference", "/plots/zmp_x/sim/measured",
        "/plots/zmp_y/sim/measured", "/plots/zmp_error/sim/x", "/plots/zmp_error/sim/y",
        "/plots/zmp_x_foot/sim/measured", "/plots/com_error/sim/x", "/plots/com_y/plan/reference",
        "/plots/com_y/sim/simulated", "/plots/forces/sim/fz_left", "/plots/forces/sim/fz_right",
        "/plots/margin/sim/margin", "/plots/margin/axis/zero", "/plots/support/sim/measured",
        "/plots/support/plan/planned", "/plots/feet_z/sim/right", "/plots/trunk/sim/tilt",
        "/plots/other/sim/lateral_gain", "/events", "/metadata", "/__properties/metadata", "/__properties/framing",
        "/plots/forces/events/liftoff", "/plots/forces/events/replan",
    }
    assert expected <= set(ents)
    assert "/plots/com_error/plan/commanded_x" not in ents  # not in the log: not invented
    assert not [e for e in ents if e.startswith("/plots/other/") and e.split("/")[-1] in ("base_z", "left_sole_x")]


def test_measured_zmp_series_and_time_match_input(recorded):
    _, log, _, ents = recorded
    for axis in "xy":
        col = ents[f"/plots/zmp_{axis}/sim/measured"]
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
    _, _, _, ents = recorded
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


@pytest.fixture(scope="module")
def stepped(tmp_path_factory):
    """The fabricated run after a footstep adaptation (`with_stepping`), recorded and read back."""
    model = small_model()
    log = with_stepping(fabricated_log(model))
    path = tmp_path_factory.mktemp("stepped") / "recording.rrd"
    write_recording(path, model, log)
    return log, path, read_entities(path)


def _centres(strips: list) -> np.ndarray:
    """The centre of each closed strip (its vertices but the closing one)."""
    return np.array([np.mean(np.array(s)[:-1, :2], axis=0) for s in strips])


@pytest.mark.sim
def test_adapted_footsteps_are_drawn_over_where_the_plan_had_them(stepped):
    log, _, ents = stepped
    adapted, original = ents["/world/footsteps/adapted"], ents["/world/footsteps/original"]
    np.testing.assert_allclose(_centres(adapted["LineStrips3D:strips"][0]), [[0.32, 0.2]], atol=1e-6)
    np.testing.assert_allclose(_centres(original["LineStrips3D:strips"][0]), [[0.30, 0.1]], atol=1e-6)
    assert adapted["LineStrips3D:labels"][0] == ["L1 adapted t=1.20s"]
    assert original["LineStrips3D:labels"][0] == ["L1 before adaptation"]
    assert adapted["LineStrips3D:colors"][0] == [_rgba(MAGENTA)] and original["LineStrips3D:colors"][0] == [_rgba(GREY)]
    assert original["LineStrips3D:strips"][0][0][0][2] < adapted["LineStrips3D:strips"][0][0][0][2]  # drawn under
    # the steps the adaptation left alone keep their look, the moved one is no longer among them
    assert len(ents["/world/footsteps/left"]["LineStrips3D:strips"][0]) == 1
    assert ents["/world/footsteps/left"]["LineStrips3D:labels"][0] == ["L0 t=0.00s"]
    assert len(ents["/world/footsteps/right"]["LineStrips3D:strips"][0]) == 1


@pytest.mark.sim
def test_capture_point_check_is_drawn_per_tick_and_vanishes_where_no_check_ran(stepped):
    log, _, ents = stepped
    checked = np.zeros(len(log.t_s), dtype=bool)
    checked[CHECKED_TICKS] = True
    region = ents["/world/capture/region"]["LineStrips3D:strips"]
    ring = ents["/world/capture/checked"]["LineStrips3D:strips"]
    dcm = ents["/world/capture/dcm"]["Points3D:positions"]
    for rows in (region, ring, dcm):
        assert [len(r) for r in rows] == checked.astype(int).tolist()
    k = CHECKED_TICKS.start + 60  # the checked point out of the sole
    closed = np.array(region[k][0])
    np.testing.assert_allclose(closed[:4, :2], placed_rectangle_xy(0.0, 0.1, 0.0, 0.2, 0.1), atol=1e-6)
    np.testing.assert_allclose(closed[4], closed[0], atol=0)  # a closed outline
    s = log.series
    np.testing.assert_allclose(_centres(ring[k]), [[s["cp_check_x"][k], s["cp_check_y"][k]]], atol=1e-6)
    np.testing.assert_allclose(dcm[k][0][:2], [s["dcm_x"][k], s["dcm_y"][k]], atol=1e-6)
    assert 0.0 < dcm[k][0][2] < 0.02 and 0.0 < closed[0][2] < 0.02  # on the ground
    for entity in ("region", "checked", "dcm"):
        kind = "Points3D" if entity == "dcm" else "LineStrips3D"
        assert ents[f"/world/capture/{entity}"][f"{kind}:colors"] == [[_rgba(TEAL)]]


@pytest.mark.sim
def test_the_views_show_and_name_the_stepping_marks(stepped):
    _, path, ents = stepped
    v = views(read_blueprint(path))
    (top,) = [x for name, x in v.items() if name.startswith("Feet from above")]
    (three_d,) = [x for name, x in v.items() if name.startswith("3D")]
    assert three_d["origin"] == "world"
    title = next(name for name, x in v.items() if x is three_d)
    assert "DCM" in title and "checked point" in title and "adapted" in title and "before" in title
    for entity in ("/world/capture/region", "/world/capture/checked", "/world/capture/dcm",
                   "/world/footsteps/adapted", "/world/footsteps/original"):
        assert in_view(entity, top) and in_view(entity, three_d), entity
    (margin,) = [x for x in v.values() if x["origin"] == "plots/cp_margin"]
    lo, hi = margin["y_range"]
    got = np.array([r[0] for r in ents["/plots/cp_margin/sim/margin"]["Scalars:scalars"]], dtype=float)
    assert np.isnan(got[:CHECKED_TICKS.start]).all() and np.nanmin(got) == pytest.approx(-58.0)
    assert lo < np.nanmin(got) < 0 < np.nanmax(got) < hi
    assert ents["/plots/cp_margin/axis/zero"]["Scalars:scalars"] == [[0.0], [0.0]]


@pytest.mark.sim
def test_adapt_events_are_logged_and_marked_as_the_other_events_are(stepped):
    _, _, ents = stepped
    texts = [t[0] for t in ents["/events"]["TextLog:text"]]
    levels = [lv[0] for lv in ents["/events"]["TextLog:level"]]
    i = texts.index("adapt: step 2 moved (20, 100) mm: capture point 4 mm outside the left sole")
    assert levels[i] == "WARN" and texts[i - 1].startswith("replan")  # in time order
    marker = ents["/plots/forces/events/adapt"]
    assert marker["Scalars:scalars"] == [[0.0]] and marker["SeriesPoints:names"] == [["adapt"]]
    assert marker["SeriesPoints:colors"] == [[_rgba(MAGENTA)]]  # the adapted footsteps' colour
    markers = {ents[f"/plots/forces/events/{k}"]["SeriesPoints:markers"][0][0] for k in ("adapt", "replan", "liftoff")}
    assert rr.components.MarkerShape.Square.value in markers and len(markers) == 3  # a marker of its own


@pytest.mark.sim
def test_a_run_without_stepping_records_as_before(recorded, tmp_path):
    _, _, path, ents = recorded
    assert not [e for e in ents if e.startswith(("/world/capture", "/world/footsteps/adapted",
                                                 "/world/footsteps/original", "/plots/cp_margin"))]
    assert "3D" in views(read_blueprint(path))
    model = small_model()  # stepping off: the columns are there, NaN, and no regions
    log = fabricated_log(model, n=40)
    log.series.update({c: np.full(40, np.nan) for c in ("dcm_x", "dcm_y", "cp_check_x", "cp_check_y", "cp_margin_m")})
    write_recording(tmp_path / "off.rrd", model, log)
    assert not [e for e in read_entities(tmp_path / "off.rrd") if "capture" in e or "cp_margin" in e]


def _rgba(rgb) -> int:
    """A colour as Rerun stores it (0xRRGGBBAA)."""
    r, g, b = rgb
    return (r << 24) | (g << 16) | (b << 8) | 0xFF


def test_stand_without_desired_zmp_and_two_runs_do_not_mix(tmp_path):
    model = small_model()
    a, b = tmp_path / "a.rrd", tmp_path / "b.rrd"
    write_recording(a, model, fabricated_log(model, n=60, with_desired=False))
    write_recording(b, model, fabricated_log(model, n=90))
    ea, eb = read_entities(a), read_entities(b)
    assert "/plots/zmp_x/plan/desired" not in ea and "/world/zmp/desired/point" not in ea
    assert len(ea["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 60
    assert len(eb["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 90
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
    log = fabricated_log(model, n=20)
    log.capture_regions_xy_m = np.zeros((19, 4, 2))
    with pytest.raises(ValueError, match="capture_regions_xy_m"):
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
    assert len(read_entities(path)["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 30


def test_spawn_without_display_warns_and_writes_the_file(tmp_path, monkeypatch):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)
    model = small_model()
    path = tmp_path / "spawn.rrd"
    with pytest.warns(RuntimeWarning, match="no display"):
        write_recording(path, model, fabricated_log(model, n=30), spawn=True)
    assert len(read_entities(path)["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 30


@pytest.mark.slow
def test_unreachable_viewer_warns_but_writes_the_file(tmp_path):
    model = small_model()
    path = tmp_path / "nolive.rrd"
    with pytest.warns(RuntimeWarning, match="live Rerun stream failed"):
        write_recording(path, model, fabricated_log(model, n=30), connect=f"127.0.0.1:{_free_port()}")
    assert len(read_entities(path)["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 30


def test_viewer_url():
    assert viewer_url("") == "rerun+http://127.0.0.1:9876/proxy"
    assert viewer_url("10.0.0.2:9000") == "rerun+http://10.0.0.2:9000/proxy"
    assert viewer_url("rerun+https://host/proxy") == "rerun+https://host/proxy"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
