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
