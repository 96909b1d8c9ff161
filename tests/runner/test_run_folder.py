"""The run folder: a failure before the loop still writes it; a robot file travels with the run."""

from __future__ import annotations

import json

import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.config import RunConfig
from humanoid_walk.errors import RunFailed
from humanoid_walk.paths import models_dir

pytestmark = pytest.mark.sim


def test_a_prepass_failure_writes_the_folder_with_the_reason(tmp_path, monkeypatch, capsys):
    from humanoid_walk.control import dynamics_filter

    def infeasible(self, cur, k0):
        raise RunFailed("whole-body IK infeasible at t = 1.000 s (left support; no joint at its limit): QPError")

    monkeypatch.setattr(dynamics_filter.DynamicsFilter, "compute", infeasible)
    out = tmp_path / "run"
    assert main(["run", "--scenario", "forward", "--no-rrd", "--quiet", "--out", str(out), "--duration", "1"]) == 3
    assert "run failed: whole-body IK infeasible at t = 1.000 s" in capsys.readouterr().err
    m = json.loads((out / "metrics.json").read_text())
    assert m["failed"] is True and m["failure"].startswith("whole-body IK infeasible at t = 1.000 s (left support")
    assert m["steps_completed"] == 0 and m["sim_time_s"] == 0.0
    assert {p.name for p in out.iterdir()} == {"metrics.json", "timeseries.parquet", "config.toml"}


def test_a_robot_file_is_copied_and_config_repeats_the_run(tmp_path, capsys):
    robot = tmp_path / "my-romeo.toml"
    robot.write_text((models_dir() / "robots" / "romeo.toml").read_text().replace('name = "romeo"', 'name = "mine"'))
    first, again = tmp_path / "first", tmp_path / "again"
    argv = ["run", "--robot", str(robot), "--scenario", "stand", "--duration", "0.5", "--no-rrd", "--quiet"]
    assert main([*argv, "--out", str(first)]) == 0
    saved = RunConfig.from_toml(first / "config.toml")
    assert saved.robot == str(first / "robot.toml")
    assert 'robot = "robot.toml"' in (first / "config.toml").read_text()
    robot.write_text("this file changed after the run")  # the copy, not the original, is what repeats
    assert main(["run", "--config", str(first / "config.toml"), "--no-rrd", "--quiet", "--out", str(again)]) == 0
    a, b = (json.loads((d / "metrics.json").read_text()) for d in (first, again))
    assert a["robot"] == b["robot"] == "mine"
    assert a["com_drift_after_settle_m"] == b["com_drift_after_settle_m"]


def test_stand_lasts_the_scenarios_duration(tmp_path):
    out = tmp_path / "stand"
    assert main(["run", "--robot", "icub", "--scenario", "stand", "--no-rrd", "--quiet", "--out", str(out)]) == 0
    assert json.loads((out / "metrics.json").read_text())["sim_time_s"] == pytest.approx(5.0)  # stand.toml
