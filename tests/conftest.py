"""Shared fixtures (shared test data lives in plain modules beside the tests, e.g. sway.py)."""

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def _model_cache_in_tmp(tmp_path_factory):
    """Compiled models go to a per-session folder, not ~/.cache (through os.environ, so that the
    CLI subprocesses of the tests inherit it)."""
    old = os.environ.get("HUMANOID_WALK_CACHE")
    os.environ["HUMANOID_WALK_CACHE"] = str(tmp_path_factory.mktemp("model-cache"))
    yield
    if old is None:
        os.environ.pop("HUMANOID_WALK_CACHE", None)
    else:
        os.environ["HUMANOID_WALK_CACHE"] = old


@pytest.fixture
def sent_ctrl(monkeypatch):
    """The servo targets (MuJoCo ctrl) of every control tick the test's runs send, in order."""
    import numpy as np

    from humanoid_walk.sim import simulation as sim_module

    sent = []
    real = sim_module.Simulation.advance

    def spy(self, ctrl, check=True):
        sent.append(np.array(ctrl))
        return real(self, ctrl, check)

    monkeypatch.setattr(sim_module.Simulation, "advance", spy)
    return sent


def pytest_collection_modifyitems(config, items):
    # `slow` tests run only when -m names them: a default in addopts (-m 'not slow') would be
    # replaced by any -m on the command line, and -m 'not sim' would run them
    if "slow" not in (config.getoption("markexpr") or ""):
        slow = [item for item in items if item.get_closest_marker("slow")]
        if slow:
            config.hook.pytest_deselected(items=slow)
            items[:] = [item for item in items if not item.get_closest_marker("slow")]

@pytest.fixture(scope="session")
def short_sweep(tmp_path_factory):
    """The four cases of `tests.experiments.sweeps.SHORT_SWEEP`."""
    from humanoid_walk.experiments.sweep_file import read_sweep
    from tests.experiments.sweeps import SHORT_SWEEP

    path = tmp_path_factory.mktemp("sweeps") / "short.toml"
    path.write_text(SHORT_SWEEP)
    return read_sweep(path)


@pytest.fixture(scope="session")
def local_rows(short_sweep, tmp_path_factory):
    """The short sweep's rows with one local worker: the reference of the other engines and counts."""
    from humanoid_walk.experiments.local_engine import LocalEngine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep

    out = tmp_path_factory.mktemp("sweep-local-1")
    report = run_sweep(short_sweep, LocalEngine(1), SweepOptions(out=out, progress=False))
    return report.rows


def pytest_report_header(config):
    """The versions of the bounded dependencies this run tests (CI logs say which ones ran)."""
    from tests.dependencies import header_line

    return header_line()
