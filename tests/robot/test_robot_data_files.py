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
