"""`humanoid-walk scenarios`: one row per built-in scenario with its steps and duration."""

from __future__ import annotations

from humanoid_walk.cli import main as cli
from humanoid_walk.plan.scenarios import list_scenarios


def test_scenarios_command_lists_steps_and_durations(capsys):
    assert cli.main(["scenarios", "--robot", "talos"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split()[:3] == ["scenario", "steps", "duration_s"]
    rows = {line.split()[0]: line.split() for line in out[1:]}
    assert set(rows) == {name for name, _ in list_scenarios()}
    assert rows["forward"][1:3] == ["16", "14.9"]  # 1 + 16 * 0.8 + 0.1 + 1
    assert rows["stand"][1:3] == ["0", "5.0"]
    assert "replans at 3.4 s" in " ".join(rows["sudden-change"])
    assert cli.main(["scenarios", "--robot", "nobody"]) == 2
