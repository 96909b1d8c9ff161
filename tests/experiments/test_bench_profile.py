"""The profile's text in the report: pyinstrument's banner and frame dropped, the tree capped."""

from __future__ import annotations

from humanoid_walk.experiments.bench_profile import trim_profile

PROFILE = """
pyinstrument ........................................
.
.  Profile at /somewhere/bench_profile.py:16
.
.  0.010 run_walk  humanoid_walk/runner/walk.py:1
.  |- 0.006 walk_periods  humanoid_walk/runner/walk.py:2
.  `- 0.004 set_up  humanoid_walk/runner/walk.py:3
.
"""


def test_trim_profile_keeps_the_tree():
    assert trim_profile(PROFILE).splitlines() == [
        " 0.010 run_walk  humanoid_walk/runner/walk.py:1",
        " |- 0.006 walk_periods  humanoid_walk/runner/walk.py:2",
        " `- 0.004 set_up  humanoid_walk/runner/walk.py:3"]


def test_trim_profile_caps_the_lines():
    text = "\n".join(f"line {i}" for i in range(100))
    lines = trim_profile(text, max_lines=5).splitlines()
    assert lines == ["line 0", "line 1", "line 2", "line 3", "line 4", "... (95 more lines)"]
