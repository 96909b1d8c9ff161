"""The example-robot-data files: found from the installed distribution, package:// URIs resolved."""

from __future__ import annotations

import importlib.metadata
from pathlib import Path

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot import robot_data_files as erd


def test_erd_found_from_the_installed_distribution():
    share = erd.share_dir()
    dist = importlib.metadata.distribution("example-robot-data")
    assert share.is_relative_to(Path(dist.locate_file("")).resolve())
    assert (erd.robots_dir() / "talos_data" / "robots" / "talos_reduced.urdf").is_file()
    uri = "package://example-robot-data/robots/talos_data/srdf/talos.srdf"
    assert erd.resolve_package_uri(uri) == erd.robots_dir() / "talos_data" / "srdf" / "talos.srdf"
    assert erd.resolve_package_uri("/abs/file.stl") == Path("/abs/file.stl")
    with pytest.raises(UserError, match="not found"):
        erd.robot_file("no_such_robot/robot.urdf")


@pytest.mark.parametrize("slashes", ["/", "//", "///"])
def test_package_uris_with_any_number_of_slashes_resolve(slashes):
    uri = f"package:{slashes}example-robot-data/robots/talos_data/srdf/talos.srdf"
    assert erd.resolve_package_uri(uri) == erd.robots_dir() / "talos_data" / "srdf" / "talos.srdf"
    text = f'<mesh filename="{uri}"/>'
    assert erd.resolve_package_uris(text) == f'<mesh filename="{erd.robots_dir()}/talos_data/srdf/talos.srdf"/>'


@pytest.mark.parametrize("slashes", ["/", "//", "///"])
def test_the_urdfs_own_package_comes_first_by_folder_name_or_package_xml(tmp_path, slashes):
    own = tmp_path / "my_robot_description"
    (own / "urdf").mkdir(parents=True)
    (own / "meshes").mkdir()
    (own / "meshes" / "foot.stl").write_text("solid")
    uri = f"package:{slashes}my_robot_description/meshes/foot.stl"
    assert erd.resolve_package_uri(uri, own / "urdf") == own / "meshes" / "foot.stl"
    renamed = tmp_path / "checkout"
    own.rename(renamed)
    (renamed / "package.xml").write_text("<package><name>my_robot_description</name></package>")
    assert erd.resolve_package_uri(uri, renamed / "urdf") == renamed / "meshes" / "foot.stl"
    # a package found nowhere names the example-robot-data path it looked for
    assert erd.resolve_package_uri("package://nowhere/x.stl", renamed / "urdf") == erd.share_dir() / "nowhere" / "x.stl"


def test_a_robot_data_package_name_resolves_in_the_robots_folder():
    uri = "package://talos_data/srdf/talos.srdf"
    assert erd.resolve_package_uri(uri) == erd.robots_dir() / "talos_data" / "srdf" / "talos.srdf"
