"""The Ray engine (a local Ray of 2 CPUs, started once per test session): the rows of the local
engine, a dead actor recorded as its case's error, and one line with exit 2 without Ray or
without a reachable cluster."""

from __future__ import annotations

import socket
import sys

import pytest

from humanoid_walk.cli.main import main
from tests.experiments.sweeps import SHORT_SWEEP, crashing_runner, without_timing


@pytest.fixture(scope="session")
def ray_session():
    ray = pytest.importorskip("ray", reason="the test extras install Ray")
    if not ray.is_initialized():
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="error")
    yield ray
    ray.shutdown()


@pytest.mark.sim
def test_the_rows_of_the_local_engine(ray_session, short_sweep, local_rows, tmp_path):
    from humanoid_walk.experiments.ray_engine import RayEngine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep

    report = run_sweep(short_sweep, RayEngine(2), SweepOptions(out=tmp_path, progress=False))
    assert report.counts["incomplete"] == 4  # 1.5 s of a 16-step plan
    assert without_timing(report.rows) == without_timing(local_rows)


@pytest.mark.sim
def test_a_dead_actor_is_recorded_and_replaced(ray_session, short_sweep, local_rows, tmp_path):
    from humanoid_walk.experiments.ray_engine import RayEngine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep

    engine = RayEngine(2, runner=crashing_runner)
    report = run_sweep(short_sweep, engine, SweepOptions(out=tmp_path, progress=False))
    assert report.counts == {"ok": 0, "zmp_outside": 0, "incomplete": 3, "fell": 0, "failed": 0, "error": 1}
    dead = next(r for r in report.rows if r["status"] == "error")
    assert (dead["robot"], dead["pattern.method"]) == ("g1", "preview")
    assert dead["error"].startswith("the Ray worker died running this case")
    ok = [r for r in report.rows if r["status"] == "incomplete"]
    assert without_timing(ok) == without_timing([r for r in local_rows if r["case_id"] != dead["case_id"]])


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(SHORT_SWEEP)
    return path


def test_without_ray_one_line_says_how_to_install_it(sweep_file, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    assert main(["sweep", str(sweep_file), "--engine", "ray", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err == ("humanoid-walk: error: the ray engine needs Ray: pip install 'humanoid-walk[ray]' "
                   "(or pip install ray)\n")
    assert not (tmp_path / "out").exists()


def _closed_port() -> int:
    """A port that nothing listens on (bound, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("how", ["--address", "RAY_ADDRESS"])
def test_an_unreachable_cluster_exits_2(sweep_file, tmp_path, monkeypatch, capsys, how):
    pytest.importorskip("ray", reason="the test extras install Ray")
    address = f"127.0.0.1:{_closed_port()}"
    argv = ["sweep", str(sweep_file), "--engine", "ray", "--out", str(tmp_path / "out")]
    if how == "RAY_ADDRESS":
        monkeypatch.setenv("RAY_ADDRESS", address)
    else:
        argv += ["--address", address]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"humanoid-walk: error: cannot reach the Ray cluster at '{address}': ")
    assert len(err.splitlines()) == 1 and not (tmp_path / "out").exists()
