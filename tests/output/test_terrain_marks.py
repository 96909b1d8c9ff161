"""The terrain in the recording, read back: the solids for the 3D view, the top faces shaded by
height for the top view, and nothing of it on a flat floor."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.output.blueprint import TOP_TERRAIN_LEGEND, TOP_TITLE
from humanoid_walk.output.ground_marks import Z_M
from humanoid_walk.output.recording import write_recording
from humanoid_walk.output.terrain_marks import HIGH, LOW, MAP_LIFT_M, STONE, height_colors
from humanoid_walk.output.terrain_scene import terrain_boxes
from tests.output.small_scene import fabricated_log, in_view, read_blueprint, read_entities, rgba_u32, small_model
from tests.output.small_scene import views as blueprint_views


@pytest.fixture(scope="module")
def terrain_run(tmp_path_factory):
    model = small_model(terrain=True)
    path = tmp_path_factory.mktemp("terrain") / "recording.rrd"
    write_recording(path, model, fabricated_log(model))
    return model, path, read_entities(path)


def _spatial(path):
    v = blueprint_views(read_blueprint(path))
    (top,) = [(name, x) for name, x in v.items() if name.startswith("Feet from above")]
    (three_d,) = [x for name, x in v.items() if name.startswith("3D")]
    return top, three_d


def test_the_solids_are_logged_once_as_stone_boxes(terrain_run):
    model, _, ents = terrain_run
    solids = ents["/world/terrain/solids"]
    boxes = terrain_boxes(model)
    (centers,) = solids["Boxes3D:centers"]  # one static row
    np.testing.assert_allclose(centers, [b.center_m for b in boxes], atol=1e-6)
    np.testing.assert_allclose(solids["Boxes3D:half_sizes"][0], [b.half_size_m for b in boxes], atol=1e-6)
    xyzw = [[x, y, z, w] for w, x, y, z in (b.quat_wxyz for b in boxes)]
    np.testing.assert_allclose(solids["Boxes3D:quaternions"][0], xyzw, atol=1e-6)
    assert solids["Boxes3D:colors"] == [[rgba_u32(STONE)]]
    assert solids["Boxes3D:labels"] == [["stairs[0].tread[0]", "stairs[0].tread[1]", "slope[0]"]]
    edges = ents["/world/terrain/edges"]
    assert edges["Boxes3D:centers"] == solids["Boxes3D:centers"] and edges["Boxes3D:colors"] != solids["Boxes3D:colors"]
    assert "sim_time" not in solids  # static


def test_the_top_faces_sit_on_the_solids_shaded_by_height(terrain_run):
    model, _, ents = terrain_run
    top = ents["/world/terrain/map"]
    (verts,) = top["Mesh3D:vertex_positions"]
    verts = np.array(verts)
    expected = np.concatenate([b.top_corners_m() for b in terrain_boxes(model)])
    np.testing.assert_allclose(verts[:, :2], expected[:, :2], atol=1e-6)
    np.testing.assert_allclose(verts[:, 2], expected[:, 2] + MAP_LIFT_M, atol=1e-6)
    (colors,) = top["Mesh3D:vertex_colors"]
    assert colors[4:8] == [rgba_u32(HIGH)] * 4  # the upper step (0.30 m) is the highest top
    half_way = tuple(int(c) for c in height_colors(np.array([0.15]), 0.30)[0])  # the lower step
    assert colors[:4] == [rgba_u32(half_way)] * 4 and half_way not in (LOW, HIGH)
    slab = [rgba_u32(tuple(int(c) for c in height_colors(np.array([z]), 0.30)[0])) for z in expected[8:, 2]]
    assert colors[8:] == slab and slab[0] != slab[1]  # the slope shades along its length
    (tris,) = top["Mesh3D:triangle_indices"]
    fans = [(k, k + 1, k + 2) for k in (0, 4, 8)] + [(k, k + 2, k + 3) for k in (0, 4, 8)]
    assert sorted(map(tuple, tris)) == sorted(fans)
    strips = ents["/world/terrain/map/outlines"]["LineStrips3D:strips"][0]
    assert len(strips) == 3 and all(s[0] == s[-1] for s in strips)


def test_height_colors_run_from_sand_at_the_floor_to_brown_at_the_top():
    got = height_colors(np.array([0.0, 0.15, 0.3, 0.4]), 0.3)
    assert got[0].tolist() == list(LOW) and got[2].tolist() == list(HIGH) and got[3].tolist() == list(HIGH)
    np.testing.assert_allclose(got[1], (np.array(LOW) + np.array(HIGH)) / 2, atol=0.51)
    assert height_colors(np.array([0.0]), 0.0).tolist() == [list(LOW)]


def test_the_top_view_shows_the_top_faces_and_the_3d_view_the_solids(terrain_run):
    _, path, _ = terrain_run
    (title, top), three_d = _spatial(path)
    assert title == TOP_TITLE + TOP_TERRAIN_LEGEND
    for entity in ("/world/terrain/map", "/world/terrain/map/outlines"):
        assert in_view(entity, top) and in_view(entity, three_d), entity
    for entity in ("/world/terrain/solids", "/world/terrain/edges"):
        assert in_view(entity, three_d) and not in_view(entity, top), entity  # they would hide the markings


def test_a_flat_run_has_no_terrain_and_its_layout_is_unchanged(recorded):
    _, _, path, ents = recorded
    assert not [e for e in ents if "terrain" in e]
    (title, top), _ = _spatial(path)
    assert title == TOP_TITLE
    assert not [q for q in top["contents"] if "terrain" in q]


def test_the_ground_markings_sit_on_the_step_under_them(tmp_path):
    """ZMP, CoM projection, support polygon and centres of pressure moved 0.6 m on, over the
    first step (its top at 0.15 m): each at its usual height above that top."""
    model = small_model(terrain=True)
    log = fabricated_log(model)
    for name in ("zmp_measured_x", "zmp_ref_x", "com_x", "cop_left_x"):
        log.series[name] = log.series[name] + 0.6
    log.support_polygons = [p + [0.6, 0.0] for p in log.support_polygons]
    write_recording(tmp_path / "on_step.rrd", model, log)
    ents = read_entities(tmp_path / "on_step.rrd")
    measured = np.array([r[0] for r in ents["/world/zmp/measured/point"]["Points3D:positions"] if r])
    np.testing.assert_allclose(measured[:, 2], 0.15 + Z_M["point"]["measured"], atol=1e-6)
    ground = np.array([r[0] for r in ents["/world/com/simulated/ground"]["Transform3D:translation"]])
    np.testing.assert_allclose(ground[:, 2], 0.15 + Z_M["com"], atol=1e-6)  # the top view's camera follows it up
    outline = np.array(ents["/world/support_polygon"]["LineStrips3D:strips"][0][0])
    np.testing.assert_allclose(outline[:, 2], 0.15 + Z_M["outline"], atol=1e-6)
    arrows = [r for r in ents["/world/forces/left"]["Arrows3D:origins"] if r]
    np.testing.assert_allclose(np.array([a[0] for a in arrows])[:, 2], 0.15, atol=1e-6)
    right = [r for r in ents["/world/forces/right"]["Arrows3D:origins"] if r]  # still on the floor beside it
    np.testing.assert_allclose(np.array([a[0] for a in right])[:, 2], 0.0, atol=1e-6)
