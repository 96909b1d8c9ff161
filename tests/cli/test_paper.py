"""`humanoid-walk paper`: the paper's figures and tracking table, and the summary it prints."""

from __future__ import annotations

import pytest

from humanoid_walk.cli.main import main

pytestmark = pytest.mark.sim


def test_paper_command(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out)]) == 0
    assert (out / "tracking.md").exists() and (out / "fig10.png").exists()
    printed = capsys.readouterr().out
    assert printed.count("within the paper's") >= 6
