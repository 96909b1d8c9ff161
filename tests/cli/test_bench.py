"""`humanoid-walk bench`: bad options are refused with one error line, before anything runs."""

from __future__ import annotations

import pytest

from humanoid_walk.cli.main import main as cli_main


@pytest.mark.parametrize("args", [["--part", "physics"], ["--repeat", "0"], ["--duration", "-1"],
                                  ["--robot", "asimo"]])
def test_cli_refuses_bad_options(args, capsys):
    assert cli_main(["bench", *args]) == 2
    assert "error" in capsys.readouterr().err
