"""The run's metadata in a recording: properties (flattened), the document, the recording's name."""

from __future__ import annotations

import numpy as np
from rerun.chunk import RrdReader

from humanoid_walk.output.recorded_metadata import metadata_values


def test_metadata_are_properties_and_a_document(recorded):
    _, _, path, ents = recorded
    props = ents["/__properties/metadata"]
    assert props["robot"] == [["tiny"]] and props["parameters.kp"] == [[3000.0]]
    assert "advanced" in ents["/metadata"]["TextDocument:text"][0][0]
    assert ents["/__properties"]["RecordingInfo:name"] == [["tiny / forward / advanced"]]
    assert RrdReader(path).recordings()[0].application_id == "humanoid-walk"


def test_nested_metadata_are_flattened_with_plain_values():
    meta = {"robot": "g1", "gains": {"kp": np.float64(2.5), "on": True, "deep": {"n": np.int32(3)}},
            "masses_kg": [1.0, 2.0], "array": np.array([1, 2])}
    assert metadata_values(meta) == {"robot": "g1", "gains.kp": 2.5, "gains.on": True, "gains.deep.n": 3,
                                     "masses_kg": "[1.0, 2.0]", "array": "[1, 2]"}
