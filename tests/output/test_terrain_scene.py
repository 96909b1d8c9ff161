"""The terrain's solids read from a compiled model: which geoms, their poses, their top faces."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from humanoid_walk.output.robot_scene import robot_scene
from humanoid_walk.output.terrain_scene import TerrainBox, on_surface, surface_height_m, terrain_boxes
from humanoid_walk.world.mujoco_world import add_world
from humanoid_walk.world.terrain import Box, Slope, Stairs, Terrain
from humanoid_walk.world.world import World
from tests.output.small_scene import TERRAIN_GEOMS, small_model


def test_the_world_bodys_terrain_boxes_are_read_in_model_order():
    boxes = terrain_boxes(small_model(terrain=True))
    assert [b.name for b in boxes] == ["stairs[0].tread[0]", "stairs[0].tread[1]", "slope[0]"]  # not scene/crate
    assert boxes[1].center_m == (0.9, 0.0, 0.15) and boxes[1].half_size_m == (0.15, 0.5, 0.15)
    quat = np.array(TERRAIN_GEOMS["scene/terrain/slope[0]"][2])
    np.testing.assert_allclose(boxes[2].quat_wxyz, quat / np.linalg.norm(quat), atol=1e-12)
    assert robot_scene(small_model(terrain=True)).terrain == boxes


def test_a_flat_floor_has_no_terrain():
    assert terrain_boxes(small_model()) == ()
    assert robot_scene(small_model()).terrain == ()


def test_a_robot_geom_with_the_prefix_is_not_terrain():
    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body(name="base", pos=[0, 0, 0.5])
    body.add_freejoint()
    body.add_geom(name="scene/terrain/box[0]", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.1, 0.1])
    assert terrain_boxes(spec.compile()) == ()


def test_the_top_face_of_a_step_is_its_tread():
    tread = terrain_boxes(small_model(terrain=True))[0]
    corners = tread.top_corners_m()
    np.testing.assert_allclose(corners[:, 2], 0.15)
    np.testing.assert_allclose(np.sort(np.unique(corners[:, 0])), [0.45, 0.75])
    np.testing.assert_allclose(np.sort(np.unique(corners[:, 1])), [-0.5, 0.5])
    edges = np.linalg.norm(np.diff(np.vstack([corners, corners[:1]]), axis=0), axis=1)
    np.testing.assert_allclose(edges, [0.3, 1.0, 0.3, 1.0])  # in order around the face


def test_the_top_face_of_a_yawed_and_pitched_slab_follows_its_rotation():
    slab = terrain_boxes(small_model(terrain=True))[2]
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, np.array(slab.quat_wxyz))
    rot = rot.reshape(3, 3)
    np.testing.assert_allclose(slab.rotation(), rot, atol=1e-12)
    hx, hy, hz = slab.half_size_m
    signs = ((1, 1), (-1, 1), (-1, -1), (1, -1))
    expected = [np.array(slab.center_m) + rot @ [sx * hx, sy * hy, hz] for sx, sy in signs]
    np.testing.assert_allclose(slab.top_corners_m(), expected, atol=1e-12)
    z = slab.top_corners_m()[:, 2]
    assert z[0] - z[1] == pytest.approx(0.8 * np.sin(0.2), abs=2e-3)  # about 0.2 rad of pitch: rises along x


def test_an_upside_down_box_still_shows_the_face_that_looks_up():
    box = TerrainBox("box[0]", (0.0, 0.0, 0.1), (0.2, 0.1, 0.1), (0.0, 1.0, 0.0, 0.0))  # half a turn about x
    corners = box.top_corners_m()
    np.testing.assert_allclose(corners[:, 2], 0.2, atol=1e-12)
    np.testing.assert_allclose(np.abs(corners[:, :2]), [[0.2, 0.1]] * 4, atol=1e-12)


def test_the_surface_is_the_highest_top_under_a_point_else_the_floor():
    boxes = terrain_boxes(small_model(terrain=True))
    xy = np.array([[0.0, 0.0], [0.5, 0.2], [0.8, -0.4], [1.05, 0.0], [0.6, 0.6], [np.nan, 0.0]])
    np.testing.assert_allclose(surface_height_m(boxes, xy), [0.0, 0.15, 0.30, 0.30, 0.0, np.nan])
    slab = boxes[2]
    centre, u, v = slab.top_face()
    on_slab = centre + 0.5 * u - 0.3 * v  # a point of its top face
    assert surface_height_m(boxes, on_slab[:2]) == pytest.approx(on_slab[2], abs=1e-12)
    grid = np.stack(np.meshgrid([0.5, 0.8], [0.0, 0.1]), axis=-1)  # (2, 2, 2): any leading shape
    np.testing.assert_allclose(surface_height_m(boxes, grid), [[0.15, 0.30], [0.15, 0.30]])


def test_points_go_on_the_surface_and_stay_as_they_are_on_a_flat_floor():
    boxes = terrain_boxes(small_model(terrain=True))
    points = np.array([[0.5, 0.0, 0.009], [0.0, 0.0, 0.009]])
    np.testing.assert_allclose(on_surface(points, boxes), [[0.5, 0.0, 0.159], [0.0, 0.0, 0.009]])
    assert points[0, 2] == 0.009  # not changed in place
    assert on_surface(points, ()) is points


def _world_model(terrain: Terrain) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    add_world(spec, World(terrain=terrain))
    return spec.compile()


TERRAIN = Terrain(stairs=(Stairs(start_x_m=0.45, rise_m=0.15, tread_m=0.30, count=3, landing_m=0.5),),
                  slopes=(Slope(start_x_m=2.0, length_m=1.0, angle_deg=10.0, landing_m=0.5),),
                  boxes=(Box(center_xy_m=(-1.0, 0.3), size_xy_m=(0.26, 0.18), top_z_m=0.05, yaw_deg=30.0),))


def test_the_world_builders_solids_are_read_back_as_built():
    boxes = terrain_boxes(_world_model(TERRAIN))
    solids = TERRAIN.solids()
    assert [b.name for b in boxes] == [s.name for s in solids]
    for box, solid in zip(boxes, solids):
        np.testing.assert_allclose(box.center_m, solid.center_m, atol=1e-9)
        np.testing.assert_allclose(box.half_size_m, solid.half_size_m, atol=1e-9)
        np.testing.assert_allclose(box.rotation(), solid.rotation(), atol=1e-9)
    assert terrain_boxes(_world_model(Terrain())) == ()


def test_the_surface_read_from_the_model_is_the_terrains_height():
    boxes = terrain_boxes(_world_model(TERRAIN))
    points = [(0.0, 0.0), (0.5, 0.3), (0.9, -0.8), (1.2, 0.0), (1.6, 0.5), (2.3, 0.2), (2.9, -0.4), (3.3, 0.0),
              (-1.0, 0.3), (-0.9, 0.35), (0.6, 1.2)]
    got = surface_height_m(boxes, np.array(points))
    np.testing.assert_allclose(got, [TERRAIN.height_m(x, y) for x, y in points], atol=1e-9)
    assert got[5] > 0.45 and got[8] == pytest.approx(0.05)  # on the slope, on the box
