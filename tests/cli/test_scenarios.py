"""`humanoid-walk scenarios`: one row per built-in scenario with its steps and duration."""

from __future__ import annotations

from humanoid_walk.cli import main as cli
from humanoid_walk.plan.scenarios import list_scenarios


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
    assert "does not fit: scenario 'lateral': step 0 (left foot): lateral distance 0.275" in rows["lateral"]
    assert rows["forward"].split()[1:4] == ["yes", "16", "20.5"]  # 1 + 16 * 1.15 + 0.15 + 1 (Romeo's phases)
