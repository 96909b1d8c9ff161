"""What tune writes: a plain robot file with its comment block and its tuned stabilizer gains,
and the summary table."""

from __future__ import annotations

from humanoid_walk.experiments.tune_objective import CaseScore, TrialScore
from humanoid_walk.experiments.tune_output import summary_table, tuned_comments, write_robot
from humanoid_walk.experiments.tune_space import robot_with, search_space
from humanoid_walk.robot.description import load_robot
from humanoid_walk.robot.robot_data_files import robots_dir
from tests.experiments.tune_data import g1_table

BEFORE = TrialScore(140.0, False, (CaseScore("stand", "ok", None, None, ()),
                                   CaseScore("forward", "fell", 0.04, -0.001, ("fell: trunk tilt",))))
AFTER = TrialScore(13.0, True, (CaseScore("stand", "ok", None, None, ()),
                                CaseScore("forward", "ok", 0.0121, 0.0132, ())))


def test_the_tuned_file_is_a_robot_file_with_what_was_tuned_on_top(tmp_path):
    robot = g1_table() | {"urdf": str(robots_dir() / g1_table()["urdf"])}
    space = search_space(robot)
    after = space.nominal() | {"walk.single_support_s": 0.7, "stabilizer.zmp_gain": 0.75}
    comments = tuned_comments("g1.toml", space, space.nominal(), after, (BEFORE, AFTER), (30, 10, 17), 4.25)
    path = tmp_path / "g1.tuned.toml"
    write_robot(path, robot_with(robot, after), comments)
    text = path.read_text()
    assert text.startswith("# Tuned by `humanoid-walk tune` from g1.toml: 30 trials (10 in the last session, "
                           "4.2 min), best trial 17; objective 140.00 -> 13.00")
    assert "# tuned walk.single_support_s in [0.45, 0.9]: 0.6 -> 0.7\n" in text
    assert "# before forward: fell ZMP error 40.0 mm rms, margin -1.0 mm (fell: trunk tilt)\n" in text
    assert "# after forward: ok ZMP error 12.1 mm rms, margin 13.2 mm\n" in text
    assert "# the tuned stabilizer gains are this file's [stabilizer] table: a run that sets none uses them\n" in text
    desc = load_robot(str(path))  # a plain robot file, the gains its own
    assert desc.walk.single_support_s == 0.7 and not list(tmp_path.glob(".*.tmp"))
    assert desc.stabilizer == {"zmp_gain": 0.75, "dcm_gain": 1.5}


def test_the_summary_lists_the_best_trials_passing_first():
    rows = [(0, BEFORE, {"walk.single_support_s": 0.6}), (1, AFTER, {"walk.single_support_s": 0.7})]
    lines = summary_table(rows, ["walk.single_support_s"]).splitlines()
    assert lines[0].split() == ["trial", "objective", "passed", "rms_max_mm", "margin_min_mm", "single_support_s"]
    assert lines[1].split() == ["1", "13.00", "yes", "12.1", "13.2", "0.7"]
    assert lines[2].split() == ["0", "140.00", "no", "40.0", "-1.0", "0.6"]
