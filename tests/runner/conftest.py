"""Fixtures of the run tests that simulate: built robots, kept for a test module."""

from __future__ import annotations

import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.robot.robot import build_robot


@pytest.fixture(scope="module")
def robots():
    """robots(name) -> the built robot, built once per test module."""
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = build_robot(name, RunConfig(robot=name))
        return cache[name]

    return get
