"""`humanoid-walk run --scenario stand`: files, numbers, errors and exit codes."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.config import RunConfig
from humanoid_walk.output.files import read_parquet
from humanoid_walk.paths import models_dir

pytestmark = pytest.mark.sim

COLUMNS = {"t", "base_x", "base_y", "base_z", "com_x", "com_y", "com_z", "zmp_measured_x", "zmp_measured_y",
           "zmp_margin_m", "fz_left", "fz_right", "support"}
METRICS = {"robot", "scenario", "fell", "fall_time_s", "sim_time_s", "wall_time_s", "real_time_factor"}


def _run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("robot, extra, seconds", [("g1", [], 5.0), ("talos", ["--duration", "3"], 3.0)])
def test_stand_writes_the_run_folder(tmp_path, capsys, robot, extra, seconds):
    out = tmp_path / "run"
    code, stdout, err = _run(["run", "--scenario", "stand", "--robot", robot, "--out", str(out)] + extra, capsys)
    assert code == 0, err
    assert str(out) in stdout
    ts = read_parquet(out / "timeseries.parquet")
    assert COLUMNS <= set(ts)
    assert len(ts["t"]) == round(seconds / 0.005) + 1
    assert np.diff(ts["t"]) == pytest.approx(0.005, abs=1e-9)
    assert set(ts["support"]) == {"double"}
    metrics = json.loads((out / "metrics.json").read_text())
    assert METRICS <= set(metrics)
    assert metrics["robot"] == robot and metrics["scenario"] == "stand"
    assert metrics["fell"] is False and metrics["fall_time_s"] is None
    assert metrics["sim_time_s"] == pytest.approx(seconds)
    assert metrics["real_time_factor"] == pytest.approx(metrics["sim_time_s"] / metrics["wall_time_s"])
    # the numbers the issue asks of standing still
    after = ts["t"] >= 1.0
    com = np.stack([ts["com_x"], ts["com_y"], ts["com_z"]], axis=1)[after]
    assert np.linalg.norm(com - com[0], axis=1).max() < 0.005
    zmp = np.stack([ts["zmp_measured_x"], ts["zmp_measured_y"]], axis=1)[after]
    assert np.abs(zmp - com[:, :2]).max() < 0.002
    mg = metrics["mass_kg"] * 9.81
    assert np.abs((ts["fz_left"] + ts["fz_right"])[after] / mg - 1).max() < 0.005
    assert (ts["zmp_margin_m"][after] > 0.02).all()
    assert metrics["com_drift_after_settle_m"] < 0.005
    # the saved configuration repeats the run
    saved = RunConfig.from_toml(out / "config.toml")
    assert saved.robot == robot and saved.scenario == "stand"
    assert saved.sim.duration_s == (None if not extra else seconds)


def test_config_file_and_flags(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text('robot = "g1"\nscenario = "stand"\n[sim]\nduration_s = 1.0\n')
    out = tmp_path / "run"
    code, _, err = _run(["run", "--config", str(cfg), "--duration", "0.5", "--out", str(out)], capsys)
    assert code == 0, err
    assert len(read_parquet(out / "timeseries.parquet")["t"]) == 101
    saved = RunConfig.from_toml(out / "config.toml")
    assert saved.robot == "g1" and saved.sim.duration_s == 0.5
    # repeating it from the saved file gives the same numbers
    out2 = tmp_path / "again"
    assert _run(["run", "--config", str(out / "config.toml"), "--out", str(out2)], capsys)[0] == 0
    a, b = read_parquet(out / "timeseries.parquet"), read_parquet(out2 / "timeseries.parquet")
    assert all(np.array_equal(a[k], b[k]) for k in a if k != "support")


def test_default_out_dir_is_new_under_runs(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        assert _run(["run", "--scenario", "stand", "--robot", "g1", "--duration", "0.1"], capsys)[0] == 0
    made = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert len(made) == 2 and all(n.endswith(("-g1-stand", "-g1-stand-2")) for n in made)


@pytest.mark.parametrize("argv, message", [
    (["--robot", "asimo"], "unknown robot 'asimo'"),
    (["--scenario", "moonwalk"], "unknown scenario 'moonwalk'"),
    (["--duration", "0"], "sim.duration_s must be > 0"),
    (["--duration", "-1"], "sim.duration_s must be > 0"),
    (["--duration", "nan"], "sim.duration_s must be finite, got nan"),
    (["--config", "/nonexistent.toml"], "config file not found"),
])
def test_bad_input_is_one_line_exit_2_no_folder(tmp_path, capsys, argv, message):
    out = tmp_path / "run"
    base = ["run", "--scenario", "stand", "--robot", "g1", "--out", str(out)]
    code, _, err = _run(base + argv, capsys)
    assert code == 2
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_unwritable_out_dir(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = _run(["run", "--scenario", "stand", "--robot", "g1", "--duration", "0.1",
                         "--out", str(blocker / "run")], capsys)
    assert code == 2 and "cannot write output folder" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]
    code, _, err = _run(["run", "--scenario", "stand", "--robot", "g1", "--out", str(blocker)], capsys)
    assert code == 2 and "not a folder" in err and blocker.read_text() == "x"


def test_a_fall_exits_3_with_the_files_written(tmp_path, capsys):
    """A Talos with weak leg servos (one description file) collapses: exit 3, fall time reported."""
    text = (models_dir() / "robots" / "talos.toml").read_text()
    weak = text.replace('name = "talos"', 'name = "weak-talos"')
    weak = weak.replace("kp = 5000.0      # N m / rad", "kp = 300.0", 1)
    assert weak != text
    robot = tmp_path / "weak-talos.toml"
    robot.write_text(weak)
    out = tmp_path / "run"
    code, _, err = _run(["run", "--scenario", "stand", "--robot", str(robot), "--out", str(out)], capsys)
    assert code == 3
    assert "the robot fell at t = " in err and len(err.strip().splitlines()) == 1
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["fell"] is True and 0 < metrics["fall_time_s"] < 10
    ts = read_parquet(out / "timeseries.parquet")
    assert ts["t"][-1] == pytest.approx(metrics["fall_time_s"])
    assert ts["base_z"][-1] < 0.6 or metrics["fall_reason"].startswith("trunk tilt")
    assert math.isfinite(metrics["wall_time_s"])
    assert Path(out / "config.toml").is_file()


def test_a_numerical_failure_exits_3_with_the_reason_written(tmp_path, capsys, monkeypatch):
    """The stand runner on a model that diverges (explicit Euler, 20 ms, fall bounds off so that
    it flails until MuJoCo reports NaN): metrics.json holds the reason, one line, exit 3."""
    import dataclasses

    from humanoid_walk.robot.description import FallBounds
    from humanoid_walk.robot.mj_options import MjOptions
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.runner import one_run as run_command
    from humanoid_walk.runner.standing import run_stand

    def diverging(robot, cfg, scenario=None, progress=None):
        desc = robot.desc
        cfg.sim.control_dt_s = 0.02
        desc = dataclasses.replace(desc, fall=FallBounds(-math.inf, math.pi))
        robot = build_robot(desc, cfg, MjOptions(timestep_s=0.02, integrator="euler"))
        return run_stand(robot, cfg)

    monkeypatch.setitem(run_command.SCENARIOS, "stand", diverging)
    out = tmp_path / "run"
    code, _, err = _run(["run", "--scenario", "stand", "--robot", "g1", "--out", str(out)], capsys)
    assert code == 3
    assert "numerical failure in the simulation near t = " in err and len(err.strip().splitlines()) == 1
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["failure"].startswith("numerical failure") and metrics["sim_time_s"] < 10
    assert (out / "timeseries.parquet").is_file()


@pytest.fixture(scope="module")
def short_stand():
    """A 0.5 s stand of G1 through `run_stand`, and its robot and configuration."""
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.runner.standing import run_stand

    cfg = RunConfig(robot="g1", scenario="stand")
    cfg.sim.duration_s = 0.5
    robot = build_robot("g1", cfg)
    return robot, cfg, run_stand(robot, cfg)


def test_stand_columns_are_the_walking_column_builder_on_the_same_trace(short_stand):
    """The stand's columns are, to the bit and in the same order, what the walking path's
    measurement and column builder give for a trace of the same ticks, stepped here."""
    from humanoid_walk.measure.contact import measure_trace
    from humanoid_walk.runner.columns import EXTRA_COLUMNS, TRACE_COLUMNS, trace_columns
    from humanoid_walk.sim.simulation import Simulation
    from humanoid_walk.sim.trace import Trace

    robot, cfg, result = short_stand
    sim = Simulation(robot.mj, cfg.sim.control_dt_s)
    n = round(0.5 / sim.control_dt_s)
    trace = Trace(sim, n + 1)
    trace.add()
    hold = sim.data.ctrl.copy()
    for _ in range(n):
        sim.advance(hold)
        trace.add()
    want = trace_columns(trace, measure_trace(trace, robot.desc.foot))
    got = result.columns
    assert list(got) == list(want) == list(TRACE_COLUMNS)
    assert not set(got) & set(EXTRA_COLUMNS)  # a walk's own columns come after these
    for name, col in want.items():
        if name == "support":
            assert got[name] == col
        else:
            assert np.array_equal(got[name], col, equal_nan=True), name


def test_stand_measures_what_the_per_tick_functions_give(short_stand):
    """The stand's after-the-loop measurement against each tick's `tick_contacts` (the walking
    loop's feedback), `support_polygon` and `signed_margin` on a trace stepped here: equal to
    rounding, polygons and labels exactly."""
    from humanoid_walk.measure.contact import SUPPORT_LABELS, trace_tick_contacts
    from humanoid_walk.measure.support_polygon import signed_margin, support_polygon
    from humanoid_walk.sim.simulation import Simulation
    from tests.ticks import Ticks

    robot, cfg, result = short_stand
    sim = Simulation(robot.mj, cfg.sim.control_dt_s)
    hold = sim.data.ctrl.copy()
    ticks = Ticks(sim, len(result.columns["t"]))
    for _ in range(len(result.columns["t"]) - 1):
        ticks.step(hold)
    tr = ticks.trace
    z = [trace_tick_contacts(tr, k) for k in range(tr.n)]
    contact = [c.force_N[:, 2] > 5.0 for c in z]
    polys = [support_polygon(tr.sole_pos_m[k], tr.sole_rot[k], robot.desc.foot, contact[k]) for k in range(tr.n)]
    ts = result.columns
    per_tick = {
        "t": tr.t_s[:tr.n], "base_z": tr.qpos[:tr.n, 2], "com_x": tr.com_m[:tr.n, 0],
        "fz_left": [c.force_N[0, 2] for c in z], "fz_right": [c.force_N[1, 2] for c in z],
        "zmp_measured_x": [c.zmp_xy_m[0] for c in z], "zmp_measured_y": [c.zmp_xy_m[1] for c in z],
        "cop_left_x": [c.cop_xy_m[0, 0] for c in z], "cop_right_y": [c.cop_xy_m[1, 1] for c in z],
        "zmp_margin_m": [signed_margin(c.zmp_xy_m, p) for c, p in zip(z, polys)],
    }
    for name, want in per_tick.items():
        np.testing.assert_allclose(ts[name], want, rtol=0, atol=1e-12, err_msg=name)
    assert ts["support"] == [SUPPORT_LABELS[int(a) + 2 * int(b)] for a, b in contact]
    assert len(result.log.support_polygons) == len(z)
    for poly, want in zip(result.log.support_polygons, polys):
        assert np.array_equal(poly, want)
