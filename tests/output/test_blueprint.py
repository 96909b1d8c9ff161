"""The stored layout (blueprint) of a recording: views, cameras, time panel, titles."""

from __future__ import annotations

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from humanoid_walk.output.blueprint import Framing, framing_from_property
from tests.output.small_scene import CHECKED_TICKS, in_view, read_blueprint, views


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


def test_the_framing_is_read_back_from_its_property():
    framing = framing_from_property({"tracked_entity": "world/robot/base/box", "pelvis_x_m": 0.5, "pelvis_y_m": -0.1,
                                     "pelvis_z_m": 0.8})
    assert framing == Framing("world/robot/base/box", (0.5, -0.1, 0.8))
    assert framing_from_property({"tracked_entity": ""}) == Framing(None, (0.0, 0.0, 1.0))  # none tracked: the defaults
