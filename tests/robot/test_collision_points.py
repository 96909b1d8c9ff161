"""Points of collision shapes, for the extent of a foot."""

from __future__ import annotations

import numpy as np
import trimesh

from humanoid_walk.robot.collision_points import foot_points, rigid_collision_points, shape_points
from humanoid_walk.robot.urdf_model import Shape, parse_urdf
from tests.robot import synthetic


def _extent(points: np.ndarray) -> np.ndarray:
    return points.max(axis=0) - points.min(axis=0)


def test_primitive_shapes_give_their_extreme_points(tmp_path):
    box = shape_points(Shape(np.eye(4), "box", (0.2, 0.1, 0.05)), tmp_path)
    assert box.shape == (8, 3) and np.array_equal(_extent(box), [0.2, 0.1, 0.05])
    sphere = shape_points(Shape(np.eye(4), "sphere", (0.03,)), tmp_path)
    assert sphere.shape == (6, 3) and np.array_equal(_extent(sphere), [0.06, 0.06, 0.06])
    cylinder = shape_points(Shape(np.eye(4), "cylinder", (0.05, 0.2)), tmp_path)
    assert cylinder.shape == (32, 3)
    np.testing.assert_allclose(_extent(cylinder), [0.1, 0.1, 0.2], atol=1e-15)
    assert shape_points(Shape(np.eye(4), ""), tmp_path) is None


def test_meshes_are_read_relative_to_the_urdf_folder_and_scaled(tmp_path):
    trimesh.creation.box(extents=(0.1, 0.2, 0.3)).export(tmp_path / "box.stl")
    stl = shape_points(Shape(np.eye(4), "mesh", mesh_file="box.stl", mesh_scale=(2.0, 1.0, 1.0)), tmp_path)
    np.testing.assert_allclose(_extent(stl), [0.2, 0.2, 0.3], atol=1e-7)
    dae = synthetic.collada_box(tmp_path / "box.dae", (0.1, 0.2, 0.3))
    np.testing.assert_allclose(_extent(shape_points(Shape(np.eye(4), "mesh", mesh_file=str(dae)), tmp_path)),
                               [0.1, 0.2, 0.3], atol=1e-12)
    assert shape_points(Shape(np.eye(4), "mesh", mesh_file="missing.stl"), tmp_path) is None


def test_a_foot_gathers_the_shapes_of_its_rigid_links_in_its_frame(tmp_path):
    model = parse_urdf(synthetic.urdf(foot_box=True))
    (pts,) = rigid_collision_points(model, "left_ankle_roll_link", tmp_path)
    np.testing.assert_allclose(pts.min(axis=0), [-0.06, -0.05, -0.05], atol=1e-15)
    np.testing.assert_allclose(pts.max(axis=0), [0.14, 0.05, 0.0], atol=1e-15)
    assert rigid_collision_points(model, "left_knee_link", tmp_path) == []  # the box is below a rotating joint


def test_a_foot_without_collision_geometry_gives_its_visual_mesh_through_its_package(tmp_path):
    own = tmp_path / "bot_description"
    (own / "urdf").mkdir(parents=True)
    (own / "meshes").mkdir()
    trimesh.creation.box(extents=(0.2, 0.1, 0.04)).export(own / "meshes" / "foot.stl")
    mesh = '<visual><geometry><mesh filename="package:///bot_description/meshes/foot.stl"/></geometry></visual>'
    text = synthetic.urdf()
    end = text.index("</link>", text.index('<link name="left_ankle_roll_link">'))
    model = parse_urdf(text[:end] + mesh + text[end:])
    pts, which = foot_points(model, "left_ankle_roll_link", own / "urdf")
    assert which == "visual" and len(pts) == 1
    np.testing.assert_allclose(_extent(pts[0]), [0.2, 0.1, 0.04], atol=1e-7)
    assert foot_points(model, "left_knee_link", own / "urdf") == ([], "")
