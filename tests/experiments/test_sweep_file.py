"""Sweep files: the grid's product and the explicit cases on top of [base], stable case ids, and
every case validated when the file is read (the error names the case and the key)."""

from __future__ import annotations

import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.errors import UserError
from humanoid_walk.experiments.sweep_file import case_id, read_sweep
from humanoid_walk.paths import models_dir

SWEEP = """
[base]
"sim.settle_s" = 0.5
[base.stabilizer]
zmp_gain = 0.5
[grid]
robot = ["talos", "g1"]
"pattern.method" = ["pzcsa", "preview"]
"push.force_n" = [0.0, 100.0]
[[cases]]
robot = "g1"
scenario = "turn"
"stabilizer.enabled" = false
[[cases]]   # the same as a grid case: merged
robot = "talos"
"pattern.method" = "pzcsa"
"push.force_n" = 0.0
"""


def _write(tmp_path, text: str):
    path = tmp_path / "sweep.toml"
    path.write_text(text)
    return path


def test_grid_and_cases_on_top_of_base(tmp_path):
    sweep = read_sweep(_write(tmp_path, SWEEP))
    assert len(sweep.cases) == 9  # 2 x 2 x 2 + 1 (the last case repeats the first)
    assert sweep.swept_keys == ["robot", "pattern.method", "push.force_n", "scenario", "stabilizer.enabled"]
    first, last = sweep.cases[0], sweep.cases[-1]
    assert first.swept == {"robot": "talos", "pattern.method": "pzcsa", "push.force_n": 0.0,
                           "scenario": "forward", "stabilizer.enabled": True}
    assert (last.config.robot, last.config.scenario, last.config.stabilizer.enabled) == ("g1", "turn", False)
    for case in sweep.cases:
        assert case.config.sim.settle_s == 0.5 and case.config.stabilizer.zmp_gain == 0.5
    assert sweep.cases[1].config.push.force_n == 100.0
    assert len({c.case_id for c in sweep.cases}) == 9


def test_case_id_is_a_hash_of_the_effective_config():
    a = RunConfig(robot="g1").for_robot({})  # g1's file has no [stabilizer]: the built-in gains
    b = RunConfig.from_dict({"robot": "g1", "pattern": {"method": "pzcsa"}, "output": {"rrd": False},
                             "stabilizer": {"zmp_gain": 0.6, "dcm_gain": 1.5, "dcm_p_gain": 0.6, "dcm_i_gain": 0.0}})
    assert case_id(a) == case_id(b)  # the defaults spelt out, the outputs aside
    assert case_id(a) == "890f5b780e16"  # stable across processes and versions of this file
    b.pattern.n_order = 200
    assert case_id(a) != case_id(b)


@pytest.mark.parametrize("text, message", [
    ('[grid]\nrobot = ["talos", "g2"]', r"case 2 \(robot=g2\): unknown robot 'g2'"),
    ('[grid]\n"pattern.method" = ["pzcsa"]\n[[cases]]\n"pattern.methd" = "x"',
     r"case 2 \(pattern.methd=x\): pattern: unknown key 'methd'"),
    ('[grid]\n"pattern.n_order" = [320, 0]',
     r"case 2 \(pattern.n_order=0\): pattern.n_order must be an integer >= 1, got 0"),
    ('[grid]\n"push.force_n" = ["strong"]', r"case 1 \(push.force_n=strong\): push.force_n must be a number"),
    ('[grid]\n"push.direction_deg" = [30, nan]',
     r"case 2 \(push.direction_deg=nan\): push.direction_deg must be finite"),
    ('[grid]\n"push.direction_deg" = ["north"]',
     r"case 1 \(push.direction_deg=north\): push.direction_deg must be a number, got 'north'"),
    ('[grid]\nscenario = ["forward", "nowhere.toml"]', r"case 2 \(scenario=nowhere.toml\): .*nowhere.toml"),
    ('[gird]\nrobot = ["g1"]', r"unknown key 'gird'"),
    ('[base]\n"sim.settle_s" = 1.0', r"no cases"),
    ('[grid]\nrobot = []', r"'robot' has no values"),
])
def test_a_bad_case_names_the_case_and_the_key(tmp_path, text, message):
    with pytest.raises(UserError, match=message):
        read_sweep(_write(tmp_path, text))


def test_a_sweep_can_set_the_push_heading(tmp_path):
    sweep = read_sweep(_write(tmp_path, '[base]\n"push.force_n" = 50.0\n[grid]\n"push.direction_deg" = [0, 45, 400]\n'))
    assert [c.config.push.direction_deg for c in sweep.cases] == [0.0, 45.0, 400.0]
    assert sweep.swept_keys == ["push.direction_deg"] and len({c.case_id for c in sweep.cases}) == 3


def test_a_case_on_a_robot_with_its_own_gains_runs_and_is_named_with_them(tmp_path):
    talos = (models_dir() / "robots" / "talos.toml").read_text()
    robot = tmp_path / "tuned.toml"
    robot.write_text(talos + "\n[stabilizer]\nzmp_gain = 0.9\n")  # its urdf: in example-robot-data
    sweep = read_sweep(_write(tmp_path, f'[grid]\nrobot = ["talos", {str(robot)!r}]\n'
                                        '"stabilizer.dcm_gain" = [1.5, 2.0]\n'))
    gains = {(c.config.robot == "talos", c.config.stabilizer.dcm_gain): c.config.stabilizer.zmp_gain
             for c in sweep.cases}
    assert gains == {(True, 1.5): 0.6, (True, 2.0): 0.6, (False, 1.5): 0.9, (False, 2.0): 0.9}
    assert len({c.case_id for c in sweep.cases}) == 4
