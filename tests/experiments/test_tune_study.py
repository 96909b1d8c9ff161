"""The tuning study on a fake engine (no simulation): the robot as written first, the sampler
finding better values, resuming where it stopped, Ctrl-C keeping what finished; then a short real
study (slow)."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.tune_space import search_space
from humanoid_walk.experiments.tune_study import (
    TuneOptions,
    batch_size,
    default_suite,
    open_study,
    run_study,
    trial_tasks,
    tune_checks,
)
from tests.experiments.tune_data import FakeEngine, g1_table

ONLY_SINGLE_SUPPORT = {k: False for k in ("walk.double_support_s", "walk.com_height_m", "servo.kp_scale",
                                          "servo.kv_scale", "stabilizer.zmp_gain", "stabilizer.dcm_gain")}


def _setup(tmp_path, trials: int, resume: bool = False, tune: dict | None = None):
    robot = g1_table() | {"tune": ONLY_SINGLE_SUPPORT if tune is None else tune}
    space = search_space(robot)
    checks = tune_checks(default_suite("g1", ("forward",)), "g1", "suite")
    options = TuneOptions(trials=trials, storage=f"sqlite:///{tmp_path / 's.db'}", study_name="s",
                          folder=tmp_path / "trials", resume=resume)
    return robot, space, checks, options, open_study(options, space)


def test_the_first_trial_is_the_robot_as_written_and_later_ones_do_better(tmp_path):
    robot, space, checks, options, study = _setup(tmp_path, trials=12)
    report = run_study(study, space, robot, checks, FakeEngine(), options)
    ss = robot["walk"]["single_support_s"]
    assert [t.number for t in report.trials] == list(range(12)) and not report.interrupted
    assert report.baseline().values == {"walk.single_support_s": ss}
    assert report.baseline().score.value_mm == pytest.approx(10.0 + 200.0 * abs(ss - 0.9))
    best = report.best()
    assert best.score.passed and abs(best.values["walk.single_support_s"] - 0.9) < abs(ss - 0.9)
    written = (tmp_path / "trials" / f"trial_{best.number:04d}.toml").read_text()
    assert f"single_support_s = {round(best.values['walk.single_support_s'], 4)}" in written


def test_a_resumed_study_runs_only_the_trials_it_lacks(tmp_path):
    robot, space, checks, options, study = _setup(tmp_path, trials=3)
    first = run_study(study, space, robot, checks, FakeEngine(), options)
    robot, space, checks, options, study = _setup(tmp_path, trials=5, resume=True)
    engine = FakeEngine()
    again = run_study(study, space, robot, checks, engine, options)
    assert engine.calls == 2 and again.earlier == 3
    assert [t.number for t in again.trials] == [0, 1, 2, 3, 4]
    assert [t.values for t in again.trials[:3]] == [t.values for t in first.trials]


def test_ctrl_c_keeps_the_finished_trials_and_a_resume_goes_on(tmp_path):
    robot, space, checks, options, study = _setup(tmp_path, trials=6)
    report = run_study(study, space, robot, checks, FakeEngine(interrupt_after=3), options)
    assert report.interrupted and [t.number for t in report.trials] == [0, 1]
    assert [t.state.name for t in study.get_trials()] == ["COMPLETE", "COMPLETE", "FAIL"]
    robot, space, checks, options, study = _setup(tmp_path, trials=6, resume=True)
    assert len(run_study(study, space, robot, checks, FakeEngine(), options).trials) == 6


def test_an_existing_study_needs_resume_and_resume_needs_a_study(tmp_path):
    _setup(tmp_path, trials=1)
    with pytest.raises(UserError, match="a study 's' exists in sqlite:///.*: give --resume to continue it"):
        _setup(tmp_path, trials=1)
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError, match="--resume: no study 's' in"):
        _setup(tmp_path / "empty", trials=1, resume=True)


def test_trial_tasks_put_the_trials_robot_and_stabilizer_in_each_case(tmp_path):
    checks = tune_checks(default_suite("g1"), "g1", "suite")
    trial = str(tmp_path / "trial.toml")
    tasks = trial_tasks(checks, trial, {"zmp_gain": 0.9})
    assert len(tasks) == 5 and {t.config["robot"] for t in tasks} == {trial}
    assert {t.config["stabilizer"]["zmp_gain"] for t in tasks} == {0.9}
    assert (batch_size(1, 5), batch_size(8, 5), batch_size(10, 5)) == (1, 2, 2)


def test_a_suite_that_sets_its_own_robot_is_an_error():
    suite = {"check": [{"name": "mine", "robot": "talos", "scenario": "stand", "expect": {"fell": False}}]}
    with pytest.raises(UserError, match="suite.toml: check 'mine' sets robot"):
        tune_checks(suite, "g1", "suite.toml")
