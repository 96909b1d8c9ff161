"""`humanoid-walk check`: a failing threshold exits 1 and is named with its measured value, the
JUnit report says the same, a bad suite exits 2, and the default suite passes (slow)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from humanoid_walk.cli.main import main

SUITE = """
[base]
"sim.duration_s" = 1.5
[[check]]
name = "standing start"
robot = ["talos", "g1"]
expect = { fell = false, ticks = 300, zmp_error_rms_m = "<= 0.01" }
"""
"""Talos's reference ZMP error over its first 1.5 s is 12.0 mm, G1's 8.8 mm."""

DEFAULT_SUITE = Path(__file__).parents[2] / "models" / "suites" / "default.toml"
TERRAIN_SUITE = DEFAULT_SUITE.with_name("terrain.toml")


@pytest.mark.sim
def test_a_failing_threshold_exits_1_and_is_named(tmp_path, capsys):
    suite = tmp_path / "suite.toml"
    suite.write_text(SUITE)
    junit = tmp_path / "report.xml"
    assert main(["check", str(suite), "--junit", str(junit), "--workers", "2"]) == 1
    out = capsys.readouterr().out
    # 1.5 s cuts the plan: the status says so, the thresholds judge what was measured
    assert ("| standing start | robot=talos | incomplete | FAIL | zmp_error_rms_m = 0.0119603 (expected <= 0.01) |"
            in out)
    assert "| standing start | robot=g1 | incomplete | pass |  |" in out and "1 of 2 cases pass, 1 fail" in out
    suite_el = ET.parse(junit).getroot().find("testsuite")
    assert (suite_el.get("tests"), suite_el.get("failures"), suite_el.get("errors")) == ("2", "1", "0")
    talos, g1 = suite_el.findall("testcase")
    assert talos.find("failure").get("message") == "zmp_error_rms_m = 0.0119603 (expected <= 0.01)"
    assert g1.find("failure") is None and g1.get("name") == "robot=g1"
    assert set(g1.attrib) == {"classname", "name", "time"}  # the standard attributes only
    props = {p.get("name"): p.get("value") for p in g1.find("properties")}
    assert props["status"] == "incomplete" and props["ticks"] == "300" and props["fell"] == "False"
    assert props["zmp_error_rms_m.expected"] == "<= 0.01" and float(props["zmp_error_rms_m"]) < 0.01
    assert "zmp_error_rms_m = 0.00" in g1.find("system-out").text and ": pass" in g1.find("system-out").text


def test_a_bad_suite_exits_2_before_running_and_its_report_names_the_problem(tmp_path, capsys):
    suite = tmp_path / "suite.toml"
    suite.write_text('[[check]]\nname = "x"\nexpect = { zmp_error_rms_m = "~ 0.01" }\n')
    assert main(["check", str(suite), "--junit", str(tmp_path / "r.xml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("humanoid-walk: error: ") and "'~ 0.01' is not \"OP NUMBER\"" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "out").exists()  # nothing ran
    suite_el = ET.parse(tmp_path / "r.xml").getroot().find("testsuite")
    assert (suite_el.get("tests"), suite_el.get("failures"), suite_el.get("errors")) == ("1", "0", "1")
    (case,) = suite_el.findall("testcase")
    assert "'~ 0.01' is not \"OP NUMBER\"" in case.find("error").get("message")


def test_the_suites_cover_every_built_in_scenario_on_both_robots():
    """The default suite every flat scenario, the terrain suite the terrain ones (the scenarios
    with a [terrain]), on Talos and G1 with the defaults."""
    from humanoid_walk.experiments.check_suite import read_suite, suite_sweep
    from humanoid_walk.plan.scenarios import scenario_dir, scenario_names
    from humanoid_walk.toml_tables import read_toml

    terrain = {s for s in scenario_names() if "terrain" in read_toml(scenario_dir() / f"{s}.toml", "scenario")}
    for suite, names in ((DEFAULT_SUITE, set(scenario_names()) - terrain), (TERRAIN_SUITE, terrain)):
        cases = suite_sweep(read_suite(suite)).cases
        assert sorted((c.config.robot, c.config.scenario) for c in cases) == sorted(
            (r, s) for r in ("talos", "g1") for s in names)
        assert all(c.config.stabilizer.enabled and c.config.pattern.method == "pzcsa" for c in cases)


@pytest.mark.slow
@pytest.mark.sim
def test_the_default_suite_passes(tmp_path, capsys):
    code = main(["check", str(DEFAULT_SUITE), "--workers", "2", "--out", str(tmp_path / "out")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "20 of 20 cases pass" in out
    import pyarrow.parquet as pq

    from humanoid_walk.experiments.check_suite import KNOWN

    rows = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    not_ok = {(r["robot"], r["scenario"]): r["status"] for r in rows if r["status"] != "ok"}
    assert len(rows) == 20 and not_ok == {}
    assert set().union(*rows) - {"case_id"} <= KNOWN  # standing's metrics too
