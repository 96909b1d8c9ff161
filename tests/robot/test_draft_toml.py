"""The draft written as a description file: TOML that reads back to the draft's values."""

from __future__ import annotations

import tomllib

from humanoid_walk.robot.draft import draft_description
from humanoid_walk.robot.draft_toml import draft_toml
from tests.robot import synthetic


def test_the_toml_reads_back_with_the_notes_as_comments_on_top(tmp_path):
    urdf = tmp_path / "synthetic.urdf"
    urdf.write_text(synthetic.urdf(foot_box=True))
    draft = draft_description(urdf, "mine")
    text = draft_toml(draft, "robots/synthetic.urdf")
    lines = text.splitlines()
    assert lines[0] == "# Draft of mine by `humanoid-walk robots init`:"
    assert lines[1] == ("# 6 + 6 leg joints, 23.00 kg, leg length 0.650 m, CoM 0.491 m above the soles, "
                        "posture knees bent")
    assert lines[1:1 + len(draft.notes)] == [f"# {n}" for n in draft.notes]
    data = tomllib.loads(text)
    assert (data["name"], data["urdf"], data["left_sole"]) == ("mine", "robots/synthetic.urdf", "left_sole")
    assert "mujoco" not in data and "frames" not in data  # empty tables are left out
    assert data["posture"] == draft.values["posture"] and data["walk"] == draft.values["walk"]


def test_an_empty_posture_is_kept(tmp_path):
    urdf = tmp_path / "synthetic.urdf"
    urdf.write_text(synthetic.urdf())
    draft = draft_description(urdf, "mine")
    draft.values["posture"] = {}
    assert tomllib.loads(draft_toml(draft, "x.urdf"))["posture"] == {}
