"""`humanoid-walk scenarios`: one row per built-in scenario with its steps and duration."""

from __future__ import annotations

import pytest

from humanoid_walk.cli import main as cli
from humanoid_walk.plan.scenarios import list_scenarios

pytestmark = pytest.mark.sim  # a plan that passes its checks is followed by the whole-body IK too


def test_scenarios_command_lists_steps_and_durations(capsys):
    assert cli.main(["scenarios", "--robot", "talos"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split()[:4] == ["scenario", "fits", "steps", "duration_s"]
    rows = {line.split()[0]: line.split() for line in out[1:]}
    assert set(rows) == {name for name, _ in list_scenarios()}
    assert rows["forward"][1:4] == ["yes", "16", "14.9"]  # 1 + 16 * 0.8 + 0.1 + 1
    assert rows["stand"][1:4] == ["yes", "0", "5.0"]
    assert "replans at 3.4 s" in " ".join(rows["sudden-change"])
    assert cli.main(["scenarios", "--robot", "nobody"]) == 2


def test_every_scenario_is_listed_with_why_it_does_not_fit(tmp_path, capsys):
    """A robot whose limits a scenario exceeds: that row says why, the others are still listed."""
    from humanoid_walk.paths import models_dir

    text = (models_dir() / "robots" / "romeo.toml").read_text()
    narrow = tmp_path / "romeo-narrow.toml"
    narrow.write_text(text.replace("step_width_max_m = 0.30", "step_width_max_m = 0.25"))
    assert cli.main(["scenarios", "--robot", str(narrow)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "unnamed scenarios scaled x0.835" in out[0]
    rows = {line.split()[0]: line for line in out[1:]}
    assert set(rows) == {name for name, _ in list_scenarios()}
    assert rows["lateral"].split()[1] == "no"  # 0.192 m + 0.1 m x 0.835 apart
    assert "does not fit: scenario 'lateral': step 1 (left foot): lateral distance 0.275" in rows["lateral"]
    assert rows["forward"].split()[1:4] == ["yes", "16", "20.5"]  # 1 + 16 * 1.15 + 0.15 + 1 (Romeo's phases)
    # the plan checks pass, but Romeo's ankle pitch cannot hold its soles on the slope
    assert rows["slope-up"].split()[1] == "no"
    assert "does not fit: the whole-body IK cannot follow its plan: whole-body IK infeasible at t = " \
        in rows["slope-up"]
    assert "RAnklePitch (-0.524 at lower -0.524)" in rows["slope-up"]


def test_every_push_of_a_scenario_is_listed(tmp_path, capsys, monkeypatch):
    from humanoid_walk.plan import scenarios

    (tmp_path / "shoved.toml").write_text(
        'description = "shoved twice"\n[generator]\nkind = "straight"\nn_steps = 8\nstep_length_m = 0.2\n'
        '[[push]]\nforce_n = 50\nduration_s = 0.1\ntime_s = 2\ndirection = "left"\n'
        '[[push]]\nforce_n = 30\nduration_s = 0.2\ntime_s = 4.5\ndirection_deg = 45\n')
    monkeypatch.setattr(scenarios, "scenario_dir", lambda: tmp_path)
    assert cli.main(["scenarios", "--robot", "talos"]) == 0
    (row,) = capsys.readouterr().out.splitlines()[1:]
    assert row.split()[:2] == ["shoved", "yes"]
    assert row.endswith("shoved twice, push 50 N left for 0.1 s at 2 s, push 30 N at 45 deg for 0.2 s at 4.5 s")


def test_the_push_scenario_lists_its_push(capsys):
    assert cli.main(["scenarios", "--robot", "g1"]) == 0
    rows = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()[1:]}
    assert rows["push"].endswith(", push 30 N left for 0.1 s at 4.85 s")
