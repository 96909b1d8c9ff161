"""`humanoid-walk tune`: its bad inputs (one line, exit 2, nothing written), then a short real study
and its resumption (slow)."""

from __future__ import annotations

import json

import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.config import RunConfig
from humanoid_walk.paths import models_dir
from humanoid_walk.robot.description import load_robot

SHORT_SUITE = """
[base]
"sim.duration_s" = 1.5
[[check]]
name = "short"
scenario = ["stand", "forward"]
expect = { fell = false }
"""
"""Two cases of 300 ticks (standing, and the standing start of forward)."""


def _robot(tmp_path, extra: str = ""):
    path = tmp_path / "g1.toml"
    path.write_text((models_dir() / "robots" / "g1.toml").read_text() + extra)
    return path


@pytest.mark.parametrize(("extra", "argv", "message"), [
    ('\n[tune]\n"walk.single_suport_s" = [0.5, 0.8]\n', [],
     "tune.walk.single_suport_s: unknown parameter (known: walk.single_support_s,"),
    ("", ["--trials", "0"], "--trials must be >= 1, got 0"),
    ("", ["--suite", "nowhere.toml"], "suite file not found: 'nowhere.toml'"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, extra, argv, message):
    robot = _robot(tmp_path, extra)
    assert main(["tune", str(robot), "--out", str(tmp_path / "t.toml"), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g1.toml"]


def test_an_existing_output_needs_resume(tmp_path, capsys):
    (tmp_path / "t.toml").write_text("")
    assert main(["tune", str(_robot(tmp_path)), "--out", str(tmp_path / "t.toml")]) == 2
    assert "exists: give another --out, or --resume" in capsys.readouterr().err


@pytest.mark.sim
@pytest.mark.slow
def test_a_short_study_writes_a_robot_file_that_runs_and_resumes(tmp_path, capsys):
    suite = tmp_path / "short.toml"
    suite.write_text(SHORT_SUITE)
    out = tmp_path / "g1.tuned.toml"
    argv = ["tune", str(_robot(tmp_path)), "--suite", str(suite), "--workers", "1", "--out", str(out), "--quiet"]
    assert main([*argv, "--trials", "2"]) == 0
    printed = capsys.readouterr().out
    assert f"wrote {out}: trial " in printed and "passes the suite" in printed
    assert "2 trials (2 in the last session" in out.read_text()
    assert main([*argv, "--trials", "3", "--resume"]) == 0
    assert "3 trials (1 in the last session" in out.read_text()
    assert sorted(p.name for p in (tmp_path / "g1.tuned.trials").iterdir()) == [
        "trial_0000.toml", "trial_0001.toml", "trial_0002.toml"]
    assert not list(tmp_path.glob("*.run.toml"))  # the gains are the robot file's own
    run = tmp_path / "run"
    assert main(["run", "--robot", str(out), "--scenario", "stand", "--duration", "1",
                 "--no-rrd", "--quiet", "--out", str(run)]) == 0
    assert not json.loads((run / "metrics.json").read_text())["fell"]
    tuned = load_robot(str(out)).stabilizer
    assert set(tuned) == {"zmp_gain", "dcm_gain"}
    assert RunConfig.from_toml(run / "config.toml").stabilizer.zmp_gain == tuned["zmp_gain"]
