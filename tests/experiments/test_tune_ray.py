"""The Ray Tune study: the search space as Ray Tune's distributions, the searcher's first points,
the trials' names and records, the storage folder's experiments and a trial scored on a fake case
runner (all without Ray); then a short real study on a local Ray of 1 CPU, resumed (slow)."""

from __future__ import annotations

import json
import sys
from types import SimpleNamespace

import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.errors import UserError
from humanoid_walk.experiments.tune_objective import TrialScore
from humanoid_walk.experiments.tune_ray import (
    METRIC,
    Part,
    TrialNames,
    TrialSetup,
    check_resume,
    find_parts,
    metrics_of,
    param_space,
    record_of,
    storage_folder,
    trial_number,
    trial_score,
    warm_start,
)
from humanoid_walk.experiments.tune_space import search_space
from humanoid_walk.experiments.tune_study import TrialRecord, default_suite, tune_checks
from humanoid_walk.paths import models_dir
from humanoid_walk.toml_tables import read_toml
from tests.experiments.tune_data import FakeEngine, g1_table

FAKE_TUNE = SimpleNamespace(uniform=lambda low, high: ("uniform", low, high),
                            loguniform=lambda low, high: ("loguniform", low, high))
"""Ray Tune's two distribution constructors, recording what they were given."""


def test_the_space_becomes_uniform_and_loguniform_distributions_over_the_same_ranges():
    robot = g1_table() | {"tune": {"walk.single_support_s": [0.5, 0.8], "walk.com_height_m": 0.6,
                                   "stabilizer.dcm_gain": False}}
    space = search_space(robot)
    dists = param_space(FAKE_TUNE, space)
    assert list(dists) == ["walk.single_support_s", "walk.double_support_s", "servo.kp_scale", "servo.kv_scale",
                           "stabilizer.zmp_gain"]
    assert dists["walk.single_support_s"] == ("uniform", 0.5, 0.8)
    assert dists["servo.kp_scale"] == dists["servo.kv_scale"] == ("loguniform", 0.4, 2.5)
    assert dists["stabilizer.zmp_gain"] == ("uniform", 0.0, 1.2)
    ds = next(p for p in space.params if p.name == "walk.double_support_s")
    assert dists["walk.double_support_s"] == ("uniform", ds.low, ds.high)


def test_a_new_study_starts_at_the_robot_as_written_and_a_later_one_from_every_earlier_trial():
    space = search_space(g1_table())
    assert warm_start([], space) == ([space.nominal()], None)
    inside = {**space.nominal(), "servo.kp_scale": 2.0}
    outside = {**space.nominal(), "servo.kp_scale": 9.0}  # a range narrowed since that trial
    records = [TrialRecord(0, space.nominal(), TrialScore(31.5, True, ())),
               TrialRecord(1, outside, TrialScore(12.0, True, ())),
               TrialRecord(2, {**inside, "walk.com_height_m": 0.65}, TrialScore(140.25, False, ()))]
    points, rewards = warm_start(records, space)
    assert points == [space.nominal(), {**inside, "walk.com_height_m": 0.65}] and rewards == [31.5, 140.25]


def test_trials_are_named_by_their_study_number():
    names = TrialNames(first=5)
    assert names(SimpleNamespace(experiment_tag="1_servo_kp_scale=1.0000")) == "trial_0005"
    assert names(SimpleNamespace(experiment_tag="3_servo_kp_scale=1.2000")) == "trial_0007"
    assert trial_number("trial_0007") == 7
    assert (Part(2, 4).name, Part(2, 4).count) == ("trials_0002-0004", 3)


def _setup(tmp_path, robot, space):
    checks = tune_checks(default_suite("g1", ("forward",)), "g1", "suite")
    return checks, TrialSetup(robot, checks, dict(space.fixed), str(tmp_path), 0.01, str(tmp_path))


def test_a_trial_writes_its_robot_file_runs_every_case_and_its_report_reads_back(tmp_path):
    robot = g1_table()
    space = search_space(robot)
    checks, setup = _setup(tmp_path, robot, space)
    values = {**space.nominal(), "walk.single_support_s": 0.7}
    ran = []

    def runner(task, robots):
        ran.append(task.config["scenario"])
        return next(FakeEngine().run([task]))

    s = trial_score(3, values, setup, runner)
    assert ran == ["stand", "forward"]
    assert read_toml(tmp_path / "trial_0003.toml")["walk"]["single_support_s"] == 0.7
    assert s.passed and s.value_mm == pytest.approx(10.0 + 200.0 * 0.2)  # FakeEngine: 20 mm per 0.1 s off 0.9 s
    metrics = metrics_of(3, s)
    assert metrics[METRIC] == s.value_mm
    record = record_of(json.loads(json.dumps(metrics)), values, space)
    assert (record.number, record.values, record.score) == (3, values, s)
    assert record_of({}, values, space) is None  # a trial that never reported (stopped, failed)


def test_the_storage_folder_holds_the_studys_experiments_in_trial_order(tmp_path):
    for name in ("trials_0002-0004", "trials_0000-0001", "trials_0005-0005", "notes", "trials_0006-0009"):
        (tmp_path / name).mkdir()
    restorable = lambda path: not path.endswith("0009")  # noqa: E731 - the last one has no experiment state
    assert find_parts(tmp_path, restorable) == [Part(0, 1), Part(2, 4), Part(5, 5)]
    assert find_parts(tmp_path / "none", restorable) == []


def test_bad_storage_and_resume_are_one_line_errors(tmp_path):
    assert storage_folder("runs/s").is_absolute()
    with pytest.raises(UserError, match="--storage 'sqlite:///s.db': --engine ray-tune takes a folder"):
        storage_folder("sqlite:///s.db")
    with pytest.raises(UserError, match="a Ray Tune study exists in '.*': give --resume to continue it"):
        check_resume(tmp_path, [Part(0, 1)], resume=False)
    with pytest.raises(UserError, match="--resume: no Ray Tune study in"):
        check_resume(tmp_path, [], resume=True)
    check_resume(tmp_path, [Part(0, 1)], resume=True)


SHORT_SUITE = """
[base]
"sim.duration_s" = 1.0
[[check]]
name = "short"
scenario = ["stand", "forward"]
expect = { fell = false }
"""
"""Two cases of 200 ticks (standing, and the standing start of forward)."""


def _cli(tmp_path, *more):
    robot = tmp_path / "g1.toml"
    if not robot.exists():
        robot.write_text((models_dir() / "robots" / "g1.toml").read_text())
        (tmp_path / "short.toml").write_text(SHORT_SUITE)
    return main(["tune", str(robot), "--engine", "ray-tune", "--suite", str(tmp_path / "short.toml"),
                 "--workers", "1", "--out", str(tmp_path / "g1.tuned.toml"), "--quiet", *more])


def test_without_ray_tune_one_line_says_how_to_install_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    assert _cli(tmp_path, "--trials", "2") == 2
    assert capsys.readouterr().err == ("humanoid-walk: error: --engine ray-tune needs Ray Tune: pip install "
                                       "'humanoid-walk[ray]' (or pip install 'ray[tune]')\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g1.toml", "short.toml"]


@pytest.fixture(scope="module")
def local_ray():
    """A local Ray of 1 CPU (one trial at a time), or the one this test session has."""
    ray = pytest.importorskip("ray", reason="the test extras install Ray")
    pytest.importorskip("ray.tune", reason="the test extras install Ray Tune")
    owned = not ray.is_initialized()
    if owned:
        ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False, logging_level="error")
    yield ray
    if owned:
        ray.shutdown()


def _tables(path):
    t = read_toml(path)
    return t["walk"], t["servo"], t.get("stabilizer")


@pytest.mark.sim
@pytest.mark.slow
def test_a_short_ray_tune_study_resumes_to_three_trials_and_writes_the_best(local_ray, tmp_path, capsys):
    from ray.tune import ExperimentAnalysis

    assert _cli(tmp_path, "--trials", "2") == 0
    storage = tmp_path / "g1.tuned.raytune"
    assert _cli(tmp_path, "--trials", "2", "--out", str(tmp_path / "other.toml"), "--storage", str(storage)) == 2
    assert "a Ray Tune study exists in" in capsys.readouterr().err and not (tmp_path / "other.toml").exists()
    assert _cli(tmp_path, "--trials", "3", "--resume") == 0
    printed = capsys.readouterr().out
    assert sorted(p.name for p in storage.iterdir()) == ["trials_0000-0001", "trials_0002-0002"]
    results = [r for part in sorted(storage.iterdir()) for r in ExperimentAnalysis(str(part)).results.values()]
    assert sorted(r["number"] for r in results) == [0, 1, 2]
    trials = tmp_path / "g1.tuned.trials"
    assert sorted(p.name for p in trials.iterdir()) == ["trial_0000.toml", "trial_0001.toml", "trial_0002.toml"]
    written = read_toml(tmp_path / "g1.toml")
    first = _tables(trials / "trial_0000.toml")
    assert first[:2] == (written["walk"], written["servo"])  # trial 0 is the robot as written
    assert next(r for r in results if r["number"] == 0)["config"] == search_space(written).nominal()
    best = min(results, key=lambda r: (not r["passed"], r[METRIC]))
    assert f"wrote {tmp_path / 'g1.tuned.toml'}: trial {best['number']} " in printed
    tuned = tmp_path / "g1.tuned.toml"
    assert _tables(tuned) == _tables(trials / f"trial_{best['number']:04d}.toml")
    assert "3 trials (1 in the last session" in tuned.read_text()
