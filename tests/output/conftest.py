"""Fixtures of the output tests."""

from __future__ import annotations

import pytest

from humanoid_walk.output.recording import write_recording
from tests.output.small_scene import fabricated_log, read_entities, small_model, with_stepping


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    model = small_model()
    log = fabricated_log(model)
    path = tmp_path_factory.mktemp("rec") / "recording.rrd"
    write_recording(path, model, log)
    return model, log, path, read_entities(path)


@pytest.fixture(scope="module")
def stepped(tmp_path_factory):
    """The fabricated run after a footstep adaptation (`with_stepping`), recorded and read back."""
    model = small_model()
    log = with_stepping(fabricated_log(model))
    path = tmp_path_factory.mktemp("stepped") / "recording.rrd"
    write_recording(path, model, log)
    return log, path, read_entities(path)
