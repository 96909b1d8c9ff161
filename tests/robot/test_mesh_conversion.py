"""Collada meshes converted to STL in metres, z up, once per source file."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.robot import mesh_conversion
from tests.robot.synthetic import collada_box


def _extents(path) -> np.ndarray:
    v, _ = mesh_conversion.collada_vertices_faces(path)
    return v.max(axis=0) - v.min(axis=0)


def test_z_up_metres_is_kept(tmp_path):
    box = collada_box(tmp_path / "box.dae", (0.1, 0.2, 0.3), "Z_UP")
    np.testing.assert_allclose(_extents(box), [0.1, 0.2, 0.3], atol=1e-12)


def test_y_up_is_turned_to_z_up(tmp_path):
    """(x, y, z) -> (x, -z, y): the file's y (up) becomes z."""
    box = collada_box(tmp_path / "box.dae", (0.1, 0.2, 0.3), "Y_UP")
    np.testing.assert_allclose(_extents(box), [0.1, 0.3, 0.2], atol=1e-12)


def test_x_up_is_turned_to_z_up(tmp_path):
    box = collada_box(tmp_path / "box.dae", (0.1, 0.2, 0.3), "X_UP")
    np.testing.assert_allclose(_extents(box), [0.3, 0.2, 0.1], atol=1e-12)


def test_units_become_metres(tmp_path):
    box = collada_box(tmp_path / "box.dae", (100.0, 200.0, 300.0), "Z_UP", unit_m=0.001)
    assert mesh_conversion.collada_frame(box) == ("Z_UP", 0.001)
    np.testing.assert_allclose(_extents(box), [0.1, 0.2, 0.3], atol=1e-9)


def test_converted_once_into_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("HUMANOID_WALK_CACHE", str(tmp_path / "cache"))
    box = collada_box(tmp_path / "box.dae", (0.1, 0.2, 0.3), "Y_UP")
    stl, why = mesh_conversion.convert_mesh(box)
    assert why == "" and stl.parent == tmp_path / "cache" / "meshes"
    assert stl.stat().st_size == 84 + 50 * 12  # binary STL: header, count, 12 triangles
    stamp = stl.stat().st_mtime_ns
    again, _ = mesh_conversion.convert_mesh(box)
    assert again == stl and stl.stat().st_mtime_ns == stamp


def test_an_unreadable_file_gives_the_reason(tmp_path):
    bad = tmp_path / "broken.dae"
    bad.write_text("<COLLADA>not really")
    path, why = mesh_conversion.convert_mesh(bad)
    assert path is None and why


@pytest.mark.parametrize("name, expected", [("a.dae", True), ("a.DAE", True), ("a.stl", False)])
def test_only_collada_is_converted(name, expected):
    assert mesh_conversion.needs_conversion(name) is expected
