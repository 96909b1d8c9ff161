"""`humanoid-walk sweep`: bad files stop before anything is written, a killed sweep leaves a whole
results.parquet that --resume completes without duplicates, and --save keeps the run folders."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

import humanoid_walk as hw
from humanoid_walk.cli.main import main
from tests.experiments.sweeps import SHORT_SWEEP, without_timing


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(SHORT_SWEEP)
    return path


def test_a_bad_case_exits_2_naming_it_and_writes_nothing(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text('[grid]\nrobot = ["talos", "g1"]\n[[cases]]\n"stabilizer.enabled" = "yes"\n')
    code = main(["sweep", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "case 3 (stabilizer.enabled=yes): stabilizer.enabled must be true or false, got 'yes'" in err
    assert not (tmp_path / "out").exists()


def test_bad_options_exit_2(sweep_file, tmp_path, capsys):
    assert main(["sweep", str(sweep_file), "--workers", "0", "--out", str(tmp_path / "o")]) == 2
    assert "--workers must be >= 1, got 0" in capsys.readouterr().err
    assert main(["sweep", str(sweep_file), "--save", "everything"]) == 2
    assert main(["sweep", str(tmp_path / "missing.toml")]) == 2
    assert "sweep file not found" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


class _Engine:
    """Outcomes without runs: the first case raised, the others walked (or fell)."""

    name = "fake"

    def run(self, tasks):
        from humanoid_walk.experiments.case_run import CaseOutcome, outcome

        for i, task in enumerate(tasks):
            if i == 0:
                yield CaseOutcome(task.case_id, "error", "RuntimeError: boom at walk.py:12")
            else:
                yield outcome(task.case_id, {"fell": i == 2, "fall_reason": "trunk tilt", "steps_planned": 16,
                                             "steps_completed": 16, "zmp_margin_min_single_support_m": 0.02})


def test_a_sweep_with_an_error_case_exits_1_with_the_count_and_the_first_error(sweep_file, tmp_path, capsys,
                                                                               monkeypatch):
    from humanoid_walk.experiments import engines

    monkeypatch.setattr(engines, "make_engine", lambda *a: _Engine())
    assert main(["sweep", str(sweep_file), "--out", str(tmp_path / "out")]) == 1
    out, err = capsys.readouterr()
    assert ": 2 ok, 1 fell, 1 error" in out.splitlines()[0]
    first = _rows(tmp_path / "out")[0]["case_id"]
    line = f"1 case raised (status error); the first, {first}: RuntimeError: boom at walk.py:12"
    assert out.rstrip().endswith(line) and err == f"humanoid-walk: sweep: {line}\n"
    assert [r["status"] for r in _rows(tmp_path / "out")] == ["error", "ok", "fell", "ok"]


def _rows(out) -> list[dict]:
    return pq.read_table(out / "results.parquet").to_pylist()


@pytest.mark.sim
def test_a_killed_sweep_resumes_without_duplicates(sweep_file, tmp_path, capsys, local_rows):
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "humanoid_walk.cli", "sweep", str(sweep_file), "--out", str(out),
                             "--workers", "1", "--quiet"], start_new_session=True, stderr=subprocess.PIPE)
    try:
        while proc.poll() is None and not (out / "results.parquet").exists():
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its worker, mid-run
        proc.wait()
    done = _rows(out)  # a whole file of the cases finished before the kill
    assert 1 <= len(done) < 4 and {r["status"] for r in done} == {"incomplete"}  # 1.5 s of 16 steps
    assert main(["sweep", str(sweep_file), "--out", str(out), "--workers", "1"]) == 2
    assert "pass --resume" in capsys.readouterr().err
    assert main(["sweep", str(sweep_file), "--out", str(out), "--workers", "2", "--resume", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["ran"], report["skipped"], report["counts"]["incomplete"]) == (4 - len(done), len(done), 4)
    rows = _rows(out)
    assert [r["case_id"] for r in rows] == [r["case_id"] for r in local_rows]  # no duplicates, file order
    assert without_timing(rows) == without_timing(local_rows)
    assert sorted(p.name for p in (out / "runs").iterdir()) == sorted(r["case_id"] for r in rows)
    assert (out / "sweep.toml").read_text() == SHORT_SWEEP


@pytest.mark.sim
def test_save_all_keeps_the_whole_run_folder(tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text('[[cases]]\nrobot = "g1"\n"sim.duration_s" = 0.3\n')
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--save", "all", "--workers", "1", "--quiet"]) == 0
    (row,) = _rows(tmp_path / "out")
    folder = tmp_path / "out" / "runs" / row["case_id"]
    assert sorted(p.name for p in folder.iterdir()) == ["config.toml", "metrics.json", "recording.rrd",
                                                          "timeseries.parquet"]
    assert row["ticks"] == 60 and row["record_wall_time_s"] > 0


@pytest.mark.sim
def test_save_timeseries_keeps_run_folders(tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text('[[cases]]\nrobot = "g1"\n"sim.duration_s" = 0.5\n')
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--save", "timeseries", "--workers", "1"]) == 0
    text = capsys.readouterr().out
    assert "1 cases (1 run now, 0 already done)" in text and ": 0 ok, 1 incomplete, 0 error" in text
    (row,) = _rows(tmp_path / "out")
    run = hw.load_run(tmp_path / "out" / "runs" / row["case_id"])
    assert run.timeseries.num_rows == row["ticks"] == 100
    assert run.metrics["zmp_error_rms_m"] == row["zmp_error_rms_m"] and run.config.robot == "g1"
