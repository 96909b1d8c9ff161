"""Bad input anywhere (suites, sweeps, plans, robot files, config files, flags, API options) is one
line on stderr that names the bad value and the closest good one, exit 2, nothing written."""

from __future__ import annotations

import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.paths import models_dir

PLAN = "[[steps]]\nside = 'left'\nx_m = 0.15\ny_m = 0.085\n"


def _robot_file(text: str) -> str:
    return (models_dir() / "robots" / "g1.toml").read_text().replace("step_height_m =", text)


BAD_INPUTS = [
    # (file name, file text, argv after the command (FILE is the file's path), bad value, closest good one)
    ("suite.toml", '[[check]]\nname = "a"\nexpect = { zmp_error_rms_m = "~ 0.01" }\n',
     ["check", "FILE"], "'~ 0.01'", '"<= 0.01"'),
    ("suite.toml", '[[check]]\nname = "a"\nexpect = { zmp_eror_rms_m = "<= 0.02" }\n',
     ["check", "FILE"], "'zmp_eror_rms_m'", "'zmp_error_rms_m'"),
    ("suite.toml", '[[check]]\nname = "a"\nexpect = { status = "okay" }\n',
     ["check", "FILE"], "'okay'", "'ok'"),
    ("suite.toml", '[[check]]\nname = "a"\nrobot = ["talos", "g2"]\nexpect = { fell = false }\n',
     ["check", "FILE"], "'g2'", "'g1'"),
    ("sweep.toml", '[grid]\n"pattern.metod" = ["pzcsa", "preview"]\n',
     ["sweep", "FILE"], "'metod'", "'pattern.method'"),
    ("sweep.toml", '[[cases]]\nrobot = "g1"\nscenario = "forwad"\n',
     ["sweep", "FILE"], "'forwad'", "'forward'"),
    ("sweep.toml", '[[cases]]\nmethod = "preview"\n',
     ["sweep", "FILE"], "'method'", "'pattern.method'"),
    ("plan.toml", PLAN.replace("x_m", "x"), ["run", "--scenario", "FILE"], "'x'", "'x_m'"),
    ("plan.toml", PLAN.replace("'left'", "'lef'"), ["run", "--scenario", "FILE"], "'lef'", "'left'"),
    ("robot.toml", _robot_file("step_heigth_m ="), ["run", "--robot", "FILE"], "'step_heigth_m'",
     "'walk.step_height_m'"),
    ("config.toml", "[stabilizer]\nenable = false\n", ["run", "--config", "FILE"], "'enable'",
     "'stabilizer.enabled'"),
    (None, None, ["run", "--method", "prevew"], "'prevew'", "'preview'"),
    (None, None, ["run", "--robot", "talso"], "'talso'", "'talos'"),
]


@pytest.mark.parametrize("name, text, argv, bad, good", BAD_INPUTS)
def test_a_bad_input_is_one_line_naming_it_and_the_closest_good_one(tmp_path, capsys, name, text, argv, bad, good):
    files = []
    if name is not None:
        (tmp_path / name).write_text(text)
        files = [name]
    argv = [str(tmp_path / name) if a == "FILE" else a for a in argv]
    code = main([*argv, "--out", str(tmp_path / "out")])
    out, err = capsys.readouterr()
    assert code == 2, err
    assert err.startswith("humanoid-walk: error: ") and len(err.strip().splitlines()) == 1, err
    assert bad in err and f"did you mean {good}?" in err, err
    assert "Traceback" not in err and out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == files  # nothing written, not even --out


def test_an_api_option_names_the_section_that_has_it():
    import humanoid_walk as hw

    with pytest.raises(hw.UserError, match=r"^options: unknown key 'method' \(did you mean 'pattern.method'\?\)"):
        hw.run(robot="g1", method="preview")
    with pytest.raises(hw.UserError, match=r"pattern: unknown key 'metod' \(did you mean 'pattern.method'\?\)"):
        hw.run(robot="g1", **{"pattern.metod": "preview"})


def test_robot_names_are_case_insensitive_and_listed_from_the_registry(capsys):
    from humanoid_walk.cli.main import build_parser
    from humanoid_walk.cli.run import effective_config
    from humanoid_walk.robot.description import robot_names

    args = build_parser().parse_args(["run", "--robot", "G1"])
    assert effective_config(args).robot == "g1"
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    from humanoid_walk.plan.scenarios import scenario_names

    packed = "".join(capsys.readouterr().out.split())  # argparse wraps lines (and hyphenated names)
    assert f"({','.join(robot_names())})" in packed and "romeo" in packed and "icub" in packed
    assert ",".join(scenario_names()) in packed  # the scenarios too


def test_a_setting_without_effect_is_a_warning_line(tmp_path, capsys):
    blocker = tmp_path / "out"
    blocker.write_text("a file where the run folder would go")
    assert main(["run", "--stepping", "on", "--stabilizer", "off", "--out", str(blocker)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[0].startswith("humanoid-walk: warning: stepping.enabled = true (--stepping on) has no effect "
                               "with stabilizer.enabled = false (--stabilizer off)")
    assert lines[1].startswith("humanoid-walk: error: output ") and len(lines) == 2
