"""`humanoid-walk run` for walking: a user's plan file, the run folder, exact repeats, bad plans."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.output.files import read_parquet

pytestmark = pytest.mark.sim

SHORT_PLAN = """
description = "two steps forward"
start_hold_s = 1.0
end_hold_s = 0.5
[[steps]]
side = "left"
x_m = 0.15
y_m = 0.085
[[steps]]
side = "right"
x_m = 0.15
y_m = -0.085
"""


def _run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("plans") / "two_steps.toml"
    path.write_text(SHORT_PLAN)
    return path


@pytest.fixture(scope="module")
def first_run(plan_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "walk"
    code = main(["run", "--scenario", str(plan_file), "--out", str(out), "--quiet"])
    return code, out


def test_a_plan_file_walks_and_writes_the_folder(first_run, plan_file):
    code, out = first_run
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == ["config.toml", "metrics.json", "recording.rrd",
                                                       "timeseries.parquet"]
    m = json.loads((out / "metrics.json").read_text())
    assert m["scenario"] == plan_file.stem and m["method"] == "pzcsa" and m["stabilizer"] == "on"
    assert m["steps_planned"] == 2 and m["steps_completed"] == 2 and not m["fell"]
    assert m["status"] == "ok" and m["zmp_margin_min_single_support_m"] > 0
    ts = read_parquet(out / "timeseries.parquet")
    n = len(ts["t"])
    assert n == m["ticks"]
    for col in ("zmp_desired_x", "zmp_ref_y", "com_ref_z", "support_planned", "left_sole_planned_x",
                "zmp_measured_x", "zmp_margin_m", "fz_left", "fz_right", "support", "base_z"):
        assert len(ts[col]) == n, col
    # the final feet stand where the plan put them (metres)
    assert ts["left_sole_x"][-1] == pytest.approx(0.15, abs=0.02)
    assert ts["right_sole_x"][-1] == pytest.approx(0.15, abs=0.02)
    # the recording holds the measured ZMP of timeseries.parquet, the blueprint and the meshes
    from rerun.chunk import RrdReader

    from tests.output.small_scene import read_entities

    assert RrdReader(str(out / "recording.rrd")).blueprints()
    ents = read_entities(out / "recording.rrd")
    for axis in "xy":
        got = np.array([row[0] for row in ents[f"/plots/zmp_{axis}/sim/measured"]["Scalars:scalars"]], dtype=float)
        want = ts[f"zmp_measured_{axis}"]
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
        assert np.nanmax(np.abs(got - want)) < 1e-9
    meshes = [e for e, c in ents.items() if "Mesh3D:vertex_positions" in c and e.startswith("/world/robot/")]
    assert len(meshes) > 20  # Talos' visual meshes
    assert "/world/footsteps/left" in ents and "/world/support_polygon" in ents


def test_config_toml_repeats_the_run_exactly(first_run, tmp_path, capsys):
    _, out = first_run
    again = tmp_path / "again"
    code, stdout, _ = _run(["run", "--config", str(out / "config.toml"), "--out", str(again), "--json",
                            "--no-rrd"], capsys)
    assert code == 0
    a = json.loads((out / "metrics.json").read_text())
    b = json.loads(stdout)
    assert b == json.loads((again / "metrics.json").read_text())
    for key in a:
        if key not in ("wall_time_s", "loop_wall_time_s", "execute_wall_time_s", "real_time_factor",
                       "wall_per_tick_us", "record_wall_time_s", "record_overhead_fraction", "parameters"):
            assert a[key] == b[key], key
    ta, tb = read_parquet(out / "timeseries.parquet"), read_parquet(again / "timeseries.parquet")
    np.testing.assert_array_equal(ta["zmp_measured_x"], tb["zmp_measured_x"])


BAD_PLANS = [
    ("[[steps]]\nside = 'left'\nx_m = 0.1\n", "y_m"),                                   # missing field
    ("[[steps]]\nside = 'left'\nx_m = nan\ny_m = 0.085\n", "nan"),                       # NaN
    ("[[steps]]\nside = 'left'\nx_m = 0.9\ny_m = 0.085\n", "step 1 (left foot)"),                    # unreachable
    ("[[steps]]\nside = 'left'\nx_m = 0.1\ny_m = 0.085\nsingle_support_s = -1\n", "single_support_s"),
    ("[[steps]]\nside = 'left'\nx_m = 0.1\ny_m = 0.085\ncolour = 'red'\n", "colour"),    # unknown key
    ("[[steps]]\nside = 'left'\nx_m = 0.1\ny_m = 0.085\n[push]\nforce_n = 50\nduration_s = 0.1\ntime_s = 0.5\n"
     "direction = 'left'\ndirection_deg = 90\n", "push: give 'direction' or 'direction_deg', not both"),
    ("[[steps]]\nside = 'left'\nx_m = 0.1\ny_m = 0.085\n[[push]]\nforce_n = 50\nduration_s = 0.1\ntime_s = 0.5\n"
     "direction_deg = nan\n", "push[0].direction_deg must be finite, got nan"),
]


@pytest.mark.parametrize("text, word", BAD_PLANS)
def test_a_bad_plan_is_one_line_exit_2_and_no_folder(tmp_path, capsys, text, word):
    plan = tmp_path / "bad.toml"
    plan.write_text(text)
    out = tmp_path / "run"
    code, _, err = _run(["run", "--scenario", str(plan), "--out", str(out)], capsys)
    assert code == 2
    assert word in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bad.toml"]


@pytest.mark.parametrize("argv, word", [
    (["--method", "magic"], "magic"),
    (["--poles", "0.9,1.2"], "1.2"),
    (["--n-order", "0"], "n_order"),
    (["--robot", "asimo"], "asimo"),
    (["--scenario", "missing/plan.toml"], "missing/plan.toml"),
    (["--com-height", "-1"], "com_height"),
    (["--config", "nowhere.toml"], "nowhere.toml"),
])
def test_bad_flags_are_one_line_exit_2(tmp_path, capsys, argv, word):
    out = tmp_path / "run"
    code, _, err = _run(["run", *argv, "--out", str(out)], capsys)
    assert code == 2 and word in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_a_duration_that_cuts_the_plan_is_said_in_words_and_in_metrics_json(tmp_path, capsys):
    out = tmp_path / "short"
    code, stdout, err = _run(["run", "--robot", "g1", "--duration", "2", "--no-rrd", "--out", str(out)], capsys)
    assert code == 0 and err == ""  # the run did what it was asked; its status says how far it got
    first = stdout.splitlines()[0]
    assert first == ("g1 forward (pzcsa, stabilizer on): status incomplete: the duration (2.00 s simulated) "
                     "ended the run before the plan: steps 1/16 completed")
    m = json.loads((out / "metrics.json").read_text())
    assert (m["status"], m["steps_completed"], m["steps_planned"], m["fell"]) == ("incomplete", 1, 16, False)


def test_an_ik_failure_ends_the_run_with_exit_3_and_the_reason(plan_file, tmp_path, capsys, monkeypatch):
    """An infeasible whole-body IK (placo raises) ends the run: the reason in metrics.json, exit 3."""
    from humanoid_walk.control import whole_body_ik as kinematics

    calls = {"n": 0}
    real = kinematics.WholeBodyIK.solve

    def failing(self, targets, predict=False):
        calls["n"] += 1
        if calls["n"] > 80:  # after the warm-up and about the first second (50 solves / s)
            raise kinematics.RunFailed("whole-body IK failed: Infeasible QP")
        return real(self, targets, predict)

    monkeypatch.setattr(kinematics.WholeBodyIK, "solve", failing)
    out = tmp_path / "run"
    code, _, err = _run(["run", "--scenario", str(plan_file), "--stabilizer", "off", "--out", str(out), "--quiet"],
                        capsys)
    assert code == 3
    assert "Infeasible QP" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    m = json.loads((out / "metrics.json").read_text())
    assert m["failure"] == "whole-body IK failed: Infeasible QP" and m["sim_time_s"] < 2.0
    assert m["status"] == "failed"
    assert (out / "timeseries.parquet").is_file()
